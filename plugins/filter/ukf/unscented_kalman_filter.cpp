#include "unscented_kalman_filter.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <sstream>

#include "estgraph/error.hpp"
#include "estgraph/estimation/covariance.hpp"
#include "estgraph/estimation/gaussian.hpp"
#include "estgraph/estimation/lower_cholesky.hpp"
#include "estgraph/estimation/unscented_transform.hpp"

namespace estgraph::plugins {

namespace {

UnscentedKalmanFilter::LinearPrediction parse_linear_prediction(const Parameters& params) {
  const std::string& value = params.string("linear_prediction");
  if (value == "auto") return UnscentedKalmanFilter::LinearPrediction::Auto;
  if (value == "on") return UnscentedKalmanFilter::LinearPrediction::On;
  if (value == "off") return UnscentedKalmanFilter::LinearPrediction::Off;
  params.fail("linear_prediction", "expected auto, on or off, got '" + value + "'");
}

std::string prefix(const std::string& node) { return node_label("filter.ukf", node); }

}  // namespace

PluginManifest UnscentedKalmanFilter::manifest() {
  PluginManifest m;
  m.name = "filter.ukf";
  m.kind = PluginKind::Filter;
  m.version = "1.0.0";
  m.description =
      "Unscented Kalman filter, eqs. (8)-(16): scaled, Julier or cubature sigma points, "
      "additive noise, log-likelihood from the innovations";
  m.parameters
      .choice("sigma_points", "scaled", {"scaled", "julier", "cubature"},
              "Sigma-point rule: scaled (Van der Merwe 2004: alpha, beta, kappa; 2n+1 points), "
              "julier (Julier & Uhlmann 1997: kappa; 2n+1 points) or cubature (Arasaratnam & "
              "Haykin 2009; 2n points)")
      .real("alpha", 1e-3, "",
            "scaled rule: spread of the sigma points around the mean (0 < alpha <= 1). Below "
            "about 1e-2 the large negative central weight costs digits (about 1e-8 relative "
            "agreement with the exact Kalman filter at alpha = 1e-3 on linear models)",
            1e-8, 1.0)
      .real("beta", 2.0, "", "scaled rule: prior knowledge of the distribution (2 for a Gaussian)")
      .real("kappa", 0.0, "",
            "scaled and julier rules: secondary scaling; n + kappa must be > 0 (Julier's "
            "heuristic for Gaussians is kappa = 3 - n)")
      .choice("linear_prediction", "auto", {"auto", "on", "off"},
              "Prediction step for models that declare linear dynamics: auto/on use the exact "
              "x = A x + u - C theta, P = A P A' + Q (identical to the unscented transform of a "
              "linear map, cheaper); off always propagates sigma points. on fails for models "
              "without linear dynamics")
      .choice("repair", "none", {"none", "nearest_pd"},
              "What to do when a covariance is not positive definite: none = stop with an error "
              "naming the epoch and the smallest eigenvalue; nearest_pd = replace it by the "
              "nearest positive-definite matrix, count it (covariance_repairs) and warn")
      .real("repair_floor", 1e-12, "",
            "nearest_pd: eigenvalues are raised to at least repair_floor x the largest one",
            0.0, 1.0);
  return m;
}

UnscentedKalmanFilter::UnscentedKalmanFilter(const Parameters& params) : node_(params.node()) {
  rule_ = estimation::parse_sigma_point_rule(params.string("sigma_points"));
  rule_parameters_.alpha = params.real("alpha");
  rule_parameters_.beta = params.real("beta");
  rule_parameters_.kappa = params.real("kappa");
  if (!(rule_parameters_.alpha > 0.0)) params.fail("alpha", "must be > 0");
  linear_prediction_ = parse_linear_prediction(params);
  const std::string& repair = params.string("repair");
  repair_ = CovarianceRepair(repair == "nearest_pd" ? CovarianceRepair::Policy::NearestPositiveDefinite
                                                    : CovarianceRepair::Policy::None,
                             params.real("repair_floor"));
}

void UnscentedKalmanFilter::prepare(const Model& model, int max_measurements) {
  const int n = model.state_dimension();
  if (n < 1) throw ConfigError(prefix(node_) + ": the model has state dimension " +
                               std::to_string(n) + ", expected at least 1");
  if (set_.state_dimension() != n) {
    try {
      set_ = estimation::SigmaPointSet(rule_, n, rule_parameters_);
    } catch (const ConfigError& error) {
      throw ConfigError(prefix(node_) + ": " + error.what());
    }
    prediction_.resize(set_);
  }
  const int N = set_.point_count();
  sigma_.resize(n, N);
  measured_.resize(max_measurements, N);
  cross_.resize(n, max_measurements);
  whitened_innovation_.resize(max_measurements);
  predicted_measurement_.resize(max_measurements);
  state_lower_.resize(n, n);
  innovation_lower_.resize(max_measurements, max_measurements);
  difference_.resize(max_measurements, n);
}

void UnscentedKalmanFilter::factor_covariance(Eigen::Ref<Eigen::MatrixXd> P,
                                              Eigen::Ref<Eigen::MatrixXd> L, const char* what,
                                              int t, const CovarianceOrigin& origin) {
  if (estimation::try_lower_cholesky(P, L)) return;  // the hot path
  // Failure path (allocates): CholeskyFactorization names the epoch and smallest eigenvalue.
  estimation::CholeskyFactorization factorization;
  try {
    factorization.compute(P, what, t);
  } catch (const NumericalError& error) {
    repair_.repair(P, what, t, prefix(node_) + ": " + error.what() + explain_indefinite(origin));
    factorization.compute(P, what, t);
  }
  L = factorization.lower();  // borderline matrices the fast loop refused but LLT accepts
}

std::string UnscentedKalmanFilter::explain_indefinite(const CovarianceOrigin& origin) const {
  const auto definite = [](const Eigen::MatrixXd& M) {
    return Eigen::LLT<Eigen::MatrixXd>(M).info() == Eigen::Success;
  };
  // A negative central covariance weight (scaled rule, alpha² (n + kappa) < n) makes a
  // sigma-point covariance an indefinite combination: Σ W^(c) δδᵀ, and P_xy S⁻¹ P_xyᵀ in
  // eq. (16), can then exceed what they approximate on a strongly nonlinear function.
  std::string fix = "try repair: nearest_pd, or check the model's noise covariances";
  const double w0 = set_.center_covariance_weight();
  if (w0 < 0.0) {
    std::ostringstream text;
    text.precision(3);
    text << "the sigma-point rule's central covariance weight is " << w0
         << ", which can do this on a strongly nonlinear measurement: try alpha: 1, "
            "sigma_points: cubature, or repair: nearest_pd";
    fix = text.str();
  }
  if (origin.updated != nullptr && origin.update_epoch >= 1 && !definite(Eigen::Map<const Eigen::MatrixXd>(origin.updated, origin.updated_size, origin.updated_size)))
    return "; it lost definiteness in the measurement update of epoch " +
           std::to_string(origin.update_epoch) + " (P - P_xy S^-1 P_xy^T, eq. (16)); " + fix;
  if (origin.added_noise != nullptr) {
    if (!definite(*origin.added_noise))
      return "; the model's measurement noise covariance R_t is itself not positive definite";
    return "; its sigma-point part sum W_c (Y - y)(Y - y)^T is indefinite (eq. (14)); " + fix;
  }
  return "";
}

void UnscentedKalmanFilter::run(const Model& model, const RunContext& context,
                                FilterResult& result) {
  const int n = model.state_dimension();
  const int T = model.epoch_count();
  int max_measurements = 0;
  for (int t = 1; t <= T; ++t)
    max_measurements = std::max(max_measurements, model.measurement_dimension(t));
  prepare(model, max_measurements);

  const LinearDynamics* linear = nullptr;
  if (linear_prediction_ != LinearPrediction::Off) {
    linear = model.linear_dynamics();
    if (linear_prediction_ == LinearPrediction::On && linear == nullptr)
      throw CapabilityError(prefix(node_) +
                            ": linear_prediction: on needs a model with linear dynamics "
                            "(LinearDynamics capability), and this model does not provide it; "
                            "use linear_prediction: auto or off");
  }
  used_linear_prediction_ = linear != nullptr;
  theta_ = model.parameters();
  if (linear != nullptr)
    for (int t = 1; t <= T; ++t) estimation::check_linear_dynamics(model, *linear, t, theta_.size());

  result.start(model, "filter.ukf", node_);
  result.sigma_points = SigmaPointRuleChoice{rule_, rule_parameters_};
  repair_.begin_pass();
  int last_update = 0;  // the latest epoch with a measurement update (for error messages)

  for (int t = 1; t <= T; ++t) {
    result.time[t] = model.epoch_time(t);
    auto x_predicted = result.predicted_mean[t];
    auto P_predicted = result.predicted_covariance[t];

    // --- prediction, eqs. (8)–(11) ----------------------------------------------------------
    if (linear != nullptr) {
      prediction_.predict_linear(model, *linear, t, theta_, result.filtered_mean[t - 1],
                                 result.filtered_covariance[t - 1], x_predicted, P_predicted,
                                 result.cross_covariance[t]);
    } else {
      factor_covariance(result.filtered_covariance[t - 1], state_lower_,
                        "filtered covariance P_{t|t}", t - 1,
                        {last_update == t - 1 ? result.filtered_covariance[t - 1].data() : nullptr, n,
                         last_update});
      prediction_.predict_unscented(model, t, result.filtered_mean[t - 1], state_lower_,
                                    x_predicted, P_predicted, result.cross_covariance[t]);
    }

    auto x = result.filtered_mean[t];
    auto P = result.filtered_covariance[t];
    const int m = model.measurement_dimension(t);
    if (m == 0) {  // an epoch without measurements: prediction only
      x = x_predicted;
      P = P_predicted;
      continue;
    }
    const Eigen::VectorXd& y = model.measurement(t);
    const Eigen::MatrixXd& R = model.measurement_noise(t);
    if (y.size() != m || R.rows() != m || R.cols() != m)
      throw DataError(prefix(node_) + ": at epoch " + std::to_string(t) + " the model reports " +
                      std::to_string(m) + " measurements but y_t has size " +
                      std::to_string(y.size()) + " and R_t is " + std::to_string(R.rows()) +
                      " x " + std::to_string(R.cols()));

    // --- update, eqs. (12)–(16), sigma points redrawn from N(x_{t|t-1}, P_{t|t-1}) -----------
    factor_covariance(P_predicted, state_lower_, "predicted covariance P_{t|t-1}", t,
                      {linear != nullptr ? result.filtered_covariance[t - 1].data() : nullptr, n,
                       last_update});
    set_.generate(x_predicted, state_lower_, sigma_);
    auto Y = measured_.topRows(m);
    model.measure(t, sigma_, Y);  // eq. (12)
    auto y_predicted = predicted_measurement_.head(m);
    const auto normalize = [&model, t](Eigen::Ref<Eigen::MatrixXd> differences) {
      model.normalize_measurement_differences(t, differences);
    };
    estimation::center_sigma_points(set_, Y, y_predicted, normalize);  // eq. (13)
    auto S = result.innovation_covariance[t];
    estimation::unscented_covariance(set_, Y, S);  // eq. (14)
    S += R;
    auto P_xy = cross_.leftCols(m);
    estimation::unscented_cross_covariance_from_factor(set_, state_lower_, Y,
                                                       difference_.topRows(m), P_xy);
    if (result.record_measurement_cross_covariance)
      result.measurement_cross_covariance[t] = P_xy;

    auto innovation = result.innovation[t];
    innovation = y - y_predicted;
    normalize(innovation);
    if (!innovation.allFinite()) {
      Eigen::Index bad = 0;
      for (; bad < m; ++bad)
        if (!std::isfinite(innovation(bad))) break;
      std::ostringstream message;
      message << prefix(node_) << ": at epoch " << t << " measurement " << bad << " ";
      if (!std::isfinite(y(bad)))
        message << "is " << y(bad) << " in the data (a missing value must be left out of y_t)";
      else
        message << "is predicted as " << y_predicted(bad) << " (the state estimate is not finite)";
      if (std::isfinite(y(bad))) throw NumericalError(message.str());
      throw DataError(message.str());
    }

    auto L_S = innovation_lower_.topLeftCorner(m, m);
    factor_covariance(S, L_S, "innovation covariance S_t", t, {nullptr, 0, 0, &R});
    // Square-root form of eqs. (15)–(16): W = L_S⁻¹ P_XYᵀ, e = L_S⁻¹ ν,
    // x = x⁻ + Wᵀ e, P = P⁻ − Wᵀ W (exactly symmetric). Wᵀ = P_XY L_S⁻ᵀ is solved in place
    // of P_XY (n x m, no transpose), with the small-matrix kernels of covariance.hpp (Eigen's
    // blocked solves and GEMM spend their time packing at these sizes).
    auto W_transpose = P_xy;
    estimation::solve_lower_transpose_right_in_place(L_S, W_transpose);
    auto e = whitened_innovation_.head(m);
    e = innovation;
    estimation::solve_lower_in_place(L_S, e);
    estimation::multiply(W_transpose, e, x);
    x += x_predicted;
    estimation::multiply_transposed_lower(W_transpose, W_transpose, P);  // Wᵀ W, lower
    P.triangularView<Eigen::Lower>() = P_predicted - P;
    estimation::mirror_lower_triangle(P);
    last_update = t;
    const double log_determinant = estimation::cholesky_log_determinant(L_S);
    const double term = estimation::gaussian_log_density_from_whitened(m, log_determinant, e.squaredNorm());
    result.epoch_log_likelihood[static_cast<std::size_t>(t)] = term;
    result.log_likelihood += term;
  }
  if (repair_.repair_count() > 0) repair_.report(context, prefix(node_));
}

}  // namespace estgraph::plugins
