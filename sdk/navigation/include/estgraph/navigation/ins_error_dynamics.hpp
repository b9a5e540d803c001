#pragma once
/// \file ins_error_dynamics.hpp
/// Continuous-time linear error model of a local-navigation-frame (NED) strapdown INS with
/// curvilinear position — the 9-state model behind eq. (1) of the seed paper.
///
/// Formulation: the **phi-angle** (true-frame) error model of Groves (2013), "Principles of
/// GNSS, Inertial, and Multisensor Integrated Navigation Systems", 2nd ed., §14.2.4,
/// eqs. (14.64)–(14.71) (submatrices F_11 … F_33), the same model as Farrell & Barth (1998)
/// ch. 11, whose notation ρ for the attitude error the seed paper uses. The attitude error is
/// the small rotation between the INS-computed body-to-NED matrix and the true one, and the
/// velocity and position errors are differences of NED components and of (L, λ, h); the
/// frame-rate errors δω_ie, δω_en therefore appear in the attitude equation (unlike the
/// psi-angle model). All first-order terms are kept, including the derivatives of the radii
/// of curvature and of normal gravity with respect to latitude and height, which Groves drops.
///
/// Sign convention (differs from Groves, whose errors are INS − true): every error is
/// **true − INS**, so that the measurement of eq. (2) reads r_t = g(p_t^INS + δp_t), and
///     v_eb_n(true)  = v_eb_n(INS) + δv_n
///     C_b_n(true)   = exp([ρ×]) C_b_n(INS)           (ρ: rotation vector, NED axes)
///     (L, λ, h)(true) = (L, λ, h)(INS) + δp
/// The IMU outputs f̃_b = f_b + b_a + n_a and ω̃_ib_b = ω_ib_b + b_g + n_g feed the INS
/// uncompensated; then
///     d/dt x = F x − B (Θ + n),  x = [δv_n, ρ, δp] (9),  Θ = [b_a, b_g] (6),
///     B = [[C_b_n, 0], [0, C_b_n], [0, 0]],
/// which, discretised, gives exactly the form of eq. (1): X_t = A_t X_{t−1} − C_t Θ + G_t w_t.
/// Derivation (first order, our signs):
///     δv̇ = −[f_n×] ρ − [(2ω_ie + ω_en)×] δv + [v×](2 δω_ie + δω_en) + δg − C_b_n (b_a + n_a)
///     ρ̇  = −[ω_in×] ρ − δω_ie − δω_en − C_b_n (b_g + n_g)
///     δL̇ = δ(v_N / (R_N + h)),  δλ̇ = δ(v_E / ((R_E + h) cos L)),  δḣ = −δv_D
/// with f_n = C_b_n f̃_b and every nominal quantity taken from the INS solution.

#include <Eigen/Core>

#include "estgraph/navigation/earth_model.hpp"

namespace estgraph::navigation {

/// Layout of the 9-state INS error vector.
struct InsErrorIndex {
  static constexpr int velocity = 0;  ///< δv_n: north, east, down velocity error, m/s
  static constexpr int attitude = 3;  ///< ρ: rotation vector true-NED ← INS-NED, rad (NED axes)
  static constexpr int position = 6;  ///< δL [rad], δλ [rad], δh [m]
  static constexpr int size = 9;
  static constexpr int parameter_size = 6;  ///< Θ = [b_a (m/s²), b_g (rad/s)], body axes
};

using InsErrorMatrix = Eigen::Matrix<double, 9, 9>;
using InsErrorInputMatrix = Eigen::Matrix<double, 9, 6>;
using InsErrorVector = Eigen::Matrix<double, 9, 1>;

/// The INS-computed navigation state at which the error model is linearised.
struct InsLinearizationPoint {
  double latitude = 0.0;  ///< geodetic latitude L, rad
  double height = 0.0;    ///< height above the WGS84 ellipsoid h, m
  Eigen::Vector3d v_eb_n = Eigen::Vector3d::Zero();  ///< Earth-relative velocity, NED, m/s
};

/// The part of F that depends on position and velocity only (everything except the
/// specific-force coupling F_vρ = −[f_n×], which is left zero). Radii, rates and normal gravity
/// come from `earth` (EarthModel, GeographicLib), the Earth the strapdown mechanization uses;
/// the gravity partials are central differences of EarthModel::gravity_n.
/// Cost: a few hundred flops and 5 gravity evaluations.
void ins_error_dynamics_without_specific_force(const InsLinearizationPoint& point,
                                               InsErrorMatrix& F,
                                               const EarthModel& earth = EarthModel::wgs84());
/// The same with the gravity partials given: `gravity_gradient` = ∂g_n/∂(φ, λ, h) (rows N, E,
/// D; columns per rad, per rad, per m), e.g. from NormalGravityGrid along a trajectory. No
/// gravity evaluation, one sine and cosine.
void ins_error_dynamics_without_specific_force(const InsLinearizationPoint& point,
                                               const Eigen::Matrix3d& gravity_gradient,
                                               InsErrorMatrix& F,
                                               const EarthModel& earth = EarthModel::wgs84());

/// Sets the specific-force coupling F_vρ = −[f_ib_n ×] (block rows 0..2, columns 3..5).
void set_specific_force_coupling(const Eigen::Vector3d& f_ib_n, InsErrorMatrix& F);

/// The full F at a linearisation point with the specific force f_ib_n = C_b_n f̃_ib_b.
InsErrorMatrix ins_error_dynamics(const InsLinearizationPoint& point, const Eigen::Vector3d& f_ib_n,
                                  const EarthModel& earth = EarthModel::wgs84());

/// B = [[C_b_n, 0], [0, C_b_n], [0, 0]] (the sign of the bias input is in the model: −B Θ).
InsErrorInputMatrix ins_error_input(const Eigen::Matrix3d& C_b_n);

}  // namespace estgraph::navigation
