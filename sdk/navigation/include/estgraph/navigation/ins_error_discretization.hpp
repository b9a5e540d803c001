#pragma once
/// \file ins_error_discretization.hpp
/// Discretisation of the continuous INS error model (ins_error_dynamics.hpp) over the
/// intervals between aiding epochs (GNSS epochs), from the IMU-rate nominal INS trajectory:
///
///     x_k = Φ_k x_{k−1} − C_k Θ + w_k,   w_k ~ N(0, Q_k)                       (eq. (1))
///     Φ_k = Π_i Φ_i,   C_k = Σ_i Φ(t_k, t_{i+1}) Γ_i,   Q_k = Σ_i Φ(t_k, t_{i+1}) Γ_i S Γ_iᵀ Φᵀ
///
/// over the IMU steps i in (t_{k−1}, t_k], with F_i, B_i held constant over a step (the mean of
/// their values at the step's two end points, each with the specific force of its own sample:
/// trapezoidal, second order in time), Φ_i = exp(F_i dt) and Γ_i = ∫_0^dt exp(F_i s) ds B_i
/// both by their Taylor series to third order in dt (cf. Van Loan 1978, "Computing integrals
/// involving the matrix exponential"). The IMU white noise n_i
/// is one draw per IMU sample, held over the step (zero-order hold), so its per-step
/// covariance is S = diag(σ_a², σ_a², σ_a², σ_g², σ_g², σ_g²) — the σ of one sample, not a PSD.

#include <Eigen/Core>
#include <vector>

#include "estgraph/navigation/earth_model.hpp"
#include "estgraph/navigation/ins_error_dynamics.hpp"
#include "estgraph/navigation/strapdown_mechanization.hpp"

namespace estgraph::navigation {

/// Accumulates Φ, C and Q over the IMU steps i = 1..N of one interval.
///
/// Algorithm: the steps are kept, and the sums are formed backwards from the end of the
/// interval when the result is first asked for:
///     R ← I;  for i = N..1:  G_i = R Γ_i,  C += G_i,  Q += G_i S G_iᵀ,  R ← R Φ_i;   Φ = R
/// (R = Φ(t_k, t_{i+1}) when G_i is formed). This is the forward recursion Φ ← Φ_i Φ, C ← Φ_i C + Γ_i,
/// Q ← Φ_i Q Φ_iᵀ + Γ_i S Γ_iᵀ with the products associated the other way round, at about
/// half its cost: R Φ_i and R Γ_i are combinations of R F, R F², R F³ — three products with
/// the sparse F (the error model has 42 non-zeros of 81, its δλ column is empty) — Γ_i only
/// enters through the non-zeros of B, and Q is one product W Wᵀ of the stacked G_i S^{1/2}.
/// Equal to the forward recursion to round-off (3e-15 of each column; measured in
/// tests/tight_ins_gps/test_navigation_kernels.cpp). The loops are plain C++ compiled twice,
/// for the baseline instruction set and, on x86-64 CPUs that have it, for AVX2 (chosen at run
/// time; about 1.6 times faster): the same operations in the same order — AVX2 without FMA —
/// so both give the same results bit for bit (set_discretization_avx2(false) forces the
/// baseline, for that test).
///
/// Allocates only when an interval has more steps than any interval before. Not thread-safe:
/// the accessors finish the accumulation on first use (so call them once per interval).
class InsErrorDiscretization {
 public:
  InsErrorDiscretization() { reset(); }

  /// Starts a new interval: Φ = I, C = 0, Q = 0.
  void reset();

  /// Appends one step of length dt > 0 s with constant F (9x9), B (9x6) and per-sample noise
  /// variances `noise_variance` = (σ_a² ×3 [m²/s⁴], σ_g² ×3 [rad²/s²]).
  void add_step(const InsErrorMatrix& F, const InsErrorInputMatrix& B, double dt,
                const Eigen::Matrix<double, 6, 1>& noise_variance);

  /// add_step(½(F_start + F_end), ins_error_input(½(C_start + C_end)), dt, noise_variance) —
  /// the trapezoidal step of discretize_ins_error_model — for F's built by ins_error_dynamics
  /// (…_without_specific_force + set_specific_force_coupling), whose zero pattern is then known
  /// instead of checked, and with the mean formed in place.
  void add_model_step(const InsErrorMatrix& F_start, const InsErrorMatrix& F_end, const Eigen::Matrix3d& C_start,
                      const Eigen::Matrix3d& C_end, double dt, const Eigen::Matrix<double, 6, 1>& noise_variance);

  const InsErrorMatrix& transition() const { return finished().transition_; }          ///< Φ_k
  const InsErrorInputMatrix& bias_input() const { return finished().bias_input_; }      ///< C_k (x = … − C Θ)
  const InsErrorMatrix& noise_covariance() const { return finished().noise_covariance_; }  ///< Q_k
  int step_count() const { return steps_used_; }  ///< steps added since reset()

  // Storage of the kept steps (public only for the kernels in ins_error_discretization.cpp).
  /// Where a 9-row matrix can be non-zero, column by column (F: 9 columns, B: the first 6);
  /// for F also without the rows k whose column k is empty (X F then has a zero column k, so
  /// (X F) F leaves those rows out).
  struct Pattern {
    unsigned char count[9];
    unsigned char row[9][9];
    unsigned char count_nonzero_columns[9];
    unsigned char row_nonzero_columns[9][9];
  };
  struct Step {
    InsErrorMatrix F;
    InsErrorInputMatrix B;
    double dt = 0.0;
    Eigen::Matrix<double, 6, 1> noise_sigma;  ///< S^{1/2}
    /// The patterns of ins_error_dynamics / ins_error_input (shared), or of this F / B.
    bool model_F = true, model_B = true;
    Pattern own_F;
    Pattern own_B;
  };

 private:
  const InsErrorDiscretization& finished() const {
    if (!finished_) finish();
    return *this;
  }
  void finish() const;

  Step& next_step(const Eigen::Matrix<double, 6, 1>& noise_variance, double dt);

  std::vector<Step> steps_;
  int steps_used_ = 0;
  Eigen::Matrix<double, 6, 1> last_variance_ = Eigen::Matrix<double, 6, 1>::Constant(-1.0);
  Eigen::Matrix<double, 6, 1> last_sigma_;  ///< its square root
  mutable bool finished_ = true;
  /// W = [G_1 S^{1/2}, …, G_N S^{1/2}], 9 x 6N, row-major (Q = W Wᵀ from contiguous rows).
  mutable Eigen::Matrix<double, 9, Eigen::Dynamic, Eigen::RowMajor> stacked_;
  mutable InsErrorMatrix transition_;
  mutable InsErrorInputMatrix bias_input_;
  mutable InsErrorMatrix noise_covariance_;
};

/// Whether InsErrorDiscretization uses its AVX2 loops (true by default when the CPU has
/// AVX2); `enabled = false` forces the baseline loops (identical results). Returns the previous
/// setting. Thread-safe; meant for tests and benchmarks.
bool set_discretization_avx2(bool enabled);
/// True when the CPU (and the build) can run the AVX2 loops.
bool discretization_avx2_available();

/// IMU white-noise level: σ of one sample.
struct ImuWhiteNoise {
  double accelerometer_sigma = 0.0;  ///< m/s² per sample (per axis)
  double gyro_sigma = 0.0;           ///< rad/s per sample (per axis)
};

/// The discrete model of one interval (t_{k−1}, t_k] and the INS position at t_k.
struct DiscreteInsErrorModel {
  InsErrorMatrix transition;          ///< A_k = Φ_k
  InsErrorInputMatrix bias_input;     ///< C_k
  InsErrorMatrix noise_covariance;    ///< Q_k
  /// INS position at t_k (linearly interpolated when t_k falls between IMU epochs).
  GeodeticPosition ins_position;
};

/// Discretises over every interval of `epoch_times` = (t_0, t_1, …, t_T), strictly increasing
/// and inside [nominal.front().time, nominal.back().time] (1 µs tolerance).
///   nominal:  the INS solution at the IMU epochs j = 0..K (StrapdownMechanization::run, fed
///             the measured IMU), strictly increasing times; its state (position, velocity,
///             C_b_n) and f_b are used, F at each sample with f_n = C_b_n f_b.
/// An epoch time between two IMU epochs splits that step (the INS position there is
/// interpolated linearly). Returns T models (entry k−1 for the interval ending at t_k).
/// The gravity partials of F come from a NormalGravityGrid (normal_gravity_grid.hpp).
/// Throws DataError naming the offending epoch or sample.
std::vector<DiscreteInsErrorModel> discretize_ins_error_model(
    const std::vector<NominalSample>& nominal, const std::vector<double>& epoch_times, const ImuWhiteNoise& noise,
    const EarthModel& earth = EarthModel::wgs84());

/// discretize_ins_error_model with its workspace kept, for callers that discretise again and
/// again (a model relinearised at every learner iteration): once `models` and the workspace
/// have their sizes, run() allocates nothing. One object per thread.
class InsErrorModelDiscretizer {
 public:
  explicit InsErrorModelDiscretizer(const EarthModel& earth = EarthModel::wgs84()) : earth_(earth) {}
  /// As discretize_ins_error_model, into `models` (resized to T).
  void run(const std::vector<NominalSample>& nominal, const std::vector<double>& epoch_times,
           const ImuWhiteNoise& noise, std::vector<DiscreteInsErrorModel>& models);

 private:
  const EarthModel& earth_;
  InsErrorDiscretization discretization_;
};

}  // namespace estgraph::navigation
