// configs/examples/linear_gaussian.yaml run THROUGH THE HOST (framework::run_experiment, plugins
// loaded from the build tree): the KF + RTS results handed to on_run equal the independent
// stacked least-squares solution and the stacked-measurement density to 1e-9 relative. The
// reference matrices are read from the YAML file here with yaml-cpp, not from the plugin.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "estgraph/framework/experiment_runner.hpp"
#include "linear_gaussian_fixture.hpp"

namespace {

Eigen::MatrixXd yaml_matrix(const YAML::Node& node) {
  if (!node) return Eigen::MatrixXd(0, 0);
  const auto rows = static_cast<Eigen::Index>(node.size());
  const auto cols = static_cast<Eigen::Index>(node[0].size());
  Eigen::MatrixXd M(rows, cols);
  for (Eigen::Index i = 0; i < rows; ++i)
    for (Eigen::Index j = 0; j < cols; ++j) M(i, j) = node[i][j].as<double>();
  return M;
}

Eigen::VectorXd yaml_vector(const YAML::Node& node) {
  if (!node) return Eigen::VectorXd(0);
  Eigen::VectorXd v(static_cast<Eigen::Index>(node.size()));
  for (Eigen::Index i = 0; i < v.size(); ++i) v[i] = node[i].as<double>();
  return v;
}

const estgraph::ChainResult* find_node(const std::vector<estgraph::ChainResult>& nodes,
                                       const std::string& name) {
  for (const auto& node : nodes)
    if (node.node == name) return &node;
  return nullptr;
}

}  // namespace

TEST(LinearGaussianThroughTheHost, ExampleGraphEqualsTheStackedProblem) {
  const std::filesystem::path graph =
      std::filesystem::path(ESTGRAPH_CONFIG_DIR) / "examples" / "linear_gaussian.yaml";
  const YAML::Node params = YAML::LoadFile(graph.string())["nodes"]["model"]["params"];
  const Eigen::MatrixXd A = yaml_matrix(params["A"]), B = yaml_matrix(params["B"]),
                        Q = yaml_matrix(params["Q"]), H = yaml_matrix(params["H"]),
                        R = yaml_matrix(params["R"]), P0 = yaml_matrix(params["P0"]);
  const Eigen::VectorXd theta = yaml_vector(params["theta"]), x0 = yaml_vector(params["x0"]);
  Eigen::VectorXd u = yaml_vector(params["u"]);
  if (u.size() == 0) u = Eigen::VectorXd::Zero(A.rows());

  const std::filesystem::path out =
      std::filesystem::temp_directory_path() / "estgraph_test_linear_gaussian_host";
  std::filesystem::remove_all(out);

  estgraph::framework::RunOptions options;
  options.output_directory = out;
  options.runs = 3;
  options.threads = 2;
  options.quiet = true;
  options.plugin_paths = {ESTGRAPH_BUILD_PLUGIN_DIR};
  int calls = 0;
  double worst_mean = 0, worst_covariance = 0, worst_lag_one = 0, worst_likelihood = 0;
  std::vector<double> log_likelihoods(3, 0.0);
  std::vector<Eigen::VectorXd> first_smoothed_mean(3);
  options.on_run = [&](int run, const std::vector<estgraph::ChainResult>& nodes) {
    ++calls;
    const estgraph::ChainResult* rts = find_node(nodes, "rts");
    const estgraph::ChainResult* kf = find_node(nodes, "kf");
    ASSERT_NE(rts, nullptr);
    ASSERT_NE(kf, nullptr);
    ASSERT_NE(rts->smoother, nullptr);
    ASSERT_NE(rts->filter, nullptr);
    ASSERT_NE(rts->data, nullptr);
    ASSERT_EQ(rts->data->epoch_count(), 200);
    int empty = 0;
    for (const auto& epoch : rts->data->epochs) empty += epoch.y.size() == 0;
    EXPECT_EQ(empty, 40);  // observed_rows: every 5th epoch has no fix

    const reference::LinearGaussianProblem problem =
        reference::problem_from_data(A, B, theta, u, Q, H, R, x0, P0, *rts->data);
    const reference::DenseSmoothing dense = reference::solve_dense(problem);
    const double direct = reference::stacked_log_likelihood(problem);
    const double mean_error = fixture::relative_difference(rts->smoother->smoothed_mean, dense.mean);
    const double covariance_error =
        fixture::relative_difference(rts->smoother->smoothed_covariance, dense.covariance);
    const double lag_one_error =
        fixture::relative_difference(rts->smoother->lag_one_covariance, dense.lag_one, 1);
    const double likelihood_error = std::abs(kf->filter->log_likelihood - direct) / std::abs(direct);
    worst_mean = std::max(worst_mean, mean_error);
    worst_covariance = std::max(worst_covariance, covariance_error);
    worst_lag_one = std::max(worst_lag_one, lag_one_error);
    worst_likelihood = std::max(worst_likelihood, likelihood_error);
    EXPECT_LT(mean_error, 1e-9) << "run " << run;
    EXPECT_LT(covariance_error, 1e-9) << "run " << run;
    EXPECT_LT(lag_one_error, 1e-9) << "run " << run;
    EXPECT_LT(likelihood_error, 1e-9) << "run " << run;
    log_likelihoods[static_cast<size_t>(run)] = kf->filter->log_likelihood;
    first_smoothed_mean[static_cast<size_t>(run)] = rts->smoother->smoothed_mean[0];
  };
  const estgraph::framework::ExperimentResult result =
      estgraph::framework::run_experiment(graph, options);
  EXPECT_EQ(calls, 3);
  EXPECT_EQ(result.runs_completed, 3);
  std::printf(
      "[agreement] through the host, 3 runs of T=200: smoothed mean %.3g, covariance %.3g, "
      "lag-one %.3g, log-likelihood %.3g (max relative)\n",
      worst_mean, worst_covariance, worst_lag_one, worst_likelihood);

  // Different runs draw different data; the metrics sink reports the same likelihood.
  EXPECT_NE(log_likelihoods[0], log_likelihoods[1]);
  ASSERT_EQ(result.metrics.size(), 3u);
  for (int run = 0; run < 3; ++run) {
    ASSERT_TRUE(result.metrics[static_cast<size_t>(run)].has_value());
    const estgraph::Metrics& metrics = *result.metrics[static_cast<size_t>(run)];
    ASSERT_TRUE(metrics.count("metrics.kf.log_likelihood")) << "run " << run;
    EXPECT_EQ(metrics.at("metrics.kf.log_likelihood"), log_likelihoods[static_cast<size_t>(run)]);
    EXPECT_TRUE(metrics.count("metrics.rts.rmse.x[m]"));
    EXPECT_TRUE(metrics.count("metrics.kf.mean_nees"));
  }

  // The estimates file of run 0 round-trips the smoothed mean at t = 0 exactly (shortest form).
  std::filesystem::path csv;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(out))
    if (entry.path().filename() == "rts_estimates.csv" &&
        entry.path().parent_path().filename().string().find("0000") != std::string::npos)
      csv = entry.path();
  ASSERT_FALSE(csv.empty()) << "no run-0000 rts_estimates.csv under " << out;
  std::ifstream file(csv);
  std::string header, row;
  std::getline(file, header);
  std::getline(file, row);
  EXPECT_EQ(header.rfind("time[s],x[m],y[m],vx[m/s],vy[m/s],sigma_x[m]", 0), 0u) << header;
  EXPECT_NE(header.find(",true_x[m]"), std::string::npos);
  EXPECT_NE(header.find(",nees,measurements,nis"), std::string::npos);
  std::stringstream fields(row);
  std::string field;
  std::getline(fields, field, ',');  // time
  for (int i = 0; i < 4; ++i) {
    std::getline(fields, field, ',');
    EXPECT_EQ(std::stod(field), first_smoothed_mean[0][i]) << "state " << i;
  }
  std::filesystem::remove_all(out);
}
