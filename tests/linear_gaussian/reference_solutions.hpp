#pragma once
// Independent reference computations for a time-invariant linear-Gaussian model — written
// without any Kalman recursion, from the joint Gaussian of all states and measurements:
//
//  (1) Smoothing as one weighted least-squares problem over X = [x_0; …; x_T]:
//        min ‖x_0 − m_0‖²_{P0⁻¹} + Σ_t ‖x_t − A x_{t−1} − b‖²_{Q⁻¹} + Σ_t ‖y_t − H_t x_t‖²_{R_t⁻¹}
//      with b = u − C Θ. Its normal equations Λ X = η are block tridiagonal; the solution is the
//      smoothed mean and Λ⁻¹ is the smoothed joint covariance (blocks P_{t|T}, P_{t,t−1|T}).
//  (2) The log-likelihood as the density of the stacked measurement vector Y ~ N(μ_Y, Σ_Y),
//      with μ_Y and Σ_Y built explicitly from the prior moments of X.
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <vector>

#include "estgraph/data_set.hpp"

namespace reference {

struct LinearGaussianProblem {
  Eigen::MatrixXd A, Q, P0;
  Eigen::VectorXd m0, b;               ///< b = u − C Θ
  std::vector<Eigen::MatrixXd> H, R;   ///< per epoch 1..T at index t−1 (m_t may be 0)
  std::vector<Eigen::VectorXd> y;      ///< per epoch 1..T at index t−1
  int n() const { return static_cast<int>(A.rows()); }
  int T() const { return static_cast<int>(y.size()); }
};

/// The problem of a time-invariant model x_t = A x + u + B Θ + w, y_t = H_{r_t} x_t + v over a
/// data set: r_t = epoch.ids (all rows of H when ids is empty and y has m entries).
LinearGaussianProblem problem_from_data(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                        const Eigen::VectorXd& theta, const Eigen::VectorXd& u,
                                        const Eigen::MatrixXd& Q, const Eigen::MatrixXd& H,
                                        const Eigen::MatrixXd& R, const Eigen::VectorXd& m0,
                                        const Eigen::MatrixXd& P0, const estgraph::DataSet& data);

/// Information matrix Λ ((T+1)n square, sparse) and right-hand side η of the normal equations.
void normal_equations(const LinearGaussianProblem& problem, Eigen::SparseMatrix<double>& Lambda,
                      Eigen::VectorXd& eta);

struct DenseSmoothing {
  std::vector<Eigen::VectorXd> mean;             ///< x_{t|T}
  std::vector<Eigen::MatrixXd> covariance;       ///< P_{t|T}
  std::vector<Eigen::MatrixXd> lag_one;          ///< Cov(x_t, x_{t−1}|Y), t ≥ 1
};
/// Dense LDLT solve and dense inverse of Λ (small problems).
DenseSmoothing solve_dense(const LinearGaussianProblem& problem);

/// Sparse solve of Λ X = η with CHOLMOD (supernodal Cholesky); means only.
std::vector<Eigen::VectorXd> solve_sparse_cholmod(const LinearGaussianProblem& problem);

/// The stacked measurement vector Y = [y_1; …; y_T] (epochs with m_t = 0 contribute nothing)
/// and its prior moments μ_Y = E[Y], Σ_Y = Cov(Y), dense, built from the prior moments of
/// the states (no Kalman recursion). μ_Y is affine in b = u − C Θ; Σ_Y does not depend on b.
void stacked_measurement_moments(const LinearGaussianProblem& problem, Eigen::VectorXd& Y,
                                 Eigen::VectorXd& mu_Y, Eigen::MatrixXd& Sigma_Y);

/// log N(Y; μ_Y, Σ_Y) of the stacked measurements, dense.
double stacked_log_likelihood(const LinearGaussianProblem& problem);

}  // namespace reference
