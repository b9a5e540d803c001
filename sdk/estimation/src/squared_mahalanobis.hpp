#pragma once
/// \file squared_mahalanobis.hpp
/// d = eᵀ P⁻¹ e for a symmetric positive-definite P without forming P⁻¹ or calling Eigen's
/// blocked LLT and triangular solve (whose setup dominates at n ≤ 10, the NEES and NIS of the
/// sinks): P = L Lᵀ by an unblocked row-oriented Cholesky (Cholesky–Banachiewicz; Golub & Van
/// Loan, Matrix Computations, 4th ed., §4.2.5) interleaved with the forward substitution
/// z = L⁻¹ e (ibid. alg. 3.1.1), row j of L and z_j in one pass; d = ‖z‖².
///
/// N > 0 fixes n at compile time (the loops unroll, L lives on the stack); N = 0 takes n at run
/// time and a caller's scratch of squared_mahalanobis_scratch(n) doubles. Nothing allocates.
/// Results agree with an LLT-based evaluation to rounding (a different summation order).

#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

namespace estgraph::estimation::detail {

/// Doubles of scratch the run-time-size form needs: packed rows of L (n(n+1)/2; the diagonal is
/// kept as 1/L_jj), 1/L_jj and z (n each).
constexpr std::size_t squared_mahalanobis_scratch(int n) {
  return static_cast<std::size_t>(n) * static_cast<std::size_t>(n + 1) / 2 + 2 * static_cast<std::size_t>(n);
}

/// `distance` ← eᵀ P⁻¹ e. P: n x n column-major, only its lower triangle is read; e: n values.
/// Returns false — `distance` unspecified — when a pivot is not positive and finite (P not
/// numerically positive definite, or a NaN/inf entry): the caller then runs
/// CholeskyFactorization::compute on P, which throws the message naming the epoch.
template <int N>
inline bool squared_mahalanobis(const double* P, const double* e, int n_at_run_time, double* scratch,
                                double& distance) {
  constexpr int kFixed = N > 0 ? N : 1;
  const int n = N > 0 ? N : n_at_run_time;
  double fixed_storage[N > 0 ? kFixed * (kFixed + 1) / 2 + 2 * kFixed : 1];
  double* const L = N > 0 ? fixed_storage : scratch;  // row j at offset j(j+1)/2
  double* const inverse_diagonal = L + n * (n + 1) / 2;
  double* const z = inverse_diagonal + n;
  double sum = 0.0;
  for (int j = 0; j < n; ++j) {
    double* const Lj = L + j * (j + 1) / 2;
    for (int i = 0; i < j; ++i) {
      const double* const Li = L + i * (i + 1) / 2;
      double value = P[i * n + j];  // P(j, i), lower triangle
      for (int k = 0; k < i; ++k) value -= Lj[k] * Li[k];
      Lj[i] = value * inverse_diagonal[i];
    }
    double pivot = P[j * n + j];
    double whitened = e[j];
    for (int k = 0; k < j; ++k) {
      pivot -= Lj[k] * Lj[k];
      whitened -= Lj[k] * z[k];
    }
    if (!(pivot > 0.0) || !(pivot < std::numeric_limits<double>::infinity())) return false;
    const double diagonal = std::sqrt(pivot);
    inverse_diagonal[j] = 1.0 / diagonal;
    z[j] = whitened * inverse_diagonal[j];
    sum += z[j] * z[j];
  }
  distance = sum;
  return true;
}

/// The same for any n: the unrolled form for n ≤ 8 (the range-bearing and linear-Gaussian
/// states, every 2-D or 3-D measurement), above that the run-time form with `scratch` (grown
/// when too small, so once per size).
inline bool squared_mahalanobis(const double* P, const double* e, int n, std::vector<double>& scratch,
                                double& distance) {
  switch (n) {
    case 1: return squared_mahalanobis<1>(P, e, n, nullptr, distance);
    case 2: return squared_mahalanobis<2>(P, e, n, nullptr, distance);
    case 3: return squared_mahalanobis<3>(P, e, n, nullptr, distance);
    case 4: return squared_mahalanobis<4>(P, e, n, nullptr, distance);
    case 5: return squared_mahalanobis<5>(P, e, n, nullptr, distance);
    case 6: return squared_mahalanobis<6>(P, e, n, nullptr, distance);
    case 7: return squared_mahalanobis<7>(P, e, n, nullptr, distance);
    case 8: return squared_mahalanobis<8>(P, e, n, nullptr, distance);
    default:
      if (scratch.size() < squared_mahalanobis_scratch(n)) scratch.resize(squared_mahalanobis_scratch(n));
      return squared_mahalanobis<0>(P, e, n, scratch.data(), distance);
  }
}

}  // namespace estgraph::estimation::detail
