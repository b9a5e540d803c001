#pragma once
/// \file unscented_kalman_filter.hpp
/// `filter.ukf`: the unscented Kalman filter of eqs. (8)–(16) of the seed paper with additive
/// process and measurement noise (Julier & Uhlmann 1997; Van der Merwe & Wan 2001).
///
/// Per epoch t = 1..T:
///   prediction   sigma points of N(x_{t-1|t-1}, P_{t-1|t-1}) through f_t (eqs. (8)–(11)), or,
///                when the model declares linear dynamics and `linear_prediction` allows it,
///                the exact x⁻ = A x + u − C Θ, P⁻ = A P Aᵀ + Q (same numbers, cheaper);
///   update       sigma points REDRAWN from N(x_{t|t-1}, P_{t|t-1}) (so that Q_t is seen by
///                the measurement transform), through h_t (eqs. (12)–(14)), then
///                K = P_XY S⁻¹, x = x⁻ + K ν (15), P = P⁻ − K S Kᵀ (16).
///   m_t = 0      prediction only (filtered = predicted).
/// With FilterResult::record_measurement_cross_covariance set, the P_XY of eq. (15) (n x m_t)
/// is stored per epoch (n x 0 without measurements); off, nothing is recorded.
///
/// Eq. (16) is evaluated in square-root form: with S = L_S L_Sᵀ and W = L_S⁻¹ P_XYᵀ,
/// K ν = Wᵀ (L_S⁻¹ ν) and K S Kᵀ = Wᵀ W, an exactly symmetric rank-m downdate. The same
/// whitened innovation gives log N(ν; 0, S) for the log-likelihood.
///
/// A covariance that is not positive definite stops the filter with NumericalError naming the
/// epoch, the matrix and its smallest eigenvalue — unless `repair: nearest_pd` is chosen, which
/// replaces it by the nearest positive-definite matrix (Higham 1988, eigenvalues raised to a
/// floor), counts each repair (counter "covariance_repairs") and warns once per pass listing
/// the epochs. Nothing is ever repaired silently.
///
/// Hot path: all sigma points of an epoch go through the model in one batched call; every
/// buffer is sized once per pass, so a pass allocates nothing after the first one.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "estgraph/estimation/cholesky_factorization.hpp"
#include "estgraph/estimation/sigma_point_set.hpp"
#include "estgraph/estimation/unscented_prediction.hpp"
#include "estgraph/filter.hpp"
#include "estgraph/plugin.hpp"

#include "covariance_repair.hpp"

namespace estgraph::plugins {

class UnscentedKalmanFilter final : public Filter {
 public:
  enum class LinearPrediction { Auto, On, Off };

  static PluginManifest manifest();
  explicit UnscentedKalmanFilter(const Parameters& params);

  void run(const Model& model, const RunContext& context, FilterResult& result) override;

  /// The rule used in the last pass (valid after run()).
  const estimation::SigmaPointSet& sigma_points() const { return set_; }
  /// True if the last pass used the exact linear prediction.
  bool used_linear_prediction() const { return used_linear_prediction_; }

 private:
  void prepare(const Model& model, int max_measurements);
  /// Where a covariance that is to be factored comes from, for the failure message.
  struct CovarianceOrigin {
    /// The measurement-updated covariance P is made from (P itself for a filtered covariance,
    /// P_{t-1|t-1} for an exact linear prediction), and the epoch of that update (0: none).
    const double* updated = nullptr;  ///< its values, updated_size x updated_size
    Eigen::Index updated_size = 0;
    int update_epoch = 0;
    /// For S_t = Σ W^(c) δδᵀ + R_t: the noise covariance R_t.
    const Eigen::MatrixXd* added_noise = nullptr;
  };
  /// L ← chol(P) (lower, zeros above). On failure: NumericalError naming the matrix, the
  /// epoch, the smallest eigenvalue and — from `origin` — where definiteness was lost and what
  /// to change; or, with repair: nearest_pd, P repaired in place.
  void factor_covariance(Eigen::Ref<Eigen::MatrixXd> P, Eigen::Ref<Eigen::MatrixXd> L,
                         const char* what, int t, const CovarianceOrigin& origin);
  /// The failure path of factor_covariance: why P is not positive definite, "" if unknown.
  std::string explain_indefinite(const CovarianceOrigin& origin) const;

  std::string node_;
  estimation::SigmaPointRule rule_;
  estimation::SigmaPointParameters rule_parameters_;
  LinearPrediction linear_prediction_ = LinearPrediction::Auto;
  CovarianceRepair repair_;

  // Workspace, sized in prepare().
  estimation::SigmaPointSet set_;
  estimation::UnscentedPrediction prediction_;
  Eigen::MatrixXd state_lower_;      ///< n x n, Cholesky factor of P_{t-1|t-1} or P_{t|t-1}
  Eigen::MatrixXd innovation_lower_; ///< m_max x m_max, factor of S_t in its top-left m x m
  Eigen::MatrixXd difference_;       ///< m_max x n, δ₊ − δ₋ of the measurement points
  Eigen::MatrixXd sigma_;            ///< n x N, redrawn points for the update
  Eigen::MatrixXd measured_;         ///< m_max x N
  Eigen::MatrixXd cross_;            ///< n x m_max, P_XY, then Wᵀ = P_XY L_S⁻ᵀ in place
  Eigen::VectorXd whitened_innovation_;  ///< m_max
  Eigen::VectorXd predicted_measurement_;  ///< m_max
  Eigen::VectorXd theta_;
  bool used_linear_prediction_ = false;
};

}  // namespace estgraph::plugins
