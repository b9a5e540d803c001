#pragma once
/// \file unscented_prediction.hpp
/// The prediction step x_{t-1|t-1} → x_{t|t-1} of a Gaussian filter, shared by filter.ukf and
/// smoother.urts (Särkkä 2008 recomputes exactly this step in the backward pass):
///
///   unscented (eqs. (8)–(11) of the seed paper, additive process noise):
///     χ = sigma points of N(x, L Lᵀ);  χ⁻ = f_t(χ);  x⁻ = Σ W^(m) χ⁻;
///     P⁻ = Σ W^(c) δχ⁻ δχ⁻ᵀ + Q_t;     C = Σ W^(c) (χ − x)(χ⁻ − x⁻)ᵀ = Cov(x_{t-1}, x_t)
///
///   exact, when the model declares linear dynamics x_t = A_t x + u_t − C_t Θ + w_t (eq. (1)):
///     x⁻ = A x + u − C Θ;  P⁻ = A P Aᵀ + Q;  C = P Aᵀ
///
/// The unscented transform of a linear map is exact, so both give the same numbers (to
/// round-off); the linear form costs two n x n products instead of N model evaluations.
/// All work happens in preallocated storage: after resize() nothing allocates.

#include <Eigen/Core>

#include "estgraph/estimation/sigma_point_set.hpp"
#include "estgraph/model.hpp"

namespace estgraph::estimation {

class UnscentedPrediction {
 public:
  /// Sizes the workspace for a rule (n x N sigma points). Cheap when nothing changed.
  void resize(const SigmaPointSet& set);
  const SigmaPointSet& sigma_points() const { return set_; }

  /// Unscented prediction from N(x, L Lᵀ) with L the lower Cholesky factor of P_{t-1|t-1}
  /// (zeros above the diagonal). x_predicted (n), P_predicted (n x n, exactly symmetric),
  /// cross (n x n) must be sized by the caller.
  void predict_unscented(const Model& model, int t, const Eigen::Ref<const Eigen::VectorXd>& x,
                         const Eigen::Ref<const Eigen::MatrixXd>& lower_factor,
                         Eigen::Ref<Eigen::VectorXd> x_predicted,
                         Eigen::Ref<Eigen::MatrixXd> P_predicted, Eigen::Ref<Eigen::MatrixXd> cross);

  /// Exact prediction for linear dynamics; `theta` is the model's Θ (size p, may be empty).
  void predict_linear(const Model& model, const LinearDynamics& dynamics, int t,
                      const Eigen::Ref<const Eigen::VectorXd>& theta,
                      const Eigen::Ref<const Eigen::VectorXd>& x,
                      const Eigen::Ref<const Eigen::MatrixXd>& P,
                      Eigen::Ref<Eigen::VectorXd> x_predicted,
                      Eigen::Ref<Eigen::MatrixXd> P_predicted, Eigen::Ref<Eigen::MatrixXd> cross);

  /// The propagated points' deviations χ⁻ − x⁻ of the last unscented prediction (n x N).
  const Eigen::MatrixXd& propagated_deviations() const { return propagated_; }

 private:
  SigmaPointSet set_;
  Eigen::MatrixXd sigma_;       ///< n x N
  Eigen::MatrixXd propagated_;  ///< n x N
  Eigen::MatrixXd product_;     ///< n x n (unused since the linear prediction needs no A P; kept for the layout)
  Eigen::MatrixXd difference_;  ///< n x n, δ₊ − δ₋
};

/// Throws ConfigError unless `dynamics` of the model at epoch t have the expected sizes
/// (A: n x n, C: n x p, u: n) — a check the filters run once per pass, not per epoch.
void check_linear_dynamics(const Model& model, const LinearDynamics& dynamics, int t,
                           Eigen::Index parameter_dimension);

}  // namespace estgraph::estimation
