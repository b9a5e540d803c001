// Process-wide cache of INS linearisations (see the header).
#include "estgraph/navigation/ins_linearization_cache.hpp"

#include <algorithm>

#include "estgraph/error.hpp"

namespace estgraph::navigation {

namespace {

// Same owner (control block), not merely the same address: a data set freed and another
// allocated at its address never match.
bool same_data(const std::weak_ptr<const DataSet>& cached, const DataSetPtr& data) {
  return !cached.owner_before(data) && !data.owner_before(cached) && !cached.expired();
}

}  // namespace

InsLinearizationCache& InsLinearizationCache::instance() {
  static InsLinearizationCache cache;
  return cache;
}

std::shared_ptr<const InsLinearization> InsLinearizationCache::find_or_compute(
    const DataSetPtr& data, const ImuWhiteNoise& noise, const Eigen::VectorXd& theta_reference,
    const Fill& fill) {
  if (!data) throw DataError("InsLinearizationCache: no data set");
  if (theta_reference.size() != 6)
    throw ConfigError("InsLinearizationCache: Theta_ref must have 6 entries, got " +
                      std::to_string(theta_reference.size()));
  const Eigen::Matrix<double, 6, 1> point = theta_reference;
  std::shared_ptr<InsLinearization> storage;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (auto it = entries_.begin(); it != entries_.end(); ++it) {
      if (same_data(it->data, data) && it->noise.accelerometer_sigma == noise.accelerometer_sigma &&
          it->noise.gyro_sigma == noise.gyro_sigma && it->theta_reference == point) {
        std::shared_ptr<const InsLinearization> found = it->linearization;
        std::rotate(it, it + 1, entries_.end());  // most recently used last
        ++statistics_.hits;
        return found;
      }
    }
    ++statistics_.misses;
    storage = storage_for_miss();
  }
  fill(*storage);
  std::lock_guard<std::mutex> lock(mutex_);
  if (capacity_ > 0) {
    if (entries_.capacity() < capacity_ + 1) entries_.reserve(capacity_ + 1);
    entries_.push_back(Entry{data, noise, point, storage});
    trim();
  }
  return storage;
}

std::shared_ptr<InsLinearization> InsLinearizationCache::storage_for_miss() {
  trim();
  if (capacity_ > 0 && entries_.size() >= capacity_) {
    // use_count() == 1: only this cache holds it, and no other thread can copy it while the
    // lock is held.
    for (auto it = entries_.begin(); it != entries_.end(); ++it) {
      if (it->linearization.use_count() == 1) {
        std::shared_ptr<InsLinearization> recycled = std::move(it->linearization);
        entries_.erase(it);
        return recycled;
      }
    }
  }
  return std::make_shared<InsLinearization>();
}

void InsLinearizationCache::trim() {
  entries_.erase(std::remove_if(entries_.begin(), entries_.end(), [](const Entry& e) { return e.data.expired(); }),
                 entries_.end());
  if (entries_.size() > capacity_)
    entries_.erase(entries_.begin(), entries_.begin() + static_cast<std::ptrdiff_t>(entries_.size() - capacity_));
}

void InsLinearizationCache::clear() {
  std::lock_guard<std::mutex> lock(mutex_);
  entries_.clear();
  statistics_ = Statistics();
}

void InsLinearizationCache::set_capacity(std::size_t capacity) {
  std::lock_guard<std::mutex> lock(mutex_);
  capacity_ = capacity;
  trim();
}

std::size_t InsLinearizationCache::capacity() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return capacity_;
}

std::size_t InsLinearizationCache::size() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return static_cast<std::size_t>(
      std::count_if(entries_.begin(), entries_.end(), [](const Entry& e) { return !e.data.expired(); }));
}

InsLinearizationCache::Statistics InsLinearizationCache::statistics() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return statistics_;
}

}  // namespace estgraph::navigation
