// The learner configs THROUGH THE HOST (framework::run_experiment, plugins from the build tree):
//  - configs/examples/linear_gaussian_learners.yaml: every learner reaches the same estimate,
//    sink.calibration_table's table1.csv agrees with the per-run metrics, the figures exist;
//  - bad input: learner.em on a model without linear dynamics names learner and model.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "estgraph/error.hpp"
#include "estgraph/framework/experiment_runner.hpp"
#include "estgraph/sink.hpp"
#include "learner_host_support.hpp"

namespace {

namespace fs = std::filesystem;
using learner_test::host_options;
using learner_test::read_csv;

fs::path scratch(const std::string& name) {
  const auto path = fs::temp_directory_path() / ("estgraph_test_learners_" + name);
  fs::remove_all(path);
  return path;
}



TEST(LearnersThroughTheHost, EveryLearnerReachesTheSameEstimateAndTheTableSaysSo) {
  auto options = host_options("linear", 20);
  std::map<std::string, std::vector<Eigen::VectorXd>> estimates;
  options.on_run = [&](int, const std::vector<estgraph::ChainResult>& nodes) {
    for (const auto& node : nodes)
      if (node.learner != nullptr) estimates[node.node].push_back(node.learner->parameters);
  };
  const auto result = estgraph::framework::run_experiment(
      fs::path(ESTGRAPH_CONFIG_DIR) / "examples" / "linear_gaussian_learners.yaml", options);
  ASSERT_EQ(result.runs_completed, 20);
  ASSERT_EQ(estimates.size(), 5u);
  // Every learner maximises the same quadratic log-likelihood: same Θ̂ per run to 1e-6
  // (EM stops at a relative change of 1e-10 per iteration; its remaining error is ~1e-9).
  // The augmented state's prior (sigma 100 around the start) pulls its mean by
  // σ²_CRLB / σ²_prior · |Θ_0 − Θ̂| ≈ 1e-3 / 1e4 · 2 = 2e-7: 1e-5 relative there.
  for (const auto& [node, values] : estimates)
    for (std::size_t r = 0; r < values.size(); ++r)
      EXPECT_LT((values[r] - estimates.at("scoring")[r]).norm(),
                (node == "augmented" ? 1e-5 : 1e-6) * estimates.at("scoring")[r].norm())
          << node << " run " << r;

  const auto table = read_csv(options.output_directory / "table1.csv");
  ASSERT_EQ(table.size(), 1u + 5u * 2u);
  ASSERT_EQ(table[0].size(), 10u);
  EXPECT_EQ(table[0][6], "ratio");
  for (std::size_t row = 1; row < table.size(); ++row) {
    const double ratio = std::stod(table[row][6]);
    const double low = std::stod(table[row][7]), high = std::stod(table[row][8]);
    // chi2(19)/19: 2.5 % and 97.5 % quantiles 8.9065 and 32.8523 (NIST tables).
    EXPECT_NEAR(low, 8.9065 / 19.0, 1e-4);
    EXPECT_NEAR(high, 32.8523 / 19.0, 1e-4);
    // var/CRLB of a consistent estimator: inside the 95 % chi-square interval (checked for
    // this seed; a 5 % miss rate per component is expected over seeds).
    EXPECT_GT(ratio, low) << table[row][0] << " " << table[row][1];
    EXPECT_LT(ratio, high) << table[row][0] << " " << table[row][1];
    EXPECT_LT(std::abs(std::stod(table[row][9])), 3.0);
  }
  const std::string md = [&] {
    std::ifstream in(options.output_directory / "table1.md");
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }();
  EXPECT_NE(md.find("| scoring | 20/20 |"), std::string::npos) << md;
  EXPECT_NE(md.find("rts (Θ known)"), std::string::npos) << md;
  if (std::system("command -v gnuplot > /dev/null 2>&1") == 0) {
    for (const char* figure : {"em_estimates.png", "scoring_observability.png", "horizontal_error.png"})
      EXPECT_GT(fs::file_size(options.output_directory / figure), 1000u) << figure;
  }
}

TEST(LearnersThroughTheHost, ModelWithoutLinearDynamicsNamesLearnerAndModel) {
  auto options = host_options("nonlinear", 1);
  options.sets = {};
  const fs::path graph = scratch("nonlinear_graph.yaml");
  {
    std::ofstream out(graph);
    out << "estgraph: 1\nname: em_on_growth\nnodes:\n"
           "  truth: { plugin: model.nonstationary_growth }\n"
           "  data: { plugin: source.model_simulation, params: { epochs: 20, time_step: 1 } }\n"
           "  model: { plugin: model.nonstationary_growth }\n"
           "  ukf: { plugin: filter.ukf }\n  urts: { plugin: smoother.urts }\n"
           "  em: { plugin: learner.em }\n  metrics: { plugin: sink.summary_metrics }\n"
           "edges:\n  - truth -> data -> model -> ukf -> urts -> em -> metrics\n"
           "experiment: { mode: single, seed: 1 }\n";
  }
  try {
    estgraph::framework::run_experiment(graph, options);
    FAIL() << "expected an error";
  } catch (const std::exception& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("learner.em (node 'em') needs a model with linear dynamics"), std::string::npos) << message;
    EXPECT_NE(message.find("(model: node 'model', model.nonstationary_growth)"), std::string::npos) << message;
  }
}

}  // namespace
