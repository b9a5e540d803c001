#pragma once
/// \file rauch_tung_striebel.hpp
/// The Rauch–Tung–Striebel backward pass, shared by every Gaussian smoother: smoother.rts
/// (Kalman filter and EKF results), smoother.urts (Särkkä 2008: the same form with the
/// sigma-point cross-covariance) and the EM learners.
///
/// For t = T−1 .. 0 (seed paper eqs. (17)–(18), in the general form):
///     J_t       = C_{t+1} P_{t+1|t}⁻¹,  C_{t+1} = Cov(x_t, x_{t+1} | y_{1:t})
///                 (= P_{t|t} A_{t+1}ᵀ for linear dynamics: J_l = P_{l|l} A_lᵀ P_{l+1|l}⁻¹)
///     x_{t|T}   = x_{t|t} + J_t (x_{t+1|T} − x_{t+1|t})
///     P_{t|T}   = P_{t|t} + J_t (P_{t+1|T} − P_{t+1|t}) J_tᵀ          (exactly symmetric)
///     P_{t+1,t|T} = Cov(x_{t+1}, x_t | y_{1:T}) = P_{t+1|T} J_tᵀ        (lag-one)
/// The prediction (x_{t+1|t}, P_{t+1|t}, C_{t+1}) is either the filter's stored one
/// (FilterResult::predicted_mean/predicted_covariance/cross_covariance[t+1]) or comes from a
/// callback, so a smoother that recomputes it (unscented RTS) produces it right where it is
/// used instead of storing it for all epochs first.

#include <Eigen/Core>

#include "estgraph/filter.hpp"
#include "estgraph/smoother.hpp"

namespace estgraph::estimation {

/// The prediction of one epoch t as the backward pass reads it: x_{t|t-1} (n values),
/// P_{t|t-1} (n x n) and C_t = Cov(x_{t-1}, x_t | y_{1:t-1}) (n x n), column-major, n the
/// state dimension of the filter result (e.g. VectorXd::data(), or an EpochArray entry's).
/// Non-owning.
struct PredictionView {
  const double* mean = nullptr;
  const double* covariance = nullptr;
  const double* cross_covariance = nullptr;
};

class RauchTungStriebelBackwardPass {
 public:
  /// Smooths with the filter's own stored prediction. Fills every field of `result` (T+1
  /// entries; lag_one_covariance[0] and gain[T] are zero). Storage of `result` and of the
  /// workspace is reused: after the first call with a given (T, n) nothing is allocated.
  /// Throws NumericalError naming the epoch (and the smallest eigenvalue) when a predicted
  /// covariance P_{t+1|t} is not positive definite, or when `filtered` is incomplete or of
  /// mixed dimension. Callers prefix the message with their node.
  void run(const FilterResult& filtered, SmootherResult& result);

  /// The same with the prediction of epoch t from `predict(t)` (a callable int ->
  /// PredictionView, called for t = T..1 once each; the pointers must stay valid until the
  /// next call). filtered.predicted_* and cross_covariance are not read.
  template <class Predict>
  void run(const FilterResult& filtered, const Predict& predict, SmootherResult& result) {
    check_filtered(filtered, false);
    prepare(filtered, result);
    for (int t = filtered.epoch_count() - 1; t >= 0; --t) step(filtered, t, predict(t + 1), result);
  }

 private:
  void check_filtered(const FilterResult& filtered, bool needs_stored_prediction) const;
  void prepare(const FilterResult& filtered, SmootherResult& result);
  /// Epoch t from epoch t+1, with the prediction of epoch t+1.
  void step(const FilterResult& filtered, int t, const PredictionView& next, SmootherResult& result);

  Eigen::MatrixXd lower_;            ///< n x n, Cholesky factor of P_{t+1|t}
  Eigen::MatrixXd gain_transpose_;   ///< unused (the gain is solved in place); kept for the layout
  Eigen::MatrixXd covariance_step_;  ///< n x n, P_{t+1|T} − P_{t+1|t}
  Eigen::MatrixXd product_;          ///< n x n, J_t (P_{t+1|T} − P_{t+1|t})
  Eigen::VectorXd mean_step_;        ///< n
};

}  // namespace estgraph::estimation
