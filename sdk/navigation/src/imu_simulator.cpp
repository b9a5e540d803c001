#include "estgraph/navigation/imu_simulator.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "estgraph/error.hpp"

namespace estgraph::navigation {

namespace {
// 6-point Gauss–Legendre nodes and weights on [−1, 1].
constexpr double kNodes[6] = {-0.9324695142031521, -0.6612093864662645, -0.2386191860831969,
                              0.2386191860831969,  0.6612093864662645,  0.9324695142031521};
constexpr double kWeights[6] = {0.1713244923791704, 0.3607615730481386, 0.4679139345726910,
                                0.4679139345726910, 0.3607615730481386, 0.1713244923791704};
}  // namespace

ImuSimulator::ImuSimulator(const Trajectory& trajectory) : trajectory_(trajectory) {}

ImuRates ImuSimulator::rates(double t) const { return rates(trajectory_.at(t)); }

ImuRates ImuSimulator::rates(const TrajectoryPoint& p) const {
  const EarthModel& earth = trajectory_.earth();
  const NavigationState& s = p.state;
  const Eigen::Vector3d w_ie_n = earth.earth_rate_n(s.latitude);
  const Eigen::Vector3d w_en_n = earth.transport_rate_n(s.latitude, s.height, s.v_n);
  const Eigen::Vector3d g_n = earth.gravity_n(s.latitude, s.height);
  const Eigen::Matrix3d C_n_b = p.C_b_n.transpose();
  ImuRates r;
  r.w_ib_b = C_n_b * (w_ie_n + w_en_n) + p.w_nb_b;
  r.f_b = C_n_b * (p.a_n + (2.0 * w_ie_n + w_en_n).cross(s.v_n) - g_n);
  return r;
}

std::vector<double> ImuSimulator::sample_times(double rate_hz) const {
  if (!(rate_hz > 0.0) || !std::isfinite(rate_hz))
    throw ConfigError("IMU simulator: the IMU rate must be > 0 Hz, got " + std::to_string(rate_hz));
  const double intervals = trajectory_.duration() * rate_hz;
  const long n = std::lround(intervals);
  if (std::abs(intervals - static_cast<double>(n)) > 1e-6 || n < 1) {
    std::ostringstream m;
    m << "IMU simulator: the trajectory lasts " << trajectory_.duration() << " s, which is not a whole "
      << "number of IMU intervals at " << rate_hz << " Hz";
    throw ConfigError(m.str());
  }
  std::vector<double> times(static_cast<size_t>(n + 1));
  for (long k = 0; k <= n; ++k)
    times[static_cast<size_t>(k)] = trajectory_.start_time() + static_cast<double>(k) / rate_hz;
  times.back() = trajectory_.end_time();
  return times;
}

ImuSeries ImuSimulator::simulate(double rate_hz, ImuInputKind kind) const {
  const std::vector<double> times = sample_times(rate_hz);
  ImuSeries series;
  series.kind = kind;
  series.resize(static_cast<int>(times.size()));
  series.time = times;
  if (kind == ImuInputKind::Rates) {
    for (size_t k = 0; k < times.size(); ++k) {
      const ImuRates r = rates(times[k]);
      series.accelerometer[k] = r.f_b;
      series.gyro[k] = r.w_ib_b;
    }
    return series;
  }
  const std::vector<double>& breaks = trajectory_.breakpoints();
  series.accelerometer[0].setZero();
  series.gyro[0].setZero();
  std::vector<double> bounds;
  for (size_t k = 1; k < times.size(); ++k) {
    const double a = times[k - 1], b = times[k];
    bounds.assign({a});
    for (auto it = std::upper_bound(breaks.begin(), breaks.end(), a); it != breaks.end() && *it < b; ++it)
      if (*it - bounds.back() > 1e-12 && b - *it > 1e-12) bounds.push_back(*it);
    bounds.push_back(b);
    Eigen::Vector3d dv = Eigen::Vector3d::Zero(), dtheta = Eigen::Vector3d::Zero();
    for (size_t j = 0; j + 1 < bounds.size(); ++j) {
      const double middle = 0.5 * (bounds[j] + bounds[j + 1]);
      const double half = 0.5 * (bounds[j + 1] - bounds[j]);
      for (int q = 0; q < 6; ++q) {
        const ImuRates r = rates(middle + half * kNodes[q]);
        dv += (half * kWeights[q]) * r.f_b;
        dtheta += (half * kWeights[q]) * r.w_ib_b;
      }
    }
    series.accelerometer[k] = dv;
    series.gyro[k] = dtheta;
  }
  return series;
}

}  // namespace estgraph::navigation
