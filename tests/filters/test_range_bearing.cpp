// model.range_bearing and the nonlinear filters on it: model functions and Jacobians, bad
// data, exact linear prediction = sigma-point prediction, URTS = RTS on the UKF's stored
// cross-covariance, variable measurement sets and empty epochs, bearings across ±π, and the
// Monte Carlo consistency of the UKF (time-averaged NEES and NIS inside their two-sided 95 %
// chi-square bands).
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <cstdio>

#include "../../plugins/filter/ekf/extended_kalman_filter.hpp"
#include "../../plugins/filter/ukf/unscented_kalman_filter.hpp"
#include "../../plugins/smoother/rts/rts_smoother.hpp"
#include "../../plugins/smoother/urts/unscented_rts_smoother.hpp"
#include "estgraph/estimation/numerical_jacobian.hpp"
#include "consistency_statistics.hpp"
#include "range_bearing_fixture.hpp"

using namespace filter_test;
using estgraph::FilterResult;
using estgraph::SmootherResult;
using estgraph::Value;
using estgraph::plugins::ExtendedKalmanFilter;
using estgraph::plugins::RtsSmoother;
using estgraph::plugins::UnscentedKalmanFilter;
using estgraph::plugins::UnscentedRauchTungStriebelSmoother;

namespace {

constexpr double kPi = 3.14159265358979323846;

double nees(const Eigen::VectorXd& estimate, const Eigen::MatrixXd& covariance,
            const Eigen::VectorXd& truth) {
  const Eigen::VectorXd e = estimate - truth;
  return e.dot(covariance.ldlt().solve(e));
}

double nis(const FilterResult& r, int t) {
  return r.innovation[t].dot(r.innovation_covariance[t].ldlt().solve(r.innovation[t]));
}

}  // namespace

TEST(RangeBearingModel, MeasurementFunctionAndJacobians) {
  Eigen::MatrixXd sensors(2, 2);
  sensors << 0.0, 0.0, 500.0, -200.0;
  auto model = range_bearing_model({{"sensor_positions", matrix(sensors)}});
  estgraph::DataSet data;
  data.epochs.resize(1);
  data.epochs[0].time = 1.0;
  data.epochs[0].y = Eigen::Vector3d(100.0, 0.5, 0.1);
  data.epochs[0].ids = {0, 1, 3};
  model->bind(std::make_shared<estgraph::DataSet>(data));
  ASSERT_EQ(model->measurement_dimension(1), 3);

  const Eigen::Vector4d x(300.0, 400.0, 3.0, -1.0);
  Eigen::MatrixXd y(3, 1);
  model->measure(1, x, y);
  EXPECT_NEAR(y(0), 500.0, 1e-12);
  EXPECT_NEAR(y(1), std::atan2(400.0, 300.0), 1e-15);
  EXPECT_NEAR(y(2), std::atan2(600.0, -200.0), 1e-15);

  Eigen::MatrixXd H(3, 4), H_numerical(3, 4), points(4, 8), values(3, 8);
  model->measurement_jacobian(1, x, H);
  const Eigen::VectorXd steps = Eigen::VectorXd::Constant(4, 1e-3);
  estgraph::estimation::central_difference_jacobian(
      x, steps, [&](const auto& X, auto Y) { model->measure(1, X, Y); },
      [&](auto D) { model->normalize_measurement_differences(1, D); }, points, values, H_numerical);
  EXPECT_LE((H - H_numerical).cwiseAbs().maxCoeff(), 1e-8);

  Eigen::MatrixXd F(4, 4);
  model->dynamics_jacobian(1, x, F);
  EXPECT_EQ(F, model->transition_matrix(1));
  EXPECT_EQ(F(0, 2), 1.0);  // Δt = 1 s from t_0 = 0 to t_1 = 1

  // Bearing differences are wrapped to (−π, π]; ranges are left alone.
  Eigen::MatrixXd d(3, 3);
  d << 7.0, 7.0, 7.0, 3.5, -kPi, kPi, -4.0, 0.1, 2 * kPi + 0.25;
  model->normalize_measurement_differences(1, d);
  EXPECT_EQ(d(0, 0), 7.0);
  EXPECT_NEAR(d(1, 0), 3.5 - 2 * kPi, 1e-15);
  EXPECT_NEAR(d(1, 1), kPi, 1e-15);
  EXPECT_EQ(d(1, 2), kPi);
  EXPECT_NEAR(d(2, 0), -4.0 + 2 * kPi, 1e-15);
  EXPECT_NEAR(d(2, 2), 0.25, 1e-14);
}

TEST(RangeBearingModel, ProcessNoiseFollowsTheTimeStep) {
  auto model = range_bearing_model({{"acceleration_psd", real(0.2)}});
  estgraph::DataSet data;
  data.epochs.resize(2);
  data.epochs[0].time = 2.0;
  data.epochs[1].time = 2.5;
  model->bind(std::make_shared<estgraph::DataSet>(data));
  EXPECT_EQ(model->measurement_dimension(1), 0);
  EXPECT_NEAR(model->process_noise(1)(0, 0), 0.2 * 8.0 / 3.0, 1e-15);
  EXPECT_NEAR(model->process_noise(2)(0, 2), 0.2 * 0.125, 1e-15);
  EXPECT_NEAR(model->process_noise(2)(3, 3), 0.1, 1e-15);
  EXPECT_EQ(model->transition_matrix(2)(1, 3), 0.5);
}

TEST(RangeBearingModel, BadDataGivesOneClearError) {
  const auto bind_error = [](estgraph::DataSet data) -> std::string {
    auto model = range_bearing_model();
    data.name = "bad.csv";
    try {
      model->bind(std::make_shared<estgraph::DataSet>(data));
    } catch (const estgraph::DataError& e) {
      return e.what();
    }
    return "no error";
  };
  estgraph::DataSet data;
  data.epochs.resize(2);
  data.epochs[0].time = 1.0;
  data.epochs[1].time = 1.0;
  EXPECT_NE(bind_error(data).find("epoch 2: time 1 s does not follow"), std::string::npos)
      << bind_error(data);
  data.epochs[1].time = 2.0;
  data.epochs[1].y = Eigen::Vector2d(10.0, std::nan(""));
  EXPECT_NE(bind_error(data).find("epoch 2: measurement 1 is nan"), std::string::npos)
      << bind_error(data);
  data.epochs[1].y = Eigen::Vector3d(1, 2, 3);
  EXPECT_NE(bind_error(data).find("y has 3 entries without ids"), std::string::npos);
  data.epochs[1].y = Eigen::Vector2d(1, 2);
  data.epochs[1].ids = {0, 5};
  EXPECT_NE(bind_error(data).find("measurement id 5 is not one of 0..1"), std::string::npos);
  data.epochs[1].ids = {1, 1};
  EXPECT_NE(bind_error(data).find("appears twice"), std::string::npos);
  EXPECT_THROW(range_bearing_model({{"sensor_positions", matrix(Eigen::MatrixXd::Zero(1, 3))}}),
               estgraph::ConfigError);
  EXPECT_THROW(range_bearing_model({{"initial_covariance", matrix(-Eigen::MatrixXd::Identity(4, 4))}}),
               estgraph::ConfigError);
}

TEST(RangeBearingFilters, ExactLinearPredictionGivesTheSameNumbers) {
  auto model = simulated_range_bearing(200, 17);
  estgraph::NullReporter reporter;
  auto ctx = context(reporter, "ukf");
  for (const char* rule : {"scaled", "julier", "cubature"}) {
    FilterResult exact, sigma;
    auto ukf_auto = make<UnscentedKalmanFilter>({{"sigma_points", text(rule)}});
    ukf_auto->run(*model, ctx, exact);
    ASSERT_TRUE(ukf_auto->used_linear_prediction());
    auto ukf_off = make<UnscentedKalmanFilter>(
        {{"sigma_points", text(rule)}, {"linear_prediction", text("off")}});
    ukf_off->run(*model, ctx, sigma);
    ASSERT_FALSE(ukf_off->used_linear_prediction());
    const double mean = relative_difference(exact.filtered_mean, sigma.filtered_mean);
    const double covariance =
        relative_difference(exact.filtered_covariance, sigma.filtered_covariance);
    const double loglik = relative_difference(exact.log_likelihood, sigma.log_likelihood);
    std::printf("range-bearing %s: linear_prediction auto vs off: mean %.1e  P %.1e  loglik %.1e\n",
                rule, mean, covariance, loglik);
    // α = 1e-3 (scaled default) loses digits in the central weight; the others are at ε.
    const double tolerance = std::string(rule) == "scaled" ? 1e-8 : 1e-11;
    EXPECT_LE(std::max({mean, covariance, loglik}), tolerance) << rule;

    SmootherResult smoothed_exact, smoothed_sigma;
    make<UnscentedRauchTungStriebelSmoother>({{"sigma_points", text(rule)}})
        ->run(*model, exact, ctx, smoothed_exact);
    make<UnscentedRauchTungStriebelSmoother>(
        {{"sigma_points", text(rule)}, {"linear_prediction", text("off")}})
        ->run(*model, exact, ctx, smoothed_sigma);
    EXPECT_LE(relative_difference(smoothed_exact.smoothed_covariance,
                                  smoothed_sigma.smoothed_covariance),
              tolerance);
    EXPECT_LE(relative_difference(smoothed_exact.smoothed_mean, smoothed_sigma.smoothed_mean),
              tolerance);
  }
}

TEST(RangeBearingFilters, UnscentedSmootherEqualsRtsOnTheFiltersCrossCovariance) {
  // Särkkä's URTS recomputes the prediction from the filtered moments; smoother.rts uses the
  // cross-covariance the UKF stored. With the same rule both are the same numbers.
  auto model = simulated_range_bearing(150, 23);
  estgraph::NullReporter reporter;
  auto ctx = context(reporter, "test");
  for (const char* rule : {"scaled", "julier", "cubature"}) {
    const std::map<std::string, Value> params = {{"sigma_points", text(rule)},
                                                 {"alpha", real(0.5)},
                                                 {"linear_prediction", text("off")}};
    FilterResult filtered;
    make<UnscentedKalmanFilter>(params)->run(*model, ctx, filtered);
    SmootherResult urts, rts;
    make<UnscentedRauchTungStriebelSmoother>(params)->run(*model, filtered, ctx, urts);
    make<RtsSmoother>({})->run(*model, filtered, ctx, rts);
    // prediction: from_filter reuses exactly what the recomputation gives: bit-identical.
    auto shortcut_params = params;
    shortcut_params["prediction"] = text("from_filter");
    SmootherResult shortcut;
    make<UnscentedRauchTungStriebelSmoother>(shortcut_params)->run(*model, filtered, ctx, shortcut);
    EXPECT_EQ(shortcut.smoothed_mean, urts.smoothed_mean) << rule;
    EXPECT_EQ(shortcut.smoothed_covariance, urts.smoothed_covariance) << rule;
    EXPECT_EQ(shortcut.lag_one_covariance, urts.lag_one_covariance) << rule;
    const double mean = relative_difference(urts.smoothed_mean, rts.smoothed_mean);
    const double covariance = relative_difference(urts.smoothed_covariance, rts.smoothed_covariance);
    const double lag_one = relative_difference(urts.lag_one_covariance, rts.lag_one_covariance, 1);
    std::printf("range-bearing %s: URTS vs RTS on the UKF result: mean %.1e  P %.1e  P_t,t-1 %.1e\n",
                rule, mean, covariance, lag_one);
    EXPECT_LE(std::max({mean, covariance, lag_one}), 1e-11) << rule;
    // Smoothing helps: the smoothed covariance is below the filtered one (trace) mid-track.
    EXPECT_LT(urts.smoothed_covariance[75].trace(), filtered.filtered_covariance[75].trace());
    // Lag-one covariance is P_{t|T} J_{t-1}ᵀ.
    const Eigen::MatrixXd expected = urts.smoothed_covariance[75] * urts.gain[74].transpose();
    EXPECT_LE((urts.lag_one_covariance[75] - expected).cwiseAbs().maxCoeff(),
              1e-12 * expected.cwiseAbs().maxCoeff());
  }
}

TEST(RangeBearingFilters, VariableMeasurementSizesAndEmptyEpochs) {
  // Ranges and bearings come and go: [r, b], [r], [], [b], [r, b], [], [], ...
  auto model = simulated_range_bearing(
      120, 31, {{"observed_ids", id_lists({{0, 1}, {0}, {}, {1}, {0, 1}, {}, {}})}});
  estgraph::NullReporter reporter;
  auto ctx = context(reporter, "test");
  const std::vector<int> expected_m = {2, 1, 0, 1, 2, 0, 0};
  for (int t = 1; t <= model->epoch_count(); ++t)
    ASSERT_EQ(model->measurement_dimension(t), expected_m[(t - 1) % 7]) << t;
  const Eigen::MatrixXd truth = *model->true_states();

  std::vector<std::unique_ptr<estgraph::Filter>> filters;
  filters.push_back(make<UnscentedKalmanFilter>());
  filters.push_back(make<UnscentedKalmanFilter>({{"sigma_points", text("cubature")}, {"linear_prediction", text("off")}}));
  filters.push_back(make<ExtendedKalmanFilter>());
  filters.push_back(make<ExtendedKalmanFilter>({{"jacobians", text("numerical")}}));
  for (auto& filter : filters) {
    FilterResult r;
    filter->run(*model, ctx, r);
    ASSERT_EQ(r.epoch_count(), 120);
    double log_likelihood = 0.0, total_nees = 0.0;
    for (int t = 1; t <= 120; ++t) {
      const int m = expected_m[(t - 1) % 7];
      ASSERT_EQ(r.innovation[t].size(), m);
      ASSERT_EQ(r.innovation_covariance[t].rows(), m);
      if (m == 0) {
        EXPECT_EQ(r.filtered_mean[t], r.predicted_mean[t]);
        EXPECT_EQ(r.filtered_covariance[t], r.predicted_covariance[t]);
      } else {
        // The log-likelihood is the sum of the innovation densities.
        log_likelihood += -0.5 * (m * std::log(2 * kPi) +
                                  std::log(r.innovation_covariance[t].determinant()) + nis(r, t));
      }
      total_nees += nees(r.filtered_mean[t], r.filtered_covariance[t], truth.col(t));
    }
    EXPECT_NEAR(r.log_likelihood, log_likelihood, 1e-9 * std::abs(log_likelihood));
    EXPECT_LT(total_nees / 120, 8.0);  // sane (n = 4 expected); the MC test below is the real check
    SmootherResult s;
    make<UnscentedRauchTungStriebelSmoother>()->run(*model, r, ctx, s);
    EXPECT_LT(s.smoothed_covariance[60].trace(), r.filtered_covariance[60].trace());
  }
}

TEST(RangeBearingFilters, BearingsAcrossPlusMinusPi) {
  // The target passes behind the sensor along the negative x-axis: its bearing jumps between
  // +π and −π. Without wrapping, the innovations would be ≈ 2π (NIS ≈ 1e6).
  auto model = simulated_range_bearing(
      80, 5, {{"initial_mean", vector(Eigen::Vector4d(-800.0, 300.0, 0.0, -8.0))},
              {"initial_covariance", matrix(Eigen::MatrixXd(Eigen::Vector4d(25, 25, 1, 1).asDiagonal()))}});
  int crossings = 0;
  for (int t = 2; t <= 80; ++t)
    crossings += std::abs(model->measurement(t)(1) - model->measurement(t - 1)(1)) > kPi;
  ASSERT_GE(crossings, 1);
  estgraph::NullReporter reporter;
  auto ctx = context(reporter, "test");
  for (auto* filter : std::initializer_list<estgraph::Filter*>{
           make<UnscentedKalmanFilter>().release(), make<ExtendedKalmanFilter>().release()}) {
    std::unique_ptr<estgraph::Filter> owner(filter);
    FilterResult r;
    filter->run(*model, ctx, r);
    double worst = 0.0;
    for (int t = 1; t <= 80; ++t) worst = std::max(worst, std::abs(r.innovation[t](1)));
    EXPECT_LT(worst, 0.05);  // 10 σ_b
  }
}

TEST(RangeBearingFilters, MonteCarloNeesAndNisConsistency) {
  // 100 runs of 100 epochs of the config's scenario (seeds of this test, not the host's);
  // every sigma-point rule and the EKF. The default UKF must meet the criterion (both
  // time-averaged bands); every filter must meet the NIS band and the two NEES tests that need
  // no independence in time (see consistency_statistics.hpp).
  const int runs = 100, T = 100;
  estgraph::NullReporter reporter;
  auto ctx = context(reporter, "ukf");
  std::vector<std::pair<std::string, std::unique_ptr<estgraph::Filter>>> filters;
  filters.emplace_back("filter.ukf scaled (default)", make<UnscentedKalmanFilter>());
  filters.emplace_back("filter.ukf julier kappa=3-n", make<UnscentedKalmanFilter>({{"sigma_points", text("julier")}, {"kappa", real(-1.0)}}));
  filters.emplace_back("filter.ukf cubature", make<UnscentedKalmanFilter>({{"sigma_points", text("cubature")}}));
  filters.emplace_back("filter.ekf", make<ExtendedKalmanFilter>());
  std::vector<ConsistencyStatistics> statistics(filters.size());
  const auto scenario = manoeuvring_target_scenario();
  const auto truth_model = range_bearing_model(scenario, "truth");
  for (int run = 0; run < runs; ++run) {
    estgraph::Random random(estgraph::Random::derive(20260101, run));
    auto data = truth_model->simulate(T, 1.0, random);
    auto model = range_bearing_model(scenario);
    model->bind(data);
    for (size_t f = 0; f < filters.size(); ++f) {
      FilterResult r;
      filters[f].second->run(*model, ctx, r);
      statistics[f].add(r, *data->true_states);
    }
  }
  for (size_t f = 0; f < filters.size(); ++f) {
    const ConsistencyStatistics& s = statistics[f];
    s.print(filters[f].first + " (direct)");
    EXPECT_GE(s.nis(), s.nis_low()) << filters[f].first;
    EXPECT_LE(s.nis(), s.nis_high()) << filters[f].first;
    EXPECT_GE(s.epochs_inside(), 88) << filters[f].first;
    EXPECT_LE(std::abs(s.nees() - s.n), s.run_interval()) << filters[f].first;
  }
  EXPECT_GE(statistics[0].nees(), statistics[0].nees_low());
  EXPECT_LE(statistics[0].nees(), statistics[0].nees_high());
}

TEST(RangeBearingFilters, CloseRangeUkfIsMoreConsistentThanEkf) {
  // A strongly nonlinear variant: the target starts ~70 m from the sensor with a 20 m prior
  // σ, bearing σ 0.05 rad, range σ 1 m. The EKF linearises the bearing over a spread it cannot
  // represent and becomes overconfident; the UKF stays closer to NEES = n (but not exactly
  // consistent either). Printed for the closing note.
  const std::map<std::string, Value> scenario = {
      {"initial_mean", vector(Eigen::Vector4d(60.0, 40.0, 5.0, -3.0))},
      {"initial_covariance", matrix(Eigen::MatrixXd(Eigen::Vector4d(400, 400, 25, 25).asDiagonal()))},
      {"bearing_sigma", real(0.05)},
      {"range_sigma", real(1.0)}};
  const int runs = 100, T = 100;
  estgraph::NullReporter reporter;
  auto ctx = context(reporter, "test");
  auto ukf = make<UnscentedKalmanFilter>();
  auto ekf = make<ExtendedKalmanFilter>();
  ConsistencyStatistics u, e;
  const auto truth_model = range_bearing_model(scenario, "truth");
  for (int run = 0; run < runs; ++run) {
    estgraph::Random random(estgraph::Random::derive(777, run));
    auto data = truth_model->simulate(T, 1.0, random);
    auto model = range_bearing_model(scenario);
    model->bind(data);
    FilterResult r;
    ukf->run(*model, ctx, r);
    u.add(r, *data->true_states);
    ekf->run(*model, ctx, r);
    e.add(r, *data->true_states);
  }
  u.print("filter.ukf, close-range scenario");
  e.print("filter.ekf, close-range scenario");
  // Neither is exactly consistent here (a Gaussian filter cannot be); the UKF is closer.
  EXPECT_LT(std::abs(u.nees() - 4.0), std::abs(e.nees() - 4.0));
  EXPECT_LT(std::abs(u.nis() - 2.0), std::abs(e.nis() - 2.0));
}

TEST(RangeBearingFilters, LostDefinitenessInTheUpdateIsNamedWithAFix) {
  // An agile target (q = 10 m²/s³) passing 25 m from the sensor, σ 5 m and 5 mrad: near the
  // sensor the bearing is strongly nonlinear over the prior spread, and the default scaled
  // rule (alpha = 1e-3, central covariance weight ≈ −1e6) makes S_t (eq. (14)) or P_{t|t}
  // (eq. (16)) indefinite in some runs. The error must say where definiteness was lost and
  // what to change; the suggested alpha: 1 and cubature rules must filter the same data.
  const std::map<std::string, Value> scenario = {
      {"range_sigma", real(5.0)}, {"bearing_sigma", real(0.005)}, {"acceleration_psd", real(10.0)},
      {"initial_mean", vector(Eigen::Vector4d(-60.0, 25.0, 10.0, 0.0))},
      {"initial_covariance", matrix(Eigen::MatrixXd(Eigen::Vector4d(1, 1, 0.1, 0.1).asDiagonal()))}};
  estgraph::NullReporter reporter;
  auto ctx = context(reporter, "filter");
  auto ukf = make<UnscentedKalmanFilter>();
  auto ukf_alpha_one = make<UnscentedKalmanFilter>({{"alpha", real(1.0)}});
  auto cubature = make<UnscentedKalmanFilter>({{"sigma_points", text("cubature")}});
  const auto truth_model = range_bearing_model(scenario, "truth");
  int failures = 0, update_failures = 0, innovation_failures = 0;
  for (int run = 0; run < 5000 && (update_failures == 0 || innovation_failures == 0); ++run) {
    estgraph::Random random(estgraph::Random::derive(4242, run));
    auto model = range_bearing_model(scenario);
    model->bind(truth_model->simulate(20, 1.0, random));
    FilterResult r;
    try {
      ukf->run(*model, ctx, r);
      continue;
    } catch (const estgraph::NumericalError& e) {
      ++failures;
      const std::string message = e.what();
      EXPECT_NE(message.find("is not positive definite (smallest eigenvalue"), std::string::npos)
          << message;
      const bool update = message.find("covariance P_{t|t") != std::string::npos;
      const bool innovation = message.find("innovation covariance S_t") != std::string::npos;
      EXPECT_TRUE(update || innovation) << message;
      update_failures += update;
      innovation_failures += innovation;
      if (update)
        EXPECT_NE(message.find("it lost definiteness in the measurement update of epoch"),
                  std::string::npos)
            << message;
      if (innovation)
        EXPECT_NE(message.find("its sigma-point part sum W_c (Y - y)(Y - y)^T is indefinite"),
                  std::string::npos)
            << message;
      EXPECT_NE(message.find("central covariance weight is -"), std::string::npos) << message;
      EXPECT_NE(message.find("try alpha: 1, sigma_points: cubature, or repair: nearest_pd"),
                std::string::npos)
          << message;
      if ((update && update_failures == 1) || (innovation && innovation_failures == 1))
        std::printf("[definiteness] run %d: %s\n", run, message.c_str());
    }
    EXPECT_NO_THROW(ukf_alpha_one->run(*model, ctx, r)) << "run " << run;
    EXPECT_NO_THROW(cubature->run(*model, ctx, r)) << "run " << run;
  }
  // Both ways of losing definiteness occur (eq. (16) and eq. (14)).
  EXPECT_GE(update_failures, 1) << failures << " failures, none in P_{t|t}";
  EXPECT_GE(innovation_failures, 1) << failures << " failures, none in S_t";
}
