#include "estgraph/epoch_array.hpp"

#include <cstdlib>
#include <new>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace estgraph::detail {

namespace {
// Transparent huge pages are 2 MiB on x86-64 and arm64 (4 KiB base pages). Blocks from 4 MiB
// on are aligned to them and advised, so that first touching a block costs one page fault per
// 2 MiB instead of one per 4 KiB; smaller blocks come from malloc as usual.
constexpr std::size_t kHugePage = std::size_t{2} << 20;
constexpr std::size_t kAdvisedFrom = 2 * kHugePage;
}  // namespace

double* allocate_epoch_block(std::size_t count) {
  if (count == 0) return nullptr;
  if (count > SIZE_MAX / sizeof(double)) throw std::bad_alloc();
  const std::size_t bytes = count * sizeof(double);
  void* block = nullptr;
  if (bytes >= kAdvisedFrom) {
    const std::size_t rounded = (bytes + kHugePage - 1) / kHugePage * kHugePage;
    if (posix_memalign(&block, kHugePage, rounded) != 0) throw std::bad_alloc();
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    madvise(block, rounded, MADV_HUGEPAGE);  // advice only: without THP nothing changes
#endif
  } else {
    block = std::malloc(bytes);
    if (block == nullptr) throw std::bad_alloc();
  }
  return static_cast<double*>(block);
}

void free_epoch_block(double* block) noexcept { std::free(block); }

}  // namespace estgraph::detail
