// Per-run cost of a Monte Carlo campaign on a CSV data set, against one filter + smoother
// pass, in the same invocation and with the same plugin libraries (the build tree's):
//   source.csv_measurements (a T-epoch range-bearing track this benchmark writes)
//   -> model.range_bearing -> filter.ukf -> smoother.urts -> sink.summary_metrics,
//   a campaign of 100 runs on 1 thread, through framework::run_validated_graph; arguments:
//   T, and whether the sink is there (0: the smoother is the graph's last node).
// Counters (wall time; the *_cpu_ variants: CPU time of the thread, less sensitive to load):
//   pass_ms  filter.ukf + smoother.urts over the data set, storage reused (as bench_filters),
//            mean of 20 passes;
//   run_ms   campaign time / runs (everything a run costs: source, model, filter, smoother,
//            sink, run folder and metrics.json, and the campaign's own files);
//   ratio    run_ms / pass_ms (issue 12: at most 1.2).
// Report medians:
//   bench_campaign --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <time.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "estgraph/filter.hpp"
#include "estgraph/framework/experiment_runner.hpp"
#include "estgraph/model.hpp"
#include "estgraph/smoother.hpp"
#include "estgraph/source.hpp"
#include "../common/graph_pass.hpp"
#include "../common/range_bearing_track.hpp"

namespace fs = std::filesystem;
namespace fw = estgraph::framework;

namespace {

constexpr int kRuns = 100;

fs::path write_graph(const fs::path& folder, int epochs, bool sink) {
  fs::create_directories(folder);
  bench::write_range_bearing_track(folder / "track.csv", epochs);
  const fs::path graph = folder / "campaign.yaml";
  std::ofstream(graph) << R"(estgraph: 1
name: bench_campaign
nodes:
)" << bench::range_bearing_graph_nodes()
                      << (sink ? R"(  metrics:  { plugin: sink.summary_metrics }
edges:
  - data -> model -> filter -> smoother -> metrics
  - filter -> metrics
)"
            : R"(edges:
  - data -> model -> filter -> smoother
)") << "experiment: { mode: monte_carlo, runs: " << kRuns << ", seed: 1, threads: 1 }\n";
  return graph;
}

constexpr int kPasses = 20;  // per iteration, so that the pass is timed over as long as a campaign

/// Wall and CPU time of this thread (the campaign runs on the calling thread with 1 thread).
struct Clock {
  std::chrono::steady_clock::time_point wall = std::chrono::steady_clock::now();
  double cpu = thread_cpu_seconds();

  static double thread_cpu_seconds() {
    timespec t{};
    ::clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
  }
  double wall_seconds() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - wall).count(); }
  double cpu_seconds() const { return thread_cpu_seconds() - cpu; }
};

void CampaignPerRunVsPass(benchmark::State& state) {
  const int epochs = static_cast<int>(state.range(0));
  const bool sink = state.range(1) != 0;
  const fs::path folder = fs::temp_directory_path() /
                          ("estgraph_bench_campaign_" + std::to_string(epochs) + (sink ? "_sink" : ""));
  const fw::ValidatedGraph graph = fw::load_graph(write_graph(folder, epochs, sink), {}, {ESTGRAPH_BUILD_PLUGIN_DIR});
  // The pass: the graph's own plugins and parameters, bound to the data the source reads.
  bench::GraphPass kernel(graph);

  fw::RunOptions options;
  options.quiet = true;
  double pass_wall = 0, pass_cpu = 0, run_wall = 0, run_cpu = 0;
  for (auto _ : state) {
    const Clock passes;
    for (int k = 0; k < kPasses; ++k) {
      kernel.pass();
      benchmark::DoNotOptimize(kernel.smoothed().smoothed_mean[0].data());
    }
    pass_wall += passes.wall_seconds() / kPasses;
    pass_cpu += passes.cpu_seconds() / kPasses;

    options.output_directory = folder / "results";
    const Clock campaign;
    const fw::ExperimentResult result = fw::run_validated_graph(graph, options);
    run_wall += campaign.wall_seconds() / kRuns;
    run_cpu += campaign.cpu_seconds() / kRuns;
    if (result.runs_completed != kRuns) state.SkipWithError("the campaign did not complete");
    fs::remove_all(options.output_directory);  // written by the campaign above
  }
  const double iterations = static_cast<double>(state.iterations());
  state.counters["pass_ms"] = 1e3 * pass_wall / iterations;
  state.counters["run_ms"] = 1e3 * run_wall / iterations;
  state.counters["ratio"] = run_wall / pass_wall;
  state.counters["pass_cpu_ms"] = 1e3 * pass_cpu / iterations;
  state.counters["run_cpu_ms"] = 1e3 * run_cpu / iterations;
  state.counters["ratio_cpu"] = run_cpu / pass_cpu;
}

}  // namespace

// T = 1000 and 10000 epochs, with and without the sink; each iteration is one pass and one
// 100-run campaign.
BENCHMARK(CampaignPerRunVsPass)
    ->ArgsProduct({{1000, 10000}, {0, 1}})
    ->ArgNames({"T", "sink"})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);

BENCHMARK_MAIN();
