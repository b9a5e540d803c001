#pragma once
/// \file first_touch_ahead.hpp
/// First touch of large result blocks on an idle core (docs/performance.md, "First touch on an
/// idle core").
///
/// The first write to fresh memory makes the kernel find and clear a page: in a 10^5-epoch run
/// of `estgraph run` that was ~15 % of the process's time (clear_page in the page faults of
/// the filter's and the smoother's result blocks), paid on the thread that computes. While a
/// FirstTouchAhead exists, every EpochArray block of at least 2 MiB that is allocated is
/// handed to one background thread, which asks the kernel to populate it (madvise
/// MADV_POPULATE_WRITE, Linux >= 5.14: the page faults of a write, without writing) in 2 MiB
/// steps, alternately from both ends of the block: a filter fills its blocks from the front, a
/// smoother from the back, and both then mostly find their pages present. Populating never
/// changes the block's contents, so it may run while the owner writes it.
///
/// Only safe where a freed block stays mapped: the host's heap policy (run_heap.hpp) is in
/// force (no mmap'd blocks, no trimming). available() says whether this process qualifies.

#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <mutex>
#include <thread>
#include <vector>

namespace estgraph::framework {

class FirstTouchAhead {
 public:
  /// Whether a FirstTouchAhead can work here: the heap policy is adopted and the kernel
  /// populates (MADV_POPULATE_WRITE). It is worth its thread only where a core is idle.
  static bool available();

  /// Installs the allocation hook and starts the thread. At most one exists at a time (a
  /// second one throws std::logic_error).
  FirstTouchAhead();
  /// Stops the thread (blocks not yet populated are left to their owners' page faults) and
  /// removes the hook.
  ~FirstTouchAhead();
  FirstTouchAhead(const FirstTouchAhead&) = delete;
  FirstTouchAhead& operator=(const FirstTouchAhead&) = delete;

  /// Queues [block, block + bytes) (what the hook does; public for tests).
  void enqueue(void* block, std::size_t bytes) noexcept;
  /// Waits until every queued block is populated (for tests).
  void wait_idle();
  /// Bytes populated so far, and whether the kernel refused (the helper then stops working).
  std::size_t populated_bytes() const;
  bool refused() const;

 private:
  struct Range {
    std::uintptr_t front, back;  // the part not populated yet: [front, back)
    std::size_t bytes;           // the whole range
    bool next_from_back = false;
  };
  void serve();

  mutable std::mutex mutex_;
  std::condition_variable wake_, idle_;
  std::vector<Range> ranges_;
  bool stop_ = false, working_ = false, refused_ = false;
  std::size_t populated_ = 0;
  std::thread thread_;
};

}  // namespace estgraph::framework
