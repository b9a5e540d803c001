#pragma once
/// \file parameter_m_step.hpp
/// The Θ-part of the EM M-step for x_t = A_t x_{t−1} + u_t − C_t Θ + w_t, w_t ~ N(0, Q_t)
/// (seed paper eqs. (6)–(7)). Only the smoothed means enter:
///
///     Θ̂ = argmin_Θ Σ_t ‖L_t⁻¹ (C_t Θ − e_t)‖²,   e_t = A_t x̂_{t−1|T} + u_t − x̂_{t|T},
///
/// with Q_t = L_t L_tᵀ. Its normal equations are eq. (7): M Θ = Σ C_tᵀ Q_t⁻¹ e_t with
/// M = Σ C_tᵀ Q_t⁻¹ C_t. M is never formed nor inverted: the whitened C̃_t = L_t⁻¹ C_t of all
/// epochs are stacked (nT x p) and factored once per linearisation as C̃ D⁻¹ = Q R
/// (D = its column norms, so that b_a in m/s² and b_g in rad/s do not set the conditioning)
/// followed by an SVD of the p x p R. Each M-step is then one whitening of e_t and a p-vector
/// product. cond(M) = cond(C̃)² is reported both raw and after the column scaling.
///
/// A block M-step (the paper's variant, §3.1) minimises the same sum over the parameters of
/// one block with the others fixed: exactly the conditional maximum of (6).
///
/// Singular M (a direction of Θ that no C_t reaches): the step is taken in the observable
/// subspace only (pseudo-inverse on the scaled problem) and unobservable() names the missing
/// directions by their parameters, so nothing becomes NaN.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "estgraph/model.hpp"
#include "estgraph/smoother.hpp"

namespace estgraph::plugins {

class ParameterMStep {
 public:
  /// Factors every Q_t, whitens C_t and factors the stack (once per linearisation: call again
  /// after the model is relinearised). `blocks` lists the parameter indices of each block
  /// (may be empty when only full() is used). Throws NumericalError naming the epoch when a
  /// Q_t is not positive definite.
  void prepare(const Model& model, const LinearDynamics& dynamics,
               const std::vector<std::vector<int>>& blocks, const std::vector<std::string>& names);

  /// Eq. (7): theta ← argmin over all parameters, from the smoothed means of `smoothed`.
  void full(const SmootherResult& smoothed, Eigen::VectorXd& theta);
  /// Block b of prepare(): theta(block) ← argmin with the other entries of theta fixed.
  void block(int b, const SmootherResult& smoothed, Eigen::VectorXd& theta);

  /// D: the column norms of the stacked whitened C (p), the natural scale of Θ's components
  /// (a unit change of D_i Θ_i weighs alike in every component).
  const Eigen::VectorXd& column_scale() const { return column_scale_; }
  /// Condition number of M (2-norm), and of D⁻¹ M D⁻¹ (column-scaled).
  double condition_number() const { return condition_; }
  double scaled_condition_number() const { return scaled_condition_; }
  /// Directions of Θ that M does not determine, e.g. "b_a_x[m/s^2] + 0.71 b_g_y[rad/s]";
  /// empty when M has full rank.
  const std::vector<std::string>& unobservable() const { return unobservable_; }

 private:
  void whiten_residuals(const SmootherResult& smoothed);  // z_ ← Qᵀ ẽ

  const Model* model_ = nullptr;
  const LinearDynamics* dynamics_ = nullptr;
  int n_ = 0, p_ = 0, T_ = 0;
  std::vector<Eigen::MatrixXd> noise_lower_;  ///< L_t, t = 1..T (index t − 1)
  Eigen::MatrixXd orthonormal_;               ///< Q of the stacked whitened C (nT x p)
  Eigen::VectorXd column_scale_;              ///< D, p
  Eigen::MatrixXd full_solve_;                ///< D⁻¹ R⁺ (p x p): Θ = full_solve_ z
  std::vector<Eigen::MatrixXd> block_solve_;  ///< per block: pseudo-inverse of R_{:,B} D_B⁻¹
  std::vector<std::vector<int>> blocks_;
  Eigen::MatrixXd triangular_;                ///< R_s of the column-scaled stack (p x p)
  Eigen::MatrixXd unscaled_triangular_;       ///< R = R_s D (acts on Θ in its units)
  Eigen::VectorXd residual_;                  ///< ẽ stacked (nT)
  Eigen::VectorXd z_;                         ///< Qᵀ ẽ (p)
  Eigen::VectorXd epoch_residual_;            ///< e_t (n)
  double condition_ = 0.0, scaled_condition_ = 0.0;
  std::vector<std::string> unobservable_;
};

}  // namespace estgraph::plugins
