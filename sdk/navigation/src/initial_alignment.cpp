#include "estgraph/navigation/initial_alignment.hpp"

#include <cmath>
#include <sstream>

#include "estgraph/error.hpp"
#include "estgraph/navigation/rotation.hpp"
#include "estgraph/navigation/strapdown_mechanization.hpp"

namespace estgraph::navigation {

namespace {

std::string seconds(double t) {
  std::ostringstream s;
  s.precision(10);
  s << t;
  return s.str();
}

// Rate samples (increments divided by their interval; row 0 of increments takes row 1's).
Eigen::Vector3d rate(const std::vector<Eigen::Vector3d>& values, const ImuSeries& imu, std::size_t i) {
  if (imu.kind == ImuInputKind::Rates) return values[i];
  const std::size_t k = i == 0 ? 1 : i;
  return values[k] / (imu.time[k] - imu.time[k - 1]);
}

// Antenna ECEF position at t, linear between the fixes around it (nullopt outside).
std::optional<Eigen::Vector3d> fix_at(const std::vector<AlignmentFix>& fixes, double t, std::size_t* index = nullptr) {
  for (std::size_t i = 0; i + 1 < fixes.size(); ++i) {
    if (fixes[i].time <= t && t <= fixes[i + 1].time) {
      const double a = (t - fixes[i].time) / (fixes[i + 1].time - fixes[i].time);
      if (index != nullptr) *index = i;
      return Eigen::Vector3d((1.0 - a) * fixes[i].r_e + a * fixes[i + 1].r_e);
    }
  }
  return std::nullopt;
}

}  // namespace

InitialAlignment align_from_data(const ImuSeries& imu, const std::vector<AlignmentFix>& fixes,
                                 const AlignmentOptions& options, const EarthModel& earth) {
  if (imu.size() < 2) throw DataError("initial alignment: the IMU series has fewer than 2 rows");
  if (fixes.size() < 2) throw DataError("initial alignment: fewer than 2 GNSS fixes");
  const double t0 = imu.time.front();
  InitialAlignment out;
  std::ostringstream summary;

  // Position at t_0 (antenna; the lever arm is applied once the attitude is known).
  std::size_t fix_index = 0;
  std::optional<Eigen::Vector3d> antenna = fix_at(fixes, t0, &fix_index);
  if (!antenna && fixes.front().time > t0 && fixes.front().time - t0 <= 1.0) {
    antenna = fixes.front().r_e;
    fix_index = 0;
  }
  if (!antenna) {
    throw DataError("initial alignment: no GNSS fix at the IMU start t_0 = " + seconds(t0) + " s (fixes cover " +
                    seconds(fixes.front().time) + " to " + seconds(fixes.back().time) +
                    " s); start the IMU inside the GNSS span");
  }
  const GeodeticPosition p0 = earth.ecef_to_geodetic(*antenna);
  const double g = earth.gravity_n(p0.latitude, p0.height).norm();

  // Static interval.
  double static_start = t0, static_end = t0;
  if (options.static_interval) {
    static_start = options.static_interval->first;
    static_end = options.static_interval->second;
    if (!(static_end > static_start) || static_start < t0 - 1e-9 || static_end > imu.time.back()) {
      throw DataError("initial alignment: the declared static interval [" + seconds(static_start) + ", " +
                      seconds(static_end) + "] s must be increasing and inside the IMU data [" + seconds(t0) +
                      ", " + seconds(imu.time.back()) + "] s");
    }
  } else {
    // IMU: the first window of `static_window` seconds whose mean specific force or rate is
    // off (window means, so that engine vibration does not count as motion) ...
    std::size_t window_start = 0;
    double end_imu = imu.time.back();
    while (window_start < imu.time.size()) {
      Eigen::Vector3d f = Eigen::Vector3d::Zero(), w = Eigen::Vector3d::Zero();
      std::size_t i = window_start;
      for (; i < imu.time.size() && imu.time[i] < imu.time[window_start] + options.static_window; ++i) {
        f += rate(imu.accelerometer, imu, i);
        w += rate(imu.gyro, imu, i);
      }
      const double n = static_cast<double>(i - window_start);
      if (std::abs((f / n).norm() - g) > options.static_specific_force_threshold ||
          (w / n).norm() > options.static_rate_threshold) {
        end_imu = imu.time[window_start];
        break;
      }
      window_start = i;
    }
    // ... and the GNSS track: the last fix before the antenna moved `static_displacement`.
    double end_gnss = imu.time.back();
    for (std::size_t i = 0; i < fixes.size(); ++i) {
      if (fixes[i].time >= t0 && (fixes[i].r_e - *antenna).norm() > options.static_displacement) {
        end_gnss = i > 0 ? fixes[i - 1].time : fixes[i].time;
        break;
      }
    }
    static_end = std::max(t0, std::min(end_imu, end_gnss));
    out.static_detected = true;
  }
  if (static_end - static_start < options.minimum_static_duration) {
    throw DataError("initial alignment: the static interval from the IMU start lasts " +
                    seconds(static_end - static_start) + " s, less than the " +
                    seconds(options.minimum_static_duration) +
                    " s needed to level (declare one with static_interval, give the thresholds, or start the log "
                    "while the vehicle stands still)");
  }
  if (static_start > t0 + 1e-9) {
    throw DataError("initial alignment: the static interval must start at the IMU start t_0 = " + seconds(t0) +
                    " s (the INS is initialised at t_0), got " + seconds(static_start) + " s");
  }
  Eigen::Vector3d f_mean = Eigen::Vector3d::Zero(), w_mean = Eigen::Vector3d::Zero();
  Eigen::Vector3d f_square = Eigen::Vector3d::Zero();
  int samples = 0;
  for (std::size_t i = 0; i < imu.time.size() && imu.time[i] <= static_end; ++i) {
    if (imu.time[i] < static_start) continue;
    const Eigen::Vector3d f = rate(imu.accelerometer, imu, i);
    f_mean += f;
    f_square += f.cwiseProduct(f);
    w_mean += rate(imu.gyro, imu, i);
    ++samples;
  }
  f_mean /= samples;
  w_mean /= samples;
  const Eigen::Vector3d f_variance = (f_square / samples - f_mean.cwiseProduct(f_mean)).cwiseMax(0.0);
  out.static_start = static_start;
  out.static_end = static_end;
  const double roll = std::atan2(-f_mean.y(), -f_mean.z());
  const double pitch = std::atan2(f_mean.x(), std::hypot(f_mean.y(), f_mean.z()));
  summary << "static " << seconds(static_start - t0) << "-" << seconds(static_end - t0) << " s after t_0 ("
          << (out.static_detected ? "detected" : "declared") << ", " << samples << " samples)";

  NavigationState s;
  s.time = t0;
  s.latitude = p0.latitude;
  s.longitude = p0.longitude;
  s.height = p0.height;
  s.v_n.setZero();
  auto set_attitude = [&](double yaw) {
    s.q_b_n = Eigen::Quaterniond(dcm_from_euler(roll, pitch, yaw));
    s.q_b_n.normalize();
  };
  auto static_gyro_bias = [&]() {
    return Eigen::Vector3d(w_mean - s.C_b_n().transpose() * earth.earth_rate_n(p0.latitude));
  };

  // Heading.
  double yaw = 0.0;
  double heading_sigma = 1e-3;
  if (options.heading) {
    yaw = *options.heading;
    out.heading_time = std::nan("");
    summary << ", heading given";
  } else {
    // The first fix `heading_baseline` metres from the static position, and the fix where the
    // travel over that baseline began.
    const Eigen::Matrix3d C_e_n = earth.C_n_e(p0.latitude, p0.longitude).transpose();
    std::size_t end_index = fixes.size(), start_index = 0;
    for (std::size_t i = 0; i < fixes.size(); ++i) {
      if (fixes[i].time < t0) continue;
      if ((fixes[i].r_e - *antenna).norm() >= options.heading_baseline) {
        end_index = i;
        break;
      }
    }
    if (end_index == fixes.size()) {
      throw DataError("initial alignment: the GNSS track never moves " + seconds(options.heading_baseline) +
                      " m from the start position, so it gives no heading; set the initial heading");
    }
    start_index = end_index;
    while (start_index > 0 && (fixes[end_index].r_e - fixes[start_index - 1].r_e).norm() < options.heading_baseline)
      --start_index;
    if (start_index > 0) --start_index;
    const Eigen::Vector3d d_n = C_e_n * (fixes[end_index].r_e - fixes[start_index].r_e);
    const double track = std::atan2(d_n.y(), d_n.x());
    const double baseline = std::hypot(d_n.x(), d_n.y());
    const double t_heading = 0.5 * (fixes[start_index].time + fixes[end_index].time);
    // Yaw change from t_0 to t_heading by the strapdown INS from yaw 0 (gyro bias removed).
    set_attitude(0.0);
    const Eigen::Vector3d b_g = static_gyro_bias();
    ImuSeries head;
    head.kind = imu.kind;
    for (std::size_t i = 0; i < imu.time.size() && (head.time.empty() || imu.time[i - 1] < t_heading); ++i) {
      const double dt = i == 0 ? 0.0 : imu.time[i] - imu.time[i - 1];
      head.time.push_back(imu.time[i]);
      head.accelerometer.push_back(imu.accelerometer[i]);
      head.gyro.push_back(imu.kind == ImuInputKind::Rates ? Eigen::Vector3d(imu.gyro[i] - b_g)
                                                           : Eigen::Vector3d(imu.gyro[i] - b_g * dt));
    }
    double yaw_change = 0.0;
    if (head.size() >= 2) {
      const std::vector<NominalSample> run = StrapdownMechanization(earth).run(head, s);
      yaw_change = euler_from_dcm(run.back().state.C_b_n()).z();
    }
    yaw = track - yaw_change;
    out.heading_time = t_heading;
    const double sigma_h = std::hypot(fixes[start_index].sigma_neu.x(), fixes[start_index].sigma_neu.y());
    heading_sigma = std::hypot(std::sqrt(2.0) * sigma_h / baseline, options.heading_floor_sigma);
    summary << ", heading " << seconds(track * 180.0 / M_PI) << " deg from the track " << seconds(t_heading - t0)
            << " s after t_0 over " << seconds(baseline) << " m (gyro yaw change " << seconds(yaw_change * 180.0 / M_PI)
            << " deg)";
  }
  yaw = std::remainder(yaw, 2.0 * M_PI);
  set_attitude(yaw);
  out.gyro_bias = static_gyro_bias();

  // Lever arm: the IMU is at the antenna minus C_b_n l_b.
  const Eigen::Vector3d imu_e = *antenna - earth.C_n_e(p0.latitude, p0.longitude) * (s.C_b_n() * options.lever_arm);
  const GeodeticPosition p_imu = earth.ecef_to_geodetic(imu_e);
  s.latitude = p_imu.latitude;
  s.longitude = p_imu.longitude;
  s.height = p_imu.height;

  const bool static_at_start = static_end > t0;
  const AlignmentFix& near = fixes[fix_index];
  out.position_sigma = Eigen::Vector3d(near.sigma_neu.x(), near.sigma_neu.y(), near.sigma_neu.z()).array() + 0.01;
  out.velocity_sigma = Eigen::Vector3d::Constant(static_at_start ? options.static_velocity_sigma : 1.0);
  const double tilt_noise = std::sqrt(f_variance.maxCoeff() / samples) / g;
  const double tilt = std::hypot(tilt_noise, options.accelerometer_bias_sigma / g);
  out.attitude_sigma = Eigen::Vector3d(tilt, tilt, heading_sigma);
  out.state = s;
  summary << "; roll " << seconds(roll * 180.0 / M_PI) << " deg, pitch " << seconds(pitch * 180.0 / M_PI)
          << " deg, yaw " << seconds(yaw * 180.0 / M_PI) << " deg";
  out.summary = summary.str();
  return out;
}

}  // namespace estgraph::navigation
