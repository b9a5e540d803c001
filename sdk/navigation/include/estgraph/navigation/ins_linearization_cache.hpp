#pragma once
/// \file ins_linearization_cache.hpp
/// A process-wide cache of INS linearisations: the discretised INS error model of a data set
/// (Φ_k, C_k, Q_k and p_k^INS of every aiding interval, ins_error_discretization.hpp) and the
/// nominal INS at the epochs, for one linearisation point Θ_ref.
///
/// Why: within one Monte Carlo run several model instances linearise the same data at the same
/// points — every learner gets its own model bound to the run's data (all at `nominal_bias`),
/// the Cramér–Rao bound at the truth is evaluated on a model relinearised at the true Θ (the
/// oracle's point), then moved back to Θ̂ — and each linearisation re-mechanises and
/// re-discretises the whole IMU record (≈ 40 ms on takeoff-510, 51 000 IMU samples, the cost
/// of ten E-steps). A linearisation is a deterministic function of the key below, so a cached
/// one is bit for bit the one that would be computed.
///
/// Key: the data set (its identity, held weakly: an entry dies with its data set and can never
/// be matched by a later data set at the same address), the IMU white-noise levels (they enter
/// Q_k) and Θ_ref (6 entries, compared exactly). Valid for models whose aiding epochs are the
/// data set's epoch times and whose nominal INS is the strapdown mechanization of the data
/// set's IMU series minus Θ_ref from its initial INS state — `model.tight_ins_gps`
/// and the models built on the same INS error state.
///
/// Bounded: at most capacity() entries (least recently used dropped first; ≈ 1 MB each on
/// takeoff-510). Once full, a miss refills the storage of the least recently used entry that no
/// model holds any more, so a model relinearised again and again allocates nothing.
/// Thread-safe.

#include <Eigen/Core>
#include <cstddef>
#include <functional>
#include <memory>
#include <mutex>
#include <vector>

#include "estgraph/data_set.hpp"
#include "estgraph/navigation/ins_error_discretization.hpp"
#include "estgraph/navigation/navigation_state.hpp"

namespace estgraph::navigation {

/// The part of an INS error-state model's linearisation that depends on Θ_ref.
struct InsLinearization {
  std::vector<DiscreteInsErrorModel> intervals;   ///< entry k−1: the interval ending at epoch k
  std::vector<NavigationState> ins_at_epochs;     ///< the nominal INS at epochs 0..T
};

class InsLinearizationCache {
 public:
  struct Statistics {
    std::size_t hits = 0;
    std::size_t misses = 0;
  };

  /// The process's cache (shared by every model plugin that links estgraph::navigation).
  static InsLinearizationCache& instance();

  explicit InsLinearizationCache(std::size_t capacity = 16) : capacity_(capacity) {}

  /// Writes every member of its argument (whose vectors may hold a previous linearisation's
  /// values and sizes).
  using Fill = std::function<void(InsLinearization&)>;

  /// The linearisation of (data, noise, theta_reference) (size 6): cached, or made by `fill`
  /// (called without the lock held; an exception from it propagates and nothing is stored).
  std::shared_ptr<const InsLinearization> find_or_compute(const DataSetPtr& data, const ImuWhiteNoise& noise,
                                                          const Eigen::VectorXd& theta_reference, const Fill& fill);

  /// Drops every entry (e.g. between benchmark cases) and resets the statistics.
  void clear();
  /// Sets the capacity (0 disables the cache: every call computes). Drops entries above it.
  void set_capacity(std::size_t capacity);
  std::size_t capacity() const;
  /// Entries whose data set is still alive.
  std::size_t size() const;
  Statistics statistics() const;

 private:
  struct Entry {
    std::weak_ptr<const DataSet> data;
    ImuWhiteNoise noise;
    Eigen::Matrix<double, 6, 1> theta_reference;
    std::shared_ptr<InsLinearization> linearization;
  };
  void trim();  ///< drops expired entries, then the least recently used above capacity_
  /// Storage for a miss: an unheld least recently used entry's when the cache is full (removed
  /// from the cache), else new.
  std::shared_ptr<InsLinearization> storage_for_miss();

  mutable std::mutex mutex_;
  std::size_t capacity_;
  std::vector<Entry> entries_;  ///< most recently used last
  Statistics statistics_;
};

}  // namespace estgraph::navigation
