#include "augmented_state_learner.hpp"

#include <cmath>
#include <sstream>

#include "estgraph/error.hpp"
#include "estgraph/estimation/cramer_rao_bound.hpp"

#include "augmented_state_model.hpp"

namespace estgraph::plugins {

PluginManifest AugmentedStateLearner::manifest() {
  PluginManifest m;
  m.name = "learner.augmented_state";
  m.kind = PluginKind::Learner;
  m.version = "1.0.0";
  m.description =
      "Theta appended to the state with zero process noise, one filter (+ smoother) pass: the classical "
      "joint-state baseline; any filter, any model with parameters";
  m.parameters.optional("prior_sigma", ParameterType::Vector, "",
                        "Prior standard deviation of Theta around its starting value: one value for all "
                        "components or p values, in the parameters' units; default 10 |Theta_0| (1 where "
                        "Theta_0 = 0). Large = diffuse");
  estimation::LearnerControls defaults;
  defaults.max_iterations = 1;
  defaults.parameter_tolerance = 0.0;
  estimation::LearnerControls::declare(m.parameters, defaults);
  return m;
}

AugmentedStateLearner::AugmentedStateLearner(const Parameters& params)
    : node_(params.node()), controls_(estimation::LearnerControls::read(params)) {
  if (params.has("prior_sigma")) {
    prior_sigma_ = params.vector("prior_sigma");
    if (prior_sigma_.size() == 0 || !prior_sigma_.allFinite() || !(prior_sigma_.array() > 0.0).all())
      params.fail("prior_sigma", "every sigma must be finite and > 0");
  }
}

void AugmentedStateLearner::run(Model& model, Filter& filter, Smoother* smoother, const RunContext& context,
                                LearnerResult& result) {
  const std::string me = node_label("learner.augmented_state", context.node.empty() ? node_ : context.node);
  const Eigen::VectorXd theta0 = controls_.start(model, me);
  const int p = static_cast<int>(theta0.size());
  const int n = model.state_dimension();
  Eigen::VectorXd sigma(p);
  if (prior_sigma_.size() == 0) {
    for (int i = 0; i < p; ++i) sigma(i) = theta0(i) != 0.0 ? 10.0 * std::abs(theta0(i)) : 1.0;
  } else if (prior_sigma_.size() == 1) {
    sigma.setConstant(prior_sigma_(0));
  } else if (prior_sigma_.size() == p) {
    sigma = prior_sigma_;
  } else {
    throw ConfigError(me + ": prior_sigma has " + std::to_string(prior_sigma_.size()) +
                      " entries; expected 1 or p = " + std::to_string(p));
  }
  Relinearization* relinearization = controls_.relinearization(model, me);
  const Eigen::MatrixXd prior = sigma.array().square().matrix().asDiagonal();
  estimation::LearnerRecorder recorder(model, theta0, result);
  Eigen::VectorXd theta = theta0;
  Eigen::MatrixXd posterior;
  FilterResult filtered;
  SmootherResult smoothed;
  for (int k = 0; k < controls_.max_iterations; ++k) {
    if (context.cancelled()) break;
    if (k == 0 ? controls_.relinearize_first(relinearization, theta) : controls_.relinearize_before(k))
      relinearization->relinearize(theta);
    model.set_parameters(theta0);  // the inner Θ is unused by the augmented dynamics; keep it defined
    AugmentedStateModel augmented(model, theta0, prior);
    filter.run(augmented, context, filtered);
    recorder.e_step();
    const int T = augmented.epoch_count();
    if (smoother != nullptr) smoother->run(augmented, filtered, context, smoothed);
    const auto mean = smoother ? smoothed.smoothed_mean[0] : filtered.filtered_mean[static_cast<std::size_t>(T)];
    const auto covariance =
        smoother ? smoothed.smoothed_covariance[0] : filtered.filtered_covariance[static_cast<std::size_t>(T)];
    theta = mean.tail(p);
    posterior = covariance.bottomRightCorner(p, p);
    if (!theta.allFinite()) throw NumericalError(me + ": the augmented filter gave a non-finite Theta");
    recorder.iteration(theta);
    recorder.log_likelihood(filtered.log_likelihood);  // log p(Y) of the joint model, not log p(Y|Theta)
    recorder.progress(context, controls_.max_iterations);
  }
  model.set_parameters(theta);
  std::vector<std::string> names = model.parameter_names();
  Eigen::MatrixXd table(p, p + 1);
  for (int i = 0; i < p; ++i) {
    result.diagnostics["posterior_sigma." + names[static_cast<std::size_t>(i)]] = std::sqrt(posterior(i, i));
    table(i, 0) = i;
    table.row(i).tail(p) = posterior.row(i);
  }
  std::vector<std::string> columns = {"row"};
  for (const std::string& name : names) columns.push_back(name);
  result.tables["posterior_covariance"] = Table(std::move(columns), std::move(table));
  result.diagnostics["augmented_state_dimension"] = n + p;
  // The history holds the joint model's log p(Y); the CRLB pass appends log p(Y|Theta-hat).
  result.log_likelihood_history.clear();
  recorder.finish(theta, true, "one augmented-state pass" + std::string(controls_.max_iterations > 1 ? " per iteration" : ""));
  result.diagnostics["estimation_time_s"] = recorder.elapsed();
  estimation::complete_learner_result(model, filter, context, controls_, me, result);
  result.wall_time = recorder.elapsed();
}

}  // namespace estgraph::plugins
