#include "fisher_scoring_learner.hpp"

#include <chrono>
#include <cmath>
#include <sstream>

#include "estgraph/error.hpp"
#include "estgraph/estimation/cramer_rao_bound.hpp"
#include "estgraph/estimation/innovation_sensitivity.hpp"
#include "estgraph/estimation/parameter_information.hpp"

namespace estgraph::plugins {

namespace {

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

PluginManifest FisherScoringLearner::manifest() {
  PluginManifest m;
  m.name = "learner.scoring";
  m.kind = PluginKind::Learner;
  m.version = "1.0.0";
  m.description =
      "Fisher scoring / Gauss-Newton on the innovations for constant parameters of a model with linear dynamics: "
      "sensitivities through the filter's own gains, step halving, the Cramer-Rao bound from the same recursion";
  ParameterSchema& s = m.parameters;
  s.real("step_tolerance", 1e-3, "",
         "Converged when every component of the step is below this many bound standard errors", 0.0)
      .real("decrement_tolerance", 1e-4, "",
            "Converged when the step's predicted increase of log p(Y|Theta), g' I^-1 g / 2 (half the Newton "
            "decrement), falls below this: smaller changes are below the filter's round-off and no step test can "
            "resolve them",
            0.0)
      .integer("max_step_halvings", 20, "", "Step halvings before giving up on an iteration", 0, 60)
      .real("stall_tolerance", 0.1, "",
            "When no step halving increases log p(Y|Theta): converged if the full step is below this many bound "
            "standard errors (the score is the linearised model's, the filter's log-likelihood also carries the "
            "measurement's curvature, so their maxima differ by a small fraction of a standard error), else "
            "failed",
            0.0)
      .real("relinearize_threshold", 0.1, "",
            "With relinearize_every: skip a due relinearisation while the new Theta is within this many bound "
            "standard errors of the linearisation point (the linearisation error it would remove is second order "
            "in that distance)",
            0.0);
  estimation::LearnerControls defaults;
  defaults.max_iterations = 50;
  defaults.parameter_tolerance = 0.0;
  estimation::LearnerControls::declare(s, defaults);
  return m;
}

FisherScoringLearner::FisherScoringLearner(const Parameters& params)
    : node_(params.node()), controls_(estimation::LearnerControls::read(params)) {
  step_tolerance_ = params.real("step_tolerance");
  decrement_tolerance_ = params.real("decrement_tolerance");
  max_step_halvings_ = static_cast<int>(params.integer("max_step_halvings"));
  stall_tolerance_ = params.real("stall_tolerance");
  relinearize_threshold_ = params.real("relinearize_threshold");
}

void FisherScoringLearner::run(Model& model, Filter& filter, Smoother*, const RunContext& context,
                               LearnerResult& result) {
  const std::string me = node_label("learner.scoring", context.node.empty() ? node_ : context.node);
  if (model.linear_dynamics() == nullptr)
    throw CapabilityError(me + " needs a model with linear dynamics (LinearDynamics: A_t and C_t for the sensitivity "
                               "recursion dx/dTheta), and this model does not provide it");
  Eigen::VectorXd theta = controls_.start(model, me);
  Relinearization* relinearization = controls_.relinearization(model, me);
  const std::vector<std::string> names = model.parameter_names();
  estimation::LearnerRecorder recorder(model, theta, result);

  FilterResult filtered;
  filtered.record_measurement_cross_covariance = true;
  estimation::InnovationSensitivity sensitivity;
  double filter_time = 0.0, sensitivity_time = 0.0, relinearize_time = 0.0;
  int filter_passes = 0, relinearizations = 0;
  auto filter_pass = [&](const Eigen::VectorXd& at) {
    const auto start = std::chrono::steady_clock::now();
    model.set_parameters(at);
    filter.run(model, context, filtered);
    ++filter_passes;
    recorder.e_step();
    filter_time += seconds_since(start);
    if (!std::isfinite(filtered.log_likelihood))
      throw NumericalError(me + ": the filter at theta " + estimation::format_parameters(at) +
                           " gave log p(Y|theta) = " + std::to_string(filtered.log_likelihood));
    return filtered.log_likelihood;
  };
  auto sensitivity_pass = [&] {
    const auto start = std::chrono::steady_clock::now();
    sensitivity.compute(model, filtered);
    sensitivity_time += seconds_since(start);
  };
  auto relinearize = [&](const Eigen::VectorXd& at) {
    const auto start = std::chrono::steady_clock::now();
    relinearization->relinearize(at);
    ++relinearizations;
    relinearize_time += seconds_since(start);
  };

  if (controls_.relinearize_first(relinearization, theta)) relinearize(theta);
  double ll = filter_pass(theta);
  sensitivity_pass();
  recorder.log_likelihood(ll);

  bool converged = false;
  std::ostringstream why;
  why.precision(3);
  std::string termination;
  std::vector<std::string> warned;
  const int max_iterations = controls_.max_iterations;
  for (int k = 0; k < max_iterations; ++k) {
    if (context.cancelled()) {
      termination = "cancelled at iteration " + std::to_string(k);
      break;
    }
    const estimation::ParameterInformation information(sensitivity.information(), names);
    const Eigen::VectorXd direction = information.solve(sensitivity.score());
    if (information.rank_deficient() && warned.empty()) {
      for (const estimation::UnobservableDirection& d : information.unobservable_directions()) warned.push_back(d.text);
      std::string text;
      for (const std::string& d : warned) text += (text.empty() ? "" : "; ") + d;
      context.warning(me + ": the Fisher information is singular: the data do not determine " + text +
                      "; the step leaves these directions unchanged");
    }
    const ParameterBound& bound = information.bound();
    // The step in bound standard errors (scale-free); an unobservable component has σ = inf.
    auto step_in_sigma = [&](const Eigen::VectorXd& step) {
      double largest = 0.0;
      for (Eigen::Index i = 0; i < step.size(); ++i) {
        const double sigma = bound.standard_error(i);
        if (std::isfinite(sigma) && sigma > 0.0) largest = std::max(largest, std::abs(step(i)) / sigma);
      }
      return largest;
    };

    // A full step already below the tolerance: converged without testing it (at the maximum
    // ℓ changes by round-off only, and step halving would chase it).
    if (const double size = step_in_sigma(direction); size < step_tolerance_) {
      why << "step of " << size << " standard errors < " << step_tolerance_;
      converged = true;
      break;
    }
    if (const double gain = 0.5 * sensitivity.score().dot(direction); gain < decrement_tolerance_) {
      why << "predicted increase of log p(Y|theta) " << gain << " < " << decrement_tolerance_ << " (step "
          << step_in_sigma(direction) << " standard errors)";
      converged = true;
      break;
    }
    bool relinearize_next = controls_.relinearize_before(k + 1);
    if (relinearize_next && relinearize_threshold_ > 0.0)
      relinearize_next = step_in_sigma(theta + direction - relinearization->linearization_point()) >= relinearize_threshold_;
    double scale = 1.0;
    Eigen::VectorXd candidate;
    double candidate_ll = 0.0;
    bool accepted = false;
    int halvings = 0;
    std::string failure;
    for (; halvings <= max_step_halvings_; ++halvings, scale *= 0.5) {
      candidate = theta + scale * direction;
      try {
        // Relinearised at the candidate before it is evaluated, so that ℓ is always taken at
        // its own linearisation point — where the linearised likelihood equals the exact one to
        // first order — and one filter pass per iteration serves both the step test and the
        // next iteration's sensitivities.
        if (relinearize_next) relinearize(candidate);
        candidate_ll = filter_pass(candidate);
      } catch (const NumericalError& e) {
        // A step so long that the filter breaks down (e.g. a covariance loses definiteness
        // far from the data) is treated like a decrease of ℓ: halve it.
        failure = e.what();
        continue;
      }
      if (candidate_ll >= ll - estimation::log_likelihood_round_off(ll)) {
        accepted = true;
        break;
      }
    }
    if (!failure.empty()) result.diagnostics["step_filter_failures"] += 1;
    result.diagnostics["step_halvings"] += halvings;
    if (!accepted) {
      // No increase along the scoring direction, even for tiny steps: at a maximum to round-off
      // if the step is already negligible, else a genuine failure.
      const double size = step_in_sigma(direction);
      if (size < step_tolerance_) {
        why << "step of " << size << " standard errors < " << step_tolerance_ << " (no increase of log p(Y|theta))";
        converged = true;
      } else if (size < stall_tolerance_) {
        why << "no increase of log p(Y|theta) along a step of " << size << " standard errors < stall_tolerance "
            << stall_tolerance_ << ": at the filter's maximum to the accuracy of the linearised score";
        converged = true;
        result.diagnostics["stalled_at_maximum"] = 1.0;
      } else {
        why << "log p(Y|theta) did not increase along the scoring direction after " << max_step_halvings_
            << " step halvings (full step " << size << " standard errors)";
        if (!failure.empty()) why << "; the filter failed on the longer steps: " << failure;
      }
      if (relinearize_next) relinearize(theta);
      filter_pass(theta);  // leave the model and the recorded pass at Θ
      sensitivity_pass();
      break;
    }
    const Eigen::VectorXd step = candidate - theta;
    const double change = estimation::relative_change(theta, candidate);
    const double change_ll = candidate_ll - ll;
    theta = candidate;
    ll = candidate_ll;
    sensitivity_pass();
    recorder.iteration(theta);
    recorder.log_likelihood(ll);
    const double size = step_in_sigma(step);
    {
      std::ostringstream extra;
      extra.precision(3);
      extra << "step " << size << " sigma";
      recorder.progress(context, max_iterations, extra.str());
    }
    if (size < step_tolerance_) {
      why << "step of " << size << " standard errors < " << step_tolerance_;
      converged = true;
      break;
    }
    if (std::string reason; controls_.stop(change, change_ll, reason)) {
      why << reason;
      converged = true;
      break;
    }
    if (k + 1 == max_iterations) why << "max_iterations " << max_iterations << " reached (last step " << size << " standard errors)";
  }
  if (termination.empty()) termination = why.str();
  model.set_parameters(theta);
  result.diagnostics["filter_passes"] = filter_passes;
  result.diagnostics["relinearizations"] = relinearizations;
  result.diagnostics["time_filter_s"] = filter_time;
  result.diagnostics["time_sensitivity_s"] = sensitivity_time;
  result.diagnostics["time_relinearize_s"] = relinearize_time;
  recorder.finish(theta, converged, termination);
  result.diagnostics["estimation_time_s"] = recorder.elapsed();
  // The last pass is at Θ̂ (and, relinearised, linearised there): it is the bound at Θ̂.
  estimation::complete_learner_result(model, filter, context, controls_, me, result, &sensitivity);
  result.wall_time = recorder.elapsed();
}

}  // namespace estgraph::plugins
