#pragma once
/// \file imu_simulator.hpp
/// Exact, error-free IMU outputs of a vehicle moving along a Trajectory (analytic segments or
/// a recorded path, trajectory.hpp),
/// derived from the continuous motion (never from the mechanization's discrete steps):
///
///   ω_ib_b = C_n_b (ω_ie_n + ω_en_n) + ω_nb_b
///   f_b    = C_n_b ( dv_n/dt + (2 ω_ie_n + ω_en_n) × v_n − g_n )
///
/// (the velocity equation of strapdown_mechanization.hpp solved for f_b), with the analytic
/// dv_n/dt and ω_nb_b of the trajectory and Earth rate, transport rate and normal gravity of
/// EarthModel. Increments Δv_b, Δθ_b are the integrals of f_b and ω_ib_b over each interval by
/// 6-point Gauss–Legendre quadrature (exact for polynomials of degree 11), with the interval
/// split at the trajectory's breakpoints so that each quadrature sees a smooth integrand.

#include "estgraph/navigation/imu_sample.hpp"
#include "estgraph/navigation/trajectory.hpp"

namespace estgraph::navigation {

struct ImuRates {
  Eigen::Vector3d f_b = Eigen::Vector3d::Zero();     ///< m/s²
  Eigen::Vector3d w_ib_b = Eigen::Vector3d::Zero();  ///< rad/s
};

class ImuSimulator {
 public:
  /// Keeps a reference to `trajectory` (and its EarthModel).
  explicit ImuSimulator(const Trajectory& trajectory);

  /// Exact specific force and angular rate at time t.
  ImuRates rates(double t) const;
  ImuRates rates(const TrajectoryPoint& point) const;

  /// Error-free IMU series at `rate_hz` over the whole trajectory: rows at
  /// t_k = t_0 + k / rate_hz, k = 0..N, N = duration · rate_hz, which must be an integer
  /// (ConfigError otherwise).
  ImuSeries simulate(double rate_hz, ImuInputKind kind) const;
  /// The sample times simulate() uses.
  std::vector<double> sample_times(double rate_hz) const;

 private:
  const Trajectory& trajectory_;
};

}  // namespace estgraph::navigation
