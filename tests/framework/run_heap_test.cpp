// The heap policy of `estgraph run` (framework/run_heap.hpp) in this test process: memory
// allocated after adopting it is first touched in 2 MiB huge pages (where the kernel offers
// transparent huge pages), freed memory is not handed back, and with --max-memory no address
// space is reserved ahead.
//
// The reference is the page size: touching N bytes of fresh memory in 4 KiB pages takes N / 4096
// minor page faults (getrusage ru_minflt), in huge pages N / 2 MiB.
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include "estgraph/epoch_array.hpp"
#include "estgraph/framework/run_heap.hpp"

namespace fw = estgraph::framework;

namespace {

long minor_faults() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_minflt;
}

/// Empty when transparent huge pages can back an madvise'd region, else why not.
std::string huge_pages_unavailable() {
  std::ifstream file("/sys/kernel/mm/transparent_hugepage/enabled");
  std::string modes;
  if (!std::getline(file, modes)) return "no /sys/kernel/mm/transparent_hugepage/enabled";
  if (modes.find("[never]") != std::string::npos) return "transparent huge pages are [never] here: " + modes;
  return {};
}

constexpr std::size_t kBlock = std::size_t{1} << 20;
constexpr int kBlocks = 64;  // 64 MiB: 16 384 pages of 4 KiB, 32 of 2 MiB

/// Allocates kBlocks blocks of 1 MiB, writes every byte, returns the page faults it took.
long touch_blocks(std::vector<char*>& blocks) {
  const long before = minor_faults();
  for (int b = 0; b < kBlocks; ++b) {
    blocks.push_back(static_cast<char*>(std::malloc(kBlock)));
    std::memset(blocks.back(), b + 1, kBlock);
  }
  return minor_faults() - before;
}

void free_blocks(std::vector<char*>& blocks) {
  for (char* block : blocks) std::free(block);
  blocks.clear();
}

#ifndef ESTGRAPH_SANITIZED_BUILD
TEST(RunHeap, WithTheAddressSpaceLimitedNothingIsReserved) {
  // In a child: the policy is adopted once per process.
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    fw::adopt_run_heap_policy(true);
    const fw::RunHeapState state = fw::run_heap_state();
    _exit(state.adopted && state.reserved_bytes == 0 && state.advised_bytes == 0 ? 0 : 1);
  }
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0)
      << "with --max-memory the policy must reserve and advise nothing";
}
#endif

TEST(RunHeap, MemoryAllocatedAfterAdoptingItIsFirstTouchedInHugePagesAndKept) {
  fw::adopt_run_heap_policy(false);
  const fw::RunHeapState state = fw::run_heap_state();
#ifdef ESTGRAPH_SANITIZED_BUILD
  // The sanitizer's allocator replaces glibc's: the policy must stay out of its way.
  EXPECT_FALSE(state.adopted);
  GTEST_SKIP() << "the heap policy is off in sanitizer builds";
#endif
  ASSERT_TRUE(state.adopted);
  // This machine's limits allow far more than 64 MiB (a quarter of RAM, capped at 8 GiB).
  EXPECT_GE(state.reserved_bytes, std::size_t{kBlocks} * kBlock);
  std::vector<char*> blocks;
  const std::string unavailable = huge_pages_unavailable();
  const long first = touch_blocks(blocks);
  std::printf("[heap] 64 MiB first touched in %ld page faults (4 KiB pages: 16 384)\n", first);
  if (unavailable.empty()) {
    EXPECT_EQ(state.advised_bytes, state.reserved_bytes);
    // 32 huge pages; the margin covers the reservation's first partial 2 MiB and allocator
    // bookkeeping. 4 KiB paging would take 16 384.
    EXPECT_LT(first, 1000);
  }
  // Freed and allocated again (the next run of a campaign): the same memory, no new faults,
  // whatever glibc's trimming heuristics would have done.
  free_blocks(blocks);
  const long again = touch_blocks(blocks);
  free_blocks(blocks);
  EXPECT_LT(again, 50) << "freed memory was handed back to the kernel";
  // Epoch blocks come from the advised heap unaligned: no 2 MiB gaps beside them.
  estgraph::EpochMatrices covariances;
  covariances.resize(100000, 4, 4);  // 12.8 MB
  EXPECT_NE(reinterpret_cast<std::uintptr_t>(covariances.data()) % (std::size_t{2} << 20), 0u);
  if (!unavailable.empty()) GTEST_SKIP() << "page-fault bound not checked: " << unavailable;
}

}  // namespace
