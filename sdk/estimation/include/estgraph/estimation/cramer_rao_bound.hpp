#pragma once
/// \file cramer_rao_bound.hpp
/// The Cramér–Rao bound of the constant parameters Θ of a model with linear dynamics, and the
/// observability of Θ along the trajectory (seed paper §5 asks which phases make which bias
/// observable).
///
/// I(Θ) = Σ_t J_tᵀ S_t⁻¹ J_t comes from one filter pass with P_xy recorded and the
/// sensitivity recursion (innovation_sensitivity.hpp); the bound is I⁻¹ (parameter_bound()).
/// Because the information adds over epochs, a phase of the trajectory contributes the sum
/// over its epochs: the observability table lists, per phase, the share of every component's
/// information it contributes and the bound σ of every component once the data up to the end
/// of that phase are in.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "estgraph/estimation/innovation_sensitivity.hpp"
#include "estgraph/estimation/learner_controls.hpp"
#include "estgraph/filter.hpp"
#include "estgraph/learner.hpp"
#include "estgraph/table.hpp"

namespace estgraph::estimation {

/// Evaluates I(Θ) and the bound at the model's current Θ and linearisation point.
class CramerRaoBound {
 public:
  /// One pass of `filter` (P_xy recorded) + the sensitivity recursion. Throws
  /// CapabilityError when the model has no LinearDynamics.
  ParameterBound evaluate(const Model& model, Filter& filter, const RunContext& context);
  /// The same at Θ = `theta`, relinearised there when the model can; Θ and the linearisation
  /// point are restored afterwards (also when the evaluation throws).
  ParameterBound evaluate_at(Model& model, Filter& filter, const RunContext& context, const Eigen::VectorXd& theta);

  const InnovationSensitivity& sensitivity() const { return sensitivity_; }
  const FilterResult& filtered() const { return filtered_; }

 private:
  FilterResult filtered_;
  InnovationSensitivity sensitivity_;
};

/// One phase of the trajectory: epochs first..last (inclusive, 1-based).
struct ObservabilityPhase {
  std::string name;
  int first = 1, last = 1;
};

/// The scenario's trajectory segments when the data set lists them (attributes
/// "trajectory.segment_end_times" [s] and "trajectory.segment_types"), else windows of
/// `window` epochs (0 → 60).
std::vector<ObservabilityPhase> observability_phases(const Model& model, int window);

/// Columns: phase, t_start[s], t_end[s], epochs, for every parameter "share.<name>" (fraction
/// of the component's total information contributed by the phase) and "sigma_after.<name>"
/// (bound σ with the data up to the end of the phase; inf while the component is not yet
/// observable), then "min_eigenvalue_scaled" / "max_eigenvalue_scaled" of the cumulative
/// information scaled by the final diagonal (D⁻¹ I D⁻¹, 1 = as informative as at the end).
Table observability_table(const Model& model, const InnovationSensitivity& sensitivity,
                          const std::vector<ObservabilityPhase>& phases);

/// What every shipped learner does after it has converged (or stopped): with
/// controls.cramer_rao, the bound at Θ̂ (result.bound), at the true Θ linearised there when
/// the data set carries true_parameters (result.bound_at_truth), the observability table
/// (result.tables["observability"], from the truth when known), a warning naming the
/// components whose bound σ exceeds controls.observability_warning_fraction of |Θ| and one
/// naming unobservable directions; log p(Y|Θ̂) is appended to the history when missing.
/// Leaves the model at Θ̂ and at the learner's last linearisation point.
/// `at_estimate`: a sensitivity recursion the learner already ran at Θ̂ and the model's
/// current linearisation (then no pass is repeated for result.bound).
void complete_learner_result(Model& model, Filter& filter, const RunContext& context, const LearnerControls& controls,
                             const std::string& learner_label, LearnerResult& result,
                             const InnovationSensitivity* at_estimate = nullptr);

}  // namespace estgraph::estimation
