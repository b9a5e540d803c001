#include "estgraph/estimation/unscented_prediction.hpp"

#include <string>

#include "estgraph/error.hpp"
#include "estgraph/estimation/covariance.hpp"
#include "estgraph/estimation/unscented_transform.hpp"

namespace estgraph::estimation {

void UnscentedPrediction::resize(const SigmaPointSet& set) {
  set_ = set;
  const int n = set.state_dimension();
  const int N = set.point_count();
  sigma_.resize(n, N);
  propagated_.resize(n, N);
  difference_.resize(n, n);
}

void UnscentedPrediction::predict_unscented(const Model& model, int t,
                                            const Eigen::Ref<const Eigen::VectorXd>& x,
                                            const Eigen::Ref<const Eigen::MatrixXd>& lower_factor,
                                            Eigen::Ref<Eigen::VectorXd> x_predicted,
                                            Eigen::Ref<Eigen::MatrixXd> P_predicted,
                                            Eigen::Ref<Eigen::MatrixXd> cross) {
  set_.generate(x, lower_factor, sigma_);                 // eq. (8)
  model.propagate(t, sigma_, propagated_);                // eq. (9), all points in one call
  center_sigma_points(set_, propagated_, x_predicted);    // eq. (10)
  unscented_covariance(set_, propagated_, P_predicted);   // eq. (11)
  P_predicted += model.process_noise(t);
  unscented_cross_covariance_from_factor(set_, lower_factor, propagated_, difference_, cross);
}

void UnscentedPrediction::predict_linear(const Model& model, const LinearDynamics& dynamics, int t,
                                         const Eigen::Ref<const Eigen::VectorXd>& theta,
                                         const Eigen::Ref<const Eigen::VectorXd>& x,
                                         const Eigen::Ref<const Eigen::MatrixXd>& P,
                                         Eigen::Ref<Eigen::VectorXd> x_predicted,
                                         Eigen::Ref<Eigen::MatrixXd> P_predicted,
                                         Eigen::Ref<Eigen::MatrixXd> cross) {
  const Eigen::MatrixXd& A = dynamics.transition_matrix(t);
  // The small-matrix kernels of covariance.hpp (plain loops; Eigen's GEMM packs at n ≈ 10).
  // eq. (1): x_t = A_t x_{t-1} + u_t − C_t Θ.
  multiply(A, x, x_predicted);
  x_predicted += dynamics.known_input(t);
  if (theta.size() > 0) {
    auto C_theta = difference_.col(0);  // workspace (difference_ is n x n)
    multiply(dynamics.parameter_matrix(t), theta, C_theta);
    x_predicted -= C_theta;
  }
  // C = P Aᵀ, then P⁻ = A C + Q (A P Aᵀ, its lower triangle mirrored): no transpose.
  multiply_transposed(P, A, cross);
  multiply_lower(A, cross, P_predicted);
  mirror_lower_triangle(P_predicted);
  P_predicted += model.process_noise(t);
}

void check_linear_dynamics(const Model& model, const LinearDynamics& dynamics, int t,
                           Eigen::Index parameter_dimension) {
  const Eigen::Index n = model.state_dimension();
  const Eigen::MatrixXd& A = dynamics.transition_matrix(t);
  const Eigen::VectorXd& u = dynamics.known_input(t);
  if (A.rows() != n || A.cols() != n || u.size() != n)
    throw ConfigError("linear dynamics at epoch " + std::to_string(t) + ": A_t is " +
                      std::to_string(A.rows()) + " x " + std::to_string(A.cols()) +
                      " and u_t has size " + std::to_string(u.size()) + ", expected " +
                      std::to_string(n) + " x " + std::to_string(n) + " and " + std::to_string(n));
  if (parameter_dimension > 0) {
    const Eigen::MatrixXd& C = dynamics.parameter_matrix(t);
    if (C.rows() != n || C.cols() != parameter_dimension)
      throw ConfigError("linear dynamics at epoch " + std::to_string(t) + ": C_t is " +
                        std::to_string(C.rows()) + " x " + std::to_string(C.cols()) +
                        ", expected " + std::to_string(n) + " x " +
                        std::to_string(parameter_dimension));
  }
}

}  // namespace estgraph::estimation
