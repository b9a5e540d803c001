// The experiment runner through its C++ API (framework/include/estgraph/framework/
// experiment_runner.hpp), on the test plugins: determinism across thread counts, seed
// derivation, learner plumbing, sweeps, failures, cancellation, results folder contents.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <algorithm>
#include <map>
#include <set>
#include <sstream>

#include "estgraph/error.hpp"
#include "estgraph/framework/experiment_runner.hpp"
#include "estgraph/framework/plugin_registry.hpp"
#include "estgraph/framework/results_folder.hpp"
#include "estgraph/framework/usable_cpus.hpp"
#include "estgraph/random.hpp"
#include "estgraph/source.hpp"
#include "../support/test_files.hpp"

namespace fw = estgraph::framework;
namespace fs = std::filesystem;

namespace {

const fs::path kGraphs = ESTGRAPH_FRAMEWORK_GRAPHS;
const fs::path kWork = ESTGRAPH_TEST_WORK_DIR;
const fs::path kGood = fs::path(ESTGRAPH_TEST_PLUGIN_DIR) / "good";

using estgraph::testing::read_file;

/// Every file under `root`, relative path -> content.
std::map<std::string, std::string> tree(const fs::path& root) {
  std::map<std::string, std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(root))
    if (e.is_regular_file()) out[fs::relative(e.path(), root).string()] = read_file(e.path());
  return out;
}

fw::RunOptions options(const std::string& out, int threads) {
  // Each test starts from nothing (a folder left by an older estgraph has no marker and would
  // be refused); reruns into estgraph's own folders are tested in results_folder_safety_test.
  estgraph::testing::remove_results_folders(kWork / out);
  fw::RunOptions o;
  o.output_directory = kWork / out;
  o.threads = threads;
  o.plugin_paths = {kGood};
  o.quiet = true;
  return o;
}

TEST(Runner, TwentyRunCampaignIsBitIdenticalWithOneAndTwoThreads) {
  const fw::ExperimentResult one = fw::run_experiment(kGraphs / "toy_chain.yaml", options("det_1", 1));
  const fw::ExperimentResult two = fw::run_experiment(kGraphs / "toy_chain.yaml", options("det_2", 2));
  ASSERT_EQ(one.runs_completed, 20);
  ASSERT_EQ(two.runs_completed, 20);
  for (int r = 0; r < 20; ++r) {
    ASSERT_TRUE(one.metrics[r] && two.metrics[r]);
    ASSERT_EQ(one.metrics[r]->size(), two.metrics[r]->size());
    for (const auto& [name, value] : *one.metrics[r]) {
      const double other = two.metrics[r]->at(name);
      EXPECT_EQ(std::memcmp(&value, &other, sizeof value), 0) << "run " << r << " " << name;
    }
  }
  auto a = tree(kWork / "det_1"), b = tree(kWork / "det_2");
  a.erase("timing.json");  // the wall time and thread count (docs/campaigns.md)
  b.erase("timing.json");
  // graph, resolved, metrics.csv, summary.json, runs.journal, the marker, campaign.txt + per
  // run: metrics.json and 2 CSVs
  EXPECT_EQ(a.size(), 7u + 20u * 3u);
  EXPECT_EQ(a.size() + 1, b.size() + 1);
  for (const auto& [name, content] : a) EXPECT_EQ(content, b[name]) << name;
  // Runs differ from each other (seeds are per run).
  EXPECT_NE(one.metrics[0]->at("csv.kf.final_mean"), one.metrics[1]->at("csv.kf.final_mean"));
}

TEST(Runner, EachNodeDrawsFromItsDocumentedSeed) {
  // The data of run r must be what source.toy_random makes from
  // derive(derive(master, r), hash("data")) — checked by generating it independently.
  std::map<int, std::vector<double>> seen;
  fw::RunOptions o = options("seeds", 2);
  o.runs = 5;
  o.on_run = [&](int run, const std::vector<estgraph::ChainResult>& nodes) {
    const estgraph::DataSet& d = *nodes[0].data;
    ASSERT_EQ(nodes[0].node, "data");
    for (const auto& e : d.epochs) seen[run].push_back(e.y.size() ? e.y[0] : -999.0);
  };
  fw::run_experiment(kGraphs / "toy_chain.yaml", o);
  ASSERT_EQ(seen.size(), 5u);
  fw::PluginRegistry registry({kGood});
  const fw::ValidatedGraph g = fw::load_graph(kGraphs / "toy_chain.yaml", {}, {kGood});
  for (int run = 0; run < 5; ++run) {
    auto source = registry.require("source.toy_random")->create_as<estgraph::Source>(g.nodes[0].parameters);
    estgraph::RunContext c;
    c.seed = estgraph::Random::derive(estgraph::Random::derive(12345, run), estgraph::Random::hash("data"));
    estgraph::NullReporter reporter;
    c.reporter = &reporter;
    const auto d = source->generate(c);
    std::vector<double> expected;
    for (const auto& e : d->epochs) expected.push_back(e.y.size() ? e.y[0] : -999.0);
    EXPECT_EQ(seen[run], expected) << "run " << run;
  }
}

TEST(Runner, ResultsFolderHoldsGraphResolvedMetricsAndSummary) {
  const fw::ExperimentResult r = fw::run_experiment(kGraphs / "toy_chain.yaml", options("layout", 2));
  const fs::path out = kWork / "layout";
  EXPECT_EQ(read_file(out / "graph.yaml"), read_file(kGraphs / "toy_chain.yaml"));
  const std::string resolved = read_file(out / "resolved.yaml");
  EXPECT_NE(resolved.find("plugin: filter.toy_kalman"), std::string::npos) << resolved;
  EXPECT_NE(resolved.find("version: \"0.3.1\""), std::string::npos) << resolved;
  EXPECT_NE(resolved.find("covariance_update: \"joseph\""), std::string::npos) << resolved;  // a default
  EXPECT_NE(resolved.find("run_seeds: [" + std::to_string(estgraph::Random::derive(12345, 0))), std::string::npos);
  EXPECT_NE(resolved.find((fs::canonical(kGood) / "filter_toy_kalman.so").string()), std::string::npos);
  const std::string csv = read_file(out / "metrics.csv");
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "run,csv.data.epochs,csv.data.mean_y,csv.kf.final_mean,csv.kf.log_likelihood,csv.kf.rmse");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 21);
  EXPECT_TRUE(fs::exists(out / "runs" / "run-0019" / "metrics.json"));
  EXPECT_TRUE(fs::exists(out / "runs" / "run-0019" / "kf.csv"));
  EXPECT_TRUE(fs::exists(out / "campaign.txt"));  // the sink's summarize()
  EXPECT_NE(read_file(out / "campaign.txt").find("runs 20"), std::string::npos);
  const std::string summary = read_file(out / "summary.json");
  EXPECT_NE(summary.find("\"csv.data.epochs\": {\"count\": 20, \"non_finite\": 0, \"mean\": 30, \"std\": 0, "
                         "\"min\": 30, \"max\": 30}"),
            std::string::npos)
      << summary;
  // Counters are summed over runs; each distinct warning appears once with its run count.
  EXPECT_EQ(r.counters.at("kf.filter_passes"), 20.0);
  EXPECT_EQ(r.counters.at("data.epochs_generated"), 600.0);
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_EQ(r.warnings[0], "node 'kf': toy warning: covariance_update is joseph (in 20 of 20 runs)");
  EXPECT_NE(summary.find("\"kf.filter_passes\": 20"), std::string::npos);
  // Statistics recomputed from the CSV column.
  double sum = 0;
  for (int run = 0; run < 20; ++run) sum += r.metrics[run]->at("csv.kf.rmse");
  EXPECT_NE(summary.find("\"csv.kf.rmse\": {\"count\": 20"), std::string::npos);
  char mean[64];
  std::snprintf(mean, sizeof mean, "\"mean\": %.17g", sum / 20);
  EXPECT_NE(summary.find(mean), std::string::npos) << mean;
}

TEST(Runner, LearnerGetsItsOwnModelAndItsSinksSeeTheFilterAtThetaHat) {
  std::vector<double> theta_hat, model_theta;
  fw::RunOptions o = options("learner", 2);
  o.on_run = [&](int, const std::vector<estgraph::ChainResult>& nodes) {
    const estgraph::ChainResult& em = nodes[3];
    ASSERT_EQ(em.node, "em");
    ASSERT_NE(em.learner, nullptr);
    ASSERT_NE(em.filter, nullptr);
    EXPECT_EQ(em.filter_node, "kf");
    EXPECT_EQ(em.learner_node, "em");
    theta_hat.push_back(em.learner->parameters[0]);
    model_theta.push_back(em.model->parameters()[0]);
    // The filter node itself ran on its own model, still at the initial Θ = 0.
    EXPECT_EQ(nodes[2].model->parameters()[0], 0.0);
    EXPECT_NE(nodes[2].model, em.model);
    EXPECT_NE(em.filter, nodes[2].filter);
    EXPECT_NE(em.filter->log_likelihood, nodes[2].filter->log_likelihood);
  };
  const fw::ExperimentResult r = fw::run_experiment(kGraphs / "toy_learner.yaml", o);
  ASSERT_EQ(theta_hat.size(), 4u);
  EXPECT_EQ(theta_hat, model_theta);
  for (int run = 0; run < 4; ++run) {
    EXPECT_EQ(r.metrics[run]->at("csv.em.model_at_theta_hat"), 1.0);
    EXPECT_EQ(r.metrics[run]->at("csv.em.iterations"), 30.0);
    // The drift is 0.5 and the process noise small: the toy learner must get close.
    EXPECT_NEAR(r.metrics[run]->at("csv.em.theta0"), 0.5, 0.1);
  }
  EXPECT_EQ(r.counters.at("em.iterations"), 120.0);
}

TEST(Runner, SweepWritesAFolderPerValueWithCommonRandomNumbers) {
  // Run from another working directory: the Path parameter must resolve against the graph.
  const fs::path cwd = fs::current_path();
  fs::create_directories(kWork / "elsewhere");
  fs::current_path(kWork / "elsewhere");
  const fw::ExperimentResult r = fw::run_experiment(kGraphs / "toy_sweep.yaml", options("sweep", 2));
  fs::current_path(cwd);
  ASSERT_EQ(r.runs_completed, 9);
  for (const char* point : {"sweep-00", "sweep-01", "sweep-02"}) {
    EXPECT_TRUE(fs::exists(kWork / "sweep" / point / "runs" / "run-0002" / "metrics.json")) << point;
    EXPECT_TRUE(fs::exists(kWork / "sweep" / point / "metrics.csv")) << point;
    EXPECT_TRUE(fs::exists(kWork / "sweep" / point / "summary.json")) << point;
  }
  const std::string csv = read_file(kWork / "sweep" / "metrics.csv");
  EXPECT_EQ(csv.substr(0, csv.find('\n')), "sweep,model.q,run,csv.data.epochs,csv.data.mean_y,csv.kf.final_mean,csv.kf.log_likelihood,csv.kf.rmse");
  EXPECT_NE(csv.find("\n2,2.0,1,"), std::string::npos) << csv;
  EXPECT_EQ(r.labels[0], "model.q=0.5");
  EXPECT_EQ(r.labels[8], "model.q=2.0");
  // Same data in every sweep point (same run seeds), different filter results.
  for (int run = 0; run < 3; ++run) {
    EXPECT_NE(r.metrics[run]->at("csv.kf.log_likelihood"), r.metrics[3 + run]->at("csv.kf.log_likelihood"));
    EXPECT_EQ(r.metrics[run]->at("csv.data.mean_y"), r.metrics[6 + run]->at("csv.data.mean_y"));
    EXPECT_EQ(read_file(kWork / "sweep" / "sweep-00" / "runs" / fw::run_folder_name(run, 3) / "data.csv"),
              read_file(kWork / "sweep" / "sweep-02" / "runs" / fw::run_folder_name(run, 3) / "data.csv"));
  }
  const std::string summary = read_file(kWork / "sweep" / "summary.json");
  EXPECT_NE(summary.find("\"label\": \"model.q=1.0\", \"folder\": \"sweep-01\""), std::string::npos) << summary;
}

TEST(Runner, OverridesApplyAndAreRecorded) {
  fw::RunOptions o = options("overrides", 1);
  o.sets = {"data.epochs=12", "kf.covariance_update=standard"};
  o.runs = 2;
  o.seed = 77;
  const fw::ExperimentResult r = fw::run_experiment(kGraphs / "toy_chain.yaml", o);
  EXPECT_EQ(r.runs_completed, 2);
  EXPECT_EQ(r.metrics[0]->at("csv.data.epochs"), 12.0);
  const std::string resolved = read_file(kWork / "overrides" / "resolved.yaml");
  EXPECT_NE(resolved.find("seed: 77"), std::string::npos);
  EXPECT_NE(resolved.find("\"kf.covariance_update=standard\""), std::string::npos) << resolved;
  EXPECT_NE(resolved.find("covariance_update: \"standard\""), std::string::npos) << resolved;
}

fw::RunOptions fail_fast(fw::RunOptions o) {
  o.fail_fast = true;
  return o;
}

TEST(Runner, APluginThatThrowsIsReportedByNameAndRunIndex) {
  for (int threads : {1, 2}) {
    try {
      fw::run_experiment(kGraphs / "throwing.yaml", fail_fast(options("throwing_" + std::to_string(threads), threads)));
      FAIL() << "no exception";
    } catch (const fw::RunError& e) {
      const fs::path out = kWork / ("throwing_" + std::to_string(threads));
      EXPECT_EQ(std::string(e.what()),
                "run 3, node 'kf' (filter.throwing 6.6.6): deliberate failure in run 3: covariance not positive "
                "definite at epoch 7 (" + out.string() + " left as it was; partial results and error.txt in " +
                    out.string() + ".failed)")
          << threads;
      EXPECT_EQ(e.run(), 3);
      EXPECT_EQ(e.node(), "kf");
    }
  }
  try {
    fw::run_experiment(kGraphs / "throwing_unknown.yaml", fail_fast(options("throwing_unknown", 2)));
    FAIL() << "no exception";
  } catch (const fw::RunError& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.substr(0, what.find(" (/")),
              "run 2, node 'kf' (filter.throwing 6.6.6): unknown exception (not derived from std::exception)");
  }
  // The host is still usable afterwards.
  EXPECT_EQ(fw::run_experiment(kGraphs / "toy_chain.yaml", options("after_throw", 2)).runs_completed, 20);
}

TEST(Runner, AFailedRunIsRecordedAndTheOthersGoOn) {
  // throwing.yaml: 6 runs, run 3 throws. The same with 1 and 2 threads.
  std::map<std::string, std::string> first;
  for (int threads : {1, 2}) {
    const std::string name = "keep_going_" + std::to_string(threads);
    const fs::path out = kWork / name;
    const fw::ExperimentResult r = fw::run_experiment(kGraphs / "throwing.yaml", options(name, threads));
    EXPECT_EQ(r.output_directory, out);  // the campaign ran to its end: its folder takes the place
    EXPECT_EQ(r.runs_requested, 6);
    EXPECT_EQ(r.runs_completed, 5);
    ASSERT_EQ(r.failures.size(), 1u);
    const fw::RunFailure& f = r.failures[0];
    EXPECT_EQ(f.run, 3);
    EXPECT_EQ(f.sweep_point, -1);
    EXPECT_EQ(f.seed, estgraph::Random::derive(1, 3));  // experiment.seed 1
    EXPECT_EQ(f.node, "kf");
    EXPECT_EQ(f.plugin, "filter.throwing 6.6.6");
    const std::string message =
        "run 3, node 'kf' (filter.throwing 6.6.6): deliberate failure in run 3: covariance not positive definite at "
        "epoch 7";
    EXPECT_EQ(f.message, message);
    ASSERT_EQ(r.metrics.size(), 6u);
    EXPECT_FALSE(r.metrics[3]);
    for (int run : {0, 1, 2, 4, 5}) EXPECT_TRUE(r.metrics[static_cast<std::size_t>(run)]) << run;
    EXPECT_EQ(read_file(out / "failed_runs.csv"), "run,seed,node,plugin,message\n3," + std::to_string(f.seed) +
                                                 ",kf,filter.throwing 6.6.6,\"" + message + "\"\n");  // quoted: it holds commas
    EXPECT_EQ(read_file(out / "runs" / "run-0003" / "error.txt"),
              "status: failed\nrun: 3\nseed: " + std::to_string(f.seed) +
                  "\nnode: kf\nplugin: filter.throwing 6.6.6\nmessage: " + message + "\n");
    EXPECT_FALSE(fs::exists(out / "runs" / "run-0003" / "metrics.json"));
    // Tables and summaries hold the 5 completed runs only; the sink's summary too.
    const std::string csv = read_file(out / "metrics.csv");
    EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 6) << csv;
    EXPECT_EQ(csv.find("\n3,"), std::string::npos) << csv;
    const std::string summary = read_file(out / "summary.json");
    EXPECT_NE(summary.find("\"runs_completed\": 5,\n  \"runs_failed\": 1,\n  \"failed_runs\": [\n    {\"run\": 3, "),
              std::string::npos)
        << summary;
    EXPECT_NE(summary.find("\"count\": 5,"), std::string::npos) << summary;
    EXPECT_EQ(read_file(out / "campaign.txt").substr(0, 8), "runs 5\n0") << read_file(out / "campaign.txt");
    auto files = tree(out);
    files.erase("timing.json");
    if (first.empty()) first = files;
    else EXPECT_EQ(files, first);
  }
}

/// The seed, graph and plugins of faulty_campaign.yaml without its faults.
fw::RunOptions without_faults(fw::RunOptions o) {
  o.sets = {"kf.runs=[200]", "kf.crash_run=-1"};
  return o;
}

TEST(Runner, IsolatedCampaignSurvivesACrashAndItsHealthyRunsEqualACleanCampaign) {
  // faulty_campaign.yaml: 200 runs; runs 17 and 123 throw, run 60 raises SIGSEGV.
  const fw::ExperimentResult clean =
      fw::run_experiment(kGraphs / "faulty_campaign.yaml", without_faults(options("faulty_clean", 2)));
  ASSERT_EQ(clean.runs_completed, 200);
  ASSERT_TRUE(clean.failures.empty());
  // One thread: batches of 25 runs per worker, so the crash of run 60 is mid-batch and runs 61
  // to 74 go to a new worker.
  fw::RunOptions o = options("faulty_isolated", 1);
  o.isolate = true;
  const fw::ExperimentResult r = fw::run_experiment(kGraphs / "faulty_campaign.yaml", o);
  EXPECT_EQ(r.runs_completed, 197);
  ASSERT_EQ(r.failures.size(), 3u);
  EXPECT_EQ(r.failures[0].message,
            "run 17, node 'kf' (filter.throwing 6.6.6): deliberate failure in run 17: covariance not positive definite "
            "at epoch 7");
  EXPECT_EQ(r.failures[1].message, "run 60, node 'kf' (filter.throwing 6.6.6): worker process killed by signal 11 (SIGSEGV)");
  EXPECT_EQ(r.failures[1].node, "kf");
  EXPECT_EQ(r.failures[1].plugin, "filter.throwing 6.6.6");
  EXPECT_EQ(r.failures[2].run, 123);
  // The healthy runs are bit-identical to the clean campaign's, files and all.
  std::vector<const estgraph::Metrics*> healthy;
  for (int run = 0; run < 200; ++run) {
    const std::size_t j = static_cast<std::size_t>(run);
    if (run == 17 || run == 60 || run == 123) {
      EXPECT_FALSE(r.metrics[j]) << run;
      continue;
    }
    ASSERT_TRUE(r.metrics[j]) << run;
    EXPECT_EQ(*r.metrics[j], *clean.metrics[j]) << run;
    healthy.push_back(&*clean.metrics[j]);
    const std::string folder = "runs/" + fw::run_folder_name(run, 200);
    EXPECT_EQ(tree(kWork / "faulty_isolated" / folder), tree(kWork / "faulty_clean" / folder)) << run;
  }
  // metrics.csv: the clean campaign's rows without the three faulty runs, byte for byte.
  std::istringstream clean_rows(read_file(kWork / "faulty_clean" / "metrics.csv"));
  std::string expected, line;
  while (std::getline(clean_rows, line))
    if (line.rfind("17,", 0) != 0 && line.rfind("60,", 0) != 0 && line.rfind("123,", 0) != 0) expected += line + "\n";
  EXPECT_EQ(read_file(kWork / "faulty_isolated" / "metrics.csv"), expected);
  // summary.json: the statistics of the clean campaign's 197 healthy runs.
  const std::string summary = read_file(kWork / "faulty_isolated" / "summary.json");
  for (const auto& [name, s] : fw::metric_statistics(healthy)) {
    ASSERT_EQ(s.count, 197) << name;
    const std::string entry = "\"" + name + "\": {\"count\": 197, \"non_finite\": 0, \"mean\": " +
                              fw::format_json_number(s.mean) + ", \"std\": " + fw::format_json_number(s.standard_deviation) +
                              ", \"min\": " + fw::format_json_number(s.minimum) +
                              ", \"max\": " + fw::format_json_number(s.maximum) + "}";
    EXPECT_NE(summary.find(entry), std::string::npos) << entry << "\n" << summary;
  }
  EXPECT_NE(summary.find("\"runs_failed\": 3,"), std::string::npos);
  EXPECT_EQ(read_file(kWork / "faulty_isolated" / "campaign.txt").substr(0, 9), "runs 197\n");
  EXPECT_NE(read_file(kWork / "faulty_isolated" / "runs" / "run-0060" / "error.txt")
                .find("\nnode: kf\nplugin: filter.throwing 6.6.6\nmessage: run 60, node 'kf' (filter.throwing "
                      "6.6.6): worker process killed by signal 11 (SIGSEGV)\n"),
            std::string::npos);
}

TEST(Runner, IsolatedRunsAreIdenticalToInProcessRuns) {
  fw::RunOptions o = options("isolated_toy", 2);
  o.isolate = true;
  const fw::ExperimentResult isolated = fw::run_experiment(kGraphs / "toy_chain.yaml", o);
  const fw::ExperimentResult plain = fw::run_experiment(kGraphs / "toy_chain.yaml", options("plain_toy", 1));
  ASSERT_EQ(isolated.runs_completed, 20);
  for (int r = 0; r < 20; ++r) EXPECT_EQ(*isolated.metrics[r], *plain.metrics[r]) << r;
  EXPECT_EQ(isolated.warnings, plain.warnings);  // they travel back from the workers
  EXPECT_EQ(isolated.counters, plain.counters);
  auto a = tree(kWork / "isolated_toy"), b = tree(kWork / "plain_toy");
  for (auto* t : {&a, &b}) t->erase("timing.json");
  EXPECT_EQ(a, b);
}

TEST(Runner, IsolationOptionsAreChecked) {
  fw::RunOptions o = options("isolation_options", 1);
  o.max_memory_mib = 100;
  EXPECT_THROW(
      {
        try {
          fw::run_experiment(kGraphs / "toy_chain.yaml", o);
        } catch (const estgraph::ConfigError& e) {
          EXPECT_STREQ(e.what(), "--max-memory limits the worker processes of --isolate; add --isolate or drop --max-memory");
          throw;
        }
      },
      estgraph::ConfigError);
  o.isolate = true;
  o.max_memory_mib = 0;
  EXPECT_THROW(fw::run_experiment(kGraphs / "toy_chain.yaml", o), estgraph::ConfigError);
  o.max_memory_mib.reset();
  o.on_run = [](int, const std::vector<estgraph::ChainResult>&) {};
  try {
    fw::run_experiment(kGraphs / "toy_chain.yaml", o);
    FAIL() << "no exception";
  } catch (const estgraph::ConfigError& e) {
    EXPECT_STREQ(e.what(), "RunOptions::on_run cannot be used with isolate: the run's results stay in its worker process");
  }
  EXPECT_FALSE(fs::exists(kWork / "isolation_options"));  // refused before anything is written
}

TEST(Runner, ConstructorFailuresAreValidationErrors) {
  try {
    fw::run_experiment(kGraphs / "throwing_constructor.yaml", options("throwing_constructor", 1));
    FAIL() << "no exception";
  } catch (const fw::GraphError& e) {
    EXPECT_NE(std::string(e.what()).find("throwing_constructor.yaml:6:10: error: node 'kf' (filter.throwing 6.6.6) could not be created: deliberate failure: covariance"),
              std::string::npos)
        << e.what();
  }
}

TEST(Runner, CancelledCampaignStopsAndSaysSo) {
  std::atomic<bool> cancel{true};
  fw::RunOptions o = options("cancelled", 2);
  o.cancel = &cancel;
  const fw::ExperimentResult r = fw::run_experiment(kGraphs / "toy_chain.yaml", o);
  EXPECT_TRUE(r.cancelled);
  EXPECT_EQ(r.runs_completed, 0);
  // An interrupted campaign does not take the results folder's place.
  EXPECT_EQ(r.output_directory, kWork / "cancelled.interrupted");
  EXPECT_FALSE(fs::exists(kWork / "cancelled"));
  EXPECT_NE(read_file(kWork / "cancelled.interrupted" / "summary.json").find("\"cancelled\": true"), std::string::npos);
}

TEST(Runner, InvalidGraphsThrowGraphErrorWithEveryDiagnostic) {
  try {
    fw::run_experiment(kGraphs / "bad_values.yaml", options("bad_values", 1));
    FAIL() << "no exception";
  } catch (const fw::GraphError& e) {
    EXPECT_EQ(e.diagnostics().error_count(), 3) << e.what();
    EXPECT_NE(std::string(e.what()).find("3 errors in"), std::string::npos);
  }
}

}  // namespace

TEST(Runner, NodeCallsGetTheCoresTheRunsInFlightLeaveIdle) {
  // RunContext::threads = min(threads asked, usable CPUs) / runs in flight, at least 1.
  const int cpus = fw::usable_cpus();
  const auto threads_of = [](const fw::ExperimentResult& r) {
    std::set<double> seen;
    for (const auto& m : r.metrics)
      if (m) seen.insert(m->at("csv.threads"));
    return seen;
  };
  fw::RunOptions one_run = options("call_threads_single", 0);
  one_run.runs = 1;
  one_run.sets = {"csv.report_threads=true"};
  EXPECT_EQ(threads_of(fw::run_experiment(kGraphs / "toy_chain.yaml", one_run)), std::set<double>{double(cpus)});
  fw::RunOptions asked_one = options("call_threads_one", 1);
  asked_one.runs = 1;
  asked_one.sets = one_run.sets;
  EXPECT_EQ(threads_of(fw::run_experiment(kGraphs / "toy_chain.yaml", asked_one)), std::set<double>{1.0});
  fw::RunOptions campaign = options("call_threads_campaign", 2);
  campaign.sets = one_run.sets;
  EXPECT_EQ(threads_of(fw::run_experiment(kGraphs / "toy_chain.yaml", campaign)),
            std::set<double>{double(std::max(1, std::min(2, cpus) / 2))});
}
