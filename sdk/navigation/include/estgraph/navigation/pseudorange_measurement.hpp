#pragma once
/// \file pseudorange_measurement.hpp
/// The pseudorange measurement of eq. (2) of the seed paper as a function of an INS **error
/// state** whose position part is δp = (δL, δλ, δh) (true − INS) and which holds the receiver
/// clock bias b (metres):
///
///     h_i(X) = P(r, b; r_s,i, c·(Δtsv − TGD)_i),   r = g(p_INS + δp)
///
/// g is the geodetic → ECEF map of WGS84 (EarthModel::geodetic_to_ecef, GeographicLib) and P
/// the pseudorange of pseudorange_model.hpp (geometric range with the Sagnac term, receiver
/// clock, satellite clock correction, optional delays) — the same function the pseudorange
/// simulator uses, so model and data agree by construction. The functions work on batches
/// (columns of X, e.g. all sigma points of an epoch) and allocate nothing.

#include <Eigen/Core>

#include "estgraph/navigation/earth_model.hpp"

namespace estgraph::navigation {

/// Where δp and b sit in the state vector.
struct PseudorangeStateLayout {
  int position = 6;    ///< index of δL (then δλ, δh)
  int clock_bias = 9;  ///< index of b, m
};

/// The satellites of one epoch.
struct PseudorangeSatellites {
  /// m x 3: ECEF satellite positions at transmission (frame of transmit time), m.
  const Eigen::MatrixXd* positions_e = nullptr;
  /// m: satellite clock corrections c·(Δtsv − TGD), m (subtracted from the range).
  const Eigen::VectorXd* clock_corrections = nullptr;
  /// m or nullptr: ionospheric + tropospheric delays, m (added).
  const Eigen::VectorXd* delays = nullptr;
  /// nullptr, or the antenna's offset from the point of the state (e.g. the lever arm
  /// C_n_e C_b_n l_b of an IMU-centred INS state), ECEF, m: the range is taken from
  /// r = g(p_INS + δp) + offset. Held constant in the Jacobian (its dependence on the attitude
  /// error is the model's to state).
  const Eigen::Vector3d* antenna_offset_e = nullptr;
};

/// Y.col(j) = h(X.col(j)) for every column; X is n x N, Y is m x N.
/// `ins_position` is the nominal p_INS of eq. (2) at the epoch.
void predict_pseudoranges(const GeodeticPosition& ins_position, const PseudorangeSatellites& satellites,
                          const PseudorangeStateLayout& layout, const Eigen::Ref<const Eigen::MatrixXd>& X,
                          Eigen::Ref<Eigen::MatrixXd> Y);

/// H = ∂h/∂X at x (m x n): (∂P/∂r)ᵀ ∂r/∂p in the δp columns, 1 in the clock column, 0
/// elsewhere, with ∂r/∂(L, λ, h) = [(R_N + h) n̂, (R_E + h) cos L ê, û] in ECEF (exact for the
/// ellipsoid; n̂, ê, û the local north, east, up at p_INS + δp).
void pseudorange_jacobian(const GeodeticPosition& ins_position, const PseudorangeSatellites& satellites,
                          const PseudorangeStateLayout& layout, const Eigen::Ref<const Eigen::VectorXd>& x,
                          Eigen::Ref<Eigen::MatrixXd> H);

}  // namespace estgraph::navigation
