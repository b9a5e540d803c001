// Peak memory of a whole `estgraph run` grows linearly with the data set, at a bounded cost
// per epoch (issue 12): CSV source → model.range_bearing (4 states) → filter.ukf →
// smoother.urts → sink.summary_metrics, run as a child process at two lengths T; its peak
// resident set (getrusage ru_maxrss) gives bytes per epoch = ΔRSS / ΔT.
//
// The bounds: the filter and smoother results alone need 928 B per epoch (per epoch t: x, P
// filtered and predicted, the prediction cross-covariance, the innovation (m = 2) and S_t, the
// time and log-likelihood term; x, P, lag-one covariance and gain smoothed: 116 doubles), so
// a measurement below that did not see the run; the data set, the CSV text and its cell table
// add about 350 B, and 2 MiB huge pages round the heap up. Above 1 500 B per epoch, storage
// went back to one heap block per entry (1 600 B per epoch before issue 12) or something else
// grows with T.
#include <gtest/gtest.h>

#include <sys/resource.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "../../bench/common/child_process.hpp"
#include "../../bench/common/range_bearing_track.hpp"

namespace fs = std::filesystem;

namespace {

constexpr double kResultBytesPerEpoch = 928;
constexpr double kMaxBytesPerEpoch = 1500;

/// Resource usage of `estgraph run` on the range-bearing graph over T epochs, as a child.
rusage run_range_bearing(const fs::path& root, int epochs) {
  const fs::path folder = root / ("T" + std::to_string(epochs));
  fs::create_directories(folder);
  bench::write_range_bearing_track(folder / "track.csv", epochs);
  std::ofstream(folder / "graph.yaml") << "estgraph: 1\nname: memory\nnodes:\n"
                                       << bench::range_bearing_graph_nodes()
                                       << "  metrics:  { plugin: sink.summary_metrics }\n"
                                          "edges:\n  - data -> model -> filter -> smoother -> metrics\n"
                                          "  - filter -> metrics\n";
  const bench::ChildOutcome child =
      bench::run_child({ESTGRAPH_EXECUTABLE, "run", (folder / "graph.yaml").string(), "--out", (folder / "out").string(),
                        "-q", "--plugin-path", ESTGRAPH_BUILD_PLUGIN_DIR});
  EXPECT_TRUE(child.succeeded()) << "estgraph run failed at T = " << epochs;
  fs::remove_all(folder);  // written by this test
  return child.usage;
}

/// Peak resident set in bytes of `estgraph run` on the range-bearing graph over T epochs.
double peak_resident_bytes(const fs::path& root, int epochs) {
  return 1024.0 * static_cast<double>(run_range_bearing(root, epochs).ru_maxrss);
}

TEST(EndToEndMemory, PeakResidentSetGrowsLinearlyWithBoundedBytesPerEpoch) {
#ifdef ESTGRAPH_SANITIZED_BUILD
  // AddressSanitizer's redzones and quarantine add to every allocation (1 697 B per epoch
  // there): the bounds are the release layout's.
  GTEST_SKIP() << "peak memory per epoch is a release-build figure";
#endif
  // A child's ru_maxrss is at least this process's peak (child_process.hpp): this test process
  // stays far below the runs' peaks.
  const fs::path root = fs::path(ESTGRAPH_TEST_WORK_DIR) / "end_to_end_memory";
  fs::remove_all(root);  // this test's own scratch folder
  const int small = 20000, middle = 60000, large = 100000;
  const double at_small = peak_resident_bytes(root, small);
  const double at_middle = peak_resident_bytes(root, middle);
  const double at_large = peak_resident_bytes(root, large);
  const double first = (at_middle - at_small) / (middle - small);
  const double second = (at_large - at_middle) / (large - middle);
  const double overall = (at_large - at_small) / (large - small);
  std::printf("[memory] peak RSS %.1f / %.1f / %.1f MB at T = %d / %d / %d: %.0f B per epoch (%.0f, %.0f)\n",
              at_small / 1e6, at_middle / 1e6, at_large / 1e6, small, middle, large, overall, first, second);
  EXPECT_GT(overall, kResultBytesPerEpoch);
  EXPECT_LT(overall, kMaxBytesPerEpoch);
  // Linear: the cost of an epoch does not grow with T (2 MiB huge pages round the heap, not
  // each block: framework/run_heap.hpp).
  EXPECT_NEAR(first, second, 0.25 * overall);
}

// The host's heap policy (framework/run_heap.hpp): a large run first touches its memory in
// 2 MiB huge pages. Reference: in 4 KiB pages, touching the resident set takes ru_maxrss / 4 KiB
// minor faults (30 000 at T = 10^5; 15 000 before the policy, when only result blocks from
// 2 MiB on were advised); in huge pages a few hundred plus the process start (~400 at T = 10).
TEST(EndToEndMemory, ALargeRunFirstTouchesItsMemoryInHugePages) {
#ifdef ESTGRAPH_SANITIZED_BUILD
  GTEST_SKIP() << "the heap policy is off in sanitizer builds";
#endif
  std::ifstream thp("/sys/kernel/mm/transparent_hugepage/enabled");
  std::string modes;
  if (!std::getline(thp, modes) || modes.find("[never]") != std::string::npos)
    GTEST_SKIP() << "transparent huge pages are not available here (" << modes << ")";
  const fs::path root = fs::path(ESTGRAPH_TEST_WORK_DIR) / "end_to_end_page_faults";
  fs::remove_all(root);  // this test's own scratch folder
  const rusage usage = run_range_bearing(root, 100000);
  const double base_pages = 1024.0 * static_cast<double>(usage.ru_maxrss) / 4096.0;
  std::printf("[faults] T = 100000: %ld minor page faults, peak RSS %.1f MB (%.0f pages of 4 KiB)\n",
              usage.ru_minflt, usage.ru_maxrss / 1024.0, base_pages);
  EXPECT_LT(static_cast<double>(usage.ru_minflt), base_pages / 8)
      << "most of the run's memory was first touched in 4 KiB pages";
}

}  // namespace
