#pragma once
/// \file trajectory.hpp
/// The true motion of a simulated vehicle as a smooth function of time, whatever defines it:
/// analytic segments (TrajectoryGenerator, trajectory_generator.hpp) or time-stamped samples
/// of a recorded path (SampledTrajectory, sampled_trajectory.hpp). ImuSimulator derives the
/// exact IMU outputs of any Trajectory.

#include <Eigen/Core>
#include <vector>

#include "estgraph/navigation/earth_model.hpp"
#include "estgraph/navigation/navigation_state.hpp"

namespace estgraph::navigation {

/// The true motion at one instant.
struct TrajectoryPoint {
  NavigationState state;                                  ///< t, φ, λ, h, v_n, q_b_n
  Eigen::Vector3d a_n = Eigen::Vector3d::Zero();          ///< d(v_n)/dt of the NED components, m/s²
  Eigen::Vector3d euler = Eigen::Vector3d::Zero();        ///< roll, pitch, yaw (yaw in (−π, π]), rad
  Eigen::Vector3d euler_rates = Eigen::Vector3d::Zero();  ///< their time derivatives, rad/s
  Eigen::Vector3d w_nb_b = Eigen::Vector3d::Zero();       ///< body rate w.r.t. NED, body axes, rad/s
  Eigen::Matrix3d C_b_n = Eigen::Matrix3d::Identity();
};

class Trajectory {
 public:
  virtual ~Trajectory();

  virtual double start_time() const = 0;
  virtual double end_time() const = 0;
  double duration() const { return end_time() - start_time(); }
  virtual const EarthModel& earth() const = 0;
  /// Times where the motion is less smooth than in between, sorted, including start and end:
  /// quadrature of IMU increments splits its intervals here.
  virtual const std::vector<double>& breakpoints() const = 0;

  /// The true motion at t in [start_time(), end_time()] (1e-9 s of slack); throws DataError outside.
  virtual TrajectoryPoint at(double t) const = 0;
  NavigationState state(double t) const { return at(t).state; }
};

}  // namespace estgraph::navigation
