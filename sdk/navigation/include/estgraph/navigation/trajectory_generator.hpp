#pragma once
/// \file trajectory_generator.hpp
/// The true motion of a simulated vehicle, from a TrajectoryStart and TrajectorySegments
/// (trajectory_segment.hpp), as smooth functions of time.
///
/// How exact it is:
///   - speed, heading, flight-path angle, attitude, their derivatives, v_n and dv_n/dt are
///     closed-form (polynomials of the smoothstep and trigonometric functions): exact to
///     round-off at any time;
///   - latitude, longitude and height are the integral of v_n on the ellipsoid
///     (φ̇ = v_N/(R_N+h), λ̇ = v_E/((R_E+h) cos φ), ḣ = −v_D), integrated once with classical
///     RK4 on a grid aligned with every segment and ramp boundary (step ≤ maximum_step,
///     0.01 s by default) and read between grid points by cubic Hermite interpolation of the
///     values and their exact derivatives. For the motions of configs/scenarios (accelerations
///     of a few m/s², transitions over seconds) the truncation errors are below 1e-9 m, far below
///     any INS test tolerance; tests check the result against GeographicLib's geodesic
///     distances along a meridian and the equator.

#include <vector>

#include "estgraph/navigation/earth_model.hpp"
#include "estgraph/navigation/navigation_state.hpp"
#include "estgraph/navigation/trajectory.hpp"
#include "estgraph/navigation/trajectory_segment.hpp"

namespace estgraph::navigation {

class TrajectoryGenerator : public Trajectory {
 public:
  /// Validates the segments (ConfigError naming the segment's `where` and index) and
  /// integrates the position. Keeps a reference to `earth`.
  TrajectoryGenerator(TrajectoryStart start, std::vector<TrajectorySegment> segments,
                      const EarthModel& earth = EarthModel::wgs84(), double maximum_step = 0.01);

  double start_time() const override { return start_.time; }
  double end_time() const override { return end_time_; }
  const EarthModel& earth() const override { return earth_; }
  const TrajectoryStart& start() const { return start_; }
  const std::vector<TrajectorySegment>& segments() const { return segments_; }
  /// Times where the motion is only C⁴ (segment bounds and ends of ramps), sorted, including
  /// start and end: quadrature of IMU increments splits its intervals here.
  const std::vector<double>& breakpoints() const override { return breakpoints_; }

  /// The true motion at t in [start_time(), end_time()] (1e-9 s of slack); throws DataError outside.
  TrajectoryPoint at(double t) const override;

 private:
  struct Plan {
    double start = 0.0, duration = 0.0, ramp = 0.0;
    double speed = 0.0, heading = 0.0, flight_path = 0.0, pitch_offset = 0.0, roll_offset = 0.0;
    double acceleration = 0.0, turn_rate = 0.0;  // pulse amplitudes
    double flight_path_change = 0.0, pitch_offset_change = 0.0, roll_offset_change = 0.0;
    bool coordinated = false;
  };
  struct Channels {
    double speed, speed_rate;
    double heading, heading_rate, heading_acceleration;
    double flight_path, flight_path_rate;
    double pitch_offset, pitch_offset_rate;
    double roll_offset, roll_offset_rate;
    bool coordinated;
  };
  Channels channels(double t) const;
  Eigen::Vector3d velocity(const Channels& c) const;
  Eigen::Vector3d position_rate(double t, const Eigen::Vector3d& position) const;
  void plan_segments();
  void integrate_position(double maximum_step);

  TrajectoryStart start_;
  std::vector<TrajectorySegment> segments_;
  const EarthModel& earth_;
  std::vector<Plan> plans_;
  std::vector<double> plan_starts_;
  std::vector<double> breakpoints_;
  double end_time_ = 0.0;
  // Position grid: times, [φ, λ, h] and their exact derivatives.
  std::vector<double> grid_time_;
  std::vector<Eigen::Vector3d> grid_position_;
  std::vector<Eigen::Vector3d> grid_rate_;
};

}  // namespace estgraph::navigation
