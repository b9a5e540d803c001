#pragma once
/// \file kalman_filter.hpp
/// `filter.kalman`: the exact Kalman filter for models with linear dynamics and linear
/// measurements (LinearDynamics + LinearMeasurement):
///
///     prediction  x_{t|t-1} = A_t x_{t-1|t-1} + u_t − C_t Θ          (eq. (1), seed paper)
///                 C_t^x     = P_{t-1|t-1} A_tᵀ      (cross-covariance, for the RTS gain)
///                 P_{t|t-1} = A_t C_t^x + Q_t
///     update      S_t = H_t P_{t|t-1} H_tᵀ + R_t = L Lᵀ,  W = L⁻¹ H_t P_{t|t-1},  z = L⁻¹ r_t
///                 x_{t|t} = x_{t|t-1} + Wᵀ z,   P_{t|t} = P_{t|t-1} − Wᵀ W   (exactly symmetric)
///                 log p(y_t | y_{1:t-1}) = −½ (m_t log 2π + log|S_t| + ‖z‖²)
///
/// with r_t = y_t − H_t x_{t|t-1}. Epochs with m_t = 0 are prediction only. When the caller
/// sets FilterResult::record_measurement_cross_covariance, P_xy,t = P_{t|t-1} H_tᵀ (n x m_t)
/// is stored for every epoch (n x 0 without measurements); otherwise nothing is recorded. After the first
/// pass over a model nothing is allocated: result storage is reused and the workspaces are
/// members (one Cholesky factorization per measurement size).

#include <Eigen/Core>
#include <vector>

#include "estgraph/estimation/cholesky_factorization.hpp"
#include "estgraph/filter.hpp"
#include "estgraph/plugin.hpp"

namespace estgraph::plugins {

class KalmanFilter final : public Filter {
 public:
  static PluginManifest manifest();
  explicit KalmanFilter(const Parameters& params);
  void run(const Model& model, const RunContext& context, FilterResult& result) override;

 private:
  std::vector<estimation::CholeskyFactorization> factor_by_size_;  ///< index m_t
  Eigen::VectorXd theta_;             ///< p
  Eigen::VectorXd offset_;            ///< n, u_t − C_t Θ
  Eigen::MatrixXd HP_;                ///< m_max x n, H P_{t|t-1}, then W = L⁻¹ H P
  Eigen::VectorXd whitened_;          ///< m_max, z = L⁻¹ r
};

}  // namespace estgraph::plugins
