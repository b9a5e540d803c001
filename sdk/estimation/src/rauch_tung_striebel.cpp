#include "estgraph/estimation/rauch_tung_striebel.hpp"

#include <string>

#include "estgraph/error.hpp"
#include "estgraph/estimation/cholesky_factorization.hpp"
#include "estgraph/estimation/covariance.hpp"

namespace estgraph::estimation {

void RauchTungStriebelBackwardPass::run(const FilterResult& filtered, SmootherResult& result) {
  check_filtered(filtered, true);
  prepare(filtered, result);
  for (int t = filtered.epoch_count() - 1; t >= 0; --t) {
    const size_t next = static_cast<size_t>(t + 1);
    step(filtered, t,
         PredictionView{filtered.predicted_mean[next].data(), filtered.predicted_covariance[next].data(),
                        filtered.cross_covariance[next].data()},
         result);
  }
}

void RauchTungStriebelBackwardPass::check_filtered(const FilterResult& filtered,
                                                   bool needs_stored_prediction) const {
  const int T = filtered.epoch_count();
  if (T < 0) throw NumericalError("the filter result is empty (no epoch, not even the prior)");
  const size_t count = static_cast<size_t>(T + 1);
  const bool complete =
      filtered.filtered_mean.size() == count && filtered.filtered_covariance.size() == count &&
      (!needs_stored_prediction ||
       (filtered.predicted_mean.size() == count && filtered.predicted_covariance.size() == count &&
        filtered.cross_covariance.size() == count));
  if (!complete)
    throw NumericalError(
        "the filter result is incomplete (the backward pass needs the filtered means and "
        "covariances" +
        std::string(needs_stored_prediction
                        ? ", the predicted means and covariances and the prediction "
                          "cross-covariance"
                        : "") +
        " for all " + std::to_string(count) + " epochs)");
}

void RauchTungStriebelBackwardPass::prepare(const FilterResult& filtered, SmootherResult& result) {
  const int T = filtered.epoch_count();
  const size_t count = static_cast<size_t>(T + 1), last = static_cast<size_t>(T);
  const Eigen::Index n = filtered.filtered_mean[last].size();
  result.smoothed_mean.resize(count, n);  // no allocation when the sizes match
  result.smoothed_covariance.resize(count, n, n);
  result.lag_one_covariance.resize(count, n, n);
  result.gain.resize(count, n, n);
  lower_.resize(n, n);
  covariance_step_.resize(n, n);
  product_.resize(n, n);
  mean_step_.resize(n);

  result.smoothed_mean[last] = filtered.filtered_mean[last];
  result.smoothed_covariance[last] = filtered.filtered_covariance[last];
  result.gain[last].setZero();
  result.lag_one_covariance[0].setZero();
}

void RauchTungStriebelBackwardPass::step(const FilterResult& filtered, int t,
                                         const PredictionView& prediction, SmootherResult& result) {
  const size_t now = static_cast<size_t>(t), next = now + 1;
  const Eigen::Index n = lower_.rows();
  const Eigen::Map<const Eigen::MatrixXd> P_predicted(prediction.covariance, n, n);
  const Eigen::Map<const Eigen::MatrixXd> C(prediction.cross_covariance, n, n);
  const Eigen::Map<const Eigen::VectorXd> x_predicted(prediction.mean, n);
  if (filtered.filtered_mean[now].size() != n || filtered.filtered_covariance[now].rows() != n)
    throw NumericalError("epoch " + std::to_string(t + 1) +
                         " of the filter result has the wrong state dimension (expected " +
                         std::to_string(n) + ")");
  factor_lower_cholesky(P_predicted, lower_, "predicted covariance P_{t|t-1}", t + 1);
  // The small-matrix kernels of covariance.hpp: at n ≈ 10 Eigen's blocked triangular solves
  // and GEMM spend their time packing. J_t = C_{t+1} P_{t+1|t}⁻¹ = (C L⁻ᵀ) L⁻¹ by two
  // triangular solves from the right, eq. (18) in the general form.
  auto J = result.gain[now];
  J = C;
  solve_lower_transpose_right_in_place(lower_, J);
  solve_lower_right_in_place(lower_, J);

  // x_{t|T}, eq. (17).
  mean_step_ = result.smoothed_mean[next] - x_predicted;
  auto x_smoothed = result.smoothed_mean[now];
  multiply(J, mean_step_, x_smoothed);
  x_smoothed += filtered.filtered_mean[now];

  // P_{t|T} = P_{t|t} + J (P_{t+1|T} − P_{t+1|t}) Jᵀ, its lower triangle mirrored.
  covariance_step_ = result.smoothed_covariance[next] - P_predicted;
  multiply(J, covariance_step_, product_);
  auto P_smoothed = result.smoothed_covariance[now];
  multiply_transposed_lower(product_, J, P_smoothed);
  P_smoothed.triangularView<Eigen::Lower>() += filtered.filtered_covariance[now];
  mirror_lower_triangle(P_smoothed);

  // Lag-one covariance Cov(x_{t+1}, x_t | y_{1:T}) = P_{t+1|T} J_tᵀ.
  multiply_transposed(result.smoothed_covariance[next], J, result.lag_one_covariance[next]);
}

}  // namespace estgraph::estimation
