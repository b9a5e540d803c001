// Sigma-point rules (weights, points, exactness of the moments they promise), the batched
// unscented transform and the central-difference Jacobians of sdk/estimation.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <cmath>

#include "estgraph/error.hpp"
#include "estgraph/estimation/numerical_jacobian.hpp"
#include "estgraph/estimation/sigma_point_set.hpp"
#include "estgraph/estimation/unscented_transform.hpp"

using estgraph::estimation::SigmaPointParameters;
using estgraph::estimation::SigmaPointRule;
using estgraph::estimation::SigmaPointSet;

namespace {

constexpr double kPi = 3.14159265358979323846;

Eigen::MatrixXd test_covariance(int n) {
  Eigen::MatrixXd M = Eigen::MatrixXd::Random(n, n);
  return M * M.transpose() + n * Eigen::MatrixXd::Identity(n, n);
}

std::vector<SigmaPointSet> all_rules(int n) {
  std::vector<SigmaPointSet> sets;
  for (double alpha : {1.0, 0.5, 0.1, 1e-3})
    sets.emplace_back(SigmaPointRule::Scaled, n, SigmaPointParameters{alpha, 2.0, 0.0});
  sets.emplace_back(SigmaPointRule::Scaled, n, SigmaPointParameters{0.3, 0.0, 3.0 - n + 0.5});
  for (double kappa : {0.0, 2.0, 3.0 - n})
    if (n + kappa > 0) sets.emplace_back(SigmaPointRule::Julier, n, SigmaPointParameters{1, 2, kappa});
  sets.emplace_back(SigmaPointRule::Cubature, n, SigmaPointParameters{});
  return sets;
}

}  // namespace

TEST(SigmaPointSet, WeightsFollowTheRules) {
  const int n = 5;
  // Scaled, Van der Merwe (2004) eq. 3.11–3.12: λ = α²(n+κ) − n.
  const SigmaPointSet scaled(SigmaPointRule::Scaled, n, {0.5, 2.0, 1.0});
  const double lambda = 0.25 * (n + 1.0) - n;
  EXPECT_EQ(scaled.point_count(), 2 * n + 1);
  EXPECT_NEAR(scaled.scale(), std::sqrt(n + lambda), 1e-15);
  EXPECT_NEAR(scaled.center_mean_weight(), lambda / (n + lambda), 1e-15);
  EXPECT_NEAR(scaled.center_covariance_weight(), lambda / (n + lambda) + 1 - 0.25 + 2.0, 1e-15);
  EXPECT_NEAR(scaled.point_weight(), 1.0 / (2 * (n + lambda)), 1e-15);
  // Julier: W0 = κ/(n+κ).
  const SigmaPointSet julier(SigmaPointRule::Julier, n, {1, 2, 2.0});
  EXPECT_NEAR(julier.center_mean_weight(), 2.0 / 7.0, 1e-15);
  EXPECT_EQ(julier.center_mean_weight(), julier.center_covariance_weight());
  EXPECT_NEAR(julier.scale(), std::sqrt(7.0), 1e-15);
  // Cubature: 2n equal weights at ±√n.
  const SigmaPointSet cubature(SigmaPointRule::Cubature, n, {});
  EXPECT_EQ(cubature.point_count(), 2 * n);
  EXPECT_FALSE(cubature.has_center_point());
  EXPECT_NEAR(cubature.scale(), std::sqrt(5.0), 1e-15);
  for (const auto& set : all_rules(n)) {
    EXPECT_NEAR(set.mean_weights().sum(), 1.0, 1e-9 * set.mean_weights().cwiseAbs().sum())
        << set.describe();
    EXPECT_EQ(set.mean_weights().size(), set.point_count());
  }
}

TEST(SigmaPointSet, RejectsUndefinedRules) {
  EXPECT_THROW(SigmaPointSet(SigmaPointRule::Julier, 4, {1, 2, -4.0}), estgraph::ConfigError);
  EXPECT_THROW(SigmaPointSet(SigmaPointRule::Scaled, 4, {0.0, 2, 0}), estgraph::ConfigError);
  EXPECT_THROW(SigmaPointSet(SigmaPointRule::Scaled, 2, {0.5, 2, -2.5}), estgraph::ConfigError);
  EXPECT_THROW(SigmaPointSet(SigmaPointRule::Cubature, 0, {}), estgraph::ConfigError);
  EXPECT_THROW(estgraph::estimation::parse_sigma_point_rule("spherical"), estgraph::ConfigError);
  EXPECT_EQ(estgraph::estimation::parse_sigma_point_rule("merwe"), SigmaPointRule::Scaled);
  try {
    SigmaPointSet(SigmaPointRule::Julier, 4, {1, 2, -4.0});
  } catch (const estgraph::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("n + kappa must be > 0"), std::string::npos) << e.what();
  }
}

TEST(SigmaPointSet, PointsReproduceMeanAndCovarianceExactly) {
  const int n = 6;
  const Eigen::MatrixXd P = test_covariance(n);
  const Eigen::VectorXd x = Eigen::VectorXd::LinSpaced(n, -3.0, 40.0);
  const Eigen::MatrixXd L = P.llt().matrixL();
  for (const auto& set : all_rules(n)) {
    Eigen::MatrixXd points(n, set.point_count());
    set.generate(x, L, points);
    // Column layout: center (if any), +γ L, −γ L.
    const int o = set.first_offset_column();
    if (set.has_center_point()) {
      EXPECT_EQ((points.col(0) - x).norm(), 0.0);
    }
    EXPECT_LE((points.col(o + 2) - x - set.scale() * L.col(2)).norm(), 1e-13 * x.norm());
    Eigen::VectorXd mean(n);
    Eigen::MatrixXd covariance(n, n);
    estgraph::estimation::center_sigma_points(set, points, mean);
    estgraph::estimation::unscented_covariance(set, points, covariance);
    const double alpha = set.parameters().alpha;
    const double tolerance = set.rule() == SigmaPointRule::Scaled && alpha < 0.01 ? 1e-9 : 1e-13;
    EXPECT_LE((mean - x).cwiseAbs().maxCoeff(), tolerance * x.cwiseAbs().maxCoeff()) << set.describe();
    EXPECT_LE((covariance - P).cwiseAbs().maxCoeff(), tolerance * P.cwiseAbs().maxCoeff())
        << set.describe();
    EXPECT_EQ((covariance - covariance.transpose()).cwiseAbs().maxCoeff(), 0.0);
  }
}

TEST(SigmaPointSet, SecondOrderExactForQuadratics) {
  // g(x) = (x_0², x_0 x_1): E = (μ_0² + P_00, μ_0 μ_1 + P_01) for any Gaussian and every rule.
  const int n = 3;
  const Eigen::MatrixXd P = test_covariance(n);
  const Eigen::Vector3d mu(1.5, -0.7, 2.0);
  const Eigen::MatrixXd L = P.llt().matrixL();
  for (const auto& set : all_rules(n)) {
    Eigen::MatrixXd points(n, set.point_count()), values(2, set.point_count());
    set.generate(mu, L, points);
    values.row(0) = points.row(0).array().square();
    values.row(1) = points.row(0).array() * points.row(1).array();
    Eigen::VectorXd mean(2);
    estgraph::estimation::center_sigma_points(set, values, mean);
    const double tolerance = set.parameters().alpha < 0.01 && set.rule() == SigmaPointRule::Scaled ? 1e-8 : 1e-12;
    EXPECT_NEAR(mean(0), mu(0) * mu(0) + P(0, 0), tolerance * 10) << set.describe();
    EXPECT_NEAR(mean(1), mu(0) * mu(1) + P(0, 1), tolerance * 10) << set.describe();
  }
}

TEST(SigmaPointSet, JulierKappaThreeMinusNMatchesTheFourthMoment) {
  // n = 1, κ = 2: E[x⁴] = 3σ⁴ for x ~ N(0, σ²) (Julier & Uhlmann 1997).
  const SigmaPointSet set(SigmaPointRule::Julier, 1, {1, 2, 2.0});
  const double sigma = 1.7;
  Eigen::MatrixXd points(1, 3), values(1, 3);
  set.generate(Eigen::VectorXd::Zero(1), Eigen::MatrixXd::Constant(1, 1, sigma), points);
  values = points.array().pow(4.0);
  Eigen::VectorXd mean(1);
  estgraph::estimation::center_sigma_points(set, values, mean);
  EXPECT_NEAR(mean(0), 3 * std::pow(sigma, 4), 1e-12);
  // The cubature rule does not (it gives σ⁴ n = σ⁴ for n = 1).
  const SigmaPointSet cubature(SigmaPointRule::Cubature, 1, {});
  Eigen::MatrixXd p2(1, 2), v2(1, 2);
  cubature.generate(Eigen::VectorXd::Zero(1), Eigen::MatrixXd::Constant(1, 1, sigma), p2);
  v2 = p2.array().pow(4.0);
  Eigen::VectorXd m2(1);
  estgraph::estimation::center_sigma_points(cubature, v2, m2);
  EXPECT_NEAR(m2(0), std::pow(sigma, 4), 1e-12);
}

TEST(UnscentedTransform, CrossCovarianceFromFactorEqualsTheDefinition) {
  const int n = 4;
  const Eigen::MatrixXd P = test_covariance(n);
  const Eigen::Vector4d x(10, -20, 3, 0.5);
  const Eigen::MatrixXd L = P.llt().matrixL();
  for (const auto& set : all_rules(n)) {
    Eigen::MatrixXd points(n, set.point_count()), values(3, set.point_count());
    set.generate(x, L, points);
    for (int i = 0; i < set.point_count(); ++i) {
      const auto p = points.col(i);
      values.col(i) << std::sin(p(0)) * p(1), p(2) * p(2) + p(3), std::exp(0.1 * p(0));
    }
    Eigen::MatrixXd state_deviations = points;
    Eigen::VectorXd x_mean(n), z_mean(3);
    estgraph::estimation::center_sigma_points(set, state_deviations, x_mean);
    estgraph::estimation::center_sigma_points(set, values, z_mean);
    Eigen::MatrixXd definition(n, 3), from_factor(n, 3), difference(3, n);
    estgraph::estimation::unscented_cross_covariance(set, state_deviations, values, definition);
    estgraph::estimation::unscented_cross_covariance_from_factor(set, L, values, difference, from_factor);
    const double tolerance = set.parameters().alpha < 0.01 && set.rule() == SigmaPointRule::Scaled ? 1e-6 : 1e-12;
    EXPECT_LE((definition - from_factor).cwiseAbs().maxCoeff(),
              tolerance * definition.cwiseAbs().maxCoeff())
        << set.describe();
  }
}

TEST(UnscentedTransform, NormalizationGivesTheMeanOfAnglesAcrossPi) {
  // Bearings of points spread around the negative x-axis: half near +π, half near −π.
  const SigmaPointSet set(SigmaPointRule::Scaled, 2, {1.0, 2.0, 0.0});
  const Eigen::Vector2d position(-100.0, 0.0);
  const Eigen::MatrixXd L = Eigen::Matrix2d::Identity() * 5.0;
  Eigen::MatrixXd points(2, 5), bearings(1, 5);
  set.generate(position, L, points);
  for (int i = 0; i < 5; ++i) bearings(0, i) = std::atan2(points(1, i), points(0, i));
  ASSERT_GT(bearings.maxCoeff(), 3.0);
  ASSERT_LT(bearings.minCoeff(), -3.0);
  const auto wrap = [](Eigen::Ref<Eigen::MatrixXd> d) {
    d = d.unaryExpr([](double v) { return std::remainder(v, 2 * kPi); });
  };
  Eigen::MatrixXd wrapped = bearings, naive = bearings;
  Eigen::VectorXd mean(1), naive_mean(1);
  estgraph::estimation::center_sigma_points(set, wrapped, mean, wrap);
  estgraph::estimation::center_sigma_points(set, naive, naive_mean);
  EXPECT_NEAR(std::abs(std::remainder(mean(0), 2 * kPi)), kPi, 1e-12);
  EXPECT_LT(wrapped.cwiseAbs().maxCoeff(), 0.1);   // deviations are small angles
  EXPECT_GT(naive.cwiseAbs().maxCoeff(), 3.0);     // without the hook they are not
}

TEST(NumericalJacobian, CentralDifferencesMatchAnalyticJacobian) {
  const Eigen::Vector3d x(0.7, -1.3, 2.0);
  const auto g = [](const Eigen::Ref<const Eigen::MatrixXd>& X, Eigen::Ref<Eigen::MatrixXd> Y) {
    for (Eigen::Index i = 0; i < X.cols(); ++i) {
      Y(0, i) = std::sin(X(0, i)) * X(1, i);
      Y(1, i) = X(2, i) * X(2, i) * X(0, i);
    }
  };
  Eigen::Matrix<double, 2, 3> analytic;
  analytic << std::cos(x(0)) * x(1), std::sin(x(0)), 0, x(2) * x(2), 0, 2 * x(2) * x(0);
  Eigen::VectorXd steps(3);
  estgraph::estimation::central_difference_steps(x, Eigen::VectorXd(), 
                                                 estgraph::estimation::default_relative_difference_step(), steps);
  Eigen::MatrixXd points(3, 6), values(2, 6), J(2, 3);
  estgraph::estimation::central_difference_jacobian(x, steps, g, estgraph::estimation::NoNormalization{},
                                                    points, values, J);
  EXPECT_LE((J - analytic).cwiseAbs().maxCoeff(), 1e-9 * analytic.cwiseAbs().maxCoeff());
}

TEST(NumericalJacobian, FourthOrderStencilIsMoreAccurate) {
  // g(x) = [exp(x0) sin(x1), x0 / (1 + x1²)] at (0.3, 1.1), each stencil at its default step.
  const Eigen::Vector2d x(0.3, 1.1);
  const auto g = [](const Eigen::Ref<const Eigen::MatrixXd>& X, Eigen::Ref<Eigen::MatrixXd> Y) {
    for (Eigen::Index i = 0; i < X.cols(); ++i) {
      Y(0, i) = std::exp(X(0, i)) * std::sin(X(1, i));
      Y(1, i) = X(0, i) / (1.0 + X(1, i) * X(1, i));
    }
  };
  const double d = 1.0 + x(1) * x(1);
  Eigen::Matrix2d analytic;
  analytic << std::exp(x(0)) * std::sin(x(1)), std::exp(x(0)) * std::cos(x(1)), 1.0 / d,
      -2.0 * x(0) * x(1) / (d * d);
  using estgraph::estimation::DifferenceOrder;
  double error[2];
  for (DifferenceOrder order : {DifferenceOrder::Second, DifferenceOrder::Fourth}) {
    Eigen::VectorXd steps(2);
    estgraph::estimation::central_difference_steps(
        x, Eigen::VectorXd(), estgraph::estimation::default_relative_difference_step(order), steps);
    const Eigen::Index count = estgraph::estimation::difference_point_count(2, order);
    Eigen::MatrixXd points(2, count), values(2, count), J(2, 2);
    estgraph::estimation::central_difference_jacobian(
        x, steps, g, estgraph::estimation::NoNormalization{}, points, values, J, order);
    error[order == DifferenceOrder::Fourth] =
        (J - analytic).cwiseAbs().maxCoeff() / analytic.cwiseAbs().maxCoeff();
  }
  std::printf("[numerical jacobian] relative error: second order %.2e, fourth order %.2e\n",
              error[0], error[1]);
  // Expected orders ε^{2/3} ≈ 4e-11 and ε^{4/5} ≈ 3e-13 (this function: 4.2e-12, 2.3e-13).
  EXPECT_LT(error[0], 1e-10);
  EXPECT_LT(error[1], 1e-12);
  EXPECT_LT(error[1], error[0] / 10.0);
}

TEST(NumericalJacobian, NormalizesAngleDifferences) {
  // d atan2(y, x)/dy at (−1, 0): −1/(x² + y²) · x... = x/(x²+y²) = −1, across the ±π cut.
  const Eigen::Vector2d x(-1.0, 0.0);
  const auto bearing = [](const Eigen::Ref<const Eigen::MatrixXd>& X, Eigen::Ref<Eigen::MatrixXd> Y) {
    for (Eigen::Index i = 0; i < X.cols(); ++i) Y(0, i) = std::atan2(X(1, i), X(0, i));
  };
  const auto wrap = [](Eigen::Ref<Eigen::MatrixXd> d) {
    d = d.unaryExpr([](double v) { return std::remainder(v, 2 * kPi); });
  };
  Eigen::VectorXd steps = Eigen::VectorXd::Constant(2, 1e-6);
  Eigen::MatrixXd points(2, 4), values(1, 4), J(1, 2);
  estgraph::estimation::central_difference_jacobian(x, steps, bearing, wrap, points, values, J);
  EXPECT_NEAR(J(0, 0), 0.0, 1e-8);
  EXPECT_NEAR(J(0, 1), -1.0, 1e-8);
  estgraph::estimation::central_difference_jacobian(x, steps, bearing,
                                                    estgraph::estimation::NoNormalization{}, points,
                                                    values, J);
  EXPECT_GT(std::abs(J(0, 1)), 1e5);  // the unwrapped difference jumps by 2π
}
