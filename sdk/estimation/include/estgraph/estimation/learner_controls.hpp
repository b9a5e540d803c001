#pragma once
/// \file learner_controls.hpp
/// What every iterative learner shares: its stopping rules and relinearisation schedule (the
/// parameters of the shipped learners, declared once), and the bookkeeping of LearnerResult —
/// Θ and log p(Y|Θ) per iteration, E-steps, wall time, the progress line with the current Θ̂.
/// Third-party learners may use it to behave like the shipped ones.

#include <Eigen/Core>
#include <chrono>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "estgraph/learner.hpp"
#include "estgraph/parameter_schema.hpp"
#include "estgraph/parameters.hpp"

namespace estgraph::estimation {

struct LearnerControls {
  int max_iterations = 100;
  /// Stop when max_i |Θ_i^{k+1} − Θ_i^k| / |Θ_i^k| falls below this (0 = never).
  double parameter_tolerance = 1e-8;
  /// Stop when |ℓ^{k+1} − ℓ^k| falls below this (log-likelihood units; 0 = never).
  double log_likelihood_tolerance = 0.0;
  /// Move the model's linearisation point to Θ̂ every N iterations (0 = never: the paper's
  /// open-loop form). Needs the model's Relinearization capability.
  int relinearize_every = 0;
  /// With relinearize_every > 0: also move the linearisation point to the starting Θ before
  /// the first pass (false: the first pass runs on the model's own linearisation, e.g. the
  /// open-loop one of bind(), which from a far start such as 10x the truth is as good a
  /// first step and saves one relinearisation of a point never visited again).
  bool relinearize_at_start = true;
  /// Start here instead of model.parameters() when given.
  std::optional<Eigen::VectorXd> initial_parameters;
  /// Compute the Cramér–Rao bound at Θ̂ (and at the truth when known) at the end.
  bool cramer_rao = true;
  /// Observability table: phases of this many epochs (0 = the scenario's segments when the
  /// data set lists them, else 60 epochs).
  int observability_window = 0;
  /// Warn about components whose final bound σ exceeds this fraction of |Θ| (0 = never).
  double observability_warning_fraction = 0.1;

  /// Declares the parameters above in a learner's schema (defaults from `defaults`).
  static void declare(ParameterSchema& schema, const LearnerControls& defaults);
  /// Reads them back (validated by the host against the schema).
  static LearnerControls read(const Parameters& params);

  /// The starting Θ: initial_parameters or the model's, with a size check naming the learner.
  Eigen::VectorXd start(const Model& model, const std::string& learner_label) const;
  /// The model's Relinearization (null when the model has none); CapabilityError naming the
  /// learner when relinearize_every > 0 and the model cannot relinearise.
  Relinearization* relinearization(Model& model, const std::string& learner_label) const;
  /// The shared stopping tests after an iteration: the relative change of Θ below
  /// parameter_tolerance, or the change of log p(Y|Θ) below log_likelihood_tolerance (each
  /// only when its tolerance is > 0). Returns true and writes why to `reason`.
  bool stop(double relative_change_of_theta, double change_of_log_likelihood, std::string& reason) const;
  /// Whether to relinearise before iteration k (k = 0 relinearises only when the model's
  /// linearisation point differs from Θ).
  bool relinearize_before(int iteration) const {
    return relinearize_every > 0 && iteration % relinearize_every == 0;
  }
  /// Whether to relinearise at the starting Θ before the first pass: relinearize_every > 0,
  /// relinearize_at_start, and the model's linearisation point differs from Θ.
  bool relinearize_first(const Relinearization* relinearization, const Eigen::VectorXd& theta) const {
    return relinearize_every > 0 && relinearize_at_start && relinearization != nullptr &&
           relinearization->linearization_point() != theta;
  }
};

/// Records an iterative learner's history into a LearnerResult.
class LearnerRecorder {
 public:
  /// Starts the clock, clears `result` and records row 0 of the history (Θ⁰).
  LearnerRecorder(const Model& model, const Eigen::VectorXd& theta0, LearnerResult& result);
  /// Appends Θ^k (k = result.iterations after the call).
  void iteration(const Eigen::VectorXd& theta);
  /// Appends log p(Y|Θ^j) for the latest Θ whose likelihood was evaluated.
  void log_likelihood(double value) { result_.log_likelihood_history.push_back(value); }
  /// Replaces the latest log-likelihood (the same Θ re-evaluated, e.g. after a relinearisation).
  void replace_log_likelihood(double value) {
    if (result_.log_likelihood_history.empty()) result_.log_likelihood_history.push_back(value);
    else result_.log_likelihood_history.back() = value;
  }
  void e_step() { ++result_.e_steps; }
  /// Progress line "iteration k/N  logL …  theta [ … ]".
  void progress(const RunContext& context, int total, const std::string& extra = {}) const;
  /// Sets parameters, converged, termination and the wall time, and writes the table
  /// "iterations" (columns iteration, e_steps: the E-steps run when Θ^k was reached).
  void finish(const Eigen::VectorXd& theta, bool converged, const std::string& termination);
  double elapsed() const;

 private:
  LearnerResult& result_;
  std::chrono::steady_clock::time_point start_;
  std::vector<int> e_steps_at_;  ///< per history row
};

/// The change of log p(Y|Θ) below which two values are equal to round-off: 1e-9 (1 + |ℓ|)
/// (a filter pass sums ~T·m terms of a few digits each).
inline double log_likelihood_round_off(double log_likelihood) { return 1e-9 * (1.0 + std::abs(log_likelihood)); }
/// max_i |b_i − a_i| / |a_i| (|a_i| below 1e-300 counts as 1e-300).
double relative_change(const Eigen::VectorXd& a, const Eigen::VectorXd& b);
/// Θ formatted for progress lines and messages, 4 significant digits.
std::string format_parameters(const Eigen::VectorXd& theta);

}  // namespace estgraph::estimation
