// (c) through the host: configs/examples/tight_ukf_true_bias.yaml run by the framework's
// experiment runner (the same code path as `estgraph run`), 10 Monte Carlo runs, with the
// NEES of every run computed from the results the host hands to on_run.
//
// Skipped while source.ins_gnss_simulator does not yet add the pseudoranges of the scenario's
// gnss: section (the coordinator wires navigation::GnssScenarioSimulator into it); from then
// on it checks the whole chain source -> model -> filter.ukf -> smoother.urts as shipped.
#include <gtest/gtest.h>

#include <filesystem>

#include <mutex>

#include "consistency_campaign.hpp"
#include "estgraph/framework/experiment_runner.hpp"
#include "estgraph/run_context.hpp"

namespace {

const std::string kGraph = std::string(ESTGRAPH_CONFIG_DIR) + "/examples/tight_ukf_true_bias.yaml";
const std::string kScenario = std::string(ESTGRAPH_CONFIG_DIR) + "/scenarios/takeoff-510.yaml";

bool source_simulates_gnss() {
  auto source = std::dynamic_pointer_cast<estgraph::Source>(estgraph::testing::create_built_plugin(
      "source.ins_gnss_simulator", "data", {{"scenario", estgraph::Value::string(kScenario)}}));
  estgraph::NullReporter reporter;
  estgraph::RunContext context;
  context.seed = 1;
  context.reporter = &reporter;
  const estgraph::DataSetPtr data = source->generate(context);
  return !data->epochs.empty() && data->epochs.front().y.size() > 0;
}

}  // namespace

TEST(TightUkfHost, ExampleGraphIsConsistentOverTenRuns) {
  if (!source_simulates_gnss())
    GTEST_SKIP() << "source.ins_gnss_simulator does not add pseudoranges yet (gnss: section not wired)";
  estgraph::framework::RunOptions options;
  options.runs = 10;
  options.threads = 2;
  options.quiet = true;
  options.output_directory = std::string(TIGHT_INS_GPS_OUTPUT_DIR) + "/host_tight_ukf_true_bias";
  std::filesystem::remove_all(options.output_directory);  // this test's own folder
  estgraph::testing::CampaignAccumulator accumulator;
  std::mutex mutex;
  int chains = 0;
  options.on_run = [&](int, const std::vector<estgraph::ChainResult>& nodes) {
    for (const estgraph::ChainResult& chain : nodes) {
      if (chain.node != "smoother" || chain.model == nullptr || chain.filter == nullptr || chain.smoother == nullptr)
        continue;
      std::lock_guard<std::mutex> lock(mutex);
      accumulator.add_run(*chain.model, *chain.filter, *chain.smoother);
      ++chains;
    }
  };
  const estgraph::framework::ExperimentResult result = estgraph::framework::run_experiment(kGraph, options);
  ASSERT_EQ(result.runs_completed, 10);
  ASSERT_EQ(chains, 10);
  const estgraph::testing::CampaignResult r = accumulator.finish(result.wall_time_seconds / 10.0);
  estgraph::testing::print_campaign("host: configs/examples/tight_ukf_true_bias.yaml, 10 runs", r);
  for (const auto* s : {&r.filtered, &r.smoothed})
    for (const auto* n : {&s->horizontal, &s->vertical, &s->full})
      EXPECT_NEAR(n->time_average(), n->dimension, 3.5 * n->standard_error() + 0.02 * n->dimension);
  EXPECT_LT(r.smoothed.horizontal_rms, r.filtered.horizontal_rms);
}
