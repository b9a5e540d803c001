#pragma once
/// \file fisher_scoring_learner.hpp
/// `learner.scoring`: maximum-likelihood Θ by Fisher scoring (Gauss–Newton on the whitened
/// innovations) for any model with LinearDynamics, with the graph's filter.
///
/// With the linearisation point fixed, ℓ(Θ) = −½ Σ_t ν_tᵀ S_t⁻¹ ν_t + const (S_t does not depend
/// on Θ, exactly for KF/EKF and to first order for the UKF). The sensitivities ∂ν_t/∂Θ come
/// from the filter's own gains (estimation/innovation_sensitivity.hpp; for the UKF its
/// statistical linearisation), so one iteration is one filter pass with P_xy recorded plus a
/// sensitivity pass:
///
///     g = −Σ J_tᵀ S_t⁻¹ ν_t,   I = Σ J_tᵀ S_t⁻¹ J_t,   Θ ← Θ + s I⁻¹ g,
///
/// with s halved until ℓ does not decrease (at most max_step_halvings times). I⁻¹ g is taken
/// on the Jacobi-scaled problem over its observable subspace (parameter_information.hpp): a
/// direction the data do not determine is left where it is and named in a warning. On a
/// linear-Gaussian model ℓ is exactly quadratic and one step reaches the maximum.
///
/// With relinearize_every, the model is relinearised at each candidate Θ before it is
/// evaluated (so ℓ is compared at the candidates' own linearisation points), unless the
/// candidate is within relinearize_threshold bound σ of the current point.
///
/// Converged when every component of the step is below `step_tolerance` bound standard
/// errors (a scale-free test: |ΔΘ_i| < tol · √(I⁻¹)_ii), when the predicted increase of ℓ,
/// ½ gᵀ I⁻¹ g, is below `decrement_tolerance` (beyond what a step test resolves), or by the
/// shared tolerances.

#include <string>

#include "estgraph/estimation/learner_controls.hpp"
#include "estgraph/learner.hpp"
#include "estgraph/plugin.hpp"

namespace estgraph::plugins {

class FisherScoringLearner final : public Learner {
 public:
  static PluginManifest manifest();
  explicit FisherScoringLearner(const Parameters& params);

  void run(Model& model, Filter& filter, Smoother* smoother, const RunContext& context,
           LearnerResult& result) override;

 private:
  std::string node_;
  estimation::LearnerControls controls_;
  double step_tolerance_ = 1e-3;
  double decrement_tolerance_ = 1e-4;
  int max_step_halvings_ = 20;
  double stall_tolerance_ = 0.1;
  double relinearize_threshold_ = 0.1;
};

}  // namespace estgraph::plugins
