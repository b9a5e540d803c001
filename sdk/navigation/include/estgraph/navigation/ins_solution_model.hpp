#pragma once
/// \file ins_solution_model.hpp
/// What a sink needs to turn an INS error-state model's estimates into positions: the nominal
/// INS at the epochs and the lever arm IMU → antenna. Implemented by the INS error-state models
/// (model.loose_ins_gps; model.tight_ins_gps and third-party models on the same error state can
/// add it); a sink finds it with dynamic_cast<const InsSolutionModel*>(chain.model).
///
/// The model's state starts with the 9 INS error states of ins_error_dynamics.hpp (true − INS:
/// δv_n, ρ, δL, δλ, δh); further states (a receiver clock) may follow and are ignored here.

#include <Eigen/Core>
#include <vector>

#include "estgraph/navigation/earth_model.hpp"
#include "estgraph/navigation/navigation_state.hpp"

namespace estgraph::navigation {

class InsSolutionModel {
 public:
  virtual ~InsSolutionModel();
  /// The nominal INS at epochs 0..T of the current linearisation point: true ≈ INS + X̂.
  virtual const std::vector<NavigationState>& ins_solution() const = 0;
  /// IMU → antenna in body axes (forward, right, down), m.
  virtual Eigen::Vector3d antenna_lever_arm() const = 0;
};

/// The nominal INS corrected by an error-state estimate x (first 9 entries, true − INS):
/// position and velocity added, attitude C_b_n = exp([ρ×]) C_b_n^INS.
NavigationState corrected_ins_state(const NavigationState& nominal, const Eigen::Ref<const Eigen::VectorXd>& x);

/// The antenna's ECEF position of a navigation state: r(L, λ, h) + C_n_e C_b_n l_b.
Eigen::Vector3d antenna_position_ecef(const NavigationState& state, const Eigen::Vector3d& lever_arm,
                                      const EarthModel& earth = EarthModel::wgs84());

/// The 3 x 3 covariance of the position error in metres, north/east/down, from an error-state
/// covariance P (rows/columns 6..8 = δL, δλ, δh) at `at`.
Eigen::Matrix3d position_covariance_ned(const NavigationState& at, const Eigen::Ref<const Eigen::MatrixXd>& P,
                                        const EarthModel& earth = EarthModel::wgs84());

}  // namespace estgraph::navigation
