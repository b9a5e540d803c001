#include "unscented_rts_smoother.hpp"

#include "estgraph/error.hpp"

namespace estgraph::plugins {

namespace {

std::string prefix(const std::string& node) { return node_label("smoother.urts", node); }

}  // namespace

PluginManifest UnscentedRauchTungStriebelSmoother::manifest() {
  PluginManifest m;
  m.name = "smoother.urts";
  m.kind = PluginKind::Smoother;
  m.version = "1.0.0";
  m.description =
      "Unscented Rauch-Tung-Striebel smoother (Sarkka 2008); eqs. (17)-(18) for linear "
      "dynamics; smoothed means, covariances and lag-one cross-covariances";
  m.parameters
      .choice("sigma_points", "filter", {"filter", "scaled", "julier", "cubature"},
              "Sigma-point rule of the recomputed prediction: filter = the rule the filter "
              "recorded in its result (filter.ukf; for a filter without sigma points, such as "
              "filter.ekf, the scaled rule with alpha 1e-3, beta 2, kappa 0), so the smoother "
              "reproduces the filter's predictions; or an explicit rule: scaled (alpha, beta, "
              "kappa), julier (kappa) or cubature")
      .optional("alpha", ParameterType::Real, "",
                "scaled rule: spread of the sigma points (0 < alpha <= 1); default 1e-3. Only "
                "with an explicit sigma_points rule")
      .optional("beta", ParameterType::Real, "",
                "scaled rule: prior knowledge of the distribution; default 2 (a Gaussian). Only "
                "with an explicit sigma_points rule")
      .optional("kappa", ParameterType::Real, "",
                "scaled and julier rules: secondary scaling, n + kappa > 0; default 0. Only with "
                "an explicit sigma_points rule")
      .choice("linear_prediction", "auto", {"auto", "on", "off"},
              "For models with linear dynamics: auto/on smooth by eqs. (17)-(18) with the "
              "filter's predicted moments (exact for a linear model, nothing recomputed); off "
              "always recomputes the prediction with sigma points. on fails for models without "
              "linear dynamics")
      .choice("prediction", "recompute", {"recompute", "from_filter"},
              "Nonlinear dynamics: recompute = the prediction from the filtered moments by sigma "
              "points (Sarkka 2008; works on any filter's output); from_filter = use the "
              "filter's stored predicted moments and cross-covariance (identical numbers for a "
              "filter.ukf result with the same sigma-point rule, and half the cost)");
  return m;
}

UnscentedRauchTungStriebelSmoother::UnscentedRauchTungStriebelSmoother(const Parameters& params)
    : node_(params.node()) {
  const std::string& rule = params.string("sigma_points");
  rule_from_filter_ = rule == "filter";
  if (rule_from_filter_) {
    for (const char* name : {"alpha", "beta", "kappa"})
      if (params.has(name))
        params.fail(name, "applies to an explicit sigma-point rule, but sigma_points is 'filter' "
                          "(the filter's own rule and parameters); set sigma_points: scaled (or "
                          "julier) to override the filter's rule");
  } else {
    choice_.rule = estimation::parse_sigma_point_rule(rule);
    if (params.has("alpha")) choice_.parameters.alpha = params.real("alpha");
    if (params.has("beta")) choice_.parameters.beta = params.real("beta");
    if (params.has("kappa")) choice_.parameters.kappa = params.real("kappa");
    if (!(choice_.parameters.alpha > 0.0 && choice_.parameters.alpha <= 1.0))
      params.fail("alpha", "must be in (0, 1], got " + std::to_string(choice_.parameters.alpha));
  }
  const std::string& linear = params.string("linear_prediction");
  if (linear == "auto") linear_prediction_ = LinearPrediction::Auto;
  else if (linear == "on") linear_prediction_ = LinearPrediction::On;
  else if (linear == "off") linear_prediction_ = LinearPrediction::Off;
  else params.fail("linear_prediction", "expected auto, on or off, got '" + linear + "'");
  const std::string& prediction = params.string("prediction");
  if (prediction == "from_filter") prediction_from_filter_ = true;
  else if (prediction != "recompute")
    params.fail("prediction", "expected recompute or from_filter, got '" + prediction + "'");
}

void UnscentedRauchTungStriebelSmoother::run(const Model& model, const FilterResult& filtered,
                                             const RunContext&, SmootherResult& result) {
  const int n = model.state_dimension();
  const int T = model.epoch_count();
  const size_t count = static_cast<size_t>(T + 1);
  if (filtered.epoch_count() != T || filtered.filtered_covariance.size() != count)
    throw ConfigError(prefix(node_) + ": the filter result has " +
                      std::to_string(filtered.epoch_count()) + " epochs but the model has " +
                      std::to_string(T) + "; smooth the result of a pass over the same model");
  if (T >= 0 && (filtered.filtered_mean[0].size() != n || filtered.filtered_covariance[0].rows() != n))
    throw ConfigError(prefix(node_) + ": the filter result has state dimension " +
                      std::to_string(filtered.filtered_mean[0].size()) +
                      " but the model has " + std::to_string(n));

  // The filter's rule unless the node names one, so the recomputed predictions are the
  // filter's (a different α changes P_{t+1|t} and hence the gain J_t).
  const SigmaPointRuleChoice wanted =
      rule_from_filter_ ? filtered.sigma_points.value_or(SigmaPointRuleChoice{}) : choice_;
  if (set_.state_dimension() != n || set_.rule() != wanted.rule ||
      set_.parameters().alpha != wanted.parameters.alpha ||
      set_.parameters().beta != wanted.parameters.beta ||
      set_.parameters().kappa != wanted.parameters.kappa) {
    try {
      set_ = estimation::SigmaPointSet(wanted.rule, n, wanted.parameters);
    } catch (const ConfigError& error) {
      throw ConfigError(prefix(node_) + ": " + error.what());
    }
    prediction_.resize(set_);
  }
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

  if (linear != nullptr || prediction_from_filter_) {
    // Linear dynamics: eqs. (17)–(18) as written, J_l = P_{l|l} A_lᵀ P_{l+1|l}⁻¹ with the
    // filter's own predicted moments (every Gaussian filter computes them exactly for a
    // linear model, and stores C = P_{l|l} A_lᵀ as its cross-covariance). Likewise with
    // prediction: from_filter for nonlinear dynamics.
    try {
      backward_.run(filtered, result);
    } catch (const NumericalError& error) {
      throw NumericalError(prefix(node_) + ": " + error.what());
    }
    return;
  }

  // Nonlinear dynamics: the prediction of each step recomputed from the filtered moments by
  // the unscented transform (Särkkä 2008, eq. (7)), then the RTS form (eqs. (8)–(9)).
  predicted_mean_.resize(n);
  predicted_covariance_.resize(n, n);
  cross_covariance_.resize(n, n);
  lower_.resize(n, n);
  const auto predict = [&](int t) {
    const auto x = filtered.filtered_mean[static_cast<size_t>(t - 1)];
    const auto P = filtered.filtered_covariance[static_cast<size_t>(t - 1)];
    estimation::factor_lower_cholesky(P, lower_, "filtered covariance P_{t|t}", t - 1);
    prediction_.predict_unscented(model, t, x, lower_, predicted_mean_, predicted_covariance_,
                                  cross_covariance_);
    return estimation::PredictionView{predicted_mean_.data(), predicted_covariance_.data(),
                                      cross_covariance_.data()};
  };
  try {
    backward_.run(filtered, predict, result);
  } catch (const NumericalError& error) {
    throw NumericalError(prefix(node_) + ": " + error.what());
  }
}

}  // namespace estgraph::plugins
