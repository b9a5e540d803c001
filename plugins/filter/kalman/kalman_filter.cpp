#include "kalman_filter.hpp"

#include <algorithm>
#include <string>

#include "estgraph/error.hpp"
#include "estgraph/estimation/covariance.hpp"
#include "estgraph/estimation/gaussian.hpp"

namespace estgraph::plugins {

PluginManifest KalmanFilter::manifest() {
  PluginManifest m;
  m.name = "filter.kalman";
  m.kind = PluginKind::Filter;
  m.version = "1.0.0";
  m.description = "Exact Kalman filter for linear-Gaussian models (square-root form update)";
  return m;
}

KalmanFilter::KalmanFilter(const Parameters&) {}

void KalmanFilter::run(const Model& model, const RunContext& context, FilterResult& result) {
  const LinearDynamics* dynamics = model.linear_dynamics();
  const LinearMeasurement* measurement = model.linear_measurement();
  if (dynamics == nullptr || measurement == nullptr)
    throw CapabilityError(
        node_label("filter.kalman", context.node) + " needs a linear model, but the model " +
        "does not provide " +
        (dynamics == nullptr && measurement == nullptr
             ? std::string("LinearDynamics (A_t, C_t, u_t) nor LinearMeasurement (H_t)")
             : dynamics == nullptr ? std::string("LinearDynamics (A_t, C_t, u_t)")
                                   : std::string("LinearMeasurement (H_t)")) +
        "; use filter.ekf or filter.ukf for a nonlinear model");

  const int n = model.state_dimension();
  const int T = model.epoch_count();
  result.start(model, "filter.kalman", context.node);

  int m_max = 0;
  for (int t = 1; t <= T; ++t) m_max = std::max(m_max, model.measurement_dimension(t));
  if (static_cast<int>(factor_by_size_.size()) < m_max + 1) factor_by_size_.resize(m_max + 1);
  if (HP_.rows() < m_max || HP_.cols() != n) HP_.resize(m_max, n);
  if (whitened_.size() < m_max) whitened_.resize(m_max);
  offset_.resize(n);
  theta_ = model.parameters();

  double log_likelihood = 0.0;

  for (int t = 1; t <= T; ++t) {
    result.time[t] = model.epoch_time(t);
    const Eigen::MatrixXd& A = dynamics->transition_matrix(t);
    const Eigen::MatrixXd& C = dynamics->parameter_matrix(t);
    const Eigen::MatrixXd& Q = model.process_noise(t);
    if (A.rows() != n || A.cols() != n || Q.rows() != n || Q.cols() != n || C.rows() != n ||
        C.cols() != theta_.size())
      throw DataError(node_label("filter.kalman", context.node) + ": at epoch " +
                      std::to_string(t) + " the model gives A " + std::to_string(A.rows()) + "x" +
                      std::to_string(A.cols()) + ", C " + std::to_string(C.rows()) + "x" +
                      std::to_string(C.cols()) + ", Q " + std::to_string(Q.rows()) + "x" +
                      std::to_string(Q.cols()) + " for n = " + std::to_string(n) +
                      " states and p = " + std::to_string(theta_.size()) + " parameters");

    // Prediction, eq. (1).
    offset_ = dynamics->known_input(t);
    if (theta_.size() > 0) offset_.noalias() -= C * theta_;
    auto x_predicted = result.predicted_mean[t];
    x_predicted.noalias() = A * result.filtered_mean[t - 1];
    x_predicted += offset_;
    auto cross = result.cross_covariance[t];
    cross.noalias() = result.filtered_covariance[t - 1] * A.transpose();
    auto P_predicted = result.predicted_covariance[t];
    P_predicted = Q;
    P_predicted.noalias() += A * cross;
    estimation::symmetrize(P_predicted);

    auto x = result.filtered_mean[t];
    auto P = result.filtered_covariance[t];
    x = x_predicted;
    P = P_predicted;
    const int m = model.measurement_dimension(t);
    if (m == 0) continue;  // prediction only

    const Eigen::MatrixXd& H = measurement->measurement_matrix(t);
    const Eigen::MatrixXd& R = model.measurement_noise(t);
    const Eigen::VectorXd& y = model.measurement(t);
    if (H.rows() != m || H.cols() != n || R.rows() != m || R.cols() != m || y.size() != m)
      throw DataError(node_label("filter.kalman", context.node) + ": at epoch " +
                      std::to_string(t) + " the model gives m_t = " + std::to_string(m) +
                      " but y has " + std::to_string(y.size()) + " entries, H is " +
                      std::to_string(H.rows()) + "x" + std::to_string(H.cols()) + ", R is " +
                      std::to_string(R.rows()) + "x" + std::to_string(R.cols()));

    auto innovation = result.innovation[t];
    innovation = y;
    innovation.noalias() -= H * x_predicted;
    model.normalize_measurement_differences(t, innovation);

    auto HP = HP_.topRows(m);
    HP.noalias() = H * P_predicted;
    // P_xy,t = P_{t|t-1} H_tᵀ (= (H P)ᵀ, P_{t|t-1} being exactly symmetric), before whitening.
    if (result.record_measurement_cross_covariance)
      result.measurement_cross_covariance[t] = HP.transpose();
    auto S = result.innovation_covariance[t];
    S = R;
    S.noalias() += HP * H.transpose();
    estimation::symmetrize(S);

    estimation::CholeskyFactorization& factor = factor_by_size_[static_cast<size_t>(m)];
    factor.compute(S, "innovation covariance S_t", t);
    factor.solve_lower_in_place(HP);  // W = L⁻¹ H P_{t|t-1}
    auto z = whitened_.head(m);
    z = innovation;
    factor.solve_lower_in_place(z);

    x.noalias() += HP.transpose() * z;
    estimation::subtract_gram(P, HP);
    const double term =
        estimation::gaussian_log_density_from_whitened(m, factor.log_determinant(), z.squaredNorm());
    result.epoch_log_likelihood[static_cast<std::size_t>(t)] = term;
    log_likelihood += term;
  }
  result.log_likelihood = log_likelihood;
}

}  // namespace estgraph::plugins
