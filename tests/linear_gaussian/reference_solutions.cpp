#include "reference_solutions.hpp"

#include <Eigen/Cholesky>
#include <Eigen/CholmodSupport>
#include <Eigen/LU>
#include <cmath>
#include <stdexcept>

namespace reference {

namespace {
void add_block(std::vector<Eigen::Triplet<double>>& triplets, int row, int col,
               const Eigen::MatrixXd& block) {
  for (int j = 0; j < block.cols(); ++j)
    for (int i = 0; i < block.rows(); ++i)
      if (block(i, j) != 0.0) triplets.emplace_back(row + i, col + j, block(i, j));
}
}  // namespace

LinearGaussianProblem problem_from_data(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                        const Eigen::VectorXd& theta, const Eigen::VectorXd& u,
                                        const Eigen::MatrixXd& Q, const Eigen::MatrixXd& H,
                                        const Eigen::MatrixXd& R, const Eigen::VectorXd& m0,
                                        const Eigen::MatrixXd& P0, const estgraph::DataSet& data) {
  LinearGaussianProblem p;
  p.A = A;
  p.Q = Q;
  p.P0 = P0;
  p.m0 = m0;
  p.b = u;
  if (theta.size() > 0) p.b += B * theta;
  std::vector<int> all_rows;
  for (int i = 0; i < H.rows(); ++i) all_rows.push_back(i);
  for (const auto& epoch : data.epochs) {
    std::vector<int> rows = epoch.ids;
    if (rows.empty() && epoch.y.size() == H.rows()) rows = all_rows;
    if (static_cast<Eigen::Index>(rows.size()) != epoch.y.size())
      throw std::runtime_error("reference: epoch with inconsistent ids");
    p.H.push_back(H(rows, Eigen::all));
    p.R.push_back(R(rows, rows));
    p.y.push_back(epoch.y);
  }
  return p;
}

void normal_equations(const LinearGaussianProblem& p, Eigen::SparseMatrix<double>& Lambda,
                      Eigen::VectorXd& eta) {
  const int n = p.n(), T = p.T(), N = (T + 1) * n;
  const Eigen::MatrixXd P0_inv = p.P0.inverse();
  const Eigen::MatrixXd Q_inv = p.Q.inverse();
  std::vector<Eigen::Triplet<double>> triplets;
  eta = Eigen::VectorXd::Zero(N);
  // Prior term: ‖x_0 − m_0‖²_{P0⁻¹}.
  add_block(triplets, 0, 0, P0_inv);
  eta.segment(0, n) += P0_inv * p.m0;
  // Dynamics terms: residual e_t = x_t − A x_{t−1} − b = [−A  I] [x_{t−1}; x_t] − b.
  const Eigen::MatrixXd AtQiA = p.A.transpose() * Q_inv * p.A;
  const Eigen::MatrixXd AtQi = p.A.transpose() * Q_inv;
  for (int t = 1; t <= T; ++t) {
    const int previous = (t - 1) * n, current = t * n;
    add_block(triplets, previous, previous, AtQiA);
    add_block(triplets, previous, current, -AtQi);
    add_block(triplets, current, previous, -AtQi.transpose());
    add_block(triplets, current, current, Q_inv);
    eta.segment(previous, n) += -AtQi * p.b;
    eta.segment(current, n) += Q_inv * p.b;
  }
  // Measurement terms: ‖y_t − H_t x_t‖²_{R_t⁻¹}.
  for (int t = 1; t <= T; ++t) {
    const Eigen::MatrixXd& H = p.H[t - 1];
    if (H.rows() == 0) continue;
    const Eigen::MatrixXd R_inv = p.R[t - 1].inverse();
    add_block(triplets, t * n, t * n, H.transpose() * R_inv * H);
    eta.segment(t * n, n) += H.transpose() * R_inv * p.y[t - 1];
  }
  Lambda.resize(N, N);
  Lambda.setFromTriplets(triplets.begin(), triplets.end());  // sums duplicates
}

DenseSmoothing solve_dense(const LinearGaussianProblem& p) {
  Eigen::SparseMatrix<double> Lambda_sparse;
  Eigen::VectorXd eta;
  normal_equations(p, Lambda_sparse, eta);
  const Eigen::MatrixXd Lambda = Lambda_sparse;
  Eigen::LDLT<Eigen::MatrixXd> ldlt(Lambda);
  if (ldlt.info() != Eigen::Success) throw std::runtime_error("dense LDLT failed");
  const Eigen::VectorXd X = ldlt.solve(eta);
  const Eigen::MatrixXd Sigma = ldlt.solve(Eigen::MatrixXd::Identity(Lambda.rows(), Lambda.cols()));
  const int n = p.n(), T = p.T();
  DenseSmoothing out;
  for (int t = 0; t <= T; ++t) {
    out.mean.push_back(X.segment(t * n, n));
    out.covariance.push_back(Sigma.block(t * n, t * n, n, n));
    out.lag_one.push_back(t == 0 ? Eigen::MatrixXd::Zero(n, n)
                                 : Eigen::MatrixXd(Sigma.block(t * n, (t - 1) * n, n, n)));
  }
  return out;
}

std::vector<Eigen::VectorXd> solve_sparse_cholmod(const LinearGaussianProblem& p) {
  Eigen::SparseMatrix<double> Lambda;
  Eigen::VectorXd eta;
  normal_equations(p, Lambda, eta);
  Eigen::CholmodSupernodalLLT<Eigen::SparseMatrix<double>, Eigen::Lower> cholmod(Lambda);
  if (cholmod.info() != Eigen::Success) throw std::runtime_error("CHOLMOD factorization failed");
  const Eigen::VectorXd X = cholmod.solve(eta);
  std::vector<Eigen::VectorXd> mean;
  for (int t = 0; t <= p.T(); ++t) mean.push_back(X.segment(t * p.n(), p.n()));
  return mean;
}

void stacked_measurement_moments(const LinearGaussianProblem& p, Eigen::VectorXd& Y,
                                 Eigen::VectorXd& mu_Y, Eigen::MatrixXd& Sigma_Y) {
  const int n = p.n(), T = p.T();
  // Prior moments of the states: μ_t = A μ_{t−1} + b, Σ_{t,t} = A Σ_{t−1,t−1} Aᵀ + Q,
  // Σ_{t,s} = A^{t−s} Σ_{s,s} for t > s.
  std::vector<Eigen::VectorXd> mu(T + 1);
  std::vector<Eigen::MatrixXd> Sigma_tt(T + 1);
  mu[0] = p.m0;
  Sigma_tt[0] = p.P0;
  for (int t = 1; t <= T; ++t) {
    mu[t] = p.A * mu[t - 1] + p.b;
    Sigma_tt[t] = p.A * Sigma_tt[t - 1] * p.A.transpose() + p.Q;
  }
  std::vector<int> offset(T + 2, 0);
  for (int t = 1; t <= T; ++t) offset[t + 1] = offset[t] + static_cast<int>(p.y[t - 1].size());
  const int M = offset[T + 1];
  Y.resize(M);
  mu_Y.resize(M);
  Sigma_Y = Eigen::MatrixXd::Zero(M, M);
  for (int t = 1; t <= T; ++t) {
    const int mt = static_cast<int>(p.y[t - 1].size());
    if (mt == 0) continue;
    Y.segment(offset[t], mt) = p.y[t - 1];
    mu_Y.segment(offset[t], mt) = p.H[t - 1] * mu[t];
    Eigen::MatrixXd Sigma_ts = Sigma_tt[t];  // Σ_{t,s} for s = t, t−1, ... (A^{t−s} Σ_{s,s})
    for (int s = t; s >= 1; --s) {
      if (s < t) {
        Eigen::MatrixXd power = Eigen::MatrixXd::Identity(n, n);
        for (int k = 0; k < t - s; ++k) power = p.A * power;
        Sigma_ts = power * Sigma_tt[s];
      }
      const int ms = static_cast<int>(p.y[s - 1].size());
      if (ms == 0) continue;
      const Eigen::MatrixXd block = p.H[t - 1] * Sigma_ts * p.H[s - 1].transpose();
      Sigma_Y.block(offset[t], offset[s], mt, ms) = block;
      Sigma_Y.block(offset[s], offset[t], ms, mt) = block.transpose();
    }
    Sigma_Y.block(offset[t], offset[t], mt, mt) += p.R[t - 1];
  }
}

double stacked_log_likelihood(const LinearGaussianProblem& p) {
  Eigen::VectorXd Y, mu_Y;
  Eigen::MatrixXd Sigma_Y;
  stacked_measurement_moments(p, Y, mu_Y, Sigma_Y);
  const Eigen::Index M = Y.size();
  Eigen::LLT<Eigen::MatrixXd> llt(Sigma_Y);
  if (llt.info() != Eigen::Success) throw std::runtime_error("Sigma_Y is not positive definite");
  const Eigen::VectorXd r = Y - mu_Y;
  const Eigen::VectorXd z = llt.matrixL().solve(r);
  const double log_det = 2.0 * llt.matrixL().toDenseMatrix().diagonal().array().log().sum();
  return -0.5 * (static_cast<double>(M) * std::log(2.0 * M_PI) + log_det + z.squaredNorm());
}

}  // namespace reference
