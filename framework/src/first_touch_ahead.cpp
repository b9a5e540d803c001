#include "estgraph/framework/first_touch_ahead.hpp"

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <stdexcept>

#include "estgraph/epoch_array.hpp"
#include "estgraph/framework/run_heap.hpp"

#if defined(__linux__)
#include <sys/mman.h>
#include <unistd.h>
#endif

namespace estgraph::framework {

namespace {

constexpr std::size_t kStep = std::size_t{2} << 20;  // one transparent huge page on x86-64 and arm64

std::atomic<FirstTouchAhead*> g_instance{nullptr};

void first_touch_hook(void* block, std::size_t bytes) noexcept {
  if (FirstTouchAhead* self = g_instance.load(std::memory_order_acquire)) self->enqueue(block, bytes);
}

#if defined(__linux__) && defined(MADV_POPULATE_WRITE)
bool kernel_populates() {
  static const bool populates = [] {
    const long page = sysconf(_SC_PAGESIZE);
    void* probe = mmap(nullptr, static_cast<std::size_t>(page), PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    if (probe == MAP_FAILED) return false;
    const bool ok = madvise(probe, static_cast<std::size_t>(page), MADV_POPULATE_WRITE) == 0;
    munmap(probe, static_cast<std::size_t>(page));
    return ok;
  }();
  return populates;
}
#endif

}  // namespace

bool FirstTouchAhead::available() {
#if defined(__linux__) && defined(MADV_POPULATE_WRITE)
  return run_heap_state().adopted && kernel_populates();
#else
  return false;
#endif
}

FirstTouchAhead::FirstTouchAhead() {
  FirstTouchAhead* none = nullptr;
  if (!g_instance.compare_exchange_strong(none, this))
    throw std::logic_error("estgraph bug: a second FirstTouchAhead while one exists");
  thread_ = std::thread([this] { serve(); });
  detail::set_epoch_block_first_touch(&first_touch_hook);
}

FirstTouchAhead::~FirstTouchAhead() {
  detail::set_epoch_block_first_touch(nullptr);
  g_instance.store(nullptr, std::memory_order_release);
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_one();
  thread_.join();
}

void FirstTouchAhead::enqueue(void* block, std::size_t bytes) noexcept {
  if (block == nullptr || bytes == 0) return;
  const auto front = reinterpret_cast<std::uintptr_t>(block);
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    if (refused_ || stop_) return;
    try {
      ranges_.push_back(Range{front, front + bytes, bytes});
    } catch (...) {
      return;  // out of memory: the owner's page faults do the work, as without this helper
    }
  }
  wake_.notify_one();
}

void FirstTouchAhead::wait_idle() {
  std::unique_lock<std::mutex> lock(mutex_);
  idle_.wait(lock, [this] { return (ranges_.empty() && !working_) || stop_; });
}

std::size_t FirstTouchAhead::populated_bytes() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return populated_;
}

bool FirstTouchAhead::refused() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return refused_;
}

void FirstTouchAhead::serve() {
#if defined(__linux__) && defined(MADV_POPULATE_WRITE)
  const auto page = static_cast<std::uintptr_t>(sysconf(_SC_PAGESIZE));
  std::unique_lock<std::mutex> lock(mutex_);
  while (!stop_) {
    if (ranges_.empty()) {
      working_ = false;
      idle_.notify_all();
      wake_.wait(lock, [this] { return stop_ || !ranges_.empty(); });
      continue;
    }
    // The block least populated (as a fraction) goes next: the arrays of one result are
    // filled at the same epoch, whatever their entry sizes.
    const auto least = std::min_element(ranges_.begin(), ranges_.end(), [](const Range& a, const Range& b) {
      return static_cast<double>(a.back - a.front) / static_cast<double>(a.bytes) >
             static_cast<double>(b.back - b.front) / static_cast<double>(b.bytes);
    });
    std::uintptr_t first = 0, last = 0;
    const std::uintptr_t step = std::min<std::uintptr_t>(kStep, least->back - least->front);
    if (least->next_from_back) {
      first = least->back - step;
      last = least->back;
      least->back = first;
    } else {
      first = least->front;
      last = least->front + step;
      least->front = last;
    }
    least->next_from_back = !least->next_from_back;
    if (least->front >= least->back) ranges_.erase(least);
    working_ = true;
    lock.unlock();
    // Whole pages: the pages a block shares with its neighbours are populated too, which does
    // not change their contents either.
    first &= ~(page - 1);
    last = (last + page - 1) & ~(page - 1);
    const bool ok = madvise(reinterpret_cast<void*>(first), last - first, MADV_POPULATE_WRITE) == 0;
    const int error = errno;
    lock.lock();
    if (ok) {
      populated_ += last - first;
    } else if (error == EINVAL || error == ENOSYS) {
      refused_ = true;  // this kernel does not populate: stop, the owners fault as before
      ranges_.clear();
    }
    // ENOMEM (not mapped), EFAULT, EHWPOISON: that step is left to its owner's page faults.
  }
  working_ = false;
  idle_.notify_all();
#endif
}

}  // namespace estgraph::framework
