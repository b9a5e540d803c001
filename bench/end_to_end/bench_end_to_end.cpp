// End-to-end cost of `estgraph run` (graph in, files out) against the in-process kernel, in
// one invocation (issue 12):
//   source.csv_measurements (a T-epoch range-bearing track this program writes)
//   -> model.range_bearing (4 states) -> filter.ukf -> smoother.urts -> sinks.
//
// kernel   filter.ukf + smoother.urts over the same data set with the same plugin libraries,
//          storage reused (as bench_filters UKF_URTS measures it): the fastest of 10 passes.
// process  `estgraph run <graph> --out <fresh folder> -q` as a child process, the fastest of
//          --repetitions runs, at T and at T0 = 10 epochs; per epoch = (T run − T0 run) /
//          (T − T0), so that process start, plugin loading and the results folder (the fixed
//          cost, bench/fixed_cost) drop out. Wall time, and CPU time (user + system of the
//          child, getrusage): less sensitive to the load of a shared machine.
// memory   the child's peak resident set (ru_maxrss) at T and T0: bytes per epoch =
//          (RSS(T) − RSS(T0)) / (T − T0).
//
// Graphs (sinks), each against the kernel:
//   summary        sink.summary_metrics on the smoother and the filter (the graph of issue 12)
//   estimates_csv  summary + sink.estimates_csv on the smoother (bound: ≤ 1.3 × summary)
//   full_csv       summary + sink.full_results, format csv    (bound: ≤ 2 × kernel)
//   full_hdf5      summary + sink.full_results, format hdf5   (bound: ≤ 2 × kernel)
// and with --growth the summary graph at T = 10^4, 10^5, 10^6: time per decade (bound ≤ 10.5)
// and bytes per epoch of the peak resident set.
//
//   bench_end_to_end [--epochs T] [--repetitions R] [--growth] [--only summary] [--estgraph PATH]
// --estgraph: another build's executable for the process runs (e.g. the previous version, to
// compare both under the same load); the kernel is always this build's.
// Prints the load average first: timings on a loaded machine are not comparable.
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "../common/child_process.hpp"
#include "../common/graph_pass.hpp"
#include "../common/range_bearing_track.hpp"
#include "estgraph/framework/experiment_runner.hpp"

namespace fs = std::filesystem;
namespace fw = estgraph::framework;

namespace {

constexpr int kSmallEpochs = 10;  // T0: the fixed cost of a run
constexpr int kKernelPasses = 10;

struct Variant {
  const char* name;
  const char* sinks;  // YAML node lines
  const char* edges;  // YAML edge lines besides the chain to the smoother
};

const Variant kVariants[] = {
    {"summary", "  metrics:  { plugin: sink.summary_metrics }\n",
     "  - smoother -> metrics\n  - filter -> metrics\n"},
    {"estimates_csv",
     "  metrics:  { plugin: sink.summary_metrics }\n  estimates: { plugin: sink.estimates_csv }\n",
     "  - smoother -> metrics\n  - filter -> metrics\n  - smoother -> estimates\n"},
    {"full_csv",
     "  metrics:  { plugin: sink.summary_metrics }\n  full: { plugin: sink.full_results, params: { format: csv } }\n",
     "  - smoother -> metrics\n  - filter -> metrics\n  - smoother -> full\n"},
    {"full_hdf5",
     "  metrics:  { plugin: sink.summary_metrics }\n  full: { plugin: sink.full_results, params: { format: hdf5 } }\n",
     "  - smoother -> metrics\n  - filter -> metrics\n  - smoother -> full\n"},
};

/// A folder with track.csv (T epochs) and one graph file per variant.
fs::path prepare(const fs::path& root, int epochs) {
  const fs::path folder = root / ("T" + std::to_string(epochs));
  fs::create_directories(folder);
  bench::write_range_bearing_track(folder / "track.csv", epochs);
  for (const Variant& v : kVariants)
    std::ofstream(folder / (std::string(v.name) + ".yaml"))
        << "estgraph: 1\nname: " << v.name << "\nnodes:\n"
        << bench::range_bearing_graph_nodes() << v.sinks << "edges:\n  - data -> model -> filter -> smoother\n"
        << v.edges << "experiment: { mode: single, seed: 1 }\n";
  return folder;
}

double seconds(const timeval& t) { return static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_usec); }

struct ProcessCost {
  double wall = std::numeric_limits<double>::infinity();  // s, fastest
  double cpu = std::numeric_limits<double>::infinity();   // s, user + system, fastest
  double max_rss = 0;                                     // bytes, of the fastest run
  long minor_faults = 0;                                  // of the fastest run
};

std::string estgraph_executable = ESTGRAPH_EXECUTABLE;

/// `estgraph run graph --out <folder>/out -q`, the fastest of `repetitions`.
ProcessCost run_process(const fs::path& graph, int repetitions) {
  ProcessCost best;
  const fs::path out = graph.parent_path() / ("out_" + graph.stem().string());
  for (int r = 0; r < repetitions; ++r) {
    fs::remove_all(out);  // this program's own results folder: a fresh one per run
    const auto start = std::chrono::steady_clock::now();
    const bench::ChildOutcome child =
        bench::run_child({estgraph_executable, "run", graph.string(), "--out", out.string(), "-q"});
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (!child.succeeded())
      throw std::runtime_error("estgraph run " + graph.string() + " failed (status " + std::to_string(child.status) + ")");
    const double cpu = seconds(child.usage.ru_utime) + seconds(child.usage.ru_stime);
    if (wall < best.wall) {
      best.wall = wall;
      best.max_rss = 1024.0 * static_cast<double>(child.usage.ru_maxrss);
      best.minor_faults = child.usage.ru_minflt;
    }
    best.cpu = std::min(best.cpu, cpu);
  }
  fs::remove_all(out);
  return best;
}

double thread_cpu_seconds() {
  timespec t{};
  ::clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

struct KernelCost {
  double wall = std::numeric_limits<double>::infinity();  // s per pass, fastest
  double cpu = std::numeric_limits<double>::infinity();
};

/// filter.ukf + smoother.urts of the summary graph over its data, storage reused.
KernelCost run_kernel(const fs::path& graph_file) {
  bench::GraphPass kernel(fw::load_graph(graph_file, {}, {ESTGRAPH_BUILD_PLUGIN_DIR}));
  KernelCost best;
  for (int k = 0; k < kKernelPasses; ++k) {
    const auto start = std::chrono::steady_clock::now();
    const double cpu = thread_cpu_seconds();
    kernel.pass();
    best.cpu = std::min(best.cpu, thread_cpu_seconds() - cpu);
    best.wall = std::min(best.wall, std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }
  return best;
}

std::string load_average() {
  std::ifstream in("/proc/loadavg");
  std::string one, five, fifteen;
  in >> one >> five >> fifteen;
  return one + " " + five + " " + fifteen;
}

struct PerEpoch {
  double wall_us, cpu_us, bytes;
  long faults_per_1000;
};

PerEpoch per_epoch(const ProcessCost& big, const ProcessCost& small, int epochs) {
  const double d = static_cast<double>(epochs - kSmallEpochs);
  return {1e6 * (big.wall - small.wall) / d, 1e6 * (big.cpu - small.cpu) / d, (big.max_rss - small.max_rss) / d,
          static_cast<long>(1000.0 * static_cast<double>(big.minor_faults - small.minor_faults) / d)};
}

const char* verdict(double value, double bound) { return value <= bound ? "met" : "NOT met"; }

}  // namespace

int main(int argc, char** argv) {
  int epochs = 100000, repetitions = 5;
  bool growth = false;
  std::string only;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--epochs" && i + 1 < argc) epochs = std::atoi(argv[++i]);
    else if (a == "--repetitions" && i + 1 < argc) repetitions = std::atoi(argv[++i]);
    else if (a == "--growth") growth = true;
    else if (a == "--only" && i + 1 < argc) only = argv[++i];
    else if (a == "--estgraph" && i + 1 < argc) estgraph_executable = argv[++i];
    else {
      std::fprintf(stderr, "usage: %s [--epochs T] [--repetitions R] [--growth] [--only VARIANT] [--estgraph PATH]\n",
                   argv[0]);
      return 2;
    }
  }
  if (epochs <= kSmallEpochs || repetitions < 1) {
    std::fprintf(stderr, "--epochs must be > %d and --repetitions >= 1\n", kSmallEpochs);
    return 2;
  }
  try {
    // This invocation's own scratch folder: two benchmarks at once must not share one.
    std::string pattern = (fs::temp_directory_path() / "estgraph_bench_end_to_end.XXXXXX").string();
    if (mkdtemp(pattern.data()) == nullptr) throw std::runtime_error("cannot create a folder in " + fs::temp_directory_path().string());
    const fs::path root = pattern;
    std::printf("load average (1, 5, 15 min): %s\nestgraph: %s\n", load_average().c_str(), estgraph_executable.c_str());
    const fs::path small = prepare(root, kSmallEpochs);
    const fs::path big = prepare(root, epochs);

    // The child processes first: a spawned child starts in this process's memory, and the peak
    // resident set it reports (ru_maxrss) includes this process's peak so far (exec keeps the
    // high-water mark of the memory it replaces), so the kernel's data set must come later.
    struct Measured {
      const Variant* variant;
      PerEpoch e;
    };
    std::vector<Measured> measured;
    for (const Variant& v : kVariants) {
      if (!only.empty() && only != v.name) continue;
      const std::string file = std::string(v.name) + ".yaml";
      const ProcessCost b = run_process(big / file, repetitions);
      const ProcessCost s = run_process(small / file, repetitions);
      measured.push_back({&v, per_epoch(b, s, epochs)});
    }
    struct Grown {
      int epochs;
      double wall, cpu, bytes;
    };
    std::vector<Grown> grown;
    if (growth) {
      const ProcessCost s = run_process(small / "summary.yaml", repetitions);
      for (int t : {10000, 100000, 1000000}) {
        const fs::path folder = t == epochs ? big : prepare(root, t);
        const ProcessCost b = run_process(folder / "summary.yaml", t >= 1000000 ? std::min(repetitions, 3) : repetitions);
        grown.push_back({t, b.wall - s.wall, b.cpu - s.cpu, per_epoch(b, s, t).bytes});
        if (t != epochs) fs::remove_all(folder);
      }
    }

    const KernelCost kernel = run_kernel(big / "summary.yaml");
    const double kernel_us = 1e6 * kernel.wall / epochs, kernel_cpu_us = 1e6 * kernel.cpu / epochs;
    std::printf("T = %d, fastest of %d process runs, T0 = %d subtracted\n", epochs, repetitions, kSmallEpochs);
    std::printf("%-14s %10s %10s %8s %9s %12s %10s\n", "", "us/epoch", "cpu_us", "ratio", "ratio_cpu", "rss_B/epoch",
                "faults/1k");
    std::printf("%-14s %10.3f %10.3f %8s %9s %12s %10s\n", "kernel", kernel_us, kernel_cpu_us, "1", "1", "-", "-");
    double summary_us = 0, summary_cpu_us = 0;
    for (const Measured& m : measured) {
      const PerEpoch& e = m.e;
      const char* name = m.variant->name;
      std::printf("%-14s %10.3f %10.3f %8.2f %9.2f %12.0f %10ld\n", name, e.wall_us, e.cpu_us, e.wall_us / kernel_us,
                  e.cpu_us / kernel_cpu_us, e.bytes, e.faults_per_1000);
      if (std::strcmp(name, "summary") == 0) {
        summary_us = e.wall_us;
        summary_cpu_us = e.cpu_us;
        std::printf("  issue 12: summary <= 1.5 x kernel: %s (wall), %s (cpu)\n", verdict(e.wall_us / kernel_us, 1.5),
                    verdict(e.cpu_us / kernel_cpu_us, 1.5));
      } else if (std::strcmp(name, "estimates_csv") == 0 && summary_us > 0) {
        std::printf("  issue 12: estimates_csv adds %.0f %% (wall), %.0f %% (cpu) to the run: %s (<= 30 %%)\n",
                    100.0 * (e.wall_us / summary_us - 1), 100.0 * (e.cpu_us / summary_cpu_us - 1),
                    verdict(e.wall_us / summary_us, 1.3));
      } else {
        std::printf("  issue 12: %s <= 2 x kernel: %s (wall), %s (cpu)\n", name, verdict(e.wall_us / kernel_us, 2.0),
                    verdict(e.cpu_us / kernel_cpu_us, 2.0));
      }
    }
    if (growth) {
      std::printf("\ngrowth, summary graph (fastest of %d; T0 = %d subtracted)\n", repetitions, kSmallEpochs);
      std::printf("%-10s %10s %10s %12s %12s %12s\n", "T", "run_s", "cpu_s", "x decade", "cpu x decade", "rss_B/epoch");
      for (std::size_t k = 0; k < grown.size(); ++k) {
        const Grown& g = grown[k];
        if (k > 0)
          std::printf("%-10d %10.3f %10.3f %12.2f %12.2f %12.0f\n", g.epochs, g.wall, g.cpu, g.wall / grown[k - 1].wall,
                      g.cpu / grown[k - 1].cpu, g.bytes);
        else
          std::printf("%-10d %10.3f %10.3f %12s %12s %12.0f\n", g.epochs, g.wall, g.cpu, "-", "-", g.bytes);
      }
      std::printf("  issue 12 bound: x decade <= 10.5\n");
    }
    std::printf("load average after: %s\n", load_average().c_str());
    fs::remove_all(root);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_end_to_end: %s\n", e.what());
    return 1;
  }
  return 0;
}
