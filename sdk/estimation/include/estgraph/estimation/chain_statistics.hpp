#pragma once
/// \file chain_statistics.hpp
/// Error and consistency statistics of the estimates along one chain (ChainResult), shared by
/// the sinks that write estimates and metrics:
///   NEES_t = e_tᵀ P_t⁻¹ e_t,  e_t = x̂_t − x_t (truth), expected n for a consistent estimator;
///   NIS_t  = r_tᵀ S_t⁻¹ r_t  (filter innovations), expected m_t;
///   RMSE_i = sqrt(mean_t e_{t,i}²) per state, over epochs 0..T.

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "estgraph/parameters.hpp"
#include "estgraph/sink.hpp"

namespace estgraph::estimation {

enum class EstimateChoice {
  Automatic,  ///< smoothed when the chain has a smoother, else filtered
  Filtered,
  Smoothed,
};

/// The means and covariances a chain's estimates consist of (T+1 entries each).
struct EstimateSeries {
  const EpochVectors* mean = nullptr;
  const EpochMatrices* covariance = nullptr;
  std::string label;  ///< "filtered" or "smoothed"
};

/// Selects the estimates of a chain; nullopt when it has none of the requested kind (e.g. a
/// source node, or Smoothed for a chain without smoother).
/// The sinks' `estimates` choice parameter ("auto", "filtered", "smoothed") read back.
EstimateChoice estimate_choice(const Parameters& params, const std::string& name = "estimates");

std::optional<EstimateSeries> select_estimates(const ChainResult& chain, EstimateChoice choice);

struct ChainStatistics {
  std::vector<double> time;              ///< T+1
  bool has_truth = false;
  std::vector<double> nees;              ///< T+1, when has_truth
  Eigen::VectorXd rmse;                  ///< n, when has_truth
  double mean_nees = 0.0;                ///< over epochs 0..T, when has_truth
  bool has_innovations = false;          ///< the chain has a filter result
  std::vector<double> nis;               ///< T+1; NaN where m_t = 0 (and at t = 0)
  std::vector<int> measurement_count;    ///< T+1, m_t
  double mean_nis = 0.0;                 ///< mean over epochs with m_t > 0 (expected: mean m_t)
  double nis_per_measurement = 0.0;      ///< Σ NIS_t / Σ m_t (expected 1)
};

/// Which parts compute_chain_statistics computes. The NIS depends on the filter result only:
/// a sink with several chains on one filter (`filter -> sink` and `smoother -> sink`) computes
/// it once and skips it for the others.
enum class StatisticsParts {
  All,             ///< estimates (truth, NEES, RMSE) and innovations (NIS)
  EstimatesOnly,   ///< has_innovations stays false
};

/// Whether the per-epoch series (time, nees, nis, measurement_count) are kept. A summary needs
/// only the means and the RMSE: without the series it touches no fresh memory per epoch.
enum class EpochSeries {
  Kept,
  Omitted,  ///< time, nees, nis and measurement_count stay empty
};

/// Computes the statistics of `estimates` (from select_estimates) of `chain`. Truth is read in
/// place from chain.model->true_states() (not copied). Throws NumericalError naming the
/// matrix, the chain's node and the epoch if a covariance is not positive definite or has a
/// non-finite entry ("smoothed covariance of node 'rts' at epoch 4 is not positive definite
/// (smallest eigenvalue ..., size n)", CholeskyFactorization's messages), DataError naming the
/// same if a mean, covariance or innovation covariance has the wrong size.
ChainStatistics compute_chain_statistics(const ChainResult& chain, const EstimateSeries& estimates,
                                         StatisticsParts parts = StatisticsParts::All,
                                         EpochSeries series = EpochSeries::Kept);

}  // namespace estgraph::estimation
