#pragma once
/// \file covariance.hpp
/// Small helpers that keep covariance matrices exactly symmetric (DESIGN.md: "symmetric
/// covariance updates (Joseph form or symmetrize)"). None of them allocates when the
/// workspace arguments already have the right size.

#include <Eigen/Core>

namespace estgraph::estimation {

/// P ← ½ (P + Pᵀ), in place; P is n x n.
void symmetrize(Eigen::Ref<Eigen::MatrixXd> P);

/// Copies the lower triangle of a square matrix to its upper triangle (exact symmetry).
inline void mirror_lower_triangle(Eigen::Ref<Eigen::MatrixXd> M) {
  M.triangularView<Eigen::StrictlyUpper>() = M.transpose();
}

/// P ← P − Wᵀ W, exactly symmetric (a rank-k update of the lower triangle, mirrored).
/// P is n x n, W is k x n. This is the Kalman covariance update in square-root form:
/// with S = L Lᵀ and W = L⁻¹ H P, P − P Hᵀ S⁻¹ H P = P − Wᵀ W.
void subtract_gram(Eigen::Ref<Eigen::MatrixXd> P, const Eigen::Ref<const Eigen::MatrixXd>& W);

/// P ← P + Wᵀ W, exactly symmetric; P is n x n, W is k x n.
void add_gram(Eigen::Ref<Eigen::MatrixXd> P, const Eigen::Ref<const Eigen::MatrixXd>& W);

/// Joseph-form measurement update, valid for any gain K (not only the optimal one):
///     P ← (I − K H) P (I − K H)ᵀ + K R Kᵀ        (Bucy & Joseph 1968; Groves 2013 eq. 3.58)
/// P is n x n, K is n x m, H is m x n, R is m x m. The workspace is resized on first use and
/// reused afterwards. The result is symmetrized.
struct JosephWorkspace {
  Eigen::MatrixXd I_minus_KH;      ///< n x n
  Eigen::MatrixXd product;         ///< n x n, (I − K H) P
  Eigen::MatrixXd K_R;             ///< n x m
};
void joseph_update(Eigen::Ref<Eigen::MatrixXd> P, const Eigen::Ref<const Eigen::MatrixXd>& K,
                   const Eigen::Ref<const Eigen::MatrixXd>& H,
                   const Eigen::Ref<const Eigen::MatrixXd>& R, JosephWorkspace& workspace);

/// Largest |P(i,j) − P(j,i)| relative to max |P(i,j)| (0 for an exactly symmetric or empty
/// matrix, +inf for a non-square one), for input checks.
double relative_asymmetry(const Eigen::Ref<const Eigen::MatrixXd>& P);

// ---- Small dense kernels -------------------------------------------------------------------
// The filters' and smoothers' per-epoch products and triangular solves at n, m ≲ 16. At these
// sizes Eigen's blocked GEMM and triangular solvers spend most of their time packing their
// operands (and a dynamic-size GEMM first zeroes its destination); these are column-oriented
// loops compiled for each row count up to 16 (a column of the result stays in registers and
// the loop over its rows is vectorized; larger sizes run the same loops with a run-time
// count), for the baseline instruction set and for AVX2 (chosen at run time, without FMA).
// Each entry is summed in a fixed order (over the inner index, first to last), so the results
// are identical bit for bit whatever the dispatch. They allocate nothing. Each writes
// its result from zero (callers add their own terms afterwards, as `C = B; C += A * X` would);
// the output must not alias an input. Sizes are the caller's responsibility (not checked).

/// C ← A B; A is r x k, B k x c, C r x c (k = 0 gives zeros).
void multiply(const Eigen::Ref<const Eigen::MatrixXd>& A, const Eigen::Ref<const Eigen::MatrixXd>& B,
              Eigen::Ref<Eigen::MatrixXd> C);

/// C ← A Bᵀ; A is r x k, B c x k, C r x c.
void multiply_transposed(const Eigen::Ref<const Eigen::MatrixXd>& A,
                         const Eigen::Ref<const Eigen::MatrixXd>& B, Eigen::Ref<Eigen::MatrixXd> C);

/// Lower triangle (diagonal included) of C ← A B for a symmetric result; A is r x k, B k x r,
/// C r x r. The strict upper triangle of C is unspecified on exit (callers mirror the lower one).
void multiply_lower(const Eigen::Ref<const Eigen::MatrixXd>& A, const Eigen::Ref<const Eigen::MatrixXd>& B,
                    Eigen::Ref<Eigen::MatrixXd> C);

/// Lower triangle (diagonal included) of C ← A Bᵀ for a symmetric result; A and B are r x k
/// (they may be the same matrix: the Gram matrix A Aᵀ), C r x r. The strict upper triangle of
/// C is unspecified on exit (callers mirror the lower one).
void multiply_transposed_lower(const Eigen::Ref<const Eigen::MatrixXd>& A,
                               const Eigen::Ref<const Eigen::MatrixXd>& B,
                               Eigen::Ref<Eigen::MatrixXd> C);

/// Triangular solves with a lower Cholesky factor L (k x k, only its lower triangle is read,
/// positive diagonal), in place:
///   solve_lower_in_place:                 B ← L⁻¹ B,  B k x c (a VectorXd binds as k x 1)
///   solve_lower_transpose_right_in_place: X ← X L⁻ᵀ,  X r x k
///   solve_lower_right_in_place:           X ← X L⁻¹,  X r x k
/// so that with P = L Lᵀ: X P⁻¹ = (X L⁻ᵀ) L⁻¹ (e.g. a smoother gain C P⁻¹ without transposes).
void solve_lower_in_place(const Eigen::Ref<const Eigen::MatrixXd>& L, Eigen::Ref<Eigen::MatrixXd> B);
void solve_lower_transpose_right_in_place(const Eigen::Ref<const Eigen::MatrixXd>& L,
                                          Eigen::Ref<Eigen::MatrixXd> X);
void solve_lower_right_in_place(const Eigen::Ref<const Eigen::MatrixXd>& L,
                                Eigen::Ref<Eigen::MatrixXd> X);

/// Whether the kernels above use their AVX2 variants (true by default when the CPU has AVX2);
/// `enabled = false` forces the baseline ones (identical results, for tests). Returns the
/// previous setting.
bool set_small_kernels_avx2(bool enabled);
/// True when the CPU (and the build) can run the AVX2 variants.
bool small_kernels_avx2_available();

/// log det(L Lᵀ) = 2 Σ log L_ii for a Cholesky factor (positive diagonal) as 2 log Π L_ii:
/// one logarithm instead of one per entry (the running product is folded into a sum of logs
/// whenever it leaves [1e-100, 1e100], so it never overflows or underflows); equal to the sum
/// of logs to round-off.
double cholesky_log_determinant(const Eigen::Ref<const Eigen::MatrixXd>& L);

}  // namespace estgraph::estimation
