#pragma once
/// \file tight_ins_gps_model.hpp
/// `model.tight_ins_gps`: the tightly coupled INS/GPS error-state model of the seed paper (§2).
///
/// State (n = 11), every error **true − INS** (navigation/ins_error_dynamics.hpp):
///     X = [δv_n (N, E, D; m/s), ρ (N, E, D; rad), δL (rad), δλ (rad), δh (m), b (m), ḃ (m/s)]
/// with b the receiver clock bias (c·δt_r) and ḃ its drift. Θ = [b_a (3, m/s²), b_g (3, rad/s)],
/// the constant IMU biases in body axes.
///
/// Dynamics, eq. (1):  X_t = A_t X_{t−1} + u_t − C_t Θ + w_t,  w_t ~ N(0, Q_t):
///   - INS block: the phi-angle local-level error model of Groves (2013) §14.2.4, eqs.
///     (14.64)–(14.71), linearised on the nominal INS (StrapdownMechanization on the measured
///     IMU minus Θ_ref, from the data set's initial INS state) and discretised over each GNSS
///     interval from the IMU-rate nominal trajectory (ins_error_discretization.hpp), including
///     the IMU white noise of the data set (σ per sample);
///   - clock block: ḃ = d + w_b, ḋ = w_d (PSDs S_b, S_d), A = [[1, Δt], [0, 1]],
///     Q = [[S_b Δt + S_d Δt³/3, S_d Δt²/2], [S_d Δt²/2, S_d Δt]] (as the pseudorange simulator);
///   - u_t = C_t Θ_ref where Θ_ref, the linearisation point, is removed from the IMU before
///     mechanizing (rates: f̃ − b_a, ω̃ − b_g per sample; increments: Δv − b_a Δt, Δθ − b_g Δt):
///     X is then the error of that corrected INS, and Θ keeps its meaning (the full biases),
///     so X_t = A_t X_{t−1} − C_t (Θ − Θ_ref) + w_t. bind() linearises at `nominal_bias`
///     (default 0: the raw open-loop INS, u_t = 0 — exactly the paper's form).
///
/// Linearisation point (Relinearization capability, LEARNERS.md "Linearisation point"):
/// relinearize(Θ_ref) moves it, e.g. to a learner's current Θ̂, recomputing everything that
/// depends on it — the nominal INS, A_t, C_t, u_t, Q_t, the INS positions p_t^INS of h_t,
/// ins_solution() and true_states() — from the data read once by bind() (the IMU series, the
/// initial state, the measurements, the truth tables). Θ (parameters()) is left alone, so after
/// relinearize(Θ̂) with Θ = Θ̂ the offset u_t − C_t Θ is exactly zero. The result equals a fresh
/// bind() with nominal_bias = Θ_ref bit for bit; on an error (non-finite result of the INS) the
/// previous linearisation stays. Cost on takeoff-510 (51 000 IMU samples, 510 epochs): see
/// docs/tight_ins_gps.md "Relinearisation" (bench/tight_ins_gps: BM_Relinearize); no heap
/// allocation after the first call.
///
/// bind() = read (noise levels, IMU, initial state, epochs y/satellites/clock corrections/
/// delays/R_t, prior, truth tables interpolated at the epochs) + mechanise (IMU − Θ_ref →
/// nominal INS) + discretise (A_t, C_t, u_t, Q_t, p_t^INS) + truth (true − INS at the epochs).
///
/// Measurement, eq. (2): y_t,i = ‖r_s,i − r‖ + Sagnac + b − c(Δtsv − TGD)_i [+ delays],
/// r = g(p_t^INS + δp_t) (GeographicLib geodetic → ECEF), one row per satellite of the epoch
/// (m_t varies, 0 allowed), R_t = σ² I. Satellite data come from the epoch's auxiliary rows in
/// the layout of navigation/gnss_measurement_columns.hpp.
/// Lever arm (`lever_arm`, else attribute gnss.lever_arm, else 0): the state is the IMU's, the
/// ranges are the antenna's, r = g(p_t^INS + δp_t) + C_n_e C_b_n^INS l_b with the nominal INS
/// attitude of the epoch (recomputed by relinearize()). The attitude error's effect on the lever
/// arm, ρ × C_b_n l_b, is neglected: |ρ|·|l_b| = 5 mm for 5 cm and 0.1 rad, against metres of
/// pseudorange noise. With l_b = 0 nothing is added (bit for bit the model without lever arm).
///
/// Capabilities: LinearDynamics (A_t, C_t, u_t; exact linear prediction in the UKF, the
/// M-step of eq. (7)), Jacobians (A_t; analytic pseudorange Jacobian for the EKF),
/// Relinearization (above).
/// true_states(): true − INS from series "truth.trajectory" and the clock truth "truth.clock".
///
/// Linearisation note (measured, see tests/tight_ins_gps): with the scenario's biases the raw
/// open-loop INS drifts by ~17 km / 80 m/s / 0.03 rad in 510 s; the linear model reproduces that
/// drift to ~1 %, but the unmodelled second-order terms (e.g. ½|ρ|²g ≈ 4e-3 m/s²) are far above
/// the IMU noise level, so a filter on the raw linearisation is overconfident late in the run.
/// `nominal_bias` = the known Θ (or relinearize(Θ̂) as Θ̂ improves) keeps the INS errors small
/// and the filter consistent.

#include <Eigen/Core>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "estgraph/model.hpp"
#include "estgraph/navigation/earth_model.hpp"
#include "estgraph/navigation/imu_sample.hpp"
#include "estgraph/navigation/ins_error_discretization.hpp"
#include "estgraph/navigation/ins_error_state_linearizer.hpp"
#include "estgraph/navigation/ins_linearization_cache.hpp"
#include "estgraph/navigation/ins_error_state_model.hpp"
#include "estgraph/navigation/ins_model_epochs.hpp"
#include "estgraph/navigation/ins_solution_model.hpp"
#include "estgraph/navigation/navigation_state.hpp"
#include "estgraph/navigation/strapdown_mechanization.hpp"
#include "estgraph/plugin.hpp"

namespace estgraph::plugins {

/// What model.tight_ins_gps keeps per epoch: y = the m_t pseudoranges, R_t = σ² I, and their
/// satellites.
struct TightInsGpsEpoch : navigation::InsModelEpoch {
  Eigen::MatrixXd satellites;         ///< m_t x 3, ECEF at transmission
  Eigen::VectorXd clock_corrections;  ///< m_t, c(Δtsv − TGD)
  Eigen::VectorXd delays;             ///< m_t (0 when not used)
};

class TightInsGpsModel final : public navigation::InsErrorStateModel<TightInsGpsEpoch> {
 public:
  static constexpr int kStateDimension = 11;
  static constexpr int kParameterDimension = 6;
  static constexpr int kClockBias = 9;
  static constexpr int kClockDrift = 10;

  static PluginManifest manifest();
  explicit TightInsGpsModel(const Parameters& params);

  void bind(DataSetPtr data) override;
  const DataSet& data() const override;

  int state_dimension() const override { return kStateDimension; }
  std::vector<std::string> state_names() const override;
  int parameter_dimension() const override { return kParameterDimension; }
  std::vector<std::string> parameter_names() const override;
  Eigen::VectorXd parameters() const override { return theta_; }
  void set_parameters(const Eigen::VectorXd& theta) override;

  void measure(int t, const Eigen::Ref<const Eigen::MatrixXd>& x, Eigen::Ref<Eigen::MatrixXd> y) const override;

  const Eigen::MatrixXd* true_states() const override { return true_states_ ? &*true_states_ : nullptr; }

  void measurement_jacobian(int t, const Eigen::Ref<const Eigen::VectorXd>& x,
                            Eigen::Ref<Eigen::MatrixXd> H) const override;

  // Relinearization
  /// Θ_ref of the current A_t, C_t, u_t, Q_t (after bind(): `nominal_bias`), size 6.
  Eigen::VectorXd linearization_point() const override;
  /// Re-mechanises the measured IMU minus Θ_ref (size 6, finite) and recomputes A_t, C_t,
  /// u_t = C_t Θ_ref, Q_t, p_t^INS, ins_solution() and true_states(); Θ unchanged. Throws
  /// DataError when not bound, ConfigError on a wrong size, NumericalError on a non-finite
  /// Θ_ref or when the INS leaves the domain of the mechanization (the model keeps its previous
  /// linearisation then).
  void relinearize(const Eigen::VectorXd& theta_reference) override;

  /// The nominal INS solution at epochs 0..T (after bind(), of the current linearisation
  /// point), e.g. to turn estimated errors into a navigation solution: true ≈ INS + X̂.
  /// DataError when the model is not bound.
  const std::vector<navigation::NavigationState>& ins_solution() const override;
  /// l_b, IMU → antenna in body axes (m), after bind().
  const Eigen::Vector3d& lever_arm() const { return lever_arm_; }
  Eigen::Vector3d antenna_lever_arm() const override { return lever_arm_; }  // InsSolutionModel

 private:
  using Epoch = TightInsGpsEpoch;

  // The steps of bind(); relinearize() repeats linearize().
  void read(const DataSet& data);  ///< what does not depend on Θ_ref
  /// The linearisation of Θ_ref (navigation::InsErrorStateLinearizer: the process's
  /// InsLinearizationCache, or computed), applied: A_t, C_t, u_t, Q_t, p_t^INS, truth().
  void linearize(const DataSetPtr& data, const Eigen::VectorXd& theta_reference);
  void apply(const navigation::InsLinearization& linearization, const Eigen::VectorXd& theta_reference);
  void truth();  ///< true − INS at the epochs

  std::string node_;
  // Configuration (optional values resolved against the data set in bind()).
  std::optional<double> accelerometer_noise_, gyro_noise_, pseudorange_sigma_;
  std::optional<double> clock_bias_psd_, clock_drift_psd_;
  std::optional<Eigen::Vector3d> prior_position_sigma_, prior_velocity_sigma_, prior_attitude_sigma_;
  std::optional<double> prior_clock_bias_, prior_clock_bias_sigma_, prior_clock_drift_sigma_;
  Eigen::VectorXd theta_;
  Eigen::VectorXd nominal_bias_;  ///< the parameter: bind()'s linearisation point
  bool atmospheric_corrections_ = true;
  bool start_from_alignment_ = false;
  std::optional<Eigen::Vector3d> lever_arm_parameter_;

  // Read once by bind().
  DataSetPtr data_;
  std::string what_;  ///< "node '…' (model.tight_ins_gps), data set '…'", for messages
  Eigen::Vector3d lever_arm_ = Eigen::Vector3d::Zero();  ///< l_b, body axes, m
  std::vector<double> times_;                 ///< t_0..t_T, s
  navigation::InsErrorStateLinearizer linearizer_;  ///< the measured IMU, initial state, epochs
  navigation::ImuWhiteNoise imu_noise_;
  std::vector<navigation::NavigationState> true_at_epochs_;  ///< truth at t_0..t_T (empty: none)

  // The current linearisation (shared with the cache and other instances; immutable).
  Eigen::VectorXd linearization_point_;
  std::shared_ptr<const navigation::InsLinearization> linearization_;
  std::optional<Eigen::MatrixXd> true_states_;
};

}  // namespace estgraph::plugins
