// navigation::align_from_data on a synthetic log: static, then driving straight.
#include <gtest/gtest.h>

#include <cmath>

#include "estgraph/error.hpp"
#include "estgraph/navigation/earth_model.hpp"
#include "estgraph/navigation/initial_alignment.hpp"
#include "estgraph/navigation/rotation.hpp"

namespace estgraph::navigation {
namespace {

constexpr double kDeg = M_PI / 180.0;

struct Log {
  ImuSeries imu;
  std::vector<AlignmentFix> fixes;
};

// Static for 10 s at the given attitude (exact specific force and Earth rate + a gyro bias),
// then moving along `yaw` at 2 m/s (constant velocity, so the IMU still reads the static
// values); fixes at 4 Hz.
Log make_log(double roll, double pitch, double yaw, const Eigen::Vector3d& gyro_bias) {
  const EarthModel& earth = EarthModel::wgs84();
  const double lat = 40.0 * kDeg, lon = -105.0 * kDeg, h = 1600.0;
  const Eigen::Matrix3d C_b_n = dcm_from_euler(roll, pitch, yaw);
  const Eigen::Vector3d f_b = C_b_n.transpose() * (-earth.gravity_n(lat, h));
  const Eigen::Vector3d w_b = C_b_n.transpose() * earth.earth_rate_n(lat) + gyro_bias;
  Log log;
  for (int k = 0; k <= 3000; ++k) {
    log.imu.time.push_back(100.0 + 0.01 * k);
    log.imu.accelerometer.push_back(f_b);
    log.imu.gyro.push_back(w_b);
  }
  const Eigen::Vector3d r0 = earth.geodetic_to_ecef(lat, lon, h);
  const Eigen::Matrix3d C_n_e = earth.C_n_e(lat, lon);
  const Eigen::Vector3d direction(std::cos(yaw), std::sin(yaw), 0.0);
  for (int k = -4; k <= 120; ++k) {
    const double t = 100.0 + 0.25 * k;
    const double travel = t > 110.0 ? 2.0 * (t - 110.0) : 0.0;
    AlignmentFix fix;
    fix.time = t;
    fix.r_e = r0 + C_n_e * (direction * travel);
    log.fixes.push_back(fix);
  }
  return log;
}

TEST(InitialAlignment, RecoversAttitudeHeadingAndGyroBias) {
  const Eigen::Vector3d bias(1e-3, -2e-3, 5e-4);
  const Log log = make_log(2.0 * kDeg, -6.0 * kDeg, 130.0 * kDeg, bias);
  AlignmentOptions options;
  const InitialAlignment a = align_from_data(log.imu, log.fixes, options);
  const Eigen::Vector3d euler = euler_from_dcm(a.state.C_b_n());
  // Normal gravity at 1600 m is 1.6e-6 rad off the ellipsoid normal: the levelling sees it.
  EXPECT_NEAR(euler.x(), 2.0 * kDeg, 1e-5);
  EXPECT_NEAR(euler.y(), -6.0 * kDeg, 1e-5);
  // Static until the track moves (t = 110 s); the heading comes from the track after that.
  EXPECT_NEAR(a.static_end, 110.0, 0.26);
  EXPECT_NEAR(euler.z(), 130.0 * kDeg, 1e-6);
  EXPECT_TRUE(a.gyro_bias.isApprox(bias, 1e-6)) << a.gyro_bias.transpose();
  EXPECT_TRUE(a.static_detected);
  EXPECT_NEAR(a.state.v_n.norm(), 0.0, 0.0);
  // Prior: tilt from the assumed accelerometer bias (0.05 / g), heading from the track.
  EXPECT_NEAR(a.attitude_sigma.x(), 0.05 / 9.8, 2e-4);
  EXPECT_GT(a.attitude_sigma.z(), 0.5 * kDeg);
  EXPECT_NE(a.summary.find("heading 130 deg from the track"), std::string::npos) << a.summary;
}

TEST(InitialAlignment, GivenHeadingAndDeclaredStaticInterval) {
  const Log log = make_log(0.0, 0.0, 10.0 * kDeg, Eigen::Vector3d::Zero());
  AlignmentOptions options;
  options.heading = 42.0 * kDeg;
  options.static_interval = std::make_pair(100.0, 105.0);
  options.lever_arm = Eigen::Vector3d(0.0, 0.0, -1.0);  // antenna 1 m above the IMU
  const InitialAlignment a = align_from_data(log.imu, log.fixes, options);
  EXPECT_NEAR(euler_from_dcm(a.state.C_b_n()).z(), 42.0 * kDeg, 1e-12);
  const GeodeticPosition antenna = EarthModel::wgs84().ecef_to_geodetic(log.fixes[4].r_e);
  EXPECT_NEAR(antenna.height - a.state.height, 1.0, 1e-6);
  EXPECT_FALSE(a.static_detected);
  EXPECT_NEAR(a.attitude_sigma.z(), 1e-3, 0.0);
}

TEST(InitialAlignment, MissingPiecesAreNamed) {
  Log log = make_log(0.0, 0.0, 0.0, Eigen::Vector3d::Zero());
  AlignmentOptions options;
  options.static_interval = std::make_pair(100.0, 101.0);
  try {
    align_from_data(log.imu, log.fixes, options);
    FAIL();
  } catch (const DataError& e) {
    EXPECT_NE(std::string(e.what()).find("the static interval from the IMU start lasts 1 s, less than the 2 s"),
              std::string::npos)
        << e.what();
  }
  for (AlignmentFix& f : log.fixes) f.r_e = log.fixes.front().r_e;  // never moves
  try {
    align_from_data(log.imu, log.fixes, AlignmentOptions{});
    FAIL();
  } catch (const DataError& e) {
    EXPECT_NE(std::string(e.what()).find("never moves 5 m"), std::string::npos) << e.what();
  }
  for (AlignmentFix& f : log.fixes) f.time += 1000.0;
  EXPECT_THROW(align_from_data(log.imu, log.fixes, AlignmentOptions{}), DataError);
}

}  // namespace
}  // namespace estgraph::navigation
