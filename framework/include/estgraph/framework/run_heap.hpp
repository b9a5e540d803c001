#pragma once
/// \file run_heap.hpp
/// The heap policy of `estgraph run` (docs/performance.md, "The host's heap"): the process's
/// memory comes from one contiguous glibc heap that is backed by 2 MiB transparent huge pages
/// and never handed back to the kernel between runs.
///
/// On the VMs these figures come from, first touching memory in 4 KiB pages costs ~2.2 ms per
/// MB and in huge pages ~0.06 ms per MB; before this policy page faults were the largest single
/// cost of a 10^5-epoch run. adopt_run_heap_policy() sets glibc's malloc so that
///   - every block, however large and from whichever thread, comes from the main heap
///     (M_MMAP_MAX = 0, M_ARENA_MAX = 1), and freed memory stays there for the next run
///     (M_TRIM_THRESHOLD = -1): a campaign's later runs reuse memory already paged in, so
///     per-run cost does not depend on when glibc trims;
///   - the heap is grown once by a reservation (address space only: nothing is resident until
///     touched) and that reservation is advised MADV_HUGEPAGE, so first touching it takes one
///     page fault per 2 MiB; later growth comes in steps of M_TOP_PAD and is advised at the
///     next cheap point (advise_run_heap_growth(), called before every node call).
/// The advice is what glibc's own tunable glibc.malloc.hugetlb=1 does, which can only be set
/// in the environment before the process starts.
///
/// Not adopted (a no-op) in sanitizer builds (AddressSanitizer replaces malloc), without glibc,
/// or when the heap does not move (another allocator). Threads that allocated before it keep
/// their glibc arena.

#include <cstddef>

namespace estgraph::framework {

/// What adopt_run_heap_policy() did, for tests and diagnostics.
struct RunHeapState {
  bool adopted = false;              ///< mallopt settings in force
  std::size_t reserved_bytes = 0;    ///< address space the heap was grown by up front
  std::size_t advised_bytes = 0;     ///< of the heap, advised MADV_HUGEPAGE so far
};

/// Once per process, on the main thread, before the graph's plugins allocate (main.cpp's
/// `run`). `address_space_limited`: the campaign sets RLIMIT_AS in forked workers
/// (--max-memory), so no address space is reserved ahead (it would count against the limit).
/// The reservation is at most a quarter of physical memory and of RLIMIT_DATA / RLIMIT_AS,
/// capped at 8 GiB, and 64 MiB under strict overcommit (vm.overcommit_memory = 2).
void adopt_run_heap_policy(bool address_space_limited);

/// Advises the heap grown since the last call (one cached sbrk(0) read when it did not grow).
/// Thread-safe; a no-op unless the policy was adopted.
void advise_run_heap_growth() noexcept;

RunHeapState run_heap_state() noexcept;

}  // namespace estgraph::framework
