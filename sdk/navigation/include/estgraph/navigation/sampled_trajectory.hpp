#pragma once
/// \file sampled_trajectory.hpp
/// A Trajectory through time-stamped samples of a recorded path (positions, and attitude when
/// given), made a smooth continuous motion so that ImuSimulator can derive exact f_b and ω_ib
/// along it.
///
/// The motion:
///   - position: the natural quintic spline (natural_quintic_spline.hpp; C⁴, exact at a start or
///     end at rest or at constant velocity) through the ECEF positions of the samples, so the
///     poles and the ±180° meridian are ordinary points; v_e and a_e are its derivatives, and
///     the navigation-frame quantities follow exactly: v_n = C_e_n v_e and, since
///     Ċ_e_n = −[ω_en_n×] C_e_n, dv_n/dt = C_e_n a_e − ω_en_n × v_n (ω_en_n of EarthModel) — the
///     dv_n/dt that TrajectoryGenerator gives and ImuSimulator expects;
///   - attitude given: the same spline through roll, pitch and yaw (roll and yaw unwrapped), and
///     ω_nb_b from the Euler angles and their rates (Euler-angle interpolation is singular at
///     pitch ±90°, so |pitch| must stay within 85°);
///   - attitude not given: yaw = the track heading and pitch = the flight-path angle of the
///     position spline's velocity at each sample, roll = 0, splined the same way; below
///     `minimum_track_speed` the heading of the nearest faster sample (earlier first) is held
///     and the pitch is 0, so a vehicle at rest keeps its heading;
///   - the sample times are the breakpoints (the spline is C⁴ there, a polynomial in between).
///
/// How close to the real motion: the spline reproduces a smooth motion sampled at interval h with
/// an error in acceleration of order h⁴ times its sixth derivative, and positions must be
/// precise to match: white noise σ in the positions appears in dv_n/dt as about 4 σ/h² RMS
/// (15 σ/h² at worst over 1000 intervals; measured), e.g. 4 m/s² for σ = 1 cm at 10 Hz. The
/// spline interpolates, it does not smooth: give a smooth path (a smoothed post-processed
/// solution, a planned path), not raw fixes.
/// Reproducing takeoff-510 from its own samples at 10 Hz: see tests/navigation/test_sampled_trajectory.cpp.

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "estgraph/navigation/natural_quintic_spline.hpp"
#include "estgraph/navigation/trajectory.hpp"

namespace estgraph::navigation {

struct TrajectorySample {
  double time = 0.0;       ///< s
  double latitude = 0.0;   ///< rad
  double longitude = 0.0;  ///< rad
  double height = 0.0;     ///< m above the ellipsoid
  std::optional<Eigen::Vector3d> euler;  ///< roll, pitch, yaw, rad (all samples or none)
  std::string where;       ///< "file:line" for messages; may be empty
};

struct SampledTrajectoryOptions {
  std::string source;                ///< names the samples in messages (e.g. the file path)
  std::optional<double> end_time;    ///< s; the motion ends here (≤ the last sample), default the last sample
  double minimum_track_speed = 0.5;  ///< m/s; below, a derived heading is held
};

class SampledTrajectory : public Trajectory {
 public:
  /// Throws DataError naming the sample's `where` (or its index) when time does not increase
  /// strictly (duplicate stamps, time going backwards), a value is not finite, |latitude| ≥ 89.5°,
  /// |pitch| > 85°, attitude is given for some samples only, or there are fewer than 3 samples.
  /// Keeps a reference to `earth`.
  explicit SampledTrajectory(std::vector<TrajectorySample> samples, SampledTrajectoryOptions options = {},
                             const EarthModel& earth = EarthModel::wgs84());

  double start_time() const override { return start_time_; }
  double end_time() const override { return end_time_; }
  const EarthModel& earth() const override { return earth_; }
  const std::vector<double>& breakpoints() const override { return breakpoints_; }
  TrajectoryPoint at(double t) const override;

  /// True when the samples carried attitude (else it was derived from the track).
  bool attitude_given() const { return attitude_given_; }
  std::size_t sample_count() const { return longitudes_.size(); }

 private:
  const EarthModel& earth_;
  double start_time_ = 0.0;
  double end_time_ = 0.0;
  bool attitude_given_ = false;
  Eigen::Vector3d origin_e_ = Eigen::Vector3d::Zero();  // ECEF of the first sample
  std::vector<double> longitudes_;                     // unwrapped, per sample
  std::vector<double> times_;
  std::vector<double> breakpoints_;
  std::optional<NaturalQuinticSpline> position_;  // ECEF − origin_e_
  std::optional<NaturalQuinticSpline> attitude_;  // roll, pitch, yaw (unwrapped)
};

}  // namespace estgraph::navigation
