// Continuous-time INS error model (phi-angle, NED, curvilinear position; errors true − INS).
// See ins_error_dynamics.hpp for the derivation; block names follow Groves (2013) §14.2.4.
#include "estgraph/navigation/ins_error_dynamics.hpp"

#include <cmath>

#include "estgraph/navigation/rotation.hpp"

namespace estgraph::navigation {

namespace {
// rotation.hpp's skew(), inline here (it is called per IMU sample).
inline Eigen::Matrix3d cross_matrix(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0.0, -v.z(), v.y(),  //
      v.z(), 0.0, -v.x(),   //
      -v.y(), v.x(), 0.0;
  return m;
}
}  // namespace

void ins_error_dynamics_without_specific_force(const InsLinearizationPoint& point,
                                               InsErrorMatrix& F, const EarthModel& earth) {
  // ∂g/∂p by central differences of the same normal gravity the mechanization uses
  // (steps ≈ 60 m in latitude and 10 m in height: truncation error < 1e-12 m/s² per unit).
  const double L = point.latitude;
  const double h = point.height;
  Eigen::Matrix3d d_gravity_dp = Eigen::Matrix3d::Zero();
  const double dL = 1e-5;
  const double dh = 10.0;
  d_gravity_dp.col(0) = (earth.gravity_n(L + dL, h) - earth.gravity_n(L - dL, h)) / (2.0 * dL);
  d_gravity_dp.col(2) = (earth.gravity_n(L, h + dh) - earth.gravity_n(L, h - dh)) / (2.0 * dh);
  ins_error_dynamics_without_specific_force(point, d_gravity_dp, F, earth);
}

void ins_error_dynamics_without_specific_force(const InsLinearizationPoint& point,
                                               const Eigen::Matrix3d& d_gravity_dp, InsErrorMatrix& F,
                                               const EarthModel& earth) {
  const double L = point.latitude;
  const double h = point.height;
  const double vN = point.v_eb_n.x();
  const double vE = point.v_eb_n.y();
  const double sinL = std::sin(L);
  const double cosL = std::cos(L);
  const double inverse_cosL = 1.0 / cosL;
  const double tanL = sinL * inverse_cosL;

  // Radii of curvature (Groves eqs. 2.105, 2.106) and their latitude derivatives
  // d/dL of a(1−e²)w^{−3/2} and a w^{−1/2}, w = 1 − e² sin²L.
  const double a = earth.equatorial_radius();
  const double e2 = earth.eccentricity_squared();
  const double omega_ie = earth.rotation_rate();
  const double w = 1.0 - e2 * sinL * sinL;
  const double sqrt_w = std::sqrt(w);
  // EarthModel::radii_from_sine, from the w and √w at hand; dR/dL = (3 R_N, R_E) e² sinL cosL / w.
  const double R_N = a * (1.0 - e2) / (w * sqrt_w);
  const double R_E = a / sqrt_w;
  const double e2_sin_cos_over_w = e2 * sinL * cosL / w;
  const double dR_N_dL = 3.0 * R_N * e2_sin_cos_over_w;
  const double dR_E_dL = R_E * e2_sin_cos_over_w;
  const double rN = R_N + h;
  const double rE = R_E + h;
  const double inverse_rN = 1.0 / rN;
  const double inverse_rE = 1.0 / rE;
  const double inverse_rN2 = inverse_rN * inverse_rN;
  const double inverse_rE2 = inverse_rE * inverse_rE;

  // Frame rates (Groves eqs. 5.41, 5.44: EarthModel::earth_rate_n, transport_rate_n) and
  // their partial derivatives.
  const Eigen::Vector3d omega_ie_n(omega_ie * cosL, 0.0, -omega_ie * sinL);
  const Eigen::Vector3d omega_en_n(vE * inverse_rE, -vN * inverse_rN, -vE * tanL * inverse_rE);
  const Eigen::Vector3d omega_in_n = omega_ie_n + omega_en_n;

  // ∂ω_ie/∂p (columns δL, δλ, δh).
  Eigen::Matrix3d d_omega_ie_dp = Eigen::Matrix3d::Zero();
  d_omega_ie_dp(0, 0) = -omega_ie * sinL;
  d_omega_ie_dp(2, 0) = -omega_ie * cosL;

  // ∂ω_en/∂v.
  Eigen::Matrix3d d_omega_en_dv = Eigen::Matrix3d::Zero();
  d_omega_en_dv(0, 1) = inverse_rE;
  d_omega_en_dv(1, 0) = -inverse_rN;
  d_omega_en_dv(2, 1) = -tanL * inverse_rE;

  // ∂ω_en/∂p.
  Eigen::Matrix3d d_omega_en_dp = Eigen::Matrix3d::Zero();
  d_omega_en_dp(0, 0) = -vE * dR_E_dL * inverse_rE2;
  d_omega_en_dp(0, 2) = -vE * inverse_rE2;
  d_omega_en_dp(1, 0) = vN * dR_N_dL * inverse_rN2;
  d_omega_en_dp(1, 2) = vN * inverse_rN2;
  d_omega_en_dp(2, 0) = -vE * inverse_cosL * inverse_cosL * inverse_rE + vE * tanL * dR_E_dL * inverse_rE2;
  d_omega_en_dp(2, 2) = vE * tanL * inverse_rE2;

  const Eigen::Matrix3d v_skew = cross_matrix(point.v_eb_n);
  constexpr int V = InsErrorIndex::velocity;
  constexpr int A = InsErrorIndex::attitude;
  constexpr int P = InsErrorIndex::position;
  F.setZero();

  // Velocity error (Groves eqs. 14.67–14.69, signs for true − INS).
  F.block<3, 3>(V, V) = -cross_matrix(2.0 * omega_ie_n + omega_en_n) + v_skew * d_omega_en_dv;
  F.block<3, 3>(V, P) = v_skew * (2.0 * d_omega_ie_dp + d_omega_en_dp) + d_gravity_dp;

  // Attitude error (Groves eqs. 14.64–14.66).
  F.block<3, 3>(A, V) = -d_omega_en_dv;
  F.block<3, 3>(A, A) = -cross_matrix(omega_in_n);
  F.block<3, 3>(A, P) = -(d_omega_ie_dp + d_omega_en_dp);

  // Position error (Groves eqs. 14.70, 14.71).
  F(P + 0, V + 0) = inverse_rN;
  F(P + 1, V + 1) = inverse_rE * inverse_cosL;
  F(P + 2, V + 2) = -1.0;
  F(P + 0, P + 0) = -vN * dR_N_dL * inverse_rN2;
  F(P + 0, P + 2) = -vN * inverse_rN2;
  F(P + 1, P + 0) = vE * sinL * inverse_rE * inverse_cosL * inverse_cosL - vE * dR_E_dL * inverse_rE2 * inverse_cosL;
  F(P + 1, P + 2) = -vE * inverse_rE2 * inverse_cosL;
}

void set_specific_force_coupling(const Eigen::Vector3d& f_ib_n, InsErrorMatrix& F) {
  // δ(C_b_n f_b) = (exp([ρ×]) − I) f_n ≈ ρ × f_n = −[f_n×] ρ  (Groves eq. 14.67).
  F.block<3, 3>(InsErrorIndex::velocity, InsErrorIndex::attitude) = -cross_matrix(f_ib_n);
}

InsErrorMatrix ins_error_dynamics(const InsLinearizationPoint& point, const Eigen::Vector3d& f_ib_n,
                                  const EarthModel& earth) {
  InsErrorMatrix F;
  ins_error_dynamics_without_specific_force(point, F, earth);
  set_specific_force_coupling(f_ib_n, F);
  return F;
}

InsErrorInputMatrix ins_error_input(const Eigen::Matrix3d& C_b_n) {
  InsErrorInputMatrix B = InsErrorInputMatrix::Zero();
  B.block<3, 3>(InsErrorIndex::velocity, 0) = C_b_n;
  B.block<3, 3>(InsErrorIndex::attitude, 3) = C_b_n;
  return B;
}

}  // namespace estgraph::navigation
