// Bad inputs give one clear error: a covariance that is not positive definite (epoch, matrix,
// smallest eigenvalue) — or, with repair: nearest_pd, an explicit, counted and warned repair;
// missing capabilities; NaN in the data; inconsistent sizes; undefined sigma-point rules.
#include <gtest/gtest.h>

#include "../support/exception_message.hpp"

#include <Eigen/Eigenvalues>

#include "../../plugins/filter/ekf/extended_kalman_filter.hpp"
#include "../../plugins/filter/ukf/unscented_kalman_filter.hpp"
#include "../../plugins/model/nonstationary_growth/nonstationary_growth_model.hpp"
#include "../../plugins/smoother/urts/unscented_rts_smoother.hpp"
#include "filter_test_support.hpp"

using namespace filter_test;
using estgraph::FilterResult;
using estgraph::plugins::ExtendedKalmanFilter;
using estgraph::plugins::UnscentedKalmanFilter;
using estgraph::plugins::UnscentedRauchTungStriebelSmoother;

namespace {

/// A 2-state random walk observed directly, x_t = x_{t-1} + w_t, y_t = x_t + v_t, with knobs
/// to break it: Q at one epoch, R at one epoch, a NaN in y, a wrong y size.
class BreakableModel final : public estgraph::Model {
 public:
  explicit BreakableModel(int T) {
    data_ = std::make_shared<estgraph::DataSet>();
    auto& epochs = const_cast<estgraph::DataSet&>(*data_).epochs;
    epochs.resize(T);
    for (int t = 1; t <= T; ++t) {
      epochs[t - 1].time = t;
      epochs[t - 1].y = Eigen::Vector2d(0.1 * t, -0.2 * t);
    }
    x0_ = Eigen::Vector2d::Zero();
    P0_ = Eigen::Matrix2d::Identity();
    Q_ = 0.01 * Eigen::Matrix2d::Identity();
    R_ = 0.1 * Eigen::Matrix2d::Identity();
  }
  int bad_Q_epoch = -1, bad_R_epoch = -1, nan_epoch = -1, wrong_size_epoch = -1;
  Eigen::Matrix2d bad_Q = -5.0 * Eigen::Matrix2d::Identity();

  void bind(estgraph::DataSetPtr) override {}
  const estgraph::DataSet& data() const override { return *data_; }
  int state_dimension() const override { return 2; }
  int epoch_count() const override { return data_->epoch_count(); }
  double epoch_time(int t) const override { return t; }
  const Eigen::VectorXd& initial_mean() const override { return x0_; }
  const Eigen::MatrixXd& initial_covariance() const override { return P0_; }
  void propagate(int, const Eigen::Ref<const Eigen::MatrixXd>& x,
                 Eigen::Ref<Eigen::MatrixXd> next) const override {
    next = x;
  }
  const Eigen::MatrixXd& process_noise(int t) const override {
    if (t == bad_Q_epoch) {
      broken_ = bad_Q;
      return broken_;
    }
    return Q_;
  }
  int measurement_dimension(int) const override { return 2; }
  const Eigen::VectorXd& measurement(int t) const override {
    y_ = data_->epochs[t - 1].y;
    if (t == nan_epoch) y_(1) = std::nan("");
    if (t == wrong_size_epoch) y_.resize(3);
    return y_;
  }
  void measure(int, const Eigen::Ref<const Eigen::MatrixXd>& x,
               Eigen::Ref<Eigen::MatrixXd> y) const override {
    y = x;
  }
  const Eigen::MatrixXd& measurement_noise(int t) const override {
    if (t == bad_R_epoch) {
      broken_ = -1.0 * Eigen::Matrix2d::Identity();
      return broken_;
    }
    return R_;
  }

 private:
  estgraph::DataSetPtr data_;
  Eigen::VectorXd x0_;
  Eigen::MatrixXd P0_, Q_, R_;
  mutable Eigen::MatrixXd broken_;
  mutable Eigen::VectorXd y_;
};

using test_support::message_of;

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

}  // namespace

TEST(FilterErrors, NonPositiveDefinitePredictionNamesEpochAndSmallestEigenvalue) {
  BreakableModel model(20);
  model.bad_Q_epoch = 7;
  estgraph::NullReporter reporter;
  auto ctx = context(reporter, "ukf");
  for (const char* prediction : {"auto", "off"}) {
    FilterResult result;
    const std::string message = message_of<estgraph::NumericalError>([&] {
      make<UnscentedKalmanFilter>({{"linear_prediction", text(prediction)}}, "ukf")
          ->run(model, ctx, result);
    });
    EXPECT_TRUE(contains(message, "filter.ukf (node 'ukf')")) << message;
    EXPECT_TRUE(contains(message, "predicted covariance P_{t|t-1} at epoch 7 is not positive definite"))
        << message;
    EXPECT_TRUE(contains(message, "smallest eigenvalue -")) << message;
  }
}

TEST(FilterErrors, NonPositiveDefiniteInnovationCovariance) {
  BreakableModel model(20);
  model.bad_R_epoch = 4;
  estgraph::NullReporter reporter;
  auto ctx = context(reporter, "test");
  FilterResult result;
  const std::string ukf = message_of<estgraph::NumericalError>(
      [&] { make<UnscentedKalmanFilter>({}, "ukf")->run(model, ctx, result); });
  EXPECT_TRUE(contains(ukf, "innovation covariance S_t at epoch 4 is not positive definite")) << ukf;
  const std::string ekf = message_of<estgraph::NumericalError>(
      [&] { make<ExtendedKalmanFilter>({}, "ekf")->run(model, ctx, result); });
  EXPECT_TRUE(contains(ekf, "filter.ekf (node 'ekf')")) << ekf;
  EXPECT_TRUE(contains(ekf, "innovation covariance S_t at epoch 4 is not positive definite")) << ekf;
}

TEST(FilterErrors, RepairPolicyIsExplicitCountedAndWarned) {
  BreakableModel model(20);
  model.bad_Q_epoch = 7;
  model.bad_Q << 0.02, 0.0, 0.0, -1.5;  // P⁻ = P + Q gets one negative eigenvalue
  RecordingReporter reporter;
  auto ctx = context(reporter, "ukf");
  FilterResult result;
  make<UnscentedKalmanFilter>({{"repair", text("nearest_pd")}, {"linear_prediction", text("off")}}, "ukf")
      ->run(model, ctx, result);
  EXPECT_EQ(reporter.counters["covariance_repairs"], 1.0);
  ASSERT_EQ(reporter.warnings.size(), 1u);
  EXPECT_TRUE(contains(reporter.warnings[0], "predicted covariance P_{t|t-1} at epoch 7")) << reporter.warnings[0];
  EXPECT_TRUE(contains(reporter.warnings[0], "nearest_pd")) << reporter.warnings[0];
  // The stored covariance is the repaired, positive-definite one.
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(result.predicted_covariance[7]);
  EXPECT_GT(solver.eigenvalues().minCoeff(), 0.0);
  EXPECT_TRUE(std::isfinite(result.log_likelihood));
  // Without the option, the same model fails.
  EXPECT_THROW(make<UnscentedKalmanFilter>({{"linear_prediction", text("off")}}, "ukf")->run(model, ctx, result),
               estgraph::NumericalError);
  // A clean pass reports nothing.
  BreakableModel clean(20);
  RecordingReporter quiet;
  auto quiet_ctx = context(quiet, "ukf");
  make<UnscentedKalmanFilter>({{"repair", text("nearest_pd")}}, "ukf")->run(clean, quiet_ctx, result);
  EXPECT_TRUE(quiet.warnings.empty());
  EXPECT_TRUE(quiet.counters.empty());
}

TEST(FilterErrors, NanInTheDataNamesTheEpoch) {
  BreakableModel model(20);
  model.nan_epoch = 12;
  estgraph::NullReporter reporter;
  auto ctx = context(reporter, "test");
  FilterResult result;
  for (bool use_ukf : {true, false}) {
    const std::string message = message_of<estgraph::DataError>([&] {
      if (use_ukf) make<UnscentedKalmanFilter>({}, "f")->run(model, ctx, result);
      else make<ExtendedKalmanFilter>({}, "f")->run(model, ctx, result);
    });
    EXPECT_TRUE(contains(message, "at epoch 12 measurement 1 is nan in the data")) << message;
  }
}

TEST(FilterErrors, InconsistentMeasurementSize) {
  BreakableModel model(20);
  model.wrong_size_epoch = 3;
  estgraph::NullReporter reporter;
  auto ctx = context(reporter, "test");
  FilterResult result;
  const std::string message = message_of<estgraph::DataError>(
      [&] { make<UnscentedKalmanFilter>({}, "f")->run(model, ctx, result); });
  EXPECT_TRUE(contains(message, "at epoch 3 the model reports 2 measurements but y_t has size 3"))
      << message;
}

TEST(FilterErrors, MissingCapabilitiesAreCapabilityErrors) {
  auto growth = make<estgraph::plugins::NonstationaryGrowthModel>({{"analytic_jacobians", boolean(false)}});
  estgraph::DataSet data;
  data.epochs.resize(5);
  for (int t = 1; t <= 5; ++t) {
    data.epochs[t - 1].time = t;
    data.epochs[t - 1].y = Eigen::VectorXd::Constant(1, 1.0);
  }
  growth->bind(std::make_shared<estgraph::DataSet>(data));
  estgraph::NullReporter reporter;
  auto ctx = context(reporter, "test");
  FilterResult result;
  const std::string ukf = message_of<estgraph::CapabilityError>([&] {
    make<UnscentedKalmanFilter>({{"linear_prediction", text("on")}}, "ukf")->run(*growth, ctx, result);
  });
  EXPECT_TRUE(contains(ukf, "linear_prediction: on needs a model with linear dynamics")) << ukf;
  const std::string ekf = message_of<estgraph::CapabilityError>([&] {
    make<ExtendedKalmanFilter>({{"jacobians", text("analytic")}}, "ekf")->run(*growth, ctx, result);
  });
  EXPECT_TRUE(contains(ekf, "jacobians: analytic needs a model with analytic Jacobians")) << ekf;
  // auto falls back to central differences and runs.
  auto ekf_auto = make<ExtendedKalmanFilter>({}, "ekf");
  ekf_auto->run(*growth, ctx, result);
  EXPECT_EQ(ekf_auto->dynamics_jacobian_used(), ExtendedKalmanFilter::JacobianUsed::Numerical);
  EXPECT_TRUE(std::isfinite(result.log_likelihood));
  const std::string urts = message_of<estgraph::CapabilityError>([&] {
    make<UnscentedRauchTungStriebelSmoother>({{"linear_prediction", text("on")}}, "urts")
        ->run(*growth, result, ctx, *std::make_unique<estgraph::SmootherResult>());
  });
  EXPECT_TRUE(contains(urts, "smoother.urts (node 'urts')")) << urts;
}

TEST(FilterErrors, UndefinedSigmaPointRuleNamesTheNode) {
  BreakableModel model(5);
  estgraph::NullReporter reporter;
  auto ctx = context(reporter, "test");
  FilterResult result;
  const std::string message = message_of<estgraph::ConfigError>([&] {
    make<UnscentedKalmanFilter>({{"sigma_points", text("julier")}, {"kappa", real(-3.0)}}, "ukf")
        ->run(model, ctx, result);
  });
  EXPECT_TRUE(contains(message, "filter.ukf (node 'ukf'): julier sigma points: n + kappa must be > 0 (n = 2"))
      << message;
}

TEST(FilterErrors, SmootherRejectsAForeignFilterResult) {
  BreakableModel model(5), longer(8);
  estgraph::NullReporter reporter;
  auto ctx = context(reporter, "test");
  FilterResult result;
  make<UnscentedKalmanFilter>({}, "ukf")->run(longer, ctx, result);
  estgraph::SmootherResult smoothed;
  const std::string message = message_of<estgraph::ConfigError>([&] {
    make<UnscentedRauchTungStriebelSmoother>({}, "urts")->run(model, result, ctx, smoothed);
  });
  EXPECT_TRUE(contains(message, "the filter result has 8 epochs but the model has 5")) << message;
}
