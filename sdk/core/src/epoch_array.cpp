#include "estgraph/epoch_array.hpp"

#include <atomic>
#include <cstdlib>
#include <new>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace estgraph::detail {

namespace {
// Transparent huge pages are 2 MiB on x86-64 and arm64 (4 KiB base pages). A block of at
// least one huge page starts on a huge-page boundary and is advised, so that first touching it
// costs one page fault per 2 MiB instead of one per 4 KiB; its tail beyond the last whole huge
// page keeps base pages (no rounding up: the resident set stays what the block uses). Smaller
// blocks come from malloc as usual.
constexpr std::size_t kHugePage = std::size_t{2} << 20;
std::atomic<bool> g_from_advised_heap{false};
std::atomic<EpochBlockFirstTouch> g_first_touch{nullptr};
}  // namespace

void set_epoch_blocks_from_advised_heap(bool advised) noexcept { g_from_advised_heap.store(advised); }

void set_epoch_block_first_touch(EpochBlockFirstTouch first_touch) noexcept { g_first_touch.store(first_touch); }

double* allocate_epoch_block(std::size_t count) {
  if (count == 0) return nullptr;
  if (count > SIZE_MAX / sizeof(double)) throw std::bad_alloc();
  const std::size_t bytes = count * sizeof(double);
  void* block = nullptr;
  if (bytes >= kHugePage && !g_from_advised_heap.load(std::memory_order_relaxed)) {
    if (posix_memalign(&block, kHugePage, bytes) != 0) throw std::bad_alloc();
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    madvise(block, bytes, MADV_HUGEPAGE);  // advice only: without THP nothing changes
#endif
  } else {
    block = std::malloc(bytes);
    if (block == nullptr) throw std::bad_alloc();
  }
  if (bytes >= kHugePage) {
    if (const EpochBlockFirstTouch first_touch = g_first_touch.load(std::memory_order_acquire)) first_touch(block, bytes);
  }
  return static_cast<double*>(block);
}

void free_epoch_block(double* block) noexcept { std::free(block); }

}  // namespace estgraph::detail
