// model.loose_ins_gps bound to the drive-0708 data set of source.ins_gnss_files.
#include <gtest/gtest.h>

#include <cmath>

#include "estgraph/error.hpp"
#include "estgraph/navigation/earth_model.hpp"
#include "estgraph/navigation/ins_solution_model.hpp"
#include "drive_0708_fixture.hpp"
#include "loose_ins_gps_model.hpp"

namespace estgraph {
namespace {

using test_support::drive;
using test_support::make_parameters;

TEST(LooseInsGpsModel, RelinearizeEqualsAFreshBindBitForBit) {
  const Eigen::VectorXd theta_ref = (Eigen::VectorXd(6) << 0.02, -0.03, 0.05, 1e-3, -2e-3, 5e-4).finished();
  plugins::LooseInsGpsModel moved(make_parameters<plugins::LooseInsGpsModel>({}));
  moved.bind(drive());
  moved.relinearize(theta_ref);
  plugins::LooseInsGpsModel fresh(
      make_parameters<plugins::LooseInsGpsModel>({{"nominal_bias", Value::from_vector(theta_ref)}}));
  fresh.bind(drive());
  ASSERT_EQ(moved.epoch_count(), fresh.epoch_count());
  EXPECT_EQ(moved.linearization_point(), theta_ref);
  Eigen::MatrixXd x = Eigen::MatrixXd::Random(9, 3) * 1e-6;
  for (int t : {1, 2, 100, moved.epoch_count()}) {
    EXPECT_EQ(moved.transition_matrix(t), fresh.transition_matrix(t)) << t;
    EXPECT_EQ(moved.parameter_matrix(t), fresh.parameter_matrix(t)) << t;
    EXPECT_EQ(moved.known_input(t), fresh.known_input(t)) << t;
    EXPECT_EQ(moved.process_noise(t), fresh.process_noise(t)) << t;
    Eigen::MatrixXd a(3, 3), b(3, 3);
    moved.measure(t, x, a);
    fresh.measure(t, x, b);
    EXPECT_EQ(a, b) << t;
  }
  EXPECT_EQ(moved.initial_covariance(), fresh.initial_covariance());
}

TEST(LooseInsGpsModel, PositionJacobianMatchesCentralDifferences) {
  plugins::LooseInsGpsModel model(make_parameters<plugins::LooseInsGpsModel>({}));
  model.bind(drive());
  const int t = 500;
  Eigen::VectorXd x = Eigen::VectorXd::Zero(9);
  x.segment<3>(6) << 2e-6, -3e-6, 4.0;
  Eigen::MatrixXd H(3, 9);
  model.measurement_jacobian(t, x, H);
  Eigen::MatrixXd numeric = Eigen::MatrixXd::Zero(3, 9);
  for (int j = 0; j < 9; ++j) {
    const double h = j < 8 ? 1e-8 : 1e-2;
    Eigen::MatrixXd points(9, 2);
    points.col(0) = x;
    points.col(1) = x;
    points(j, 0) += h;
    points(j, 1) -= h;
    Eigen::MatrixXd y(3, 2);
    model.measure(t, points, y);
    numeric.col(j) = (y.col(0) - y.col(1)) / (2 * h);
  }
  EXPECT_LT((H - numeric).cwiseAbs().maxCoeff(), 1e-3 * numeric.cwiseAbs().maxCoeff()) << H << "\n\n" << numeric;
}

TEST(LooseInsGpsModel, LeverArmAndOutages) {
  plugins::LooseInsGpsModel plain(make_parameters<plugins::LooseInsGpsModel>(
      {{"lever_arm", Value::from_vector(Eigen::Vector3d::Zero())}}));
  plain.bind(drive());
  Eigen::MatrixXd m(2, 2);
  m << 100.0, 130.0, 300.0, 330.0;
  plugins::LooseInsGpsModel coasting(make_parameters<plugins::LooseInsGpsModel>({{"outages", Value::from_matrix(m)}}));
  coasting.bind(drive());
  int removed = 0;
  for (int t = 1; t <= coasting.epoch_count(); ++t) {
    const double s = coasting.epoch_time(t) - coasting.epoch_time(0);
    const bool inside = (s >= 100 && s <= 130) || (s >= 300 && s <= 330);
    EXPECT_EQ(coasting.measurement_dimension(t), inside ? 0 : 3) << t;
    removed += inside;
  }
  EXPECT_EQ(removed, 2 * 120);  // 4 Hz fixes, t_0 off their grid
  // With the data set's lever arm (0, -0.05, 0) the predicted antenna lies 5 cm from the IMU.
  const Eigen::MatrixXd x = Eigen::MatrixXd::Zero(9, 1);
  Eigen::MatrixXd a(3, 1), b(3, 1);
  coasting.measure(10, x, a);
  plain.measure(10, x, b);
  EXPECT_NEAR((a - b).norm(), 0.05, 1e-9);
  Eigen::MatrixXd bad(1, 2);
  bad << 5.0, 1.0;
  EXPECT_THROW(plugins::LooseInsGpsModel(make_parameters<plugins::LooseInsGpsModel>({{"outages", Value::from_matrix(bad)}})),
               ConfigError);
}

TEST(LooseInsGpsModel, PositionSigmaFloorRaisesOnlyTheSmallerSigmas) {
  plugins::LooseInsGpsModel plain(make_parameters<plugins::LooseInsGpsModel>({}));
  plain.bind(drive());
  plugins::LooseInsGpsModel floored(make_parameters<plugins::LooseInsGpsModel>(
      {{"position_sigma_floor", Value::from_vector(Eigen::Vector3d(0.02, 0.005, 0.03))}}));
  floored.bind(drive());
  const navigation::EarthModel& earth = navigation::EarthModel::wgs84();
  for (int t : {1, 700, floored.epoch_count()}) {
    const navigation::GeodeticPosition at = earth.ecef_to_geodetic(plain.measurement(t));
    const Eigen::Matrix3d C = earth.C_n_e(at.latitude, at.longitude);
    const Eigen::Matrix3d given = C.transpose() * plain.measurement_noise(t) * C;
    const Eigen::Matrix3d raised = C.transpose() * floored.measurement_noise(t) * C;
    EXPECT_NEAR(raised(0, 0), std::max(given(0, 0), 0.02 * 0.02), 1e-12) << t;
    EXPECT_NEAR(raised(1, 1), given(1, 1), 1e-12) << t;  // sde ~ 1 cm > 5 mm: kept
    EXPECT_NEAR(raised(2, 2), 0.03 * 0.03, 1e-12) << t;
    EXPECT_GT(raised(0, 0), given(0, 0)) << t;
  }
}

TEST(LooseInsGpsModel, PositionSigmaFloorBadValuesAreOneLineErrors) {
  const auto message = [](const Value& v) {
    try {
      plugins::LooseInsGpsModel model(make_parameters<plugins::LooseInsGpsModel>({{"position_sigma_floor", v}}));
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string two = message(Value::from_vector(Eigen::Vector2d(0.01, 0.02)));
  EXPECT_NE(two.find("position_sigma_floor"), std::string::npos) << two;
  EXPECT_NE(two.find("one number (all axes) or a list of 3"), std::string::npos) << two;
  const std::string negative = message(Value::from_vector(Eigen::Vector3d(0.01, -0.02, 0.03)));
  EXPECT_NE(negative.find("every sigma must be finite and > 0"), std::string::npos) << negative;
  EXPECT_EQ(negative.find('\n'), std::string::npos) << negative;
}

TEST(LooseInsGpsModel, ProvidesTheInsSolutionForSinks) {
  plugins::LooseInsGpsModel model(make_parameters<plugins::LooseInsGpsModel>({}));
  const Model& as_model = model;
  const auto* solution = dynamic_cast<const navigation::InsSolutionModel*>(&as_model);
  ASSERT_NE(solution, nullptr);
  EXPECT_THROW(solution->ins_solution(), DataError);  // not bound yet
  model.bind(drive());
  ASSERT_EQ(static_cast<int>(solution->ins_solution().size()), model.epoch_count() + 1);
  EXPECT_EQ(solution->antenna_lever_arm(), Eigen::Vector3d(0, -0.05, 0));
  // At X = 0 the antenna position of the nominal INS is the model's predicted fix.
  const Eigen::MatrixXd x = Eigen::MatrixXd::Zero(9, 1);
  Eigen::MatrixXd y(3, 1);
  for (int t : {1, 1000, model.epoch_count()}) {
    model.measure(t, x, y);
    const Eigen::Vector3d a =
        navigation::antenna_position_ecef(solution->ins_solution()[static_cast<std::size_t>(t)], Eigen::Vector3d(0, -0.05, 0));
    EXPECT_LT((a - y.col(0)).norm(), 1e-6) << t;
  }
  // A correction moves the position by the error state: 1e-6 rad of latitude is ~6.4 m north.
  Eigen::VectorXd dx = Eigen::VectorXd::Zero(9);
  dx(6) = 1e-6;
  const navigation::NavigationState& n = solution->ins_solution()[5];
  const navigation::NavigationState c = navigation::corrected_ins_state(n, dx);
  EXPECT_DOUBLE_EQ(c.latitude, n.latitude + 1e-6);
  EXPECT_DOUBLE_EQ(c.height, n.height);
}

}  // namespace
}  // namespace estgraph
