#pragma once
/// \file ins_error_state_solution.hpp
/// The navigation solution of an estimated INS error state (layout of ins_error_dynamics.hpp,
/// errors true − INS): position = nominal INS + δp̂ at each aiding epoch, moved to the antenna
/// by the lever arm — what a sink compares with a reference receiver solution.
///
/// The nominal INS is the one the error-state models (model.tight_ins_gps, model.loose_ins_gps)
/// linearise on: the strapdown mechanization of the data set's series "imu" minus Θ_ref
/// (their linearisation point) from its initial.* state, read at the epochs (position and
/// velocity linear, attitude slerp between IMU rows, as InsErrorStateLinearizer).

#include <Eigen/Core>
#include <vector>

#include "estgraph/data_set.hpp"
#include "estgraph/navigation/navigation_state.hpp"

namespace estgraph::navigation {

/// The nominal INS of `data` at `times` (sorted, inside the IMU span) for Θ_ref (size 6, or
/// empty = 0). DataError as ins_data::read_imu / read_initial_state and when a time lies
/// outside the IMU rows.
std::vector<NavigationState> nominal_ins_at(const DataSet& data, const Eigen::VectorXd& theta_reference,
                                            const std::vector<double>& times);

/// A corrected position of one epoch.
struct CorrectedPosition {
  Eigen::Vector3d r_e = Eigen::Vector3d::Zero();        ///< antenna, ECEF, m
  Eigen::Vector3d sigma_neu = Eigen::Vector3d::Zero();  ///< from the δp block of P, m
};

/// INS + δp̂ (state entries 6..8: δL, δλ [rad], δh [m]) moved to the antenna by
/// C_n_e C_b_n l_b with the INS attitude corrected by ρ̂ (entries 3..5); `covariance` may be
/// empty (sigmas NaN).
CorrectedPosition corrected_antenna_position(const NavigationState& ins, const Eigen::VectorXd& x,
                                             const Eigen::MatrixXd& covariance, const Eigen::Vector3d& lever_arm);

}  // namespace estgraph::navigation
