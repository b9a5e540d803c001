// estimation::InnovationSensitivity (Gupta & Mehra 1974) on linear-Gaussian models with an
// input offset, x_t = A x_{t−1} + u + B Θ + w_t (B = −C), p = 2 and 3, varying measurement
// sets and empty epochs. For such a model ℓ(Θ) is exactly quadratic, so
//   score g        = central finite difference of the Kalman log-likelihood (exact up to
//                    round-off whatever the step) and = Mᵀ Σ_Y⁻¹ (Y − μ_Y(Θ)) of the stacked
//                    Gaussian Y ~ N(μ_Y(0) + M Θ, Σ_Y) (reference_solutions, no recursion);
//   information I  = − finite-difference Hessian of ℓ, = Mᵀ Σ_Y⁻¹ M, independent of Θ;
//   one step Θ + I⁻¹ g = the closed-form maximum (generalised least squares on the stack);
//   EKF and UKF (recorded P_xy, H_t = P_xyᵀ P⁻¹) give the Kalman filter's g and I.
// Also: the filters record P_xy only when asked, and recording changes nothing else; error
// messages. The figures are printed for the closing note (reached: about 1e-15 against the
// finite differences, 1e-13 against the stacked Gaussian; asserted 1e-10, the issue asks 1e-6).
#include <gtest/gtest.h>

#include "../support/exception_message.hpp"

#include <Eigen/Cholesky>
#include <Eigen/QR>
#include <cstdio>

#include "../../plugins/filter/ekf/extended_kalman_filter.hpp"
#include "../../plugins/filter/ukf/unscented_kalman_filter.hpp"
#include "estgraph/estimation/innovation_sensitivity.hpp"
#include "estgraph/estimation/parameter_information.hpp"
#include "linear_gaussian_fixture.hpp"

using estgraph::FilterResult;
using estgraph::Value;
using estgraph::estimation::InnovationSensitivity;

namespace {

constexpr int kEpochs = 120;

/// A model of the fixture with its own B (n x p) and true Θ; measured rows cycle through
/// [all], [0], [], [2, 1], [all], [] (m_t = 3, 1, 0, 2, 3, 0).
struct OffsetCase {
  std::string label;
  Eigen::MatrixXd B;
  Eigen::VectorXd theta;
  std::vector<std::string> names;
};

OffsetCase acceleration_case() {  // p = 2: an unknown constant acceleration (the fixture's)
  return {"p=2 acceleration", fixture::B(), fixture::theta(), {"a_x[m/s^2]", "a_y[m/s^2]"}};
}
OffsetCase drift_case() {  // p = 3: plus a constant position drift on p_x
  Eigen::MatrixXd B(4, 3);
  B << fixture::B(), Eigen::Vector4d(fixture::dt, 0.0, 0.0, 0.0);
  return {"p=3 acceleration + drift", B, Eigen::Vector3d(0.3, -0.2, 0.15),
          {"a_x[m/s^2]", "a_y[m/s^2]", "d_x[m/s]"}};
}
OffsetCase sum_case() {  // p = 2, both entering only through their sum a + b
  Eigen::MatrixXd B(4, 2);
  B << fixture::B().col(0), fixture::B().col(0);
  return {"p=2 sum only", B, Eigen::Vector2d(0.2, 0.1), {"a[m/s^2]", "b[m/s^2]"}};
}

Value names_value(const std::vector<std::string>& names) {
  Value::List list;
  for (const auto& name : names) list.push_back(Value::string(name));
  return Value::list(list);
}

std::map<std::string, Value> overrides(const OffsetCase& c) {
  using test_support::matrix;
  using test_support::vector;
  return {{"B", matrix(c.B)},
          {"theta", vector(c.theta)},
          {"parameter_names", names_value(c.names)},
          {"observed_rows",
           Value::list({Value::list({Value::integer(0), Value::integer(1), Value::integer(2)}),
                        Value::list({Value::integer(0)}), Value::list({}),
                        Value::list({Value::integer(2), Value::integer(1)}),
                        Value::list({Value::integer(0), Value::integer(1), Value::integer(2)}),
                        Value::list({})})}};
}

estgraph::Parameters with_defaults(const estgraph::PluginManifest& manifest,
                                   const std::map<std::string, Value>& given, const char* node) {
  return test_support::make_parameters(manifest, given, node);
}

/// The stacked Gaussian of the measurements: Y ~ N(μ_0 + M Θ, Σ_Y), whitened by Σ_Y = L Lᵀ.
struct StackedReference {
  Eigen::MatrixXd M_white;  ///< L⁻¹ M
  Eigen::VectorXd r0_white; ///< L⁻¹ (Y − μ_0)
  Eigen::VectorXd score(const Eigen::VectorXd& theta) const {
    return M_white.transpose() * (r0_white - M_white * theta);
  }
  Eigen::MatrixXd information() const { return M_white.transpose() * M_white; }
  /// argmax ℓ = argmin ‖L⁻¹(Y − μ_0) − L⁻¹ M Θ‖² (full rank only).
  Eigen::VectorXd maximum() const { return M_white.colPivHouseholderQr().solve(r0_white); }
};

class Problem {
 public:
  explicit Problem(const OffsetCase& c, int T = kEpochs, std::uint64_t seed = 2024) : case_(c) {
    model = fixture::simulate_and_bind(T, seed, overrides(c));
    context.reporter = &reporter;
    context.node = "test";
  }
  int p() const { return static_cast<int>(case_.B.cols()); }

  double log_likelihood(const Eigen::VectorXd& theta) {
    model->set_parameters(theta);
    FilterResult result;
    kalman.run(*model, context, result);
    return result.log_likelihood;
  }
  /// Runs `filter` at Θ with P_xy recorded and the recursion on its result.
  const InnovationSensitivity& sensitivity(estgraph::Filter& filter, const Eigen::VectorXd& theta) {
    model->set_parameters(theta);
    filtered.record_measurement_cross_covariance = true;
    filter.run(*model, context, filtered);
    recursion.compute(*model, filtered);
    return recursion;
  }
  const InnovationSensitivity& kalman_sensitivity(const Eigen::VectorXd& theta) {
    return sensitivity(kalman, theta);
  }

  /// g by central differences of ℓ: exact for a quadratic, whatever h (round-off ε|ℓ|/h).
  Eigen::VectorXd difference_score(const Eigen::VectorXd& theta, double h) {
    Eigen::VectorXd g(p());
    for (int i = 0; i < p(); ++i) {
      Eigen::VectorXd plus = theta, minus = theta;
      plus(i) += h;
      minus(i) -= h;
      g(i) = (log_likelihood(plus) - log_likelihood(minus)) / (2.0 * h);
    }
    return g;
  }
  /// −∂²ℓ/∂Θ² by central differences (four points per entry; exact for a quadratic).
  Eigen::MatrixXd difference_information(const Eigen::VectorXd& theta, double h) {
    Eigen::MatrixXd I(p(), p());
    for (int i = 0; i < p(); ++i)
      for (int j = 0; j < p(); ++j) {
        auto at = [&](double si, double sj) {
          Eigen::VectorXd x = theta;
          x(i) += si * h;
          x(j) += sj * h;
          return log_likelihood(x);
        };
        I(i, j) = -(at(1, 1) - at(1, -1) - at(-1, 1) + at(-1, -1)) / (4.0 * h * h);
      }
    return I;
  }

  StackedReference stacked() const {
    const auto& data = model->data();
    const Eigen::VectorXd zero = Eigen::VectorXd::Zero(p());
    auto problem = [&](const Eigen::VectorXd& theta) {
      return reference::problem_from_data(fixture::A(), case_.B, theta, fixture::u(), fixture::Q(),
                                          fixture::H(), fixture::R(), fixture::x0(), fixture::P0(),
                                          data);
    };
    Eigen::VectorXd Y, mu0, mu;
    Eigen::MatrixXd Sigma, unused;
    reference::stacked_measurement_moments(problem(zero), Y, mu0, Sigma);
    Eigen::MatrixXd M(Y.size(), p());
    for (int i = 0; i < p(); ++i) {
      Eigen::VectorXd y_unused;
      reference::stacked_measurement_moments(problem(Eigen::VectorXd::Unit(p(), i)), y_unused, mu,
                                             unused);
      M.col(i) = mu - mu0;  // μ_Y is affine in Θ
    }
    Eigen::LLT<Eigen::MatrixXd> llt(Sigma);
    EXPECT_EQ(llt.info(), Eigen::Success);
    StackedReference out;
    out.M_white = llt.matrixL().solve(M);
    out.r0_white = llt.matrixL().solve(Y - mu0);
    return out;
  }

  OffsetCase case_;
  std::shared_ptr<estgraph::plugins::LinearGaussianModel> model;
  estgraph::NullReporter reporter;
  estgraph::RunContext context;
  estgraph::plugins::KalmanFilter kalman{estgraph::Parameters("kf", {})};
  FilterResult filtered;
  InnovationSensitivity recursion;
};

double relative(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return (a - b).cwiseAbs().maxCoeff() / b.cwiseAbs().maxCoeff();
}

/// A start well away from the maximum, so that the score is large.
Eigen::VectorXd away(const OffsetCase& c) {
  Eigen::VectorXd theta = c.theta;
  for (Eigen::Index i = 0; i < theta.size(); ++i) theta(i) += (i % 2 == 0 ? 0.8 : -1.1) * (1 + i);
  return theta;
}

/// The same model without its LinearDynamics (and without LinearMeasurement).
class WithoutLinearDynamics final : public estgraph::Model {
 public:
  explicit WithoutLinearDynamics(const estgraph::Model& inner) : inner_(inner) {}
  void bind(estgraph::DataSetPtr) override {}
  const estgraph::DataSet& data() const override { return inner_.data(); }
  int state_dimension() const override { return inner_.state_dimension(); }
  int parameter_dimension() const override { return inner_.parameter_dimension(); }
  Eigen::VectorXd parameters() const override { return inner_.parameters(); }
  int epoch_count() const override { return inner_.epoch_count(); }
  double epoch_time(int t) const override { return inner_.epoch_time(t); }
  const Eigen::VectorXd& initial_mean() const override { return inner_.initial_mean(); }
  const Eigen::MatrixXd& initial_covariance() const override { return inner_.initial_covariance(); }
  void propagate(int t, const Eigen::Ref<const Eigen::MatrixXd>& x,
                 Eigen::Ref<Eigen::MatrixXd> next) const override {
    inner_.propagate(t, x, next);
  }
  const Eigen::MatrixXd& process_noise(int t) const override { return inner_.process_noise(t); }
  int measurement_dimension(int t) const override { return inner_.measurement_dimension(t); }
  const Eigen::VectorXd& measurement(int t) const override { return inner_.measurement(t); }
  void measure(int t, const Eigen::Ref<const Eigen::MatrixXd>& x,
               Eigen::Ref<Eigen::MatrixXd> y) const override {
    inner_.measure(t, x, y);
  }
  const Eigen::MatrixXd& measurement_noise(int t) const override {
    return inner_.measurement_noise(t);
  }
  const estgraph::Jacobians* jacobians() const override { return inner_.jacobians(); }

 private:
  const estgraph::Model& inner_;
};

using test_support::message_of;

}  // namespace

TEST(InnovationSensitivity, FixtureHasEmptyAndPartialEpochs) {
  Problem problem(drift_case());
  int empty = 0, partial = 0;
  for (int t = 1; t <= problem.model->epoch_count(); ++t) {
    empty += problem.model->measurement_dimension(t) == 0;
    partial += problem.model->measurement_dimension(t) == 1 || problem.model->measurement_dimension(t) == 2;
  }
  EXPECT_EQ(empty, kEpochs / 3);
  EXPECT_EQ(partial, kEpochs / 3);
  const auto& s = problem.kalman_sensitivity(problem.case_.theta);
  for (int t = 0; t <= s.epoch_count(); ++t)
    if (t == 0 || problem.model->measurement_dimension(t) == 0) {
      EXPECT_EQ(s.epoch_information()[static_cast<size_t>(t)].norm(), 0.0) << t;
      EXPECT_EQ(s.innovation_jacobian()[static_cast<size_t>(t)].rows(), 0) << t;
    }
}

TEST(InnovationSensitivity, ScoreEqualsFiniteDifferenceOfKalmanLogLikelihood) {
  std::printf("score vs central difference of the KF log-likelihood and vs the stacked Gaussian:\n");
  for (const OffsetCase& c : {acceleration_case(), drift_case()}) {
    Problem problem(c);
    const Eigen::VectorXd theta = away(c);
    const Eigen::VectorXd g = problem.kalman_sensitivity(theta).score();
    const double ell = problem.kalman_sensitivity(theta).log_likelihood();
    EXPECT_EQ(ell, problem.log_likelihood(theta));
    const Eigen::VectorXd fd = problem.difference_score(theta, 0.5);
    const Eigen::VectorXd stacked = problem.stacked().score(theta);
    const double vs_fd = relative(g, fd), vs_stacked = relative(g, stacked);
    std::printf("  %-26s |g| %.3e  vs FD (h=0.5) %.1e  vs stacked %.1e\n", c.label.c_str(),
                g.cwiseAbs().maxCoeff(), vs_fd, vs_stacked);
    EXPECT_LE(vs_fd, 1e-10) << c.label;
    EXPECT_LE(vs_stacked, 1e-10) << c.label;
  }
}

TEST(InnovationSensitivity, InformationEqualsMinusFiniteDifferenceHessian) {
  std::printf("information vs -(FD Hessian of the KF log-likelihood) and vs M' Sigma_Y^-1 M:\n");
  for (const OffsetCase& c : {acceleration_case(), drift_case()}) {
    Problem problem(c);
    const Eigen::VectorXd theta = away(c);
    const Eigen::MatrixXd I = problem.kalman_sensitivity(theta).information();
    EXPECT_EQ((I - I.transpose()).norm(), 0.0);
    const Eigen::MatrixXd fd = problem.difference_information(theta, 1.0);
    const Eigen::MatrixXd stacked = problem.stacked().information();
    // Linear model: I does not depend on Θ.
    const Eigen::MatrixXd at_truth = problem.kalman_sensitivity(c.theta).information();
    // The observability table: the per-epoch contributions sum to I.
    const auto& s = problem.kalman_sensitivity(theta);
    Eigen::MatrixXd sum = Eigen::MatrixXd::Zero(c.B.cols(), c.B.cols());
    for (const auto& I_t : s.epoch_information()) sum += I_t;
    const Eigen::MatrixXd halves = s.information_between(0, kEpochs / 2) +
                                   s.information_between(kEpochs / 2 + 1, kEpochs);
    std::printf("  %-26s max|I| %.3e  vs FD (h=1) %.1e  vs stacked %.1e  I(truth) vs I %.1e  "
                "sum I_t %.1e  halves %.1e\n",
                c.label.c_str(), I.cwiseAbs().maxCoeff(), relative(I, fd), relative(I, stacked),
                relative(at_truth, I), relative(sum, I), relative(halves, I));
    EXPECT_LE(relative(I, fd), 1e-10) << c.label;
    EXPECT_LE(relative(I, stacked), 1e-10) << c.label;
    EXPECT_LE(relative(at_truth, I), 1e-12) << c.label;
    EXPECT_LE(relative(sum, I), 1e-14) << c.label;
    EXPECT_LE(relative(halves, I), 1e-14) << c.label;
  }
}

TEST(InnovationSensitivity, ExtendedAndUnscentedFiltersGiveTheKalmanScoreAndInformation) {
  struct FilterCase {
    std::string label;
    std::unique_ptr<estgraph::Filter> filter;
    double tolerance;
  };
  std::vector<FilterCase> cases;
  using estgraph::plugins::ExtendedKalmanFilter;
  using estgraph::plugins::UnscentedKalmanFilter;
  for (const char* jacobians : {"auto", "numerical"})
    cases.push_back({std::string("ekf jacobians ") + jacobians,
                     std::make_unique<ExtendedKalmanFilter>(with_defaults(
                         ExtendedKalmanFilter::manifest(),
                         {{"jacobians", Value::string(jacobians)}}, "ekf")),
                     1e-8});
  const std::vector<std::pair<std::string, std::map<std::string, Value>>> rules = {
      {"scaled alpha=1", {{"alpha", Value::real(1.0)}}},
      {"scaled alpha=0.1", {{"alpha", Value::real(0.1)}}},
      {"julier kappa=0", {{"sigma_points", Value::string("julier")}}},
      {"cubature", {{"sigma_points", Value::string("cubature")}}},
      {"scaled alpha=1e-3 (default)", {}}};
  for (const auto& rule : rules)
    for (const char* prediction : {"on", "off"}) {
      auto params = rule.second;
      params["linear_prediction"] = Value::string(prediction);
      cases.push_back({"ukf " + rule.first + ", linear_prediction " + prediction,
                       std::make_unique<UnscentedKalmanFilter>(
                           with_defaults(UnscentedKalmanFilter::manifest(), params, "ukf")),
                       1e-8});
    }
  std::printf("EKF / UKF (recorded P_xy) vs KF: relative difference of score and information:\n");
  for (const OffsetCase& c : {acceleration_case(), drift_case()}) {
    Problem problem(c);
    const Eigen::VectorXd theta = away(c);
    const Eigen::VectorXd g = problem.kalman_sensitivity(theta).score();
    const Eigen::MatrixXd I = problem.kalman_sensitivity(theta).information();
    for (auto& fc : cases) {
      const auto& s = problem.sensitivity(*fc.filter, theta);
      const double dg = relative(s.score(), g), dI = relative(s.information(), I);
      std::printf("  %-26s %-44s g %.1e  I %.1e\n", c.label.c_str(), fc.label.c_str(), dg, dI);
      EXPECT_LE(std::max(dg, dI), fc.tolerance) << c.label << " " << fc.label;
    }
  }
}

TEST(InnovationSensitivity, OneScoringStepReachesTheClosedFormMaximum) {
  std::printf("one step theta + I^-1 g vs the stacked least-squares maximum:\n");
  for (const OffsetCase& c : {acceleration_case(), drift_case()}) {
    Problem problem(c);
    const Eigen::VectorXd maximum = problem.stacked().maximum();
    const Eigen::VectorXd zero = Eigen::VectorXd::Zero(c.B.cols());
    for (const Eigen::VectorXd& start :
         {zero, c.theta, away(c), Eigen::VectorXd(10.0 * c.theta), Eigen::VectorXd(-30.0 * away(c))}) {
      const auto& s = problem.kalman_sensitivity(start);
      const auto step = estgraph::estimation::solve_information(s.information(), s.score(), c.names);
      EXPECT_FALSE(step.rank_deficient);
      const Eigen::VectorXd reached = start + step.step;
      const double error = relative(reached, maximum);
      std::printf("  %-26s from [%s] -> error %.1e (kappa %.2f)\n", c.label.c_str(),
                  [&] {
                    std::string text;
                    for (Eigen::Index i = 0; i < start.size(); ++i)
                      text += (i ? " " : "") + std::to_string(start(i)).substr(0, 6);
                    return text;
                  }().c_str(),
                  error, step.condition_number);
      EXPECT_LE(error, 1e-8) << c.label;
      // At the maximum the score vanishes (relative to the score at the start).
      const double g_after = problem.kalman_sensitivity(reached).score().cwiseAbs().maxCoeff();
      const double g_before = problem.kalman_sensitivity(start).score().cwiseAbs().maxCoeff();
      if (g_before > 1.0) {
        EXPECT_LE(g_after / g_before, 1e-8) << c.label;
      }
    }
  }
}

TEST(InnovationSensitivity, ParametersEnteringOnlyThroughTheirSum) {
  Problem problem(sum_case());
  const auto& s = problem.kalman_sensitivity(Eigen::Vector2d(1.0, -2.0));
  const estgraph::estimation::ParameterInformation analysis(s.information(), sum_case().names);
  EXPECT_EQ(analysis.rank(), 1);
  const auto& bound = analysis.bound();
  ASSERT_EQ(bound.unobservable.size(), 1u);
  std::printf("sum-only model: unobservable \"%s\", scaled eigenvalue %.1e, condition %g\n",
              bound.unobservable[0].c_str(),
              analysis.unobservable_directions()[0].scaled_eigenvalue, analysis.condition_number());
  const std::string& text = bound.unobservable[0];
  EXPECT_TRUE(text == "a[m/s^2] - b[m/s^2]" || text == "b[m/s^2] - a[m/s^2]") << text;
  EXPECT_TRUE(bound.covariance.size() == 0);
  for (Eigen::Index i = 0; i < 2; ++i) {
    EXPECT_FALSE(std::isnan(bound.standard_error(i)));
    EXPECT_TRUE(std::isinf(bound.standard_error(i)));
  }
  // The restricted step moves a and b equally and reaches the maximum of a + b: the one-
  // parameter model with B = b has its maximum at ŝ = a + b.
  OffsetCase single{"p=1", fixture::B().col(0), Eigen::VectorXd::Constant(1, 0.3), {"s[m/s^2]"}};
  Problem one(single);
  const double s_hat = one.stacked().maximum()(0);
  const Eigen::VectorXd start(Eigen::Vector2d(1.0, -2.0));
  const auto step = estgraph::estimation::solve_information(s.information(), s.score(), sum_case().names);
  EXPECT_TRUE(step.rank_deficient);
  EXPECT_EQ(step.unobservable, bound.unobservable);
  EXPECT_NEAR(step.step(0), step.step(1), 1e-12 * std::abs(step.step(0)));
  const Eigen::VectorXd reached = start + step.step;
  std::printf("  step to a + b = %.12f, one-parameter maximum %.12f\n", reached.sum(), s_hat);
  EXPECT_NEAR(reached.sum(), s_hat, 1e-8 * std::abs(s_hat));
}

TEST(InnovationSensitivity, RecordingIsOffByDefaultAndChangesNothingElse) {
  Problem problem(drift_case());
  const estgraph::LinearMeasurement& linear = *problem.model->linear_measurement();
  using estgraph::plugins::ExtendedKalmanFilter;
  using estgraph::plugins::UnscentedKalmanFilter;
  std::vector<std::unique_ptr<estgraph::Filter>> filters;
  filters.push_back(std::make_unique<estgraph::plugins::KalmanFilter>(estgraph::Parameters("kf", {})));
  filters.push_back(std::make_unique<ExtendedKalmanFilter>(
      with_defaults(ExtendedKalmanFilter::manifest(), {}, "ekf")));
  filters.push_back(std::make_unique<UnscentedKalmanFilter>(
      with_defaults(UnscentedKalmanFilter::manifest(), {{"alpha", Value::real(1.0)}}, "ukf")));
  for (auto& filter : filters) {
    FilterResult off, on;
    filter->run(*problem.model, problem.context, off);
    EXPECT_TRUE(off.measurement_cross_covariance.empty());
    on.record_measurement_cross_covariance = true;
    filter->run(*problem.model, problem.context, on);
    ASSERT_EQ(on.measurement_cross_covariance.size(), off.filtered_mean.size());
    EXPECT_EQ(on.log_likelihood, off.log_likelihood);
    for (size_t t = 0; t < off.filtered_mean.size(); ++t) {
      EXPECT_EQ(on.filtered_mean[t], off.filtered_mean[t]);
      EXPECT_EQ(on.filtered_covariance[t], off.filtered_covariance[t]);
      EXPECT_EQ(on.innovation[t], off.innovation[t]);
      const auto P_xy = on.measurement_cross_covariance[t];
      const int m = t == 0 ? 0 : problem.model->measurement_dimension(static_cast<int>(t));
      ASSERT_EQ(P_xy.rows(), problem.model->state_dimension());
      ASSERT_EQ(P_xy.cols(), m);
      if (m == 0) continue;
      const Eigen::MatrixXd exact =
          on.predicted_covariance[t] * linear.measurement_matrix(static_cast<int>(t)).transpose();
      EXPECT_LE(relative(P_xy, exact), 1e-9) << t;
    }
    // Switching it off again empties it.
    on.record_measurement_cross_covariance = false;
    filter->run(*problem.model, problem.context, on);
    EXPECT_TRUE(on.measurement_cross_covariance.empty());
  }
}

TEST(InnovationSensitivity, Errors) {
  Problem problem(acceleration_case());
  FilterResult plain;
  problem.kalman.run(*problem.model, problem.context, plain);
  InnovationSensitivity s;
  const std::string no_record = message_of<estgraph::ConfigError>([&] { s.compute(*problem.model, plain); });
  std::printf("no P_xy: %s\n", no_record.c_str());
  EXPECT_NE(no_record.find("innovation sensitivity: "), std::string::npos) << no_record;
  EXPECT_NE(no_record.find("record_measurement_cross_covariance = true"), std::string::npos) << no_record;

  // A model without LinearDynamics (the EKF runs on it with the analytic Jacobians).
  WithoutLinearDynamics hidden(*problem.model);
  FilterResult recorded;
  recorded.record_measurement_cross_covariance = true;
  estgraph::plugins::ExtendedKalmanFilter ekf(
      with_defaults(estgraph::plugins::ExtendedKalmanFilter::manifest(), {}, "ekf"));
  ekf.run(hidden, problem.context, recorded);
  const std::string capability =
      message_of<estgraph::CapabilityError>([&] { s.compute(hidden, recorded); });
  std::printf("no LinearDynamics: %s\n", capability.c_str());
  EXPECT_NE(capability.find("LinearDynamics"), std::string::npos) << capability;

  // Indefinite S_t and P_{t|t-1} at epoch 7 (m_7 = 3).
  ASSERT_EQ(problem.model->measurement_dimension(7), 3);
  FilterResult broken = recorded;
  broken.innovation_covariance[7] *= -1.0;
  const std::string indefinite_S =
      message_of<estgraph::NumericalError>([&] { s.compute(*problem.model, broken); });
  std::printf("indefinite S: %s\n", indefinite_S.c_str());
  EXPECT_NE(indefinite_S.find("innovation sensitivity: innovation covariance S_t at epoch 7 is "
                              "not positive definite (smallest eigenvalue -"),
            std::string::npos)
      << indefinite_S;
  broken = recorded;
  broken.predicted_covariance[4](0, 0) = -1.0;
  const std::string indefinite_P =
      message_of<estgraph::NumericalError>([&] { s.compute(*problem.model, broken); });
  std::printf("indefinite P: %s\n", indefinite_P.c_str());
  EXPECT_NE(indefinite_P.find("predicted covariance P_{t|t-1} at epoch 4 is not positive definite"),
            std::string::npos)
      << indefinite_P;

  // A result of another binding (different T), and a P_xy of the wrong shape.
  Problem shorter(acceleration_case(), kEpochs / 2);
  const std::string epochs =
      message_of<estgraph::ConfigError>([&] { s.compute(*shorter.model, recorded); });
  std::printf("wrong epochs: %s\n", epochs.c_str());
  EXPECT_NE(epochs.find("epochs"), std::string::npos) << epochs;
  broken = recorded;
  broken.measurement_cross_covariance.resize_each(
      broken.measurement_cross_covariance.size(), [](std::size_t) { return 4; },
      [&](std::size_t t) { return t == 7 ? 2 : recorded.measurement_cross_covariance[t].cols(); });
  const std::string shape = message_of<estgraph::ConfigError>([&] { s.compute(*problem.model, broken); });
  std::printf("wrong P_xy shape: %s\n", shape.c_str());
  EXPECT_NE(shape.find("at epoch 7 the measurement cross-covariance P_xy,t is 4 x 2, expected 4 x 3"),
            std::string::npos)
      << shape;
  // After the failures the same object still computes the right thing.
  s.compute(*problem.model, recorded);
  EXPECT_LE(relative(s.information(), problem.kalman_sensitivity(problem.model->parameters()).information()),
            1e-12);
}

TEST(InnovationSensitivity, StateUnitsDoNotMatter) {
  // The same model with its states in wildly different units, x' = T x with T = diag(1e-7,
  // 1e3, 1, 1e-3) (variances from 1e-14 to 1e6: cond(P_{t|t-1}) about 1e20), bound to the
  // same measurements: g and I are unchanged. Cholesky factorizations and triangular solves
  // are insensitive to such a diagonal scaling (what matters is the conditioning of the
  // correlation matrix), so no accuracy is lost to the units.
  const OffsetCase c = drift_case();
  Problem problem(c);
  const Eigen::VectorXd theta = away(c);
  const Eigen::VectorXd g = problem.kalman_sensitivity(theta).score();
  const Eigen::MatrixXd I = problem.kalman_sensitivity(theta).information();

  const Eigen::Vector4d scale(1e-7, 1e3, 1.0, 1e-3);
  const Eigen::MatrixXd T = scale.asDiagonal(), T_inverse = scale.cwiseInverse().asDiagonal();
  using test_support::matrix;
  using test_support::vector;
  auto values = overrides(c);
  values["A"] = matrix(T * fixture::A() * T_inverse);
  values["B"] = matrix(T * c.B);
  values["u"] = vector(T * fixture::u());
  values["Q"] = matrix(T * fixture::Q() * T);
  values["H"] = matrix(fixture::H() * T_inverse);
  values["x0"] = vector(T * fixture::x0());
  values["P0"] = matrix(T * fixture::P0() * T);
  auto scaled = fixture::make_model(values, "scaled");
  scaled->bind(std::const_pointer_cast<estgraph::DataSet>(
      std::shared_ptr<const estgraph::DataSet>(problem.model, &problem.model->data())));
  scaled->set_parameters(theta);

  std::printf("states in units diag(1e-7, 1e3, 1, 1e-3) vs the original units:\n");
  using estgraph::plugins::ExtendedKalmanFilter;
  using estgraph::plugins::UnscentedKalmanFilter;
  std::vector<std::pair<std::string, std::unique_ptr<estgraph::Filter>>> filters;
  filters.emplace_back("kf", std::make_unique<estgraph::plugins::KalmanFilter>(estgraph::Parameters("kf", {})));
  filters.emplace_back("ekf", std::make_unique<ExtendedKalmanFilter>(
                                  with_defaults(ExtendedKalmanFilter::manifest(), {}, "ekf")));
  filters.emplace_back("ukf cubature, linear_prediction off",
                       std::make_unique<UnscentedKalmanFilter>(with_defaults(
                           UnscentedKalmanFilter::manifest(),
                           {{"sigma_points", Value::string("cubature")},
                            {"linear_prediction", Value::string("off")}},
                           "ukf")));
  for (auto& [label, filter] : filters) {
    FilterResult result;
    result.record_measurement_cross_covariance = true;
    filter->run(*scaled, problem.context, result);
    InnovationSensitivity s;
    s.compute(*scaled, result);
    const double dg = relative(s.score(), g), dI = relative(s.information(), I);
    std::printf("  %-36s g %.1e  I %.1e\n", label.c_str(), dg, dI);
    EXPECT_LE(std::max(dg, dI), 1e-8) << label;
  }
}
