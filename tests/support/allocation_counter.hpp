#pragma once
// Counting heap allocations in a test executable: malloc is interposed for the whole process
// (every library too) and counted only while `counting` is set, e.g.
//     allocations = 0; counting = true; filter.run(...); counting = false;
//     EXPECT_EQ(allocations.load(), 0);
// It defines malloc, so include it in exactly one translation unit of an executable.
#include <atomic>
#include <cstddef>

extern "C" void* __libc_malloc(std::size_t size);

namespace allocation_counter {
inline std::atomic<bool> counting{false};
inline std::atomic<long> allocations{0};
inline std::atomic<long long> bytes{0};  ///< requested by the allocations counted (frees not subtracted)
}  // namespace allocation_counter

extern "C" void* malloc(std::size_t size) {
  if (allocation_counter::counting.load(std::memory_order_relaxed)) {
    allocation_counter::allocations.fetch_add(1);
    allocation_counter::bytes.fetch_add(static_cast<long long>(size));
  }
  return __libc_malloc(size);
}
