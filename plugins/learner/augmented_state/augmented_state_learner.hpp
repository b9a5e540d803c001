#pragma once
/// \file augmented_state_learner.hpp
/// `learner.augmented_state`: Θ appended to the state with zero process noise and a Gaussian
/// prior (augmented_state_model.hpp), one pass of the graph's filter (and smoother): Θ̂ is the
/// Θ-part of x̂_{T|T}, its posterior covariance the Θ-block of P_{T|T}. The classical baseline
/// the seed paper contrasts EM with; works with any filter and any model with parameters.
/// For a linear-Gaussian model with a diffuse prior the posterior covariance equals the
/// inverse Fisher information I⁻¹ (the tests check it against learner.scoring's bound).
///
/// With relinearize_every > 0 and max_iterations > 1 the pass is repeated after moving the
/// model's linearisation point to the last Θ̂ (same prior each time).

#include <string>

#include "estgraph/estimation/learner_controls.hpp"
#include "estgraph/learner.hpp"
#include "estgraph/plugin.hpp"

namespace estgraph::plugins {

class AugmentedStateLearner final : public Learner {
 public:
  static PluginManifest manifest();
  explicit AugmentedStateLearner(const Parameters& params);

  void run(Model& model, Filter& filter, Smoother* smoother, const RunContext& context,
           LearnerResult& result) override;

 private:
  std::string node_;
  estimation::LearnerControls controls_;
  Eigen::VectorXd prior_sigma_;  ///< empty: 10 |Θ_0| (1 where Θ_0 = 0)
};

}  // namespace estgraph::plugins
