// On a linear-Gaussian model the unscented transform of the dynamics and of the measurement
// is exact, and the EKF's linearisation is exact, so filter.ukf (every sigma-point rule),
// filter.ekf and smoother.urts must reproduce the exact Kalman filter / RTS smoother
// (filter.kalman, smoother.rts) to round-off: means, covariances, cross-covariances,
// innovations and the log-likelihood. The model has Θ, a known input, correlated R, varying
// measurement sets and empty epochs. The figures are printed for the closing note.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <cmath>
#include <cstdio>

#include "../../plugins/filter/ekf/extended_kalman_filter.hpp"
#include "../../plugins/filter/kalman/kalman_filter.hpp"
#include "../../plugins/filter/ukf/unscented_kalman_filter.hpp"
#include "../../plugins/smoother/rts/rts_smoother.hpp"
#include "../../plugins/smoother/urts/unscented_rts_smoother.hpp"
#include "filter_test_support.hpp"

using namespace filter_test;
using estgraph::FilterResult;
using estgraph::SmootherResult;
using estgraph::Value;

namespace {

struct Agreement {
  double mean = 0, covariance = 0, predicted_mean = 0, predicted_covariance = 0, cross = 0,
         innovation = 0, innovation_covariance = 0, log_likelihood = 0;
  double worst() const {
    return std::max({mean, covariance, predicted_mean, predicted_covariance, cross, innovation,
                     innovation_covariance, log_likelihood});
  }
};

Agreement compare(const FilterResult& a, const FilterResult& reference) {
  Agreement g;
  g.mean = relative_difference(a.filtered_mean, reference.filtered_mean);
  g.covariance = relative_difference(a.filtered_covariance, reference.filtered_covariance);
  g.predicted_mean = relative_difference(a.predicted_mean, reference.predicted_mean);
  g.predicted_covariance =
      relative_difference(a.predicted_covariance, reference.predicted_covariance);
  g.cross = relative_difference(a.cross_covariance, reference.cross_covariance, 1);
  // Innovations pass near zero: relative to the largest innovation of the pass.
  g.innovation = relative_to_series(a.innovation, reference.innovation);
  g.innovation_covariance =
      relative_difference(a.innovation_covariance, reference.innovation_covariance);
  g.log_likelihood = relative_difference(a.log_likelihood, reference.log_likelihood);
  return g;
}

void print(const char* label, const Agreement& g) {
  std::printf(
      "  %-44s mean %.1e  P %.1e  P- %.1e  C %.1e  nu %.1e  S %.1e  loglik %.1e\n", label,
      g.mean, g.covariance, g.predicted_covariance, g.cross, g.innovation,
      g.innovation_covariance, g.log_likelihood);
}

class LinearAgreement : public ::testing::Test {
 protected:
  void SetUp() override {
    model_ = linear_model(240, 4711);
    auto kf = make<estgraph::plugins::KalmanFilter>({}, "kf");
    kf->run(*model_, ctx_, kalman_);
    auto rts = make<estgraph::plugins::RtsSmoother>({}, "rts");
    rts->run(*model_, kalman_, ctx_, rts_);
  }
  FilterResult run_ukf(const std::map<std::string, Value>& params) {
    FilterResult result;
    make<estgraph::plugins::UnscentedKalmanFilter>(params, "ukf")->run(*model_, ctx_, result);
    return result;
  }
  estgraph::NullReporter reporter_;
  estgraph::RunContext ctx_ = context(reporter_, "test");
  std::shared_ptr<estgraph::plugins::LinearGaussianModel> model_;
  FilterResult kalman_;
  SmootherResult rts_;
};

}  // namespace

TEST_F(LinearAgreement, FixtureHasVariableAndEmptyEpochs) {
  int empty = 0, partial = 0;
  for (int t = 1; t <= model_->epoch_count(); ++t) {
    empty += model_->measurement_dimension(t) == 0;
    partial += model_->measurement_dimension(t) == 1 || model_->measurement_dimension(t) == 2;
  }
  EXPECT_EQ(empty, 80);
  EXPECT_EQ(partial, 80);
  EXPECT_EQ(model_->parameter_dimension(), 2);
  EXPECT_TRUE(std::isfinite(kalman_.log_likelihood));
}

TEST_F(LinearAgreement, UnscentedFilterMatchesKalmanForEverySigmaPointRule) {
  struct Case {
    const char* label;
    std::map<std::string, Value> params;
    double tolerance;
  };
  const std::vector<Case> cases = {
      {"scaled alpha=1 beta=2 kappa=0", {{"alpha", real(1.0)}}, 1e-9},
      {"scaled alpha=0.5 beta=2 kappa=0", {{"alpha", real(0.5)}}, 1e-9},
      {"scaled alpha=0.1 beta=2 kappa=0", {{"alpha", real(0.1)}}, 1e-9},
      {"scaled alpha=0.1 beta=0 kappa=1", {{"alpha", real(0.1)}, {"beta", real(0.0)}, {"kappa", real(1.0)}}, 1e-9},
      // n + λ = 4e-6: the weights 1/(2(n+λ)) ≈ 1.25e5 multiply differences of h at points
      // only γ = 2e-3 σ apart, so the predicted measurement carries ≈ 1e-10 |y| of round-off.
      // Reached: means/covariances ≈ 4e-10, log-likelihood ≈ 3e-9, innovations ≈ 5e-8 of the
      // largest innovation. Tolerance 1e-7.
      {"scaled alpha=1e-3 beta=2 kappa=0", {{"alpha", real(1e-3)}}, 1e-7},
      {"julier kappa=0", {{"sigma_points", text("julier")}}, 1e-9},
      {"julier kappa=3-n=-1 (negative W0)", {{"sigma_points", text("julier")}, {"kappa", real(-1.0)}}, 1e-9},
      {"julier kappa=2", {{"sigma_points", text("julier")}, {"kappa", real(2.0)}}, 1e-9},
      {"cubature", {{"sigma_points", text("cubature")}}, 1e-9},
  };
  std::printf("UKF vs exact Kalman filter (max per-epoch relative difference):\n");
  for (const auto& c : cases) {
    for (const char* prediction : {"off", "on"}) {
      auto params = c.params;
      params["linear_prediction"] = text(prediction);
      const FilterResult ukf = run_ukf(params);
      const Agreement g = compare(ukf, kalman_);
      const std::string label = std::string(c.label) + ", linear_prediction " + prediction;
      print(label.c_str(), g);
      EXPECT_LE(g.worst(), c.tolerance) << label;
    }
  }
}

TEST_F(LinearAgreement, ExtendedFilterMatchesKalman) {
  std::printf("EKF vs exact Kalman filter:\n");
  for (const char* source : {"auto", "analytic", "numerical"}) {
    FilterResult ekf;
    auto filter = make<estgraph::plugins::ExtendedKalmanFilter>({{"jacobians", text(source)}}, "ekf");
    filter->run(*model_, ctx_, ekf);
    const Agreement g = compare(ekf, kalman_);
    print((std::string("jacobians ") + source).c_str(), g);
    // Central differences of a linear map are exact up to round-off O(ε |f| / h), with the
    // default fourth-order stencil's h ≈ 7.4e-4 · max(|x|, σ): about 1e-11 here.
    EXPECT_LE(g.worst(), 1e-9) << source;
  }
  // The second-order stencil (h ≈ 6e-6 · max(|x|, σ)) loses about two more digits.
  FilterResult ekf;
  make<estgraph::plugins::ExtendedKalmanFilter>(
      {{"jacobians", text("numerical")}, {"difference_order", text("second")}}, "ekf")
      ->run(*model_, ctx_, ekf);
  const Agreement g = compare(ekf, kalman_);
  print("jacobians numerical, second order", g);
  EXPECT_LE(g.worst(), 1e-8);
}

TEST_F(LinearAgreement, UnscentedSmootherMatchesRts) {
  std::printf("URTS vs exact RTS (smoothed mean, covariance, lag-one, gain):\n");
  struct Case {
    const char* label;
    std::map<std::string, Value> params;
    double tolerance;
  };
  const std::vector<Case> cases = {
      {"scaled alpha=1", {{"alpha", real(1.0)}}, 1e-9},
      {"scaled alpha=0.1", {{"alpha", real(0.1)}}, 1e-9},
      {"scaled alpha=1e-3", {{"alpha", real(1e-3)}}, 1e-8},
      {"julier kappa=0", {{"sigma_points", text("julier")}}, 1e-9},
      {"cubature", {{"sigma_points", text("cubature")}}, 1e-9},
  };
  for (const auto& c : cases)
    for (const char* prediction : {"off", "on"}) {
      auto params = c.params;
      params["linear_prediction"] = text(prediction);
      const FilterResult ukf = run_ukf(params);
      SmootherResult urts;
      // The smoother's default sigma_points: filter takes the rule the UKF recorded.
      make<estgraph::plugins::UnscentedRauchTungStriebelSmoother>({{"linear_prediction", text(prediction)}}, "urts")
          ->run(*model_, ukf, ctx_, urts);
      const double mean = relative_difference(urts.smoothed_mean, rts_.smoothed_mean);
      const double covariance =
          relative_difference(urts.smoothed_covariance, rts_.smoothed_covariance);
      const double lag_one =
          relative_difference(urts.lag_one_covariance, rts_.lag_one_covariance, 1);
      std::vector<Eigen::MatrixXd> gain_urts, gain_rts;  // J_t, t = 0..T-1
      for (std::size_t t = 0; t + 1 < urts.gain.size(); ++t) {
        gain_urts.emplace_back(urts.gain[t]);
        gain_rts.emplace_back(rts_.gain[t]);
      }
      const double gain = relative_difference(gain_urts, gain_rts);
      std::printf("  %-34s linear_prediction %-3s  mean %.1e  P %.1e  P_t,t-1 %.1e  J %.1e\n",
                  c.label, prediction, mean, covariance, lag_one, gain);
      EXPECT_LE(std::max({mean, covariance, lag_one, gain}), c.tolerance) << c.label << prediction;
    }
}

TEST_F(LinearAgreement, RtsOnExtendedFilterMatchesRtsOnKalman) {
  FilterResult ekf;
  make<estgraph::plugins::ExtendedKalmanFilter>({}, "ekf")->run(*model_, ctx_, ekf);
  SmootherResult smoothed;
  make<estgraph::plugins::RtsSmoother>({}, "rts")->run(*model_, ekf, ctx_, smoothed);
  const double mean = relative_difference(smoothed.smoothed_mean, rts_.smoothed_mean);
  const double covariance =
      relative_difference(smoothed.smoothed_covariance, rts_.smoothed_covariance);
  const double lag_one =
      relative_difference(smoothed.lag_one_covariance, rts_.lag_one_covariance, 1);
  std::printf("smoother.rts on filter.ekf vs on filter.kalman: mean %.1e  P %.1e  P_t,t-1 %.1e\n",
              mean, covariance, lag_one);
  EXPECT_LE(std::max({mean, covariance, lag_one}), 1e-9);
}

TEST_F(LinearAgreement, ComparisonCanFail) {
  // A wrong model (Θ changed) must be detected by the same metric.
  auto wrong = linear_model(240, 4711, {{"theta", vector(Eigen::Vector2d(0.3, -0.19))}});
  FilterResult ukf;
  make<estgraph::plugins::UnscentedKalmanFilter>({{"alpha", real(1.0)}}, "ukf")->run(*wrong, ctx_, ukf);
  EXPECT_GT(compare(ukf, kalman_).worst(), 1e-6);
}

TEST_F(LinearAgreement, PerEpochLogLikelihoodTermsAreTheGaussianDensitiesOfTheInnovations) {
  // FilterResult::epoch_log_likelihood[t] = log N(innovation_t; 0, S_t), recomputed here from the
  // stored innovation and S_t with a dense Cholesky (not the filters' whitened path); they sum
  // to log_likelihood, and are 0 at t = 0 and at epochs without measurements.
  FilterResult ekf;
  make<estgraph::plugins::ExtendedKalmanFilter>({}, "ekf")->run(*model_, ctx_, ekf);
  const FilterResult ukf = run_ukf({{"alpha", real(1.0)}});
  for (const FilterResult* r : std::initializer_list<const FilterResult*>{&kalman_, &ekf, &ukf}) {
    ASSERT_EQ(r->epoch_log_likelihood.size(), r->filtered_mean.size());
    EXPECT_EQ(r->epoch_log_likelihood[0], 0.0);
    double sum = 0.0, worst = 0.0;
    for (int t = 1; t <= r->epoch_count(); ++t) {
      const auto e = r->innovation[static_cast<std::size_t>(t)];
      const auto S = r->innovation_covariance[static_cast<std::size_t>(t)];
      double expected = 0.0;
      if (e.size() > 0) {
        const Eigen::LLT<Eigen::MatrixXd> llt(S);
        ASSERT_EQ(llt.info(), Eigen::Success);
        const double log_det = 2.0 * llt.matrixL().toDenseMatrix().diagonal().array().log().sum();
        expected = -0.5 * (static_cast<double>(e.size()) * std::log(2.0 * M_PI) + log_det + e.dot(llt.solve(e)));
      }
      worst = std::max(worst, std::abs(r->epoch_log_likelihood[static_cast<std::size_t>(t)] - expected));
      sum += r->epoch_log_likelihood[static_cast<std::size_t>(t)];
    }
    EXPECT_LT(worst, 1e-9);
    EXPECT_NEAR(sum, r->log_likelihood, 1e-9 * std::abs(r->log_likelihood));
  }
}
