#include "estgraph/framework/run_heap.hpp"

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <cstdlib>
#include <mutex>

#include "estgraph/epoch_array.hpp"

#if defined(__linux__) && defined(__GLIBC__) && !defined(ESTGRAPH_SANITIZED_BUILD)
#define ESTGRAPH_RUN_HEAP_POLICY 1
#include <fcntl.h>
#include <malloc.h>
#include <sys/mman.h>
#include <sys/resource.h>
#include <unistd.h>
#endif

namespace estgraph::framework {

namespace {

std::mutex g_mutex;
RunHeapState g_state;
// End of the heap advised so far; 0 while the policy is not adopted (advise_run_heap_growth()
// then returns after one atomic load).
std::atomic<std::uintptr_t> g_advised_end{0};

#ifdef ESTGRAPH_RUN_HEAP_POLICY
constexpr std::size_t kHugePage = std::size_t{2} << 20;  // x86-64 and arm64 with 4 KiB base pages
// Growth beyond the reservation (M_TOP_PAD): each step is advised at the next cheap point, so
// what a single node call allocates beyond it is first touched in 4 KiB pages.
constexpr int kGrowthStep = 64 << 20;
constexpr std::size_t kMaxReservation = std::size_t{8} << 30;

// vm.overcommit_memory = 2 charges address space as it is reserved, not as it is touched.
bool strict_overcommit() {
  const int fd = open("/proc/sys/vm/overcommit_memory", O_RDONLY | O_CLOEXEC);
  if (fd < 0) return false;
  char mode = 0;
  const bool read_one = read(fd, &mode, 1) == 1;
  close(fd);
  return read_one && mode == '2';
}

std::size_t reservation_bytes() {
  std::size_t bytes = kMaxReservation;
  const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGESIZE);
  if (pages > 0 && page > 0) bytes = std::min(bytes, static_cast<std::size_t>(pages) * static_cast<std::size_t>(page) / 4);
  for (const int resource : {RLIMIT_DATA, RLIMIT_AS}) {
    rlimit limit{};
    if (getrlimit(resource, &limit) == 0 && limit.rlim_cur != RLIM_INFINITY)
      bytes = std::min(bytes, static_cast<std::size_t>(limit.rlim_cur / 4));
  }
  if (strict_overcommit()) bytes = std::min(bytes, static_cast<std::size_t>(kGrowthStep));
  return bytes & ~(kHugePage - 1);
}

std::uintptr_t heap_end() { return reinterpret_cast<std::uintptr_t>(sbrk(0)); }

// Whether malloc is glibc's, serving small blocks from the brk heap (an LD_PRELOADed allocator
// answers from elsewhere and ignores mallopt).
bool malloc_uses_brk_heap() {
  void* probe = std::malloc(64);
  asm volatile("" : : "r"(probe) : "memory");
  const bool below_end = probe != nullptr && reinterpret_cast<std::uintptr_t>(probe) < heap_end();
  std::free(probe);
  return below_end;
}
#endif

}  // namespace

void adopt_run_heap_policy(bool address_space_limited) {
#ifdef ESTGRAPH_RUN_HEAP_POLICY
  const std::lock_guard<std::mutex> lock(g_mutex);
  if (g_state.adopted || !malloc_uses_brk_heap()) return;
  // One arena for all threads: worker threads' own arenas are separate mmap'd heaps that this
  // advice would not reach (a 2-thread T = 10^5 campaign took 55 000 page faults with them, 800
  // without). Contention stays low: storage is reused from run to run, so a run calls malloc
  // little, and glibc's per-thread cache serves small blocks without the arena's lock.
  if (mallopt(M_MMAP_MAX, 0) != 1 || mallopt(M_TRIM_THRESHOLD, -1) != 1 || mallopt(M_ARENA_MAX, 1) != 1) return;
  g_state.adopted = true;
  // With --max-memory the forked workers' RLIMIT_AS counts address space: reserving it (or
  // growing in 64 MiB steps) would make them fail early. They keep glibc's growth and 4 KiB pages.
  if (address_space_limited) return;
  const std::size_t bytes = reservation_bytes();
  const long page = sysconf(_SC_PAGESIZE);
  const std::uintptr_t before = (heap_end() + static_cast<std::uintptr_t>(page) - 1) & ~static_cast<std::uintptr_t>(page - 1);
  if (bytes > 0) {
    // One block as large as the reservation grows the heap by it; freed, it merges into the
    // top of the heap, which is never trimmed. Only the block's header pages are written.
    void* block = std::malloc(bytes);
    asm volatile("" : : "r"(block) : "memory");  // the compiler must not elide the pair
    std::free(block);
  }
  mallopt(M_TOP_PAD, kGrowthStep);
  const std::uintptr_t after = heap_end();
  if (after < before + bytes) return;  // brk could not grow (glibc fell back to mmap): no advice
  g_state.reserved_bytes = after - before;
  if (madvise(reinterpret_cast<void*>(before), after - before, MADV_HUGEPAGE) == 0) g_state.advised_bytes = after - before;
  g_advised_end.store(after, std::memory_order_release);
  detail::set_epoch_blocks_from_advised_heap(true);
#else
  (void)address_space_limited;
#endif
}

void advise_run_heap_growth() noexcept {
#ifdef ESTGRAPH_RUN_HEAP_POLICY
  if (g_advised_end.load(std::memory_order_acquire) == 0) return;
  const std::uintptr_t end = heap_end();
  if (end <= g_advised_end.load(std::memory_order_acquire)) return;
  const std::lock_guard<std::mutex> lock(g_mutex);
  const std::uintptr_t start = g_advised_end.load(std::memory_order_relaxed);
  if (end <= start) return;
  // Advice only: without transparent huge pages (or with THP "never") nothing changes.
  if (madvise(reinterpret_cast<void*>(start), end - start, MADV_HUGEPAGE) == 0) g_state.advised_bytes += end - start;
  g_advised_end.store(end, std::memory_order_release);
#endif
}

RunHeapState run_heap_state() noexcept {
  const std::lock_guard<std::mutex> lock(g_mutex);
  return g_state;
}

}  // namespace estgraph::framework
