// First touch of large result blocks on an idle core (framework/first_touch_ahead.hpp), in
// process, under the host's heap policy.
//
// The reference is the page fault count of the thread that writes a fresh block (getrusage
// RUSAGE_THREAD ru_minflt): one per 2 MiB (huge pages) or per 4 KiB without the helper, none
// once the helper has populated the block.
#include <gtest/gtest.h>
#include <sys/resource.h>

#include <cstdint>
#include <cstdio>
#include <stdexcept>

#include "estgraph/epoch_array.hpp"
#include "estgraph/framework/first_touch_ahead.hpp"
#include "estgraph/framework/run_heap.hpp"

namespace fw = estgraph::framework;

namespace {

long this_thread_faults() {
  rusage usage{};
  getrusage(RUSAGE_THREAD, &usage);
  return usage.ru_minflt;
}

constexpr std::size_t kEpochs = 1 << 19;  // 4 x 4 matrices: 64 MiB, 32 huge pages, 16 384 small ones

/// Writes every value of `array` on this thread; returns the page faults that took.
long write_all(estgraph::EpochMatrices& array) {
  const long before = this_thread_faults();
  double* values = const_cast<double*>(array.data());
  for (std::size_t i = 0; i < array.value_count(); ++i) values[i] = static_cast<double>(i);
  return this_thread_faults() - before;
}

/// Empty when this process can use the helper, else why not.
std::string unavailable() {
  fw::adopt_run_heap_policy(false);
  if (!fw::run_heap_state().adopted) return "the heap policy is off (sanitizer build or another allocator)";
  if (!fw::FirstTouchAhead::available()) return "a kernel without MADV_POPULATE_WRITE (Linux < 5.14)";
  return {};
}

TEST(FirstTouchAhead, ABlockItPopulatedIsWrittenWithoutPageFaults) {
  const std::string why = unavailable();
  if (!why.empty()) GTEST_SKIP() << why;
  // Without the helper: the reference, and proof that the memory is fresh.
  estgraph::EpochMatrices without;
  without.resize(kEpochs, 4, 4);
  const long faults_without = write_all(without);
  EXPECT_GE(faults_without, 32) << "64 MiB of fresh memory took fewer faults than it has huge pages";

  fw::FirstTouchAhead helper;
  estgraph::EpochMatrices with;
  with.resize(kEpochs, 4, 4);
  helper.wait_idle();
  EXPECT_FALSE(helper.refused());
  EXPECT_GE(helper.populated_bytes(), kEpochs * 16 * sizeof(double));
  const long faults_with = write_all(with);
  std::printf("[first touch] 64 MiB written in %ld page faults without the helper, %ld after it\n", faults_without,
              faults_with);
  EXPECT_LE(faults_with, 2);  // the block's partial first and last pages may be shared with others
}

TEST(FirstTouchAhead, PopulatingWhileTheOwnerWritesKeepsEveryValue) {
  const std::string why = unavailable();
  if (!why.empty()) GTEST_SKIP() << why;
  fw::FirstTouchAhead helper;
  estgraph::EpochMatrices array;
  array.resize(kEpochs, 4, 4);
  write_all(array);  // at once, racing the helper from the front while it also works from the back
  helper.wait_idle();
  const double* values = array.data();
  std::size_t wrong = 0;
  for (std::size_t i = 0; i < array.value_count(); ++i) wrong += values[i] != static_cast<double>(i);
  EXPECT_EQ(wrong, 0u);
}

TEST(FirstTouchAhead, SmallBlocksAreLeftToTheirOwner) {
  const std::string why = unavailable();
  if (!why.empty()) GTEST_SKIP() << why;
  fw::FirstTouchAhead helper;
  estgraph::EpochMatrices small;
  small.resize(1000, 4, 4);  // 128 kB: below one huge page
  helper.wait_idle();
  EXPECT_EQ(helper.populated_bytes(), 0u);
}

TEST(FirstTouchAhead, OneAtATime) {
  fw::FirstTouchAhead first;
  EXPECT_THROW(fw::FirstTouchAhead second, std::logic_error);
}

}  // namespace
