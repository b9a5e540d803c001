#pragma once
/// \file monte_carlo_consistency.hpp
/// Consistency tests of a Gaussian estimator over N Monte Carlo runs of T epochs (Bar-Shalom,
/// Li & Kirubarajan, "Estimation with Applications to Tracking and Navigation", 2001,
/// §5.4.2), from the per-epoch NEES_t = e_tᵀ P_t⁻¹ e_t (state dimension n) and
/// NIS_t = ν_tᵀ S_t⁻¹ ν_t (m_t measurements) of every run, epochs 1..T:
///
///  - time-averaged NEES  ε̄ = (1/(N T)) Σ_r Σ_t NEES_rt, two-sided band χ²(N T n)/(N T);
///  - time-averaged NIS   ν̄ = (1/(N T)) Σ_r Σ_t NIS_rt,  band χ²(Σ_r Σ_t m_rt)/(N T);
///  - per epoch, the N-run average NEES against χ²(N n)/N (count of epochs inside);
///  - a Student-t interval for E[ε̄] from the N run means.
///
/// The NIS band is exact for a consistent filter (its innovations are white). The time-
/// averaged NEES band treats all N T values as independent; estimation errors are correlated
/// in time, so the real spread of ε̄ is wider by spread_factor() = (observed spread of the run
/// means) / (spread they would have if independent). The last two tests do not need that
/// assumption. Degrees of freedom are those of the data: runs may differ in T and m_t.

#include <vector>

namespace estgraph::estimation {

/// A two-sided interval [low, high].
struct ConsistencyBand {
  double low = 0.0;
  double high = 0.0;
  bool contains(double x) const { return x >= low && x <= high; }
};

/// The two-sided `confidence` band of the average of `count` terms whose sum is χ²(dof):
/// [χ²⁻¹((1 − c)/2; dof), χ²⁻¹((1 + c)/2; dof)] / count. dof > 0, count > 0, 0 < c < 1.
ConsistencyBand chi_square_average_band(double degrees_of_freedom, double count,
                                        double confidence);

class MonteCarloConsistency {
 public:
  /// `confidence` of every band and interval, in (0, 1); ConfigError otherwise.
  explicit MonteCarloConsistency(double confidence = 0.95);

  /// One run. `nees` and `nis` have T+1 entries (entry 0, the prior, is not used); nis[t] and
  /// measurement_count[t] are read only where measurement_count[t] > 0 (NaN elsewhere is
  /// fine). `state_dimension` n must be the same for every run. ConfigError on mismatched
  /// sizes, T < 1 or a non-finite NEES.
  void add_run(const std::vector<double>& nees, const std::vector<double>& nis,
               const std::vector<int>& measurement_count, int state_dimension);

  int runs() const { return static_cast<int>(run_mean_nees_.size()); }
  int state_dimension() const { return n_; }
  double confidence() const { return confidence_; }
  /// Σ_r T_r.
  double epochs() const { return epochs_; }
  /// Σ_r Σ_t m_rt.
  double measurements() const { return measurements_; }

  double time_averaged_nees() const;
  ConsistencyBand time_averaged_nees_band() const;
  double time_averaged_nis() const;
  ConsistencyBand time_averaged_nis_band() const;  ///< needs measurements() > 0

  /// The N-run average NEES at epochs 0..T (entry 0 unused, NaN) when every run has the same
  /// T; empty otherwise.
  std::vector<double> epoch_average_nees() const;
  ConsistencyBand epoch_average_nees_band() const;  ///< χ²(N n)/N
  /// Epochs 1..T whose N-run average lies inside its band (−1 when runs differ in T).
  int epochs_inside() const;
  int epoch_count() const { return common_T_; }  ///< T when common to all runs, else −1

  /// Half width of the Student-t interval for E[ε̄] from the run means (needs 2 runs).
  double run_mean_interval() const;
  /// Observed standard deviation of the run means over the one independence predicts,
  /// sqrt(2 n / T) (≈ 1 for independent NEES, > 1 when correlated in time).
  double spread_factor() const;

 private:
  /// Sample variance (N − 1) of the run means; needs 2 runs.
  double run_mean_variance() const;

  double confidence_;
  int n_ = 0;
  int common_T_ = 0;  ///< 0 before the first run, −1 when runs differ
  double epochs_ = 0.0, measurements_ = 0.0, nees_sum_ = 0.0, nis_sum_ = 0.0;
  std::vector<double> run_mean_nees_;
  std::vector<double> run_epochs_;
  std::vector<double> epoch_nees_sum_;
};

}  // namespace estgraph::estimation
