#pragma once
/// \file innovation_sensitivity.hpp
/// Score, Fisher information and per-epoch information of the constant parameters Θ of a model
/// with linear dynamics, from one recorded filter pass: the sensitivity recursion of Gupta &
/// Mehra (1974) through the filter's own gains (docs: LEARNERS.md "Fisher scoring /
/// Gauss–Newton on the innovations"). Learners (Fisher scoring, the CRLB, the observability
/// table) use it.
///
/// Model (eq. (1) of the seed paper): x_t = A_t x_{t−1} + u_t − C_t Θ + w_t, y_t = h_t(x_t) + v_t,
/// with A_t (n x n) and C_t (n x p) from the model's LinearDynamics capability, and x_0 not
/// depending on Θ. With the linearisation point fixed, S_t does not depend on Θ (exactly for
/// the Kalman filter and the EKF, to first order for the UKF), so
///     ℓ(Θ) = log p(y_{1:T} | Θ) = −½ Σ_t ν_tᵀ S_t⁻¹ ν_t + const.
/// For t = 1..T, with D_t = ∂x̂_{t|t}/∂Θ (n x p):
///     D⁻_t = A_t D_{t−1} − C_t,  D_0 = 0             (∂x̂_{t|t−1}/∂Θ)
///     H_t  = P_xy,tᵀ P_{t|t−1}⁻¹                       (m_t x n: exactly the Jacobian for
///                                                     KF/EKF, the statistical linearisation
///                                                     for the UKF)
///     J_t  = −H_t D⁻_t                                 (∂ν_t/∂Θ, m_t x p)
///     D_t  = D⁻_t + K_t J_t,  K_t = P_xy,t S_t⁻¹        (= (I − K_t H_t) D⁻_t)
/// and, whitened by S_t = L_S L_Sᵀ (J̃_t = L_S⁻¹ J_t, ν̃_t = L_S⁻¹ ν_t):
///     score        g   = ∂ℓ/∂Θ = −Σ_t J_tᵀ S_t⁻¹ ν_t = −Σ_t J̃_tᵀ ν̃_t            (p)
///     information  I   = Σ_t I_t,   I_t = J_tᵀ S_t⁻¹ J_t = J̃_tᵀ J̃_t             (p x p)
/// For a linear-Gaussian model ℓ is exactly quadratic in Θ and I = −∂²ℓ/∂Θ², so Θ + I⁻¹ g is
/// the maximum-likelihood estimate from any Θ (one Newton step). I⁻¹ is the Cramér–Rao bound.
/// H_t · D⁻_t is evaluated as (L_P⁻¹ P_xy,t)ᵀ (L_P⁻¹ D⁻_t) with P_{t|t−1} = L_P L_Pᵀ: two
/// triangular solves, never an explicit inverse. Cholesky factorization and triangular solves
/// are insensitive to a diagonal scaling of the states, so the units of the states cost no
/// accuracy (tests: states in units spanning 1e-7..1e3, cond(P_{t|t−1}) ≈ 1e20, give the
/// same g and I to 1e-15); what costs digits is the conditioning of the correlation matrix of
/// P_{t|t−1}, about its condition number times ε relative.
///
/// Units: g in [ℓ] / [Θ_i] (ℓ is dimensionless), I_ij in 1 / ([Θ_i][Θ_j]); J_t in [y] / [Θ].
/// Epochs without measurements (m_t = 0) contribute nothing (J_t is 0 x p, I_t = 0).
///
/// The filter must have run with FilterResult::record_measurement_cross_covariance = true
/// (filter.kalman, filter.ekf and filter.ukf all record P_xy,t then) at the current Θ and on
/// the same model binding. Storage is reused: after the first compute() on the same (T, n,
/// p, m_t) nothing is allocated.

#include <Eigen/Core>
#include <vector>

#include "estgraph/filter.hpp"
#include "estgraph/model.hpp"

namespace estgraph::estimation {

class InnovationSensitivity {
 public:
  /// Runs the recursion over epochs 1..T of `filtered` with the model's A_t, C_t
  /// (LinearDynamics) and p = model.parameter_dimension(). Throws
  ///   CapabilityError  when the model has no LinearDynamics;
  ///   ConfigError      when `filtered` carries no P_xy (the text says to set
  ///                    FilterResult::record_measurement_cross_covariance before run()), or
  ///                    when its epochs / sizes do not match the model;
  ///   NumericalError   when P_{t|t−1} or S_t is not positive definite, naming the matrix,
  ///                    the epoch and the smallest eigenvalue.
  /// Messages start with "innovation sensitivity: "; callers prefix their node.
  void compute(const Model& model, const FilterResult& filtered);

  /// p of the last compute().
  int parameter_dimension() const { return static_cast<int>(score_.size()); }
  /// T of the last compute().
  int epoch_count() const { return static_cast<int>(epoch_information_.size()) - 1; }

  /// g = ∂ℓ/∂Θ = −Σ_t J_tᵀ S_t⁻¹ ν_t, p.
  const Eigen::VectorXd& score() const { return score_; }
  /// I = Σ_t J_tᵀ S_t⁻¹ J_t, p x p, exactly symmetric.
  const Eigen::MatrixXd& information() const { return information_; }
  /// I_t = J_tᵀ S_t⁻¹ J_t, p x p, t = 0..T (entry 0 and epochs without measurements: 0). The
  /// information of a phase of the trajectory is the sum over its epochs.
  const std::vector<Eigen::MatrixXd>& epoch_information() const { return epoch_information_; }
  /// Σ_{t = first..last} I_t (p x p; first and last clamped to 0..T; allocates its result).
  Eigen::MatrixXd information_between(int first, int last) const;
  /// J_t = ∂ν_t/∂Θ, m_t x p, t = 0..T (entry 0 and epochs without measurements: 0 x p).
  const std::vector<Eigen::MatrixXd>& innovation_jacobian() const { return innovation_jacobian_; }
  /// D_T = ∂x̂_{T|T}/∂Θ, n x p.
  const Eigen::MatrixXd& final_state_sensitivity() const { return D_; }
  /// log p(y_{1:T} | Θ), copied from the FilterResult.
  double log_likelihood() const { return log_likelihood_; }

 private:
  Eigen::VectorXd score_;
  Eigen::MatrixXd information_;
  std::vector<Eigen::MatrixXd> epoch_information_;
  std::vector<Eigen::MatrixXd> innovation_jacobian_;
  double log_likelihood_ = 0.0;

  // Workspace.
  Eigen::MatrixXd D_;              ///< n x p, D_t (after the update)
  Eigen::MatrixXd D_predicted_;    ///< n x p, D⁻_t, then L_P⁻¹ D⁻_t
  Eigen::MatrixXd state_lower_;    ///< n x n, L_P
  Eigen::MatrixXd innovation_lower_;  ///< m_max x m_max, L_S in its top-left m_t x m_t
  Eigen::MatrixXd whitened_cross_;    ///< n x m_max, L_P⁻¹ P_xy, then (L_S⁻¹ P_xyᵀ)ᵀ
  Eigen::MatrixXd whitened_jacobian_; ///< m_max x p, J̃_t = L_S⁻¹ J_t
  Eigen::VectorXd whitened_innovation_;  ///< m_max, ν̃_t
};

}  // namespace estgraph::estimation
