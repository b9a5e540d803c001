// The run profile (estgraph run --profile, framework/include/estgraph/framework/run_profile.hpp,
// docs/profiling.md) through the runner's C++ API on the test plugins: node calls and phases
// add up to the run, the same rows with 1 and 2 threads and with --isolate, profile.csv as
// documented, percentiles against hand-computed values, bad phase names, and a PhaseTimer
// that costs nothing without a recorder.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>
#include <tuple>

#include "../support/allocation_counter.hpp"
#include "estgraph/error.hpp"
#include "estgraph/framework/experiment_runner.hpp"
#include "estgraph/framework/run_profile.hpp"
#include "estgraph/phase_timer.hpp"
#include "../support/test_files.hpp"

namespace fw = estgraph::framework;
namespace fs = std::filesystem;

namespace {

const fs::path kGraph = fs::path(ESTGRAPH_FRAMEWORK_GRAPHS) / "profiled.yaml";
const fs::path kWork = fs::path(ESTGRAPH_TEST_WORK_DIR) / "profile";
const fs::path kGood = fs::path(ESTGRAPH_TEST_PLUGIN_DIR) / "good";

// filter.phased_work's defaults (tests/framework/plugins/phased_work_filter.cpp), seconds.
constexpr double kOuter = 20e-3, kInner = 8e-3, kRest = 5e-3;

fw::RunOptions options(const std::string& out, int threads, bool profile = true) {
  estgraph::testing::remove_results_folders(kWork / out);
  fw::RunOptions o;
  o.output_directory = kWork / out;
  o.threads = threads;
  o.plugin_paths = {kGood};
  o.quiet = true;
  o.profile = profile;
  return o;
}

const fw::ProfileRow& row(const std::vector<fw::ProfileRow>& rows, const std::string& node, const std::string& phase) {
  for (const fw::ProfileRow& r : rows)
    if (r.node == node && r.phase == phase) return r;
  throw std::runtime_error("no profile row " + node + " / " + phase);
}

using Shape = std::vector<std::tuple<std::string, std::string, std::string, int, std::int64_t>>;
Shape shape(const std::vector<fw::ProfileRow>& rows) {
  Shape out;
  for (const fw::ProfileRow& r : rows) out.emplace_back(r.node, r.plugin, r.phase, r.depth, r.calls);
  return out;
}

std::vector<std::string> split(const std::string& line, char separator) {
  std::vector<std::string> fields;
  std::stringstream in(line);
  std::string field;
  while (std::getline(in, field, separator)) fields.push_back(field);
  if (!line.empty() && line.back() == separator) fields.emplace_back();
  return fields;
}

TEST(Profile, NodeCallsAndPhasesAddUpToTheRunAndCoverMostOfIt) {
  const fw::ExperimentResult result = fw::run_experiment(kGraph, options("sums", 2));
  ASSERT_EQ(result.runs_completed, 4);
  const Shape expected = {{"data", "source.toy_random", "", 0, 4},
                          {"model", "model.toy_random_walk", "", 0, 4},
                          {"kf", "filter.phased_work", "", 0, 4},
                          {"kf", "filter.phased_work", "outer", 1, 4},
                          {"kf", "filter.phased_work", "outer/inner", 2, 4},
                          {"csv", "sink.toy_csv", "", 0, 4},
                          {"(host)", "", "", 0, 4},
                          {"(run)", "", "", 0, 4}};
  ASSERT_EQ(shape(result.profile), expected);

  const fw::ProfileRow& run = row(result.profile, "(run)", "");
  const fw::ProfileRow& host = row(result.profile, "(host)", "");
  double nodes = 0.0;
  for (const fw::ProfileRow& r : result.profile)
    if (r.depth == 0 && r.node != "(host)" && r.node != "(run)") nodes += r.total_seconds;
  // The node calls are disjoint intervals of each run on one clock: they and the host's rest
  // make up the run, and the rest is small on a graph whose nodes wait 25 ms.
  EXPECT_NEAR(nodes + host.total_seconds, run.total_seconds, 1e-9 * run.total_seconds);
  EXPECT_GE(host.median_seconds, 0.0);
  EXPECT_LE(nodes, run.total_seconds);
  EXPECT_GE(nodes, 0.8 * run.total_seconds);
  EXPECT_DOUBLE_EQ(run.share, 1.0);
  EXPECT_NEAR(nodes / run.total_seconds + host.share, 1.0, 1e-6);
  // The campaign's wall time bounds the work of its 2 threads.
  EXPECT_LE(run.total_seconds, 2.0 * result.wall_time_seconds);

  // The waits are lower bounds; a phase lies inside its parent, the parent inside its node
  // (in every run, hence also for the medians).
  const fw::ProfileRow& kf = row(result.profile, "kf", "");
  const fw::ProfileRow& outer = row(result.profile, "kf", "outer");
  const fw::ProfileRow& inner = row(result.profile, "kf", "outer/inner");
  EXPECT_GE(inner.median_seconds, kInner);
  EXPECT_GE(outer.median_seconds, kOuter);
  EXPECT_GE(kf.median_seconds, kOuter + kRest);
  EXPECT_LE(inner.total_seconds, outer.total_seconds);
  EXPECT_LE(outer.total_seconds, kf.total_seconds);
  EXPECT_LE(inner.median_seconds, outer.median_seconds);
  EXPECT_LE(outer.median_seconds, kf.median_seconds);
  EXPECT_LE(kf.median_seconds, kf.p90_seconds);
}

TEST(Profile, SameRowsWithOneAndTwoThreadsAndIsolated) {
  const fw::ExperimentResult one = fw::run_experiment(kGraph, options("one", 1));
  const fw::ExperimentResult two = fw::run_experiment(kGraph, options("two", 2));
  fw::RunOptions isolated_options = options("isolated", 2);
  isolated_options.isolate = true;
  const fw::ExperimentResult isolated = fw::run_experiment(kGraph, isolated_options);
  ASSERT_EQ(isolated.runs_completed, 4);
  EXPECT_EQ(shape(one.profile), shape(two.profile));
  EXPECT_EQ(shape(one.profile), shape(isolated.profile));
  // The isolated runs' times came through the worker's pipe.
  EXPECT_GE(row(isolated.profile, "kf", "outer/inner").median_seconds, kInner);
  EXPECT_GE(row(isolated.profile, "kf", "outer").median_seconds, kOuter);
  EXPECT_GE(row(isolated.profile, "(run)", "").median_seconds, kOuter + kRest);
}

TEST(Profile, CsvHasTheDocumentedColumnsAndOneLinePerRow) {
  const fw::ExperimentResult result = fw::run_experiment(kGraph, options("csv", 2));
  std::ifstream in(kWork / "csv" / "profile.csv");
  ASSERT_TRUE(in) << "profile.csv missing";
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "node,plugin,phase,depth,calls,total_s,median_run_s,p90_run_s,share_of_run");
  std::size_t k = 0;
  while (std::getline(in, line)) {
    ASSERT_LT(k, result.profile.size());
    const fw::ProfileRow& r = result.profile[k++];
    const std::vector<std::string> f = split(line, ',');
    ASSERT_EQ(f.size(), 9u) << line;
    EXPECT_EQ(f[0], r.node);
    EXPECT_EQ(f[1], r.plugin);
    EXPECT_EQ(f[2], r.phase);
    EXPECT_EQ(std::stoi(f[3]), r.depth);
    EXPECT_EQ(std::stoll(f[4]), r.calls);
    EXPECT_NEAR(std::stod(f[5]), r.total_seconds, 1e-8 * r.total_seconds + 1e-15);
    EXPECT_NEAR(std::stod(f[6]), r.median_seconds, 1e-8 * r.median_seconds + 1e-15);
    EXPECT_NEAR(std::stod(f[7]), r.p90_seconds, 1e-8 * r.p90_seconds + 1e-15);
    EXPECT_NEAR(std::stod(f[8]), r.share, 1e-6);
  }
  EXPECT_EQ(k, result.profile.size());
}

TEST(Profile, NothingWithoutTheOption) {
  const fw::ExperimentResult result = fw::run_experiment(kGraph, options("off", 2, false));
  EXPECT_EQ(result.runs_completed, 4);
  EXPECT_TRUE(result.profile.empty());
  EXPECT_FALSE(fs::exists(kWork / "off" / "profile.csv"));
}

TEST(Profile, PercentilesInterpolateBetweenOrderStatistics) {
  // Node 0 takes 1..10 s in runs given out of order, each run twice its node; node 1 has a
  // phase in one run only. numpy.percentile([1..10], [50, 90]) = 5.5, 9.1.
  std::vector<fw::RunProfile> runs;
  for (int v : {7, 2, 9, 4, 10, 1, 6, 3, 8, 5}) {
    fw::RunProfile p;
    p.run_seconds = 2.0 * v;
    p.samples.push_back({0, "", 1, static_cast<double>(v)});
    p.samples.push_back({1, "", 1, 0.0});
    if (v == 4) p.samples.push_back({1, "once", 3, 0.5});
    runs.push_back(p);
  }
  const std::vector<fw::ProfileRow> rows = fw::summarize_profiles(runs, {"a", "b"}, {"source.x", "sink.y"});
  ASSERT_EQ(rows.size(), 5u);
  EXPECT_EQ(rows[0].node, "a");
  EXPECT_DOUBLE_EQ(rows[0].median_seconds, 5.5);
  EXPECT_DOUBLE_EQ(rows[0].p90_seconds, 9.1);
  EXPECT_DOUBLE_EQ(rows[0].total_seconds, 55.0);
  EXPECT_DOUBLE_EQ(rows[0].share, 0.5);
  EXPECT_EQ(rows[2].phase, "once");
  EXPECT_EQ(rows[2].calls, 3);
  EXPECT_DOUBLE_EQ(rows[2].median_seconds, 0.0);  // absent in 9 of 10 runs: 0 there
  EXPECT_NEAR(rows[2].p90_seconds, 0.05, 1e-12);   // numpy.percentile([0]*9 + [0.5], 90)
  EXPECT_DOUBLE_EQ(rows[2].total_seconds, 0.5);
  EXPECT_EQ(rows[3].node, "(host)");
  EXPECT_DOUBLE_EQ(rows[3].median_seconds, 5.5);  // run − node 0 − node 1
  EXPECT_EQ(rows[4].node, "(run)");
  EXPECT_DOUBLE_EQ(rows[4].median_seconds, 11.0);
  EXPECT_DOUBLE_EQ(rows[4].p90_seconds, 18.2);
}

TEST(Profile, AnInvalidPhaseNameFailsTheRunNamingTheNode) {
  const std::string rules =
      " is not valid (1 to 64 printable ASCII characters without '/', ',' or '\"'; estgraph/phase_timer.hpp)";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"a/b", "'a/b'"}, {"a,b", "'a,b'"}, {"''", "''"}, {std::string(65, 'x'), "'" + std::string(65, 'x') + "'"}};
  for (const auto& [value, shown] : cases) {
    fw::RunOptions o = options("bad_name", 1);
    o.fail_fast = true;
    o.runs = 1;
    o.sets = {"kf.phase_name=" + (value == "a,b" ? std::string("\"a,b\"") : value)};
    try {
      fw::run_experiment(kGraph, o);
      ADD_FAILURE() << "no error for phase name " << value;
    } catch (const fw::RunError& e) {
      const std::string expected = "run 0, node 'kf' (filter.phased_work 1.0.0): PhaseTimer: phase name " + shown + rules;
      EXPECT_EQ(std::string(e.what()).substr(0, expected.size()), expected) << e.what();
      EXPECT_EQ(e.node(), "kf");
    }
    // Not looked at without --profile.
    fw::RunOptions off = options("bad_name_off", 1, false);
    off.runs = 1;
    off.sets = o.sets;
    EXPECT_EQ(fw::run_experiment(kGraph, off).runs_completed, 1);
  }
}

TEST(Profile, PhaseTimerWithoutARecorderAllocatesNothing) {
  ASSERT_EQ(estgraph::thread_phase_recorder(), nullptr);
  allocation_counter::allocations = 0;
  allocation_counter::counting = true;
  for (int i = 0; i < 1000; ++i) {
    estgraph::PhaseTimer phase("read");
    phase.stop();
  }
  allocation_counter::counting = false;
  EXPECT_EQ(allocation_counter::allocations.load(), 0);
}

TEST(Profile, ARecorderSeesNestedPhasesOnItsThreadOnly) {
  fw::RunProfiler profiler;
  {
    fw::RunProfiler::NodeCall call(&profiler, 3);
    {
      const estgraph::PhaseTimer outer("outer");
      const estgraph::PhaseTimer inner("inner");
      std::thread([] { const estgraph::PhaseTimer elsewhere("other thread"); }).join();
    }
    { const estgraph::PhaseTimer again("outer"); }
    call.end();
  }
  EXPECT_EQ(estgraph::thread_phase_recorder(), nullptr);  // unbound after the call
  const fw::RunProfile p = profiler.finish(1.0);
  ASSERT_EQ(p.samples.size(), 3u);
  EXPECT_EQ(p.samples[0].phase, "");
  EXPECT_EQ(p.samples[0].node, 3);
  EXPECT_EQ(p.samples[1].phase, "outer");
  EXPECT_EQ(p.samples[1].calls, 2);
  EXPECT_EQ(p.samples[2].phase, "outer/inner");
  EXPECT_EQ(p.samples[2].calls, 1);
  EXPECT_LE(p.samples[2].seconds, p.samples[1].seconds);
  EXPECT_LE(p.samples[1].seconds, p.samples[0].seconds);
}

}  // namespace
