#pragma once
/// \file initial_alignment.hpp
/// The initial INS state of a real data set, from the data themselves (Groves 2013 §14.4):
///   - position and velocity: the GNSS fixes (antenna) at t_0, moved to the IMU by the lever
///     arm; velocity zero when t_0 lies in the static interval, else from the fixes;
///   - roll and pitch: the mean specific force over a static interval (declared, or detected
///     from the start of the log: until the first IMU window whose mean |‖f‖ − g| or ‖ω‖
///     exceeds its threshold, or the last fix before the antenna moved `static_displacement`,
///     whichever comes first): φ = atan2(−f_y, −f_z), θ = atan2(f_x, √(f_y² + f_z²)) (Groves
///     eq. 5.101);
///   - heading: given, or from the GNSS track once moving: the direction of the displacement
///     over the first `heading_baseline` metres after the vehicle left the static position
///     (body x axis = direction of travel), carried back to t_0 by the gyro-integrated yaw
///     change over that time (strapdown mechanization from t_0 with the static gyro bias
///     removed);
///   - gyro bias: the static mean rate minus the Earth rate in body axes (a starting point for
///     the learners; the accelerometer bias is not separable from the tilt when static);
///   - the prior standard deviations, stated from what was used (see InitialAlignment).
/// The IMU series must be in body axes and SI units (rates or increments).

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "estgraph/navigation/earth_model.hpp"
#include "estgraph/navigation/imu_sample.hpp"
#include "estgraph/navigation/navigation_state.hpp"

namespace estgraph::navigation {

/// A GNSS antenna position: time in the IMU's time scale, ECEF position, NEU sigma.
struct AlignmentFix {
  double time = 0.0;
  Eigen::Vector3d r_e = Eigen::Vector3d::Zero();
  Eigen::Vector3d sigma_neu = Eigen::Vector3d::Constant(0.01);
};

struct AlignmentOptions {
  /// [start, end] of the static interval (IMU time scale); detected when absent.
  std::optional<std::pair<double, double>> static_interval;
  double static_window = 0.5;                    ///< s, window of the IMU means (detection)
  double static_specific_force_threshold = 0.2;  ///< m/s², | ‖mean f‖ − g | of a window (detection)
  double static_rate_threshold = 0.02;           ///< rad/s, ‖mean ω‖ of a window (detection)
  double static_displacement = 0.1;              ///< m the antenna may move while static (detection)
  double minimum_static_duration = 2.0;          ///< s
  std::optional<double> heading;                 ///< rad, given yaw at t_0
  double heading_baseline = 5.0;                 ///< m of travel used for the GNSS heading
  Eigen::Vector3d lever_arm = Eigen::Vector3d::Zero();  ///< IMU → antenna, body axes, m
  /// Assumed size of the accelerometer bias (m/s²): it tilts the levelling by b/g.
  double accelerometer_bias_sigma = 0.05;
  /// Heading uncertainty beyond the track geometry (vehicle slip, mounting), rad.
  double heading_floor_sigma = 0.5 * M_PI / 180.0;
  double static_velocity_sigma = 0.02;  ///< m/s
};

struct InitialAlignment {
  NavigationState state;            ///< at imu.time[0]
  Eigen::Vector3d position_sigma;   ///< NED, m: the fix sigma at t_0 (+ 1 cm for the lever arm)
  Eigen::Vector3d velocity_sigma;   ///< NED, m/s: static_velocity_sigma, or the fixes' differences
  /// Attitude error ρ sigma (N, E, D axes), rad: tilt from the accelerometer noise over the static
  /// interval and accelerometer_bias_sigma / g; heading from the track (√2 σ_h / baseline) and
  /// heading_floor_sigma, or 1e-3 rad when the heading was given.
  Eigen::Vector3d attitude_sigma;
  Eigen::Vector3d gyro_bias = Eigen::Vector3d::Zero();  ///< rad/s, body axes
  double static_start = 0.0, static_end = 0.0;  ///< the interval used
  bool static_detected = false;
  double heading_time = 0.0;  ///< when the track heading was taken (NaN when given)
  /// One line for people: what was used ("static 0.0–12.3 s (detected), heading from the track
  /// at 15.2 s over 5.1 m").
  std::string summary;
};

/// Aligns at imu.time[0]. `fixes` sorted by time; the fix interpolation at t_0 needs fixes
/// around t_0 (or the first fix within 1 s when static). Throws DataError naming what is
/// missing (no static interval of the minimum duration, no fix near t_0, never moving
/// `heading_baseline` metres while no heading is given).
InitialAlignment align_from_data(const ImuSeries& imu, const std::vector<AlignmentFix>& fixes,
                                 const AlignmentOptions& options, const EarthModel& earth = EarthModel::wgs84());

}  // namespace estgraph::navigation
