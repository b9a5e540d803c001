// The small dense kernels of estimation/covariance.hpp that the filters' and smoothers' hot
// loops use (products, triangular solves with a Cholesky factor, Gram updates, log det):
// against Eigen for every row count of the fixed-size dispatch (1..16) and beyond it, on
// blocks with outer strides, and bit for bit between the AVX2 and the baseline variants.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <cmath>
#include <vector>

#include "estgraph/estimation/covariance.hpp"

namespace est = estgraph::estimation;

namespace {

// A view with an outer stride larger than its rows (a block of a bigger matrix), filled.
struct Strided {
  Eigen::MatrixXd storage;
  Strided(Eigen::Index rows, Eigen::Index cols, int seed)
      : storage(Eigen::MatrixXd::Zero(rows + 3, cols + 1)) {
    std::srand(static_cast<unsigned>(seed));
    storage.block(1, 1, rows, cols).setRandom();
  }
  Eigen::Block<Eigen::MatrixXd> view() {
    return storage.block(1, 1, storage.rows() - 3, storage.cols() - 1);
  }
};

Eigen::MatrixXd lower_factor(Eigen::Index n, int seed) {
  std::srand(static_cast<unsigned>(seed));
  const Eigen::MatrixXd M = Eigen::MatrixXd::Random(n, n);
  const Eigen::MatrixXd P = M * M.transpose() + static_cast<double>(n) * Eigen::MatrixXd::Identity(n, n);
  Eigen::MatrixXd L = P.llt().matrixL();
  return L;
}

double relative(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  const double scale = std::max(b.cwiseAbs().maxCoeff(), 1e-300);
  return (a - b).cwiseAbs().maxCoeff() / scale;
}

const std::vector<Eigen::Index> kRows = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 23, 70};

// Runs `check` with the baseline kernels and, when the CPU has them, the AVX2 ones.
template <class Check>
void for_each_variant(const Check& check) {
  const bool previous = est::set_small_kernels_avx2(false);
  check();
  if (est::small_kernels_avx2_available()) {
    est::set_small_kernels_avx2(true);
    check();
  }
  est::set_small_kernels_avx2(previous);
}

}  // namespace

TEST(SmallKernels, ProductsEqualEigen) {
  for_each_variant([] {
    for (Eigen::Index r : kRows)
      for (Eigen::Index k : {Eigen::Index(0), Eigen::Index(1), Eigen::Index(7), r})
        for (Eigen::Index c : {Eigen::Index(1), Eigen::Index(2), Eigen::Index(5), r}) {
          Strided A(r, k, 1), B(k, c, 2), Bt(c, k, 3), C(r, c, 4), Ct(r, c, 5);
          est::multiply(A.view(), B.view(), C.view());
          const Eigen::MatrixXd expected = A.view() * B.view();
          EXPECT_LE(relative(C.view(), expected), 1e-15) << r << " " << k << " " << c;
          est::multiply_transposed(A.view(), Bt.view(), Ct.view());
          const Eigen::MatrixXd expected_t = A.view() * Bt.view().transpose();
          EXPECT_LE(relative(Ct.view(), expected_t), 1e-15) << r << " " << k << " " << c;
          // The padding around the views is untouched.
          EXPECT_EQ(C.storage.row(0).cwiseAbs().maxCoeff(), 0.0);
          EXPECT_EQ(C.storage.bottomRows(2).cwiseAbs().maxCoeff(), 0.0);
          EXPECT_EQ(C.storage.col(0).cwiseAbs().maxCoeff(), 0.0);
        }
  });
}

TEST(SmallKernels, LowerTriangleOfASymmetricProduct) {
  for_each_variant([] {
    for (Eigen::Index r : kRows)
      for (Eigen::Index k : {Eigen::Index(1), Eigen::Index(6), Eigen::Index(22)}) {
        Strided A(r, k, 6), B(r, k, 7), C(r, r, 8);
        est::multiply_transposed_lower(A.view(), B.view(), C.view());
        const Eigen::MatrixXd expected = A.view() * B.view().transpose();
        const Eigen::MatrixXd lower = C.view().triangularView<Eigen::Lower>();
        const Eigen::MatrixXd expected_lower = expected.triangularView<Eigen::Lower>();
        EXPECT_LE(relative(lower, expected_lower), 1e-15) << r << " " << k;
        // Gram matrix A Aᵀ (the same operand twice).
        est::multiply_transposed_lower(A.view(), A.view(), C.view());
        const Eigen::MatrixXd gram = A.view() * A.view().transpose();
        const Eigen::MatrixXd gram_lower = gram.triangularView<Eigen::Lower>();
        const Eigen::MatrixXd got = C.view().triangularView<Eigen::Lower>();
        EXPECT_LE(relative(got, gram_lower), 1e-15) << r << " " << k;
      }
  });
}

TEST(SmallKernels, TriangularSolvesWithACholeskyFactor) {
  for_each_variant([] {
    for (Eigen::Index k : kRows)
      for (Eigen::Index r : {Eigen::Index(1), Eigen::Index(3), Eigen::Index(11), k}) {
        const Eigen::MatrixXd L = lower_factor(k, 9);
        Strided B(k, r, 10), X(r, k, 11);
        const Eigen::MatrixXd B0 = B.view(), X0 = X.view();
        // B ← L⁻¹ B
        est::solve_lower_in_place(L, B.view());
        EXPECT_LE(relative(L * B.view(), B0), 1e-13) << k << " " << r;
        // X ← X L⁻ᵀ, then X ← X L⁻¹: X P⁻¹ with P = L Lᵀ.
        est::solve_lower_transpose_right_in_place(L, X.view());
        EXPECT_LE(relative(X.view() * L.transpose(), X0), 1e-13) << k << " " << r;
        est::solve_lower_right_in_place(L, X.view());
        EXPECT_LE(relative(X.view() * (L * L.transpose()), X0), 1e-13) << k << " " << r;
        EXPECT_EQ(X.storage.col(0).cwiseAbs().maxCoeff(), 0.0);
      }
    // Only the lower triangle of L is read.
    Eigen::MatrixXd L = lower_factor(5, 12);
    Eigen::MatrixXd garbage = L;
    garbage.triangularView<Eigen::StrictlyUpper>().setConstant(1e300);
    Eigen::MatrixXd X = Eigen::MatrixXd::Random(4, 5), Y = X;
    est::solve_lower_transpose_right_in_place(L, X);
    est::solve_lower_transpose_right_in_place(garbage, Y);
    EXPECT_EQ(X, Y);
    est::solve_lower_right_in_place(L, X);
    est::solve_lower_right_in_place(garbage, Y);
    EXPECT_EQ(X, Y);
  });
}

TEST(SmallKernels, Avx2AndBaselineAgreeBitForBit) {
  if (!est::small_kernels_avx2_available()) GTEST_SKIP() << "no AVX2 on this CPU";
  const bool previous = est::set_small_kernels_avx2(false);
  for (Eigen::Index r : kRows) {
    const Eigen::MatrixXd A = Eigen::MatrixXd::Random(r, 13), B = Eigen::MatrixXd::Random(13, r),
                          L = lower_factor(r, 13);
    Eigen::MatrixXd C[2], G[2], X[2];
    for (int variant = 0; variant < 2; ++variant) {
      est::set_small_kernels_avx2(variant == 1);
      C[variant].resize(r, r);
      G[variant].setZero(r, r);
      est::multiply(A, B, C[variant]);
      est::multiply_transposed_lower(A, A, G[variant]);
      X[variant] = B;  // 13 x r
      est::solve_lower_transpose_right_in_place(L, X[variant]);
      est::solve_lower_right_in_place(L, X[variant]);
    }
    EXPECT_EQ(C[0], C[1]) << r;
    EXPECT_EQ(G[0], G[1]) << r;
    EXPECT_EQ(X[0], X[1]) << r;
  }
  est::set_small_kernels_avx2(previous);
}

TEST(SmallKernels, GramUpdatesAreExactlySymmetric) {
  for (Eigen::Index n : {Eigen::Index(1), Eigen::Index(4), Eigen::Index(11), Eigen::Index(40)}) {
    const Eigen::MatrixXd W = Eigen::MatrixXd::Random(7, n);
    Eigen::MatrixXd P = Eigen::MatrixXd::Random(n, n);
    P = (P * P.transpose()).eval();
    P += 10.0 * Eigen::MatrixXd::Identity(n, n);
    const Eigen::MatrixXd P0 = P;
    est::subtract_gram(P, W);
    EXPECT_LE(relative(P, P0 - W.transpose() * W), 1e-15) << n;
    EXPECT_EQ(est::relative_asymmetry(P), 0.0);
    est::add_gram(P, W);
    EXPECT_LE(relative(P, P0), 1e-14) << n;
    EXPECT_EQ(est::relative_asymmetry(P), 0.0);
  }
}

TEST(SmallKernels, LogDeterminantWithoutOverflow) {
  const Eigen::MatrixXd L = lower_factor(11, 14);
  EXPECT_NEAR(est::cholesky_log_determinant(L), 2.0 * L.diagonal().array().log().sum(), 1e-12);
  // Entries whose product over- or underflows a double.
  Eigen::MatrixXd big = Eigen::MatrixXd::Identity(40, 40) * 1e150;
  Eigen::MatrixXd tiny = Eigen::MatrixXd::Identity(40, 40) * 1e-150;
  EXPECT_NEAR(est::cholesky_log_determinant(big), 80.0 * 150.0 * std::log(10.0), 1e-9);
  EXPECT_NEAR(est::cholesky_log_determinant(tiny), -80.0 * 150.0 * std::log(10.0), 1e-9);
  Eigen::MatrixXd mixed = Eigen::MatrixXd::Identity(4, 4);
  mixed.diagonal() << 1e-160, 1e300, 1e-300, 1e160;
  EXPECT_NEAR(est::cholesky_log_determinant(mixed), 0.0, 1e-9);
  EXPECT_EQ(est::cholesky_log_determinant(Eigen::MatrixXd(0, 0)), 0.0);
}
