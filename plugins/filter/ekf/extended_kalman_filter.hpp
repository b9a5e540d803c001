#pragma once
/// \file extended_kalman_filter.hpp
/// `filter.ekf`: the extended Kalman filter with additive noise.
///
///   prediction  x⁻ = f_t(x),  F = ∂f_t/∂x at x,  P⁻ = F P Fᵀ + Q_t,  C = P Fᵀ (cross-covariance
///               for the RTS smoother);
///   update      ŷ = h_t(x⁻),  H = ∂h_t/∂x at x⁻,  ν = y − ŷ (normalized, e.g. wrapped angles),
///               S = H P⁻ Hᵀ + R_t,  K = P⁻ Hᵀ S⁻¹,  x = x⁻ + K ν,  P = P⁻ − K S Kᵀ
///               (square-root form: W = L_S⁻¹ H P⁻, P = P⁻ − Wᵀ W, exactly symmetric);
///   m_t = 0     prediction only.
/// With FilterResult::record_measurement_cross_covariance set, P_xy,t = P⁻ Hᵀ (n x m_t) is
/// stored per epoch (n x 0 without measurements); off, nothing is recorded.
///
/// Jacobians (`jacobians: auto`): the model's analytic ones when it provides the Jacobians
/// capability; otherwise A_t / H_t when it declares linear dynamics / measurements; otherwise
/// central differences on the batched model functions (all perturbed points in one call;
/// `difference_order: fourth` (default) 4n points, steps ε^{1/5} · max(|x_i|, √P_ii), about
/// 1e-11 relative error on smooth functions; `second` 2n points, steps ε^{1/3} · …, about
/// 1e-9). `analytic` requires the capability, `numerical` always differentiates numerically. The log-likelihood is Σ log N(ν_t; 0, S_t).

#include <Eigen/Core>
#include <string>
#include <vector>

#include "estgraph/estimation/cholesky_factorization.hpp"
#include "estgraph/estimation/numerical_jacobian.hpp"
#include "estgraph/filter.hpp"
#include "estgraph/plugin.hpp"

namespace estgraph::plugins {

class ExtendedKalmanFilter final : public Filter {
 public:
  enum class JacobianSource { Auto, Analytic, Numerical };
  /// How the last pass obtained each Jacobian.
  enum class JacobianUsed { Analytic, Linear, Numerical };

  static PluginManifest manifest();
  explicit ExtendedKalmanFilter(const Parameters& params);

  void run(const Model& model, const RunContext& context, FilterResult& result) override;

  JacobianUsed dynamics_jacobian_used() const { return dynamics_used_; }
  JacobianUsed measurement_jacobian_used() const { return measurement_used_; }

 private:
  void prepare(int n, int max_measurements);

  std::string node_;
  JacobianSource source_ = JacobianSource::Auto;
  estimation::DifferenceOrder order_ = estimation::DifferenceOrder::Fourth;
  double relative_step_;
  JacobianUsed dynamics_used_ = JacobianUsed::Numerical;
  JacobianUsed measurement_used_ = JacobianUsed::Numerical;

  // Workspace, sized in prepare().
  std::vector<estimation::CholeskyFactorization> innovation_factors_;  ///< one per m
  Eigen::MatrixXd F_;               ///< n x n
  Eigen::MatrixXd FP_;              ///< n x n, F P
  Eigen::MatrixXd H_;               ///< m_max x n
  Eigen::MatrixXd PHt_;             ///< n x m_max, P⁻ Hᵀ
  Eigen::MatrixXd whitened_;        ///< m_max x n, W = L_S⁻¹ H P⁻
  Eigen::VectorXd whitened_innovation_;  ///< m_max
  Eigen::VectorXd predicted_measurement_;  ///< m_max
  Eigen::VectorXd steps_, scale_;   ///< n
  Eigen::MatrixXd points_;          ///< n x 4n (fourth order) or n x 2n
  Eigen::MatrixXd values_;          ///< max(n, m_max) x (4n or 2n)
};

}  // namespace estgraph::plugins
