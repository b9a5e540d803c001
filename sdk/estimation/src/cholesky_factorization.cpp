#include "estgraph/estimation/cholesky_factorization.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <sstream>

#include "estgraph/error.hpp"
#include "estgraph/estimation/lower_cholesky.hpp"

namespace estgraph::estimation {

namespace {

[[noreturn]] void throw_not_finite(const char* what, int epoch, double value, Eigen::Index row,
                                   Eigen::Index column, Eigen::Index n) {
  std::ostringstream message;
  message.precision(17);
  message << what << " at epoch " << epoch << " has a non-finite entry (" << value << " at ("
          << row << ", " << column << "), size " << n << ")";
  throw NumericalError(message.str());
}

[[noreturn]] void throw_not_positive_definite(const char* what, int epoch,
                                              const Eigen::Ref<const Eigen::MatrixXd>& P) {
  // Failure path only: the eigen decomposition allocates, which is fine here. The matrix is
  // symmetrized from its lower triangle, the part the factorization read.
  Eigen::MatrixXd symmetric = P.selfadjointView<Eigen::Lower>();
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(symmetric, Eigen::EigenvaluesOnly);
  std::ostringstream message;
  message.precision(6);
  message << what << " at epoch " << epoch << " is not positive definite (smallest eigenvalue "
          << solver.eigenvalues().minCoeff() << ", size " << P.rows() << ")";
  throw NumericalError(message.str());
}

}  // namespace

void CholeskyFactorization::compute(const Eigen::Ref<const Eigen::MatrixXd>& P, const char* what,
                                    int epoch) {
  const Eigen::Index n = P.rows();
  if (P.cols() != n) {
    std::ostringstream message;
    message << what << " at epoch " << epoch << " is not square (" << P.rows() << " x "
            << P.cols() << ")";
    throw NumericalError(message.str());
  }
  for (Eigen::Index j = 0; j < n; ++j)
    for (Eigen::Index i = j; i < n; ++i)
      if (!std::isfinite(P(i, j))) throw_not_finite(what, epoch, P(i, j), i, j, n);

  lower_.resize(n, n);  // no-op when the size repeats
  lower_.triangularView<Eigen::Lower>() = P;
  // In-place factorization on our own storage: an LLT over a Ref allocates nothing.
  Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>, Eigen::Lower> llt(lower_);
  if (llt.info() != Eigen::Success) throw_not_positive_definite(what, epoch, P);
  for (Eigen::Index i = 0; i < n; ++i)
    if (!(lower_(i, i) > 0.0)) throw_not_positive_definite(what, epoch, P);
  lower_.triangularView<Eigen::StrictlyUpper>().setZero();
}

void CholeskyFactorization::solve_in_place(Eigen::Ref<Eigen::MatrixXd> B) const {
  lower_.triangularView<Eigen::Lower>().solveInPlace(B);
  lower_.transpose().triangularView<Eigen::Upper>().solveInPlace(B);
}

void CholeskyFactorization::solve_lower_in_place(Eigen::Ref<Eigen::MatrixXd> B) const {
  lower_.triangularView<Eigen::Lower>().solveInPlace(B);
}

void CholeskyFactorization::solve_upper_in_place(Eigen::Ref<Eigen::MatrixXd> B) const {
  lower_.transpose().triangularView<Eigen::Upper>().solveInPlace(B);
}

double CholeskyFactorization::log_determinant() const {
  return 2.0 * lower_.diagonal().array().log().sum();
}

void factor_lower_cholesky(const Eigen::Ref<const Eigen::MatrixXd>& P,
                           Eigen::Ref<Eigen::MatrixXd> L, const char* what, int epoch) {
  if (try_lower_cholesky(P, L)) return;
  CholeskyFactorization factorization;
  factorization.compute(P, what, epoch);
  L = factorization.lower();
}

}  // namespace estgraph::estimation
