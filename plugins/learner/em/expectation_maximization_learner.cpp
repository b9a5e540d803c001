#include "expectation_maximization_learner.hpp"

#include <cmath>
#include <limits>
#include <sstream>

#include "estgraph/error.hpp"
#include "estgraph/estimation/cramer_rao_bound.hpp"

namespace estgraph::plugins {

namespace {

std::string label(const std::string& node) { return node_label("learner.em", node); }

// The name without its unit: "b_a_x[m/s^2]" -> "b_a_x".
std::string bare_name(const std::string& name) { return name.substr(0, name.find('[')); }

// "b_a" matches "b_a_x[m/s^2]" (a prefix ending at '_', '[' or the end of the name).
bool matches(const std::string& prefix, const std::string& name) {
  const std::string bare = bare_name(name);
  if (bare.compare(0, prefix.size(), prefix) != 0 && name != prefix) return false;
  return bare.size() == prefix.size() || name == prefix || bare[prefix.size()] == '_';
}

}  // namespace

PluginManifest ExpectationMaximizationLearner::manifest() {
  PluginManifest m;
  m.name = "learner.em";
  m.kind = PluginKind::Learner;
  m.version = "1.0.0";
  m.description =
      "EM for constant parameters of a model with linear dynamics (seed paper eqs. 3-7): E-step = the graph's "
      "filter + smoother, M-step full_inverse (eq. 7) or block_alternating, optional SQUAREM acceleration";
  ParameterSchema& s = m.parameters;
  s.choice("m_step", "full_inverse", {"full_inverse", "block_alternating"},
           "full_inverse: eq. (7) over all of Theta (whitened least squares, cond(M) reported); "
           "block_alternating: the paper's variant, one block per iteration with the others fixed")
      .string_list("blocks", {},
                   "block_alternating: the blocks in order, each a parameter-name prefix (\"b_a\" matches "
                   "b_a_x, b_a_y, b_a_z). Default: names grouped by their prefix before the last '_'")
      .choice("acceleration", "none", {"none", "squarem"},
              "squarem: Varadhan & Roland (2008) scheme S3 around the EM map, with step halving towards "
              "plain EM when the likelihood drops (one iteration = one SQUAREM cycle of 3 EM maps)");
  estimation::LearnerControls defaults;
  defaults.max_iterations = 1500;
  defaults.parameter_tolerance = 1e-8;
  estimation::LearnerControls::declare(s, defaults);
  return m;
}

ExpectationMaximizationLearner::ExpectationMaximizationLearner(const Parameters& params)
    : node_(params.node()), controls_(estimation::LearnerControls::read(params)) {
  m_step_ = params.string("m_step") == "block_alternating" ? MStep::BlockAlternating : MStep::FullInverse;
  acceleration_ = params.string("acceleration") == "squarem" ? Acceleration::Squarem : Acceleration::None;
  block_names_ = params.string_list("blocks");
  if (!block_names_.empty() && m_step_ != MStep::BlockAlternating)
    params.fail("blocks", "is only used with m_step: block_alternating");
}

std::vector<std::vector<int>> ExpectationMaximizationLearner::resolve_blocks(
    const std::vector<std::string>& names) const {
  const int p = static_cast<int>(names.size());
  std::vector<std::vector<int>> blocks;
  std::vector<int> owner(static_cast<std::size_t>(p), -1);
  if (block_names_.empty()) {
    std::vector<std::string> groups;
    for (int i = 0; i < p; ++i) {
      const std::string bare = bare_name(names[static_cast<std::size_t>(i)]);
      const std::size_t cut = bare.rfind('_');
      const std::string group = cut == std::string::npos || cut == 0 ? bare : bare.substr(0, cut);
      std::size_t g = 0;
      while (g < groups.size() && groups[g] != group) ++g;
      if (g == groups.size()) {
        groups.push_back(group);
        blocks.emplace_back();
      }
      blocks[g].push_back(i);
    }
    return blocks;
  }
  for (const std::string& prefix : block_names_) {
    std::vector<int> block;
    for (int i = 0; i < p; ++i) {
      if (!matches(prefix, names[static_cast<std::size_t>(i)])) continue;
      if (owner[static_cast<std::size_t>(i)] >= 0)
        throw ConfigError(label(node_) + ": parameter '" + names[static_cast<std::size_t>(i)] + "' is in block '" +
                          block_names_[static_cast<std::size_t>(owner[static_cast<std::size_t>(i)])] + "' and in '" +
                          prefix + "'");
      owner[static_cast<std::size_t>(i)] = static_cast<int>(blocks.size());
      block.push_back(i);
    }
    if (block.empty()) {
      std::string known;
      for (const std::string& n : names) known += (known.empty() ? "" : ", ") + n;
      throw ConfigError(label(node_) + ": block '" + prefix + "' matches no parameter of the model (parameters: " +
                        known + ")");
    }
    blocks.push_back(std::move(block));
  }
  std::string missing;
  for (int i = 0; i < p; ++i)
    if (owner[static_cast<std::size_t>(i)] < 0) missing += (missing.empty() ? "" : ", ") + names[static_cast<std::size_t>(i)];
  if (!missing.empty())
    throw ConfigError(label(node_) + ": parameters " + missing + " are in no block; list every parameter in 'blocks'");
  return blocks;
}

/// The state of one run(): E-step and M-step workspaces, the linearisation, the checks.
struct ExpectationMaximizationLearner::Pass {
  Model& model;
  Filter& filter;
  Smoother& smoother;
  const RunContext& context;
  estimation::LearnerRecorder& recorder;
  const std::vector<std::vector<int>>& blocks;
  const std::vector<std::string>& names;
  MStep m_step;
  const LinearDynamics* dynamics = nullptr;
  FilterResult filtered;
  SmootherResult smoothed;
  ParameterMStep solver;
  int linearization = 0;
  int relinearizations = 0;
  bool exact_e_step = false;  // linear-Gaussian model: EM cannot decrease log p(Y|Θ)
  double previous = std::numeric_limits<double>::quiet_NaN();
  int previous_linearization = -1;
  int decreases = 0;
  double largest_decrease = 0.0;
  int first_decrease = -1;

  void prepare() {
    dynamics = model.linear_dynamics();
    solver.prepare(model, *dynamics, blocks, names);
    ++linearization;
  }

  void relinearize(const Eigen::VectorXd& theta) {
    model.relinearization()->relinearize(theta);
    ++relinearizations;
    prepare();
  }

  /// One E-step at Θ: returns log p(Y|Θ).
  double e_step(const Eigen::VectorXd& theta) {
    model.set_parameters(theta);
    filter.run(model, context, filtered);
    smoother.run(model, filtered, context, smoothed);
    recorder.e_step();
    if (!std::isfinite(filtered.log_likelihood))
      throw NumericalError("the E-step at theta " + estimation::format_parameters(theta) +
                           " gave log p(Y|theta) = " + std::to_string(filtered.log_likelihood));
    return filtered.log_likelihood;
  }

  /// Records an accepted log-likelihood and counts decreases within one linearisation.
  void accept(double log_likelihood, int iteration) {
    if (previous_linearization == linearization &&
        log_likelihood < previous - estimation::log_likelihood_round_off(previous)) {
      ++decreases;
      if (first_decrease < 0) first_decrease = iteration;
      largest_decrease = std::max(largest_decrease, previous - log_likelihood);
    }
    previous = log_likelihood;
    previous_linearization = linearization;
    recorder.log_likelihood(log_likelihood);
  }

  /// The M-step after an E-step: block `k mod blocks` or all of Θ.
  void m_step_into(int k, Eigen::VectorXd& theta) {
    if (m_step == MStep::FullInverse)
      solver.full(smoothed, theta);
    else
      solver.block(k % static_cast<int>(blocks.size()), smoothed, theta);
    if (!theta.allFinite()) throw NumericalError("the M-step gave a non-finite theta " + estimation::format_parameters(theta));
  }

  /// The EM map F (one M-step per block for block_alternating): theta ← F(theta); returns
  /// log p(Y|theta) at the input.
  double map(Eigen::VectorXd& theta) {
    const int steps = m_step == MStep::FullInverse ? 1 : static_cast<int>(blocks.size());
    double first = 0.0;
    for (int b = 0; b < steps; ++b) {
      const double ll = e_step(theta);
      if (b == 0) first = ll;
      m_step_into(b, theta);
    }
    return first;
  }
};

void ExpectationMaximizationLearner::run(Model& model, Filter& filter, Smoother* smoother, const RunContext& context,
                                         LearnerResult& result) {
  const std::string me = label(context.node.empty() ? node_ : context.node);
  if (smoother == nullptr)
    throw ConfigError(me + " needs a smoother for its E-step (the smoothed means of eq. (7)); add an edge "
                           "'<smoother> -> " + context.node + "'");
  if (model.linear_dynamics() == nullptr)
    throw CapabilityError(me + " needs a model with linear dynamics (LinearDynamics: A_t, C_t, u_t and Q_t for the "
                               "M-step of eq. (7)), and this model does not provide it");
  Eigen::VectorXd theta = controls_.start(model, me);
  Relinearization* relinearization = controls_.relinearization(model, me);
  const std::vector<std::string> names = model.parameter_names();
  const std::vector<std::vector<int>> blocks =
      m_step_ == MStep::BlockAlternating ? resolve_blocks(names) : std::vector<std::vector<int>>{};

  estimation::LearnerRecorder recorder(model, theta, result);
  Pass pass{model, filter, *smoother, context, recorder, blocks, names, m_step_};
  pass.exact_e_step = model.linear_measurement() != nullptr && controls_.relinearize_every == 0;
  if (controls_.relinearize_first(relinearization, theta))
    pass.relinearize(theta);
  else
    pass.prepare();
  if (!pass.solver.unobservable().empty()) {
    std::string directions;
    for (const std::string& d : pass.solver.unobservable()) directions += (directions.empty() ? "" : "; ") + d;
    context.warning(me + ": M = sum C_t' Q_t^-1 C_t is singular: the dynamics do not determine " + directions +
                    "; the M-step leaves these directions at their starting values");
  }

  const int max_iterations = controls_.max_iterations;
  bool converged = false;
  std::string termination;
  std::ostringstream why;
  why.precision(3);

  // A NumericalError inside an iteration (a filter breaking down at some Θ) ends the learner
  // with the last complete Θ and the reason, unconverged; the campaign goes on.
  try {
  if (acceleration_ == Acceleration::None) {
    const int block_count = m_step_ == MStep::FullInverse ? 1 : static_cast<int>(blocks.size());
    int quiet = 0;  // consecutive M-steps below the parameter tolerance (all blocks must be quiet)
    for (int k = 0; k < max_iterations; ++k) {
      if (context.cancelled()) {
        termination = "cancelled at iteration " + std::to_string(k);
        break;
      }
      if (k > 0 && controls_.relinearize_before(k)) pass.relinearize(theta);
      const double ll = pass.e_step(theta);
      const bool comparable = pass.previous_linearization == pass.linearization;
      const double change_ll = comparable ? ll - pass.previous : INFINITY;
      pass.accept(ll, k);
      if (controls_.log_likelihood_tolerance > 0.0 && std::abs(change_ll) < controls_.log_likelihood_tolerance) {
        why << "change of log p(Y|theta) " << change_ll << " < " << controls_.log_likelihood_tolerance;
        converged = true;
        break;
      }
      Eigen::VectorXd next = theta;
      pass.m_step_into(k, next);
      const double change = estimation::relative_change(theta, next);
      theta = next;
      recorder.iteration(theta);
      recorder.progress(context, max_iterations);
      quiet = change < controls_.parameter_tolerance ? quiet + 1 : 0;
      if (quiet >= block_count) {
        why << "relative change of theta " << change << " < " << controls_.parameter_tolerance;
        converged = true;
        break;
      }
      if (k + 1 == max_iterations)
        why << "max_iterations " << max_iterations << " reached (last relative change of theta " << change << ")";
    }
  } else {
    // SQUAREM, scheme S3 (Varadhan & Roland 2008; LEARNERS.md): r = F(Θ) − Θ,
    // v = F(F(Θ)) − 2F(Θ) + Θ, α = −‖r‖/‖v‖ ≤ −1, Θ' = Θ − 2αr + α²v, Θ'' = F(Θ'); if
    // ℓ(Θ'') < ℓ(Θ), α moves halfway towards −1 (α = −1 is two plain EM steps) and Θ' is
    // redone. Norms are taken in units of the M-step's column scale, so b_a and b_g weigh alike.
    Eigen::VectorXd theta1 = theta;
    double ll0 = pass.map(theta1);
    pass.accept(ll0, 0);
    for (int k = 0; k < max_iterations; ++k) {
      if (context.cancelled()) {
        termination = "cancelled at iteration " + std::to_string(k);
        break;
      }
      if (k > 0 && controls_.relinearize_before(k)) {
        pass.relinearize(theta);
        theta1 = theta;
        ll0 = pass.map(theta1);
        // Θ is unchanged, only re-evaluated under the new linearisation: its history row keeps
        // one log-likelihood, and decreases are judged against the new value.
        pass.previous = ll0;
        pass.previous_linearization = pass.linearization;
        recorder.replace_log_likelihood(ll0);
      }
      Eigen::VectorXd theta2 = theta1;
      pass.map(theta2);
      const Eigen::VectorXd r = theta1 - theta;
      const Eigen::VectorXd v = theta2 - 2.0 * theta1 + theta;
      const Eigen::VectorXd& scale = pass.solver.column_scale();
      const double r_norm = r.cwiseProduct(scale).norm(), v_norm = v.cwiseProduct(scale).norm();
      Eigen::VectorXd accepted, accepted_next;
      double accepted_ll = 0.0;
      if (!(v_norm > 0.0)) {  // already at the fixed point to round-off
        accepted = theta2;
      } else {
        double alpha = std::min(-r_norm / v_norm, -1.0);
        int halvings = 0;
        for (;;) {
          Eigen::VectorXd candidate = theta - 2.0 * alpha * r + alpha * alpha * v;
          pass.map(candidate);  // stabilising EM step: Θ'' = F(Θ')
          Eigen::VectorXd next = candidate;
          const double ll = pass.map(next);  // ℓ(Θ'') and F(Θ''), the next cycle's first map
          if (ll >= ll0 - estimation::log_likelihood_round_off(ll0) || alpha >= -1.0 || halvings >= 30) {
            accepted = candidate;
            accepted_next = next;
            accepted_ll = ll;
            break;
          }
          alpha = 0.5 * (alpha - 1.0);
          if (alpha > -1.0 - 1e-12) alpha = -1.0;
          ++halvings;
        }
        result.diagnostics["squarem_step_halvings"] += halvings;
      }
      if (accepted_next.size() == 0) {
        accepted_next = accepted;
        accepted_ll = pass.map(accepted_next);
      }
      const double change = estimation::relative_change(theta, accepted);
      const double change_ll = accepted_ll - ll0;
      theta = accepted;
      theta1 = accepted_next;
      ll0 = accepted_ll;
      pass.accept(accepted_ll, k + 1);
      recorder.iteration(theta);
      recorder.progress(context, max_iterations, "squarem");
      if (std::string reason; controls_.stop(change, change_ll, reason)) {
        why << reason;
        converged = true;
        break;
      }
      if (k + 1 == max_iterations)
        why << "max_iterations " << max_iterations << " reached (last relative change of theta " << change << ")";
    }
  }
  } catch (const NumericalError& e) {
    theta = result.parameter_history.row(result.iterations).transpose();
    converged = false;
    termination = std::string("stopped at iteration ") + std::to_string(result.iterations) + ": " + e.what();
    context.warning(me + ": " + termination);
  }
  if (termination.empty()) termination = why.str();

  model.set_parameters(theta);
  result.diagnostics["condition_number_M"] = pass.solver.condition_number();
  result.diagnostics["scaled_condition_number_M"] = pass.solver.scaled_condition_number();
  result.diagnostics["relinearizations"] = pass.relinearizations;
  result.diagnostics["log_likelihood_decreases"] = pass.decreases;
  if (pass.decreases > 0) {
    std::ostringstream message;
    message.precision(3);
    message << me << ": log p(Y|theta) decreased " << pass.decreases << " times (first at iteration "
            << pass.first_decrease << ", largest drop " << pass.largest_decrease << ")";
    if (pass.exact_e_step)
      message << " although the model is linear-Gaussian, where EM cannot decrease it: the E-step is not exact "
                 "(is the smoother the RTS of this filter? is the filter exact?)";
    else
      message << "; EM's monotonicity holds for an exact E-step only (a sigma-point or linearised filter on a "
                 "nonlinear model, or a relinearisation, breaks it)";
    context.warning(message.str());
  }
  recorder.finish(theta, converged, termination);
  result.diagnostics["estimation_time_s"] = recorder.elapsed();
  estimation::complete_learner_result(model, filter, context, controls_, me, result);
  result.wall_time = recorder.elapsed();
}

}  // namespace estgraph::plugins
