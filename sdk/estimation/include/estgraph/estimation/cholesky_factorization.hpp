#pragma once
/// \file cholesky_factorization.hpp
/// Cholesky factorization P = L Lᵀ of a symmetric positive-definite matrix that reuses its
/// storage, with failure messages that name the quantity, the epoch and the smallest
/// eigenvalue (DESIGN.md: "Cholesky with a clear failure message").

#include <Eigen/Core>

namespace estgraph::estimation {

class CholeskyFactorization {
 public:
  CholeskyFactorization() = default;

  /// Factors P (n x n, only its lower triangle is read). No allocation when n equals the
  /// size of the previous call. `what` names the matrix for messages (e.g. "innovation
  /// covariance S_t") and `epoch` the epoch (or iteration) it belongs to.
  /// Throws estgraph::NumericalError:
  ///   "<what> at epoch <t> is not positive definite (smallest eigenvalue <λ>, size n)", or
  ///   "<what> at epoch <t> has a non-finite entry (<value> at (i, j), size n)".
  void compute(const Eigen::Ref<const Eigen::MatrixXd>& P, const char* what, int epoch);

  /// n (0 before the first compute()).
  Eigen::Index size() const { return lower_.rows(); }
  /// L, lower triangular with zeros above the diagonal, n x n.
  const Eigen::MatrixXd& lower() const { return lower_; }

  /// B ← P⁻¹ B; B is n x k (a VectorXd binds as n x 1).
  void solve_in_place(Eigen::Ref<Eigen::MatrixXd> B) const;
  /// B ← L⁻¹ B (whitening: Cov(L⁻¹ r) = I when Cov(r) = P); B is n x k.
  void solve_lower_in_place(Eigen::Ref<Eigen::MatrixXd> B) const;
  /// B ← L⁻ᵀ B; B is n x k.
  void solve_upper_in_place(Eigen::Ref<Eigen::MatrixXd> B) const;

  /// log det P = 2 Σ log L_ii.
  double log_determinant() const;

 private:
  Eigen::MatrixXd lower_;
};

/// L (n x n) ← the lower Cholesky factor of P without allocating (the fast loop of
/// lower_cholesky.hpp, for hot paths). When the loop refuses P this does what compute() does:
/// it throws the NumericalError naming `what`, `epoch` and the smallest eigenvalue, or, for a
/// borderline matrix Eigen's LLT still accepts, returns that factor (allocating, once).
void factor_lower_cholesky(const Eigen::Ref<const Eigen::MatrixXd>& P,
                           Eigen::Ref<Eigen::MatrixXd> L, const char* what, int epoch);

}  // namespace estgraph::estimation
