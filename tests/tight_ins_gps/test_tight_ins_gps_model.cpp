// model.tight_ins_gps on the reference scenario takeoff-510 (configs/scenarios/takeoff-510.yaml):
//  (a) the model's own validity check: eq. (1) propagated with the true Θ and no noise from the
//      true initial error reproduces the actual error of the open-loop INS (true − INS);
//  (b) the bound measurement function at the true state reproduces the simulated pseudoranges
//      up to their noise, and its Jacobian matches central differences;
//  bad inputs give clear errors.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "estgraph/error.hpp"
#include "estgraph/navigation/earth_model.hpp"
#include "estgraph/navigation/gnss_measurement_columns.hpp"
#include "takeoff_scenario.hpp"
#include "tight_ins_gps_model.hpp"

namespace {

using estgraph::DataSet;
using estgraph::DataSetPtr;
using estgraph::Value;
using estgraph::plugins::TightInsGpsModel;
using estgraph::testing::make_parameters;
using estgraph::testing::ScenarioData;

const std::string kScenario = std::string(ESTGRAPH_CONFIG_DIR) + "/scenarios/takeoff-510.yaml";

const ScenarioData& scenario() {
  static const ScenarioData data(kScenario);
  return data;
}

std::unique_ptr<TightInsGpsModel> make_model(const std::map<std::string, Value>& given = {}) {
  return std::make_unique<TightInsGpsModel>(make_parameters(TightInsGpsModel::manifest(), "model", given));
}

// δL, δλ (rad) → north, east (m) at the INS position; δh → down = −δh.
Eigen::Vector3d position_ned(const Eigen::VectorXd& x, double latitude, double height) {
  const auto& earth = estgraph::navigation::EarthModel::wgs84();
  return Eigen::Vector3d(x(6) * (earth.meridian_radius(latitude) + height),
                         x(7) * (earth.prime_vertical_radius(latitude) + height) * std::cos(latitude), -x(8));
}

// The analytic pseudorange Jacobian against central differences at x (steps: 1 m/s, 1 rad
// (the range does not depend on them), 1e-7 rad ≈ 0.6 m, 0.5 m, 1 m).
void expect_jacobian_matches_central_differences(const TightInsGpsModel& model, int t, const Eigen::VectorXd& x) {
  const int m = model.measurement_dimension(t);
  Eigen::MatrixXd H(m, 11);
  model.measurement_jacobian(t, x, H);
  const double steps[11] = {1, 1, 1, 1, 1, 1, 1e-7, 1e-7, 0.5, 0.5, 1};
  for (int k = 0; k < 11; ++k) {
    Eigen::MatrixXd pair(11, 2);
    pair.col(0) = x;
    pair.col(1) = x;
    pair(k, 0) += steps[k];
    pair(k, 1) -= steps[k];
    Eigen::MatrixXd y(m, 2);
    model.measure(t, pair, y);
    const Eigen::VectorXd numeric = (y.col(0) - y.col(1)) / (2.0 * steps[k]);
    for (int i = 0; i < m; ++i)
      EXPECT_NEAR(H(i, k), numeric(i), 1e-6 * std::max(1.0, std::abs(numeric(i)))) << "H(" << i << ", " << k << ")";
  }
}

}  // namespace

TEST(TightInsGpsModel, LinearErrorModelReproducesOpenLoopInsError) {
  const DataSetPtr data = scenario().generate(20240611);
  auto model = make_model();
  model->bind(data);
  ASSERT_TRUE(data->true_parameters.has_value());
  model->set_parameters(*data->true_parameters);
  const auto truth = model->true_states();
  ASSERT_NE(truth, nullptr);
  const int T = model->epoch_count();
  ASSERT_EQ(T, 510);

  // Eq. (1) without noise from the true initial error: X_t = A_t X_{t−1} + u_t − C_t Θ.
  Eigen::MatrixXd x = truth->col(0);
  Eigen::MatrixXd next(11, 1);
  double max_difference[3] = {0, 0, 0}, max_magnitude[3] = {0, 0, 0};
  std::printf("model validity on takeoff-510 (Θ = true, no noise; blocks: velocity m/s, attitude rad, position m NED)\n");
  std::printf("%6s %10s %10s %10s %10s %10s %10s\n", "t[s]", "|dv|", "model-dv", "|rho|", "model-rho", "|dp|",
              "model-dp");
  for (int t = 1; t <= T; ++t) {
    model->propagate(t, x, next);
    x = next;
    const auto& ins = model->ins_solution()[static_cast<std::size_t>(t)];
    const Eigen::VectorXd actual = truth->col(t);
    const Eigen::VectorXd difference = x.col(0) - actual;
    const double magnitudes[3] = {actual.segment<3>(0).norm(), actual.segment<3>(3).norm(),
                                  position_ned(actual, ins.latitude, ins.height).norm()};
    const double differences[3] = {difference.segment<3>(0).norm(), difference.segment<3>(3).norm(),
                                   position_ned(difference, ins.latitude, ins.height).norm()};
    for (int b = 0; b < 3; ++b) {
      max_difference[b] = std::max(max_difference[b], differences[b]);
      max_magnitude[b] = std::max(max_magnitude[b], magnitudes[b]);
    }
    if (t % 85 == 0)
      std::printf("%6.0f %10.3f %10.4f %10.5f %10.2e %10.1f %10.3f\n", model->epoch_time(t), magnitudes[0],
                  differences[0], magnitudes[1], differences[1], magnitudes[2], differences[2]);
  }
  const double relative[3] = {max_difference[0] / max_magnitude[0], max_difference[1] / max_magnitude[1],
                              max_difference[2] / max_magnitude[2]};
  std::printf("max |model − actual| / max |actual|: velocity %.4f (of %.2f m/s), attitude %.4f (of %.4f rad), "
              "position %.4f (of %.1f m)\n",
              relative[0], max_magnitude[0], relative[1], max_magnitude[1], relative[2], max_magnitude[2]);
  EXPECT_LT(relative[0], 0.02);
  EXPECT_LT(relative[1], 0.05);
  EXPECT_LT(relative[2], 0.02);
  // The check must be able to fail: without the bias input the model misses the drift.
  EXPECT_GT(max_magnitude[0], 10.0);
  EXPECT_GT(max_magnitude[2], 1000.0);
}

TEST(TightInsGpsModel, MeasurementAtTrueStateMatchesSimulatedPseudoranges) {
  const DataSetPtr data = scenario().generate(7);
  auto model = make_model();
  model->bind(data);
  const auto truth = model->true_states();
  ASSERT_NE(truth, nullptr);
  double sum_squares = 0.0, worst = 0.0;
  int count = 0, min_satellites = 1000, max_satellites = 0;
  for (int t = 1; t <= model->epoch_count(); ++t) {
    const int m = model->measurement_dimension(t);
    min_satellites = std::min(min_satellites, m);
    max_satellites = std::max(max_satellites, m);
    Eigen::MatrixXd y(m, 1);
    model->measure(t, truth->col(t), y);
    const Eigen::VectorXd residual = model->measurement(t) - y.col(0);
    sum_squares += residual.squaredNorm();
    worst = std::max(worst, residual.cwiseAbs().maxCoeff());
    count += m;
    EXPECT_EQ(model->measurement_noise(t).rows(), m);
    EXPECT_DOUBLE_EQ(model->measurement_noise(t)(0, 0), 64.0);
  }
  const double rms = std::sqrt(sum_squares / count);
  std::printf("pseudorange residuals at the true state: %d pseudoranges, %d..%d satellites per epoch, RMS %.3f m "
              "(sigma 8), max %.2f m\n",
              count, min_satellites, max_satellites, rms, worst);
  EXPECT_GE(min_satellites, 6);
  EXPECT_NEAR(rms, 8.0, 0.4);  // 4800+ residuals: the RMS is 8 m ± 1 %
  EXPECT_LT(worst, 6.0 * 8.0);

  // Analytic Jacobian vs central differences at a perturbed state (1 km, 30 m/s errors).
  const int t = 200;
  Eigen::VectorXd x = truth->col(t);
  expect_jacobian_matches_central_differences(*model, t, x);
  // Dynamics Jacobian = A_t; LinearDynamics exposes the same matrices.
  Eigen::MatrixXd F(11, 11);
  model->dynamics_jacobian(t, x, F);
  EXPECT_EQ(F, model->linear_dynamics()->transition_matrix(t));
  EXPECT_EQ(model->linear_dynamics()->parameter_matrix(t).rows(), 11);
  EXPECT_EQ(model->linear_dynamics()->parameter_matrix(t).cols(), 6);
  EXPECT_TRUE(model->linear_dynamics()->known_input(t).isZero(0.0));  // nominal_bias = 0
}

// Lever arm IMU → antenna: the predicted range moves by the lever arm projected on the line of
// sight (C_n_e C_b_n^INS l_b, nominal attitude), and the analytic Jacobian still matches central
// differences; the INS error model is unchanged.
TEST(TightInsGpsModel, LeverArmMovesTheRangeByTheProjectedLeverArm) {
  namespace nav = estgraph::navigation;
  const DataSetPtr data = scenario().generate(7);
  const Eigen::Vector3d lever(0.8, -0.3, 1.5);  // forward, right, down, m
  auto without = make_model();
  auto with = make_model({{"lever_arm", Value::from_vector(lever)}});
  without->bind(data);
  with->bind(data);
  EXPECT_EQ(with->lever_arm(), lever);
  const auto truth = with->true_states();
  ASSERT_NE(truth, nullptr);
  const nav::EarthModel& earth = nav::EarthModel::wgs84();
  double worst = 0.0, largest_shift = 0.0;
  for (int t : {1, 60, 120, 200, 333, 510}) {
    EXPECT_EQ(with->transition_matrix(t), without->transition_matrix(t));
    const int m = with->measurement_dimension(t);
    Eigen::MatrixXd y_with(m, 1), y_without(m, 1);
    with->measure(t, truth->col(t), y_with);
    without->measure(t, truth->col(t), y_without);
    const nav::NavigationState& ins = with->ins_solution()[static_cast<std::size_t>(t)];
    const Eigen::VectorXd x = truth->col(t);
    const Eigen::Vector3d r = earth.geodetic_to_ecef(ins.latitude + x(6), ins.longitude + x(7), ins.height + x(8));
    const Eigen::Vector3d lever_e = earth.C_n_e(ins.latitude, ins.longitude) * (ins.C_b_n() * lever);
    for (int i = 0; i < m; ++i) {
      const Eigen::Vector3d r_s = data->epochs[static_cast<std::size_t>(t - 1)].auxiliary.row(i).head<3>().transpose();
      const Eigen::Vector3d line_of_sight = (r_s - r).normalized();
      const double expected = -line_of_sight.dot(lever_e);  // the antenna is lever_e closer along -LOS
      worst = std::max(worst, std::abs((y_with(i) - y_without(i)) - expected));
      largest_shift = std::max(largest_shift, std::abs(expected));
    }
  }
  std::printf("lever arm (0.8, -0.3, 1.5) m: range shifts up to %.3f m, worst difference from -LOS . C_n_e C_b_n l_b "
              "%.2e m\n", largest_shift, worst);
  EXPECT_GT(largest_shift, 0.5);
  EXPECT_LT(worst, 2e-5);  // the Sagnac term's gradient (~6e-6 per m) and |l|^2 / range

  const int t = 200;
  const int m = with->measurement_dimension(t);
  const Eigen::VectorXd x = truth->col(t);
  expect_jacobian_matches_central_differences(*with, t, x);
  // The lever arm follows the nominal attitude when the model is relinearised.
  Eigen::VectorXd theta_ref = *data->true_parameters;
  with->relinearize(theta_ref);
  auto fresh = make_model({{"lever_arm", Value::from_vector(lever)}, {"nominal_bias", Value::from_vector(theta_ref)}});
  fresh->bind(data);
  Eigen::MatrixXd a(m, 1), b(m, 1);
  with->measure(t, x, a);
  fresh->measure(t, x, b);
  EXPECT_EQ(a, b);
  EXPECT_THROW(make_model({{"lever_arm", Value::from_vector(Eigen::Vector2d(1, 2))}}), estgraph::ConfigError);
}

TEST(TightInsGpsModel, PriorAndNoiseComeFromTheDataSet) {
  const DataSetPtr data = scenario().generate(3);
  auto model = make_model();
  model->bind(data);
  const Eigen::MatrixXd& P0 = model->initial_covariance();
  EXPECT_NEAR(std::sqrt(P0(0, 0)), 0.1, 1e-12);
  EXPECT_NEAR(std::sqrt(P0(5, 5)), 0.05 * M_PI / 180.0, 1e-12);
  EXPECT_NEAR(std::sqrt(P0(8, 8)), 5.0, 1e-12);
  EXPECT_NEAR(std::sqrt(P0(9, 9)), 100.0, 1e-12);
  EXPECT_NEAR(std::sqrt(P0(10, 10)), 1.0, 1e-12);
  // Q_t: clock block of the simulator, INS block from the IMU noise.
  const Eigen::MatrixXd& Q = model->process_noise(1);
  EXPECT_NEAR(Q(9, 9), 0.01 + 0.04 / 3.0, 1e-12);
  EXPECT_NEAR(Q(10, 10), 0.04, 1e-12);
  EXPECT_NEAR(Q(2, 2), 1e-6 * 0.01 * 1.0, 2e-9);  // σ_a² dt per second, ± Earth-rate coupling
  // Parameters override attributes.
  auto tuned = make_model({{"pseudorange_sigma", Value::real(3.0)}, {"prior_velocity_sigma", Value::real(0.5)}});
  tuned->bind(data);
  EXPECT_DOUBLE_EQ(tuned->measurement_noise(1)(0, 0), 9.0);
  EXPECT_NEAR(std::sqrt(tuned->initial_covariance()(1, 1)), 0.5, 1e-12);
}

TEST(TightInsGpsModel, NominalBiasCompensationGivesKnownInput) {
  const DataSetPtr data = scenario().generate(5);
  Eigen::VectorXd theta = *data->true_parameters;
  auto model = make_model({{"nominal_bias", Value::from_vector(theta)}, {"initial_parameters", Value::from_vector(theta)}});
  model->bind(data);
  const auto truth = model->true_states();
  ASSERT_NE(truth, nullptr);
  // u_t = C_t Θ_ref; with Θ = Θ_ref the drift is removed: the INS error stays small.
  EXPECT_TRUE(model->known_input(100).isApprox(model->parameter_matrix(100) * theta));
  double max_position = 0.0;
  for (int t = 0; t <= model->epoch_count(); ++t) max_position = std::max(max_position, std::abs(truth->col(t)(8)));
  std::printf("INS mechanized with the known biases removed: max |δh| %.2f m over 510 s\n", max_position);
  EXPECT_LT(max_position, 100.0);
}

TEST(TightInsGpsModel, BadInputsGiveClearErrors) {
  const DataSetPtr good = scenario().generate(9);
  auto model = make_model();
  EXPECT_THROW(model->bind(nullptr), estgraph::DataError);
  EXPECT_THROW(model->data(), estgraph::DataError);
  EXPECT_THROW(model->measurement_dimension(1), estgraph::DataError);  // not bound

  auto without_imu = std::make_shared<DataSet>(*good);
  without_imu->series.erase("imu");
  try {
    model->bind(without_imu);
    ADD_FAILURE() << "bind without an IMU series must fail";
  } catch (const estgraph::DataError& e) {
    EXPECT_NE(std::string(e.what()).find("imu"), std::string::npos) << e.what();
  }

  auto bad_pseudorange = std::make_shared<DataSet>(*good);
  bad_pseudorange->epochs[41].y(2) = std::nan("");
  try {
    model->bind(bad_pseudorange);
    ADD_FAILURE() << "a NaN pseudorange must fail";
  } catch (const estgraph::DataError& e) {
    EXPECT_NE(std::string(e.what()).find("epoch 42"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("PRN"), std::string::npos) << e.what();
  }

  auto short_auxiliary = std::make_shared<DataSet>(*good);
  short_auxiliary->epochs[0].auxiliary.conservativeResize(Eigen::NoChange, 3);
  EXPECT_THROW(model->bind(short_auxiliary), estgraph::DataError);

  auto no_noise_attribute = std::make_shared<DataSet>(*good);
  no_noise_attribute->attributes.erase("imu.gyro_noise");
  try {
    model->bind(no_noise_attribute);
    ADD_FAILURE() << "a missing noise level must fail";
  } catch (const estgraph::DataError& e) {
    EXPECT_NE(std::string(e.what()).find("gyro_noise"), std::string::npos) << e.what();
  }

  model->bind(good);
  EXPECT_THROW(model->set_parameters(Eigen::VectorXd::Zero(5)), estgraph::ConfigError);
  EXPECT_THROW(model->process_noise(0), estgraph::DataError);
  EXPECT_THROW(model->process_noise(511), estgraph::DataError);
  EXPECT_THROW(make_model({{"initial_parameters", Value::from_vector(Eigen::VectorXd::Zero(3))}}),
               estgraph::ConfigError);
  EXPECT_THROW(make_model({{"prior_position_sigma", Value::from_vector(Eigen::Vector2d(1, 2))}}),
               estgraph::ConfigError);
  EXPECT_THROW(make_model({{"pseudorange_sigma", Value::real(-1.0)}}), estgraph::ConfigError);

  // An epoch without satellites is a normal event: prediction only.
  auto gap = std::make_shared<DataSet>(*good);
  gap->epochs[99].y.resize(0);
  gap->epochs[99].auxiliary.resize(0, estgraph::navigation::gnss_columns::count);
  gap->epochs[99].ids.clear();
  model->bind(gap);
  EXPECT_EQ(model->measurement_dimension(100), 0);
  Eigen::MatrixXd empty(0, 3);
  model->measure(100, Eigen::MatrixXd::Zero(11, 3), empty);
}
