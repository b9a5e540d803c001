#pragma once
/// \file strapdown_mechanization.hpp
/// Strapdown INS mechanization in the local-level NED frame, position in latitude, longitude
/// and height — the whole-value INS whose errors the paper's error-state model (eq. 1)
/// linearises.
///
/// Navigation equations (Groves (2013) §5.4; Titterton & Weston (2004) ch. 3), continuous time:
///   q̇_b_n = ½ q_b_n ⊗ ω_ib_b − ½ ω_in_n ⊗ q_b_n,      ω_in_n = ω_ie_n + ω_en_n
///   v̇_n   = C_b_n f_b + g_n(φ, h) − (2 ω_ie_n + ω_en_n) × v_n
///   φ̇ = v_N/(R_N + h),   λ̇ = v_E/((R_E + h) cos φ),   ḣ = −v_D
/// with normal gravity g_n, Earth rate ω_ie_n, transport rate ω_en_n and radii R_N, R_E from
/// EarthModel (GeographicLib).
///
/// Algorithm: classical 4th-order Runge–Kutta on the full state (φ, λ, h, v_n, q_b_n) over
/// each IMU interval, the quaternion renormalised after every step. The IMU signal at the RK4
/// nodes (start, middle, end of the interval) comes from the 4th-order reconstruction of
/// ImuInterpolator (cubic through four rate samples, or histopolation of four increments).
/// Coning and sculling are thereby accounted for exactly up to the method's order: the
/// attitude and velocity equations are integrated with the body rotation inside the
/// interval, instead of summing increments in a frame that rotates.
/// **Global order 4** in the IMU interval h for motions whose f_b, ω_ib_b have bounded 4th
/// derivatives (doubling the IMU rate divides the truncation error by 16). The reconstruction
/// uses the sample after the next one (one sample of look-ahead), which a batch INS can afford.
///
/// Earth terms: run() evaluates normal gravity through a NormalGravityGrid (GeographicLib at
/// the nodes of a 390 m × 32 m latitude/height grid, biquadratic in between: equal to
/// EarthModel::gravity_n to GeographicLib's own round-off, ~1.5e-14 m/s²; 20 ns instead of
/// 0.2 µs per RK4 stage); step() and derivative() call EarthModel::gravity_n. The radii come from
/// the one sin φ / cos φ per stage (EarthModel::radii_from_sine). run() allocates nothing but
/// its output (the vector overload reuses the caller's storage).
///
/// Sign conventions of errors (for error-state models built on this mechanization): see
/// navigation_error.hpp.

#include <functional>
#include <vector>

#include "estgraph/navigation/earth_model.hpp"
#include "estgraph/navigation/imu_interpolation.hpp"
#include "estgraph/navigation/imu_sample.hpp"
#include "estgraph/navigation/navigation_state.hpp"
#include "estgraph/navigation/normal_gravity_grid.hpp"

namespace estgraph::navigation {

/// The nominal INS trajectory at one IMU sample time t_k: the state and everything an
/// error-state model linearised around it needs (all NED unless the name says otherwise).
struct NominalSample {
  NavigationState state;
  Eigen::Vector3d f_b = Eigen::Vector3d::Zero();     ///< specific force used at t_k, m/s²
  Eigen::Vector3d w_ib_b = Eigen::Vector3d::Zero();  ///< angular rate used at t_k, rad/s
  Eigen::Vector3d f_n = Eigen::Vector3d::Zero();     ///< C_b_n f_b, m/s²
  /// Normal gravity, m/s²: mostly down, with a small north component above the ellipsoid
  /// (−1.6e-5 m/s² at 2 km and 45°, see EarthModel::gravity_n).
  Eigen::Vector3d g_n = Eigen::Vector3d::Zero();
  Eigen::Vector3d w_ie_n = Eigen::Vector3d::Zero();  ///< Earth rate, rad/s
  Eigen::Vector3d w_en_n = Eigen::Vector3d::Zero();  ///< transport rate, rad/s
  double meridian_radius = 0.0;                      ///< R_N(φ), m
  double prime_vertical_radius = 0.0;                ///< R_E(φ), m
};

/// Time derivative of the navigation state (see the file comment).
struct NavigationDerivative {
  Eigen::Vector3d position_rate;  ///< [φ̇ rad/s, λ̇ rad/s, ḣ m/s]
  Eigen::Vector3d v_n_rate;       ///< m/s²
  Eigen::Vector4d q_b_n_rate;     ///< d/dt of q_b_n.coeffs() (Eigen order x, y, z, w)
};

class StrapdownMechanization {
 public:
  /// Keeps a reference to `earth` (EarthModel::wgs84() is a static).
  explicit StrapdownMechanization(const EarthModel& earth = EarthModel::wgs84());

  const EarthModel& earth() const { return earth_; }

  /// Mechanizes the whole series from `initial` (whose time must equal imu.time[0]) and
  /// returns the nominal trajectory at every IMU row t_0..t_N (N+1 samples, sample 0 = initial).
  /// Throws DataError for unusable IMU data, NumericalError when the state leaves the domain
  /// of the NED mechanization (|φ| ≥ 89.99°, non-finite values), naming the time.
  std::vector<NominalSample> run(const ImuSeries& imu, const NavigationState& initial) const;
  /// As run(), writing into `nominal` (resized to imu.size() rows; the vector's storage is
  /// reused, so a caller that re-mechanizes the same series allocates only the first time).
  void run(const ImuSeries& imu, const NavigationState& initial, std::vector<NominalSample>& nominal) const;
  /// As run(), handing each sample to `visit(k, sample)` instead of storing them.
  void run(const ImuSeries& imu, const NavigationState& initial,
           const std::function<void(int, const NominalSample&)>& visit) const;

  /// One RK4 step over [t_k, t_k + h] (h = input.duration). `position_compensation`, when
  /// given, carries the low-order bits of [φ, λ, h] from step to step (Kahan summation, start
  /// with zeros): over 10⁵ steps plain summation loses ~1e-7 m to round-off. run() uses it.
  NavigationState step(const NavigationState& state, const ImuStepInput& input,
                       Eigen::Vector3d* position_compensation = nullptr) const;
  /// The right-hand side of the navigation equations.
  NavigationDerivative derivative(const NavigationState& state, const Eigen::Vector3d& f_b,
                                  const Eigen::Vector3d& w_ib_b) const;
  /// Fills the Earth terms of a nominal sample for a state and the IMU values used with it.
  NominalSample describe(const NavigationState& state, const Eigen::Vector3d& f_b,
                         const Eigen::Vector3d& w_ib_b) const;

 private:
  /// derivative(), also filling the Earth terms (radii, rates, g_n, f_n) of `terms` when it is
  /// not null; gravity from `grid` when it is not null, else from EarthModel::gravity_n; sin φ
  /// and cos φ of the state given.
  NavigationDerivative evaluate(const NavigationState& state, const Eigen::Vector3d& f_b,
                                const Eigen::Vector3d& w_ib_b, NominalSample* terms, NormalGravityGrid* grid,
                                double sin_latitude, double cos_latitude) const;
  /// step(), also returning the nominal sample at the start of the step.
  NavigationState step(const NavigationState& state, const ImuStepInput& input,
                       Eigen::Vector3d* position_compensation, NominalSample& start,
                       NormalGravityGrid* grid) const;
  template <typename Slot, typename Done>
  void run_with(const ImuSeries& imu, const NavigationState& initial, Slot&& slot, Done&& done) const;

  const EarthModel& earth_;
};

}  // namespace estgraph::navigation
