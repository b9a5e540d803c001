#pragma once
/// \file filter.hpp
/// A forward pass over all epochs of a bound model.

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "estgraph/epoch_array.hpp"
#include "estgraph/model.hpp"
#include "estgraph/run_context.hpp"
#include "estgraph/sigma_point_rule.hpp"

namespace estgraph {

/// Per-epoch Gaussian summaries of a forward pass. All arrays have T+1 entries indexed by
/// epoch t = 0..T; entry 0 holds the prior (filtered = predicted = (m_0, P_0), no innovation).
/// Each array is one contiguous block (epoch_array.hpp: entry t is an Eigen::Map) sized by
/// resize_for() from the model; storage is reused, so an EM loop or the runs of a campaign
/// allocate once.
struct FilterResult {
  std::vector<double> time;                          ///< s
  EpochVectors filtered_mean;                 ///< x_{t|t}, n
  EpochMatrices filtered_covariance;    ///< P_{t|t}, n x n
  EpochVectors predicted_mean;               ///< x_{t|t-1}, n
  EpochMatrices predicted_covariance;  ///< P_{t|t-1}, n x n
  /// Cov(x_{t-1}, x_t | y_{1:t-1}), n x n: the cross-covariance of the prediction step
  /// (P_{t-1|t-1} A_tᵀ for linear dynamics). RTS-type smoothers use it for their gain.
  EpochMatrices cross_covariance;
  EpochVectors innovation;                 ///< y_t − ŷ_{t|t-1}, m_t
  EpochMatrices innovation_covariance;  ///< S_t, m_t x m_t
  /// Set by the caller before run() to ask for measurement_cross_covariance (learners'
  /// sensitivity recursion, estimation/innovation_sensitivity.hpp). Off: nothing is recorded
  /// and nothing costs.
  bool record_measurement_cross_covariance = false;
  /// P_xy,t = Cov(x_t, y_t | y_{1:t-1}), n x m_t, t = 0..T (entry 0 and epochs without
  /// measurements: n x 0); empty unless record_measurement_cross_covariance. The gain is
  /// K_t = P_xy,t S_t⁻¹ and the (statistical) linearisation of h_t is H_t = P_xy,tᵀ P_{t|t-1}⁻¹
  /// (exactly P_{t|t-1} H_tᵀ for the Kalman filter and the EKF).
  EpochMatrices measurement_cross_covariance;
  /// The sigma-point rule of the pass, set by sigma-point filters (filter.ukf); empty for
  /// filters without sigma points (filter.kalman, filter.ekf). resize_for() clears it.
  std::optional<SigmaPointRuleChoice> sigma_points;
  /// log N(innovation_t; 0, S_t), t = 0..T: the terms of log_likelihood (0 at t = 0 and at
  /// epochs without measurements). resize_for() zeroes them.
  std::vector<double> epoch_log_likelihood;
  /// log p(y_{1:T} | Θ) = Σ_t log N(innovation_t; 0, S_t) (prediction-error decomposition).
  double log_likelihood = 0.0;

  int epoch_count() const { return static_cast<int>(filtered_mean.size()) - 1; }
  /// Sizes every per-epoch entry for a model (no-op when the sizes already match).
  void resize_for(const Model& model);
  /// The start of a forward pass: resize_for(model), then epoch 0 = the prior (m_0, P_0) at
  /// t_0 with zero cross-covariance, and log_likelihood = 0. Throws ConfigError "<plugin>
  /// (node '<node>'): the model's prior has mean of size ..." when m_0 or P_0 does not have
  /// the state dimension. Allocates nothing once the sizes match.
  void start(const Model& model, const char* plugin, const std::string& node);
};

class Filter : public Plugin {
 public:
  ~Filter() override;
  PluginKind kind() const final { return PluginKind::Filter; }
  /// Runs the forward pass with the model's current Θ. Throws NumericalError naming the epoch
  /// if a covariance is not positive definite.
  virtual void run(const Model& model, const RunContext& context, FilterResult& result) = 0;
};

}  // namespace estgraph
