// estimation::ParameterInformation / parameter_bound / solve_information on hand-made
// information matrices: full rank (covariance = I⁻¹, standard errors, condition number of the
// Jacobi-scaled I, invariance to the parameters' units), rank deficient (the unobservable
// combination named by its dominant parameters, infinite instead of NaN bounds, the restricted
// step), untouched parameters, and bad input.
#include <gtest/gtest.h>

#include "../support/exception_message.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <cmath>
#include <cstdio>

#include "estgraph/error.hpp"
#include "estgraph/estimation/parameter_information.hpp"

using estgraph::estimation::ParameterInformation;
using estgraph::estimation::parameter_bound;
using estgraph::estimation::solve_information;

namespace {

const std::vector<std::string> kNames = {"b_a_x[m/s^2]", "b_g_y[rad/s]", "b_g_z[rad/s]"};

using test_support::message_of;

/// An SPD information whose parameters differ by orders of magnitude in scale.
Eigen::MatrixXd badly_scaled_information() {
  Eigen::Matrix3d correlation;
  correlation << 1.0, 0.6, -0.3, 0.6, 1.0, 0.2, -0.3, 0.2, 1.0;
  const Eigen::Vector3d scale(1e3, 1e7, 3e6);  // 1 / σ: m/s² and rad/s biases
  return scale.asDiagonal() * correlation * scale.asDiagonal();
}

}  // namespace

TEST(ParameterInformation, FullRankGivesTheInverseAndStandardErrors) {
  const Eigen::MatrixXd I = badly_scaled_information();
  const ParameterInformation analysis(I, kNames);
  EXPECT_EQ(analysis.rank(), 3);
  EXPECT_FALSE(analysis.rank_deficient());
  const auto& bound = analysis.bound();
  EXPECT_TRUE(bound.unobservable.empty());
  const Eigen::MatrixXd inverse = I.inverse();
  const double error = (bound.covariance - inverse).cwiseAbs().maxCoeff() / inverse.cwiseAbs().maxCoeff();
  EXPECT_LE(error, 1e-13);
  EXPECT_EQ((bound.covariance - bound.covariance.transpose()).norm(), 0.0);
  for (int i = 0; i < 3; ++i)
    EXPECT_NEAR(bound.standard_error(i), std::sqrt(inverse(i, i)), 1e-13 * std::sqrt(inverse(i, i)));
  EXPECT_EQ(bound.information, I);
  // κ of the scaled I is that of the correlation, not the 1e8 of the raw I.
  Eigen::Matrix3d correlation = I;
  const Eigen::Vector3d d = I.diagonal().cwiseSqrt();
  correlation = d.cwiseInverse().asDiagonal() * correlation * d.cwiseInverse().asDiagonal();
  const Eigen::Vector3d lambda = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(correlation).eigenvalues();
  EXPECT_NEAR(analysis.condition_number(), lambda(2) / lambda(0), 1e-12 * lambda(2) / lambda(0));
  std::printf("badly scaled I: raw condition %.2e, scaled condition %.3f, covariance error %.1e\n",
              Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(I).eigenvalues().maxCoeff() /
                  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(I).eigenvalues().minCoeff(),
              analysis.condition_number(), error);
  // The step I⁻¹ g.
  const Eigen::Vector3d truth(0.05, 5e-5, -2e-5);
  const Eigen::Vector3d g = I * truth;
  const auto step = solve_information(I, g, kNames);
  EXPECT_FALSE(step.rank_deficient);
  EXPECT_LE((step.step - truth).cwiseQuotient(truth).cwiseAbs().maxCoeff(), 1e-13);
  EXPECT_EQ(parameter_bound(I, kNames).standard_error, bound.standard_error);
}

TEST(ParameterInformation, NamesTheUnobservableCombination) {
  // Two rows of information: (1, 1, 1) and (0, 1, −2) ⇒ the null direction is (−3, 2, 1);
  // parameters 2 and 3 expressed in milli-units ⇒ Θ moving by (1, −2000/3, −1000/3) is not
  // seen.
  Eigen::MatrixXd J(2, 3);
  J << 1, 1, 1, 0, 1, -2;
  const Eigen::Vector3d unit(1.0, 1e-3, 1e-3);  // express parameters 2 and 3 in milli-units
  const Eigen::MatrixXd I = unit.asDiagonal() * J.transpose() * J * unit.asDiagonal();
  const ParameterInformation analysis(I, kNames);
  EXPECT_EQ(analysis.rank(), 2);
  EXPECT_TRUE(std::isinf(analysis.condition_number()));
  const auto& bound = analysis.bound();
  ASSERT_EQ(bound.unobservable.size(), 1u);
  std::printf("unobservable: \"%s\"\n", bound.unobservable[0].c_str());
  EXPECT_EQ(bound.unobservable[0], "b_a_x[m/s^2] - 667 b_g_y[rad/s] - 333 b_g_z[rad/s]");
  const Eigen::VectorXd direction = analysis.unobservable_directions()[0].direction;
  EXPECT_LE((I * direction).norm(), 1e-12 * I.norm() * direction.norm());
  EXPECT_EQ(bound.covariance.size(), 0);
  for (int i = 0; i < 3; ++i) {
    EXPECT_FALSE(std::isnan(bound.standard_error(i)));
    EXPECT_TRUE(std::isinf(bound.standard_error(i)));
  }
  // The restricted step solves I Δ = g for g in the range of I and does not move along the
  // unobservable direction (in the scaled metric).
  const Eigen::Vector3d g = I * Eigen::Vector3d(0.3, -40.0, 70.0);
  const auto step = solve_information(I, g, kNames);
  EXPECT_TRUE(step.rank_deficient);
  EXPECT_EQ(step.rank, 2);
  EXPECT_EQ(step.unobservable, bound.unobservable);
  EXPECT_LE((I * step.step - g).norm(), 1e-12 * g.norm());
  const Eigen::VectorXd D = analysis.scale();
  EXPECT_LE(std::abs((D.asDiagonal() * step.step).dot(D.asDiagonal() * direction)),
            1e-12 * (D.asDiagonal() * step.step).norm() * (D.asDiagonal() * direction).norm());
}

TEST(ParameterInformation, EstimableParametersKeepAFiniteBound) {
  // Parameters 0 and 1 enter only through their sum; parameter 2 is separate.
  Eigen::Matrix3d I;
  I << 4, 4, 0, 4, 4, 0, 0, 0, 9;
  const auto bound = parameter_bound(I, kNames);
  ASSERT_EQ(bound.unobservable.size(), 1u);
  const std::string& text = bound.unobservable[0];
  EXPECT_TRUE(text == "b_a_x[m/s^2] - b_g_y[rad/s]" || text == "b_g_y[rad/s] - b_a_x[m/s^2]") << text;
  EXPECT_TRUE(std::isinf(bound.standard_error(0)));
  EXPECT_TRUE(std::isinf(bound.standard_error(1)));
  EXPECT_NEAR(bound.standard_error(2), 1.0 / 3.0, 1e-15);
}

TEST(ParameterInformation, UntouchedParameterIsListedOnItsOwn) {
  const Eigen::Matrix3d I = Eigen::Vector3d(2.0, 0.0, 3.0).asDiagonal();
  const ParameterInformation analysis(I, kNames);
  EXPECT_EQ(analysis.rank(), 2);
  EXPECT_EQ(analysis.touched(), (std::vector<int>{0, 2}));
  EXPECT_TRUE(std::isinf(analysis.condition_number()));
  const auto& bound = analysis.bound();
  EXPECT_EQ(bound.unobservable, (std::vector<std::string>{"b_g_y[rad/s]"}));
  EXPECT_NEAR(bound.standard_error(0), std::sqrt(0.5), 1e-15);
  EXPECT_TRUE(std::isinf(bound.standard_error(1)));
  EXPECT_NEAR(bound.standard_error(2), std::sqrt(1.0 / 3.0), 1e-15);
  const auto step = solve_information(I, Eigen::Vector3d(1.0, 5.0, 3.0));
  EXPECT_LE((step.step - Eigen::Vector3d(0.5, 0.0, 1.0)).norm(), 1e-15);
  EXPECT_EQ(step.step(1), 0.0);
  EXPECT_EQ(step.unobservable, (std::vector<std::string>{"theta_1"}));  // default names
}

TEST(ParameterInformation, RankToleranceDecides) {
  // Eigenvalues of the scaled matrix 1 ± 0.999999999 ⇒ relative 5e-10.
  Eigen::Matrix2d I;
  I << 1.0, 1.0 - 1e-9, 1.0 - 1e-9, 1.0;
  EXPECT_FALSE(ParameterInformation(I, {}, 1e-10).rank_deficient());
  EXPECT_TRUE(ParameterInformation(I, {}, 1e-9).rank_deficient());
  EXPECT_EQ(ParameterInformation(Eigen::MatrixXd(0, 0)).rank(), 0);
  EXPECT_EQ(ParameterInformation(Eigen::MatrixXd(0, 0)).condition_number(), 1.0);
}

TEST(ParameterInformation, BadInput) {
  const std::string negative = message_of<estgraph::NumericalError>([] {
    Eigen::Matrix2d I;
    I << 1, 2, 2, 1;  // eigenvalues 3, −1
    ParameterInformation(I, {"a", "b"});
  });
  std::printf("indefinite: %s\n", negative.c_str());
  EXPECT_NE(negative.find("not positive semi-definite"), std::string::npos) << negative;
  const std::string asymmetric = message_of<estgraph::ConfigError>([] {
    Eigen::Matrix2d I;
    I << 1, 0.5, 0.4, 1;
    ParameterInformation analysis(I);
  });
  EXPECT_NE(asymmetric.find("not symmetric"), std::string::npos) << asymmetric;
  const std::string nan = message_of<estgraph::NumericalError>([] {
    Eigen::Matrix2d I = Eigen::Matrix2d::Identity();
    I(1, 0) = I(0, 1) = NAN;
    ParameterInformation analysis(I, {"a", "b"});
  });
  EXPECT_NE(nan.find("non-finite entry"), std::string::npos) << nan;
  EXPECT_NE(nan.find("parameters b and a"), std::string::npos) << nan;
  const std::string names = message_of<estgraph::ConfigError>(
      [] { ParameterInformation analysis(Eigen::Matrix2d::Identity(), {"a"}); });
  EXPECT_NE(names.find("1 parameter names for a 2 x 2"), std::string::npos) << names;
  const std::string negative_diagonal = message_of<estgraph::NumericalError>(
      [] { ParameterInformation analysis(Eigen::Vector2d(1, -1).asDiagonal().toDenseMatrix(), {"a", "b"}); });
  EXPECT_NE(negative_diagonal.find("information of b is negative"), std::string::npos) << negative_diagonal;
  const std::string score = message_of<estgraph::ConfigError>(
      [] { solve_information(Eigen::Matrix2d::Identity(), Eigen::Vector3d::Zero()); });
  EXPECT_NE(score.find("score has size 3, expected 2"), std::string::npos) << score;
}
