#include "estgraph/navigation/sampled_trajectory.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "estgraph/error.hpp"
#include "estgraph/navigation/rotation.hpp"

namespace estgraph::navigation {

namespace {

constexpr double kDegree = M_PI / 180.0;
constexpr double kMaximumLatitude = 89.5 * kDegree;
constexpr double kMaximumPitch = 85.0 * kDegree;

std::string seconds(double t) {
  std::ostringstream s;
  s.precision(12);
  s << t;
  return s.str();
}

double unwrap(double previous, double angle) { return previous + std::remainder(angle - previous, 2.0 * M_PI); }

}  // namespace

SampledTrajectory::SampledTrajectory(std::vector<TrajectorySample> samples, SampledTrajectoryOptions options,
                                     const EarthModel& earth)
    : earth_(earth) {
  const std::string source = options.source.empty() ? "trajectory samples" : options.source;
  auto where = [&](std::size_t k) {
    return samples[k].where.empty() ? source + ": sample " + std::to_string(k + 1) : samples[k].where;
  };
  auto fail = [&](std::size_t k, const std::string& message) { throw DataError(where(k) + ": " + message); };
  const std::size_t n = samples.size();
  if (n < 3)
    throw DataError(source + ": only " + std::to_string(n) + " trajectory sample" + (n == 1 ? "" : "s") +
                    "; a trajectory from samples needs at least 3 (the natural quintic spline through them)");
  attitude_given_ = samples.front().euler.has_value();
  for (std::size_t k = 0; k < n; ++k) {
    const TrajectorySample& s = samples[k];
    if (!std::isfinite(s.time) || !std::isfinite(s.latitude) || !std::isfinite(s.longitude) || !std::isfinite(s.height))
      fail(k, "time, latitude, longitude and height must be finite numbers");
    if (k > 0) {
      const double previous = samples[k - 1].time;
      if (s.time == previous)
        fail(k, "duplicate trajectory time stamp t = " + seconds(s.time) + " s (also at " + where(k - 1) + ")");
      if (s.time < previous)
        fail(k, "trajectory time goes backwards: t = " + seconds(s.time) + " s after " + seconds(previous) +
                    " s (" + where(k - 1) + ")");
    }
    if (!(std::abs(s.latitude) < kMaximumLatitude))
      fail(k, "latitude " + seconds(s.latitude / kDegree) + " deg is outside (-89.5, 89.5) deg");
    if (s.euler.has_value() != attitude_given_)
      fail(k, std::string("this sample ") + (attitude_given_ ? "has no" : "has an") + " attitude but the first " +
                  (attitude_given_ ? "has one" : "has none") + "; give roll, pitch, yaw in every sample or in none");
    if (s.euler) {
      if (!s.euler->allFinite()) fail(k, "roll, pitch and yaw must be finite numbers");
      if (std::abs((*s.euler)(1)) > kMaximumPitch)
        fail(k, "pitch " + seconds((*s.euler)(1) / kDegree) +
                    " deg is beyond +-85 deg (Euler-angle interpolation is singular at +-90 deg)");
    }
  }
  start_time_ = samples.front().time;
  end_time_ = samples.back().time;
  if (options.end_time) {
    if (!(*options.end_time > start_time_ && *options.end_time <= end_time_ + 1e-9))
      throw DataError(source + ": the end time " + seconds(*options.end_time) + " s is not within the samples (" +
                      seconds(start_time_) + ", " + seconds(end_time_) + "] s");
    end_time_ = std::min(*options.end_time, end_time_);
  }

  times_.resize(n);
  longitudes_.resize(n);
  origin_e_ = earth_.geodetic_to_ecef(samples[0].latitude, samples[0].longitude, samples[0].height);
  Eigen::MatrixXd positions(static_cast<Eigen::Index>(n), 3);
  for (std::size_t k = 0; k < n; ++k) {
    const TrajectorySample& s = samples[k];
    times_[k] = s.time;
    longitudes_[k] = k == 0 ? s.longitude : unwrap(longitudes_[k - 1], s.longitude);
    positions.row(static_cast<Eigen::Index>(k)) =
        (earth_.geodetic_to_ecef(s.latitude, s.longitude, s.height) - origin_e_).transpose();
  }
  position_.emplace(times_, positions);

  Eigen::MatrixXd euler(static_cast<Eigen::Index>(n), 3);
  if (attitude_given_) {
    for (std::size_t k = 0; k < n; ++k) {
      Eigen::Vector3d e = *samples[k].euler;
      if (k > 0) {
        const Eigen::Vector3d previous = euler.row(static_cast<Eigen::Index>(k - 1)).transpose();
        e(0) = unwrap(previous(0), e(0));
        e(2) = unwrap(previous(2), e(2));
      }
      euler.row(static_cast<Eigen::Index>(k)) = e.transpose();
    }
  } else {
    // Track heading and flight-path angle of the spline's velocity at each sample.
    std::vector<std::optional<double>> heading(n);
    std::vector<double> flight_path(n, 0.0);
    for (std::size_t k = 0; k < n; ++k) {
      const Eigen::Vector3d v_e = position_->evaluate(times_[k], 1).row(1).transpose();
      const Eigen::Vector3d v_n =
          earth_.C_n_e(samples[k].latitude, samples[k].longitude).transpose() * v_e;
      const double horizontal = std::hypot(v_n.x(), v_n.y());
      if (v_n.norm() >= options.minimum_track_speed) {
        heading[k] = std::atan2(v_n.y(), v_n.x());
        flight_path[k] = std::atan2(-v_n.z(), horizontal);
      }
    }
    const auto first_moving = std::find_if(heading.begin(), heading.end(), [](const auto& h) { return h.has_value(); });
    double held = first_moving == heading.end() ? 0.0 : **first_moving;
    for (std::size_t k = 0; k < n; ++k) {
      if (heading[k]) held = k == 0 ? *heading[k] : unwrap(held, *heading[k]);
      if (std::abs(flight_path[k]) > kMaximumPitch)
        fail(k, "the track's flight-path angle " + seconds(flight_path[k] / kDegree) +
                    " deg is beyond +-85 deg (give the attitude in the file)");
      euler.row(static_cast<Eigen::Index>(k)) << 0.0, flight_path[k], held;
    }
  }
  attitude_.emplace(times_, euler);

  breakpoints_.clear();
  for (double t : times_)
    if (t < end_time_) breakpoints_.push_back(t);
  breakpoints_.push_back(end_time_);
}

TrajectoryPoint SampledTrajectory::at(double t) const {
  if (!(t >= start_time_ - 1e-9 && t <= end_time_ + 1e-9)) {
    std::ostringstream m;
    m.precision(12);
    m << "trajectory: time " << t << " s is outside the trajectory [" << start_time_ << ", " << end_time_ << "] s";
    throw DataError(m.str());
  }
  t = std::min(std::max(t, start_time_), end_time_);
  const Eigen::MatrixXd p = position_->evaluate(t, 2);
  const Eigen::Vector3d r_e = origin_e_ + p.row(0).transpose();
  const Eigen::Vector3d v_e = p.row(1).transpose();
  const Eigen::Vector3d a_e = p.row(2).transpose();
  const GeodeticPosition g = earth_.ecef_to_geodetic(r_e);

  TrajectoryPoint point;
  NavigationState& state = point.state;
  state.time = t;
  state.latitude = g.latitude;
  state.height = g.height;
  // Continuous longitude: unwrapped against the sample before t.
  auto it = std::upper_bound(times_.begin(), times_.end(), t);
  const std::size_t k = it == times_.begin() ? 0 : static_cast<std::size_t>(it - times_.begin() - 1);
  state.longitude = unwrap(longitudes_[k], g.longitude);
  const Eigen::Matrix3d C_e_n = earth_.C_n_e(state.latitude, state.longitude).transpose();
  state.v_n = C_e_n * v_e;
  const Eigen::Vector3d w_en_n = earth_.transport_rate_n(state.latitude, state.height, state.v_n);
  point.a_n = C_e_n * a_e - w_en_n.cross(state.v_n);

  const Eigen::MatrixXd e = attitude_->evaluate(t, 1);
  const double roll = e(0, 0), pitch = e(0, 1), yaw = e(0, 2);
  state.q_b_n = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX());
  point.C_b_n = state.q_b_n.toRotationMatrix();
  point.euler = Eigen::Vector3d(std::remainder(roll, 2.0 * M_PI), pitch, std::remainder(yaw, 2.0 * M_PI));
  point.euler_rates = e.row(1).transpose();
  point.w_nb_b = body_rate_from_euler_rates(roll, pitch, e(1, 0), e(1, 1), e(1, 2));
  return point;
}

}  // namespace estgraph::navigation
