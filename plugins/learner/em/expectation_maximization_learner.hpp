#pragma once
/// \file expectation_maximization_learner.hpp
/// `learner.em`: maximum-likelihood Θ by expectation–maximisation (seed paper §3, eqs. (3)–(7))
/// for any model with LinearDynamics x_t = A_t x_{t−1} + u_t − C_t Θ + w_t.
///
///   E-step   the graph's filter + smoother at Θ^k (UKF + URTS, EKF + RTS, KF + RTS): the
///            smoothed means x̂_{t|T} and log p(Y|Θ^k) from the filter's innovations;
///   M-step   `full_inverse`: eq. (7), Θ^{k+1} = M⁻¹ Σ C_tᵀ Q_t⁻¹ (A_t x̂_{t−1|T} + u_t − x̂_{t|T}),
///            solved by whitening with the Cholesky factor of Q_t and a QR of the stacked
///            whitened C_t (parameter_m_step.hpp), cond(M) reported;
///            `block_alternating`: the paper's variant, one block of Θ per iteration (b_a0 with
///            b_g0 fixed, then b_g0 with b_a0 fixed), blocks declared by parameter names.
///   SQUAREM  `acceleration: squarem` wraps the EM map F (one M-step per block in turn) in
///            Varadhan & Roland's (2008) scheme S3 with its monotonicity safeguard.
///
/// Stopping: max_iterations, relative change of Θ, change of log p(Y|Θ). On a linear-Gaussian
/// model (exact E-step, no relinearisation) log p(Y|Θ) cannot decrease: every decrease is
/// counted (diagnostic "log_likelihood_decreases") and reported, as it is on any model.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "estgraph/estimation/learner_controls.hpp"
#include "estgraph/learner.hpp"
#include "estgraph/plugin.hpp"

#include "parameter_m_step.hpp"

namespace estgraph::plugins {

class ExpectationMaximizationLearner final : public Learner {
 public:
  enum class MStep { FullInverse, BlockAlternating };
  enum class Acceleration { None, Squarem };

  static PluginManifest manifest();
  explicit ExpectationMaximizationLearner(const Parameters& params);

  void run(Model& model, Filter& filter, Smoother* smoother, const RunContext& context,
           LearnerResult& result) override;

 private:
  struct Pass;  // one run()'s state
  std::vector<std::vector<int>> resolve_blocks(const std::vector<std::string>& names) const;

  std::string node_;
  MStep m_step_ = MStep::FullInverse;
  Acceleration acceleration_ = Acceleration::None;
  std::vector<std::string> block_names_;
  estimation::LearnerControls controls_;
};

}  // namespace estgraph::plugins
