#include "estgraph/estimation/covariance.hpp"

#include "estgraph/cpu_features.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <utility>

namespace estgraph::estimation {

void symmetrize(Eigen::Ref<Eigen::MatrixXd> P) {
  const Eigen::Index n = P.rows();
  for (Eigen::Index j = 0; j < n; ++j)
    for (Eigen::Index i = j + 1; i < n; ++i) {
      const double mean = 0.5 * (P(i, j) + P(j, i));
      P(i, j) = mean;
      P(j, i) = mean;
    }
}

namespace {

// P(i, j) += sign · Σ_r W(r, i) W(r, j) on the lower triangle, mirrored. The columns of W are
// contiguous, so each entry is one dot product of two of them; at the sizes of a Kalman update
// (k, n ≲ 20) this beats the blocked rank-k update (SYRK), which packs W first.
void update_gram(Eigen::Ref<Eigen::MatrixXd> P, const Eigen::Ref<const Eigen::MatrixXd>& W,
                 double sign) {
  const Eigen::Index n = P.rows(), k = W.rows(), ldw = W.outerStride();
  if (n > 32 || k > 32) {  // large: the blocked update is the faster one
    P.selfadjointView<Eigen::Lower>().rankUpdate(W.transpose(), sign);
    mirror_lower_triangle(P);
    return;
  }
  const double* w = W.data();
  for (Eigen::Index j = 0; j < n; ++j) {
    const double* wj = w + j * ldw;
    for (Eigen::Index i = j; i < n; ++i) {
      const double* wi = w + i * ldw;
      double sum = 0.0;
      for (Eigen::Index r = 0; r < k; ++r) sum += wi[r] * wj[r];
      P(i, j) += sign * sum;
    }
  }
  mirror_lower_triangle(P);
}

}  // namespace

void subtract_gram(Eigen::Ref<Eigen::MatrixXd> P, const Eigen::Ref<const Eigen::MatrixXd>& W) {
  update_gram(P, W, -1.0);
}

void add_gram(Eigen::Ref<Eigen::MatrixXd> P, const Eigen::Ref<const Eigen::MatrixXd>& W) {
  update_gram(P, W, 1.0);
}

void joseph_update(Eigen::Ref<Eigen::MatrixXd> P, const Eigen::Ref<const Eigen::MatrixXd>& K,
                   const Eigen::Ref<const Eigen::MatrixXd>& H,
                   const Eigen::Ref<const Eigen::MatrixXd>& R, JosephWorkspace& workspace) {
  const Eigen::Index n = P.rows();
  const Eigen::Index m = H.rows();
  workspace.I_minus_KH.resize(n, n);
  workspace.product.resize(n, n);
  workspace.K_R.resize(n, m);
  workspace.I_minus_KH.noalias() = -K * H;
  workspace.I_minus_KH.diagonal().array() += 1.0;
  workspace.product.noalias() = workspace.I_minus_KH * P;
  workspace.K_R.noalias() = K * R;
  P.noalias() = workspace.product * workspace.I_minus_KH.transpose();
  P.noalias() += workspace.K_R * K.transpose();
  symmetrize(P);
}

double relative_asymmetry(const Eigen::Ref<const Eigen::MatrixXd>& P) {
  if (P.rows() != P.cols()) return std::numeric_limits<double>::infinity();
  if (P.size() == 0) return 0.0;
  const double scale = P.cwiseAbs().maxCoeff();
  if (!(scale > 0.0)) return 0.0;
  return (P - P.transpose()).cwiseAbs().maxCoeff() / scale;
}

// ---- Small dense kernels (see the header) -------------------------------------------------
//
// Two patterns: C(:, j) = Σ_l f(j, l) A(:, l) (every product), and the triangular solves in the
// same column form. Both are compiled for each row count R ≤ 16 — the contiguous dimension of
// A, C and X, n or m_t in a filter — so that a column of the result (two for the products)
// stays in registers over the whole sum, in packets of four and two doubles; and compiled twice:
// for the baseline instruction set and, on x86-64, for AVX2 (chosen at run time). Every entry
// is the same sequence of multiplications and additions in every variant (AVX2 without FMA),
// so the results are identical bit for bit whatever the row count's dispatch or the vector
// width. Larger R take plain loops with a run-time count (same order of operations).

namespace {

constexpr int kMaxFixedRows = 16;

#define ESTGRAPH_INLINE inline __attribute__((always_inline))

typedef double Quad __attribute__((vector_size(32)));
typedef double Pair __attribute__((vector_size(16)));

/// R doubles in registers: R/4 quads, then a pair and a single as R needs.
template <int R>
struct Column {
  static constexpr int quads = R / 4;
  static constexpr bool has_pair = (R % 4) >= 2, has_single = (R % 2) == 1;
  Quad q[quads > 0 ? quads : 1];
  Pair p;
  double s;

  ESTGRAPH_INLINE void zero() {
    for (int i = 0; i < quads; ++i) q[i] = Quad{0.0, 0.0, 0.0, 0.0};
    p = Pair{0.0, 0.0};
    s = 0.0;
  }
  ESTGRAPH_INLINE void load(const double* x) {
    for (int i = 0; i < quads; ++i) __builtin_memcpy(&q[i], x + 4 * i, sizeof(Quad));
    if constexpr (has_pair) __builtin_memcpy(&p, x + 4 * quads, sizeof(Pair));
    if constexpr (has_single) s = x[R - 1];
  }
  ESTGRAPH_INLINE void store(double* x) const {
    for (int i = 0; i < quads; ++i) __builtin_memcpy(x + 4 * i, &q[i], sizeof(Quad));
    if constexpr (has_pair) __builtin_memcpy(x + 4 * quads, &p, sizeof(Pair));
    if constexpr (has_single) x[R - 1] = s;
  }
  /// this += f x
  ESTGRAPH_INLINE void add_scaled(double f, const double* x) {
    const Quad f4 = {f, f, f, f};
    for (int i = 0; i < quads; ++i) {
      Quad v;
      __builtin_memcpy(&v, x + 4 * i, sizeof(Quad));
      q[i] += f4 * v;
    }
    if constexpr (has_pair) {
      const Pair f2 = {f, f};
      Pair v;
      __builtin_memcpy(&v, x + 4 * quads, sizeof(Pair));
      p += f2 * v;
    }
    if constexpr (has_single) s += f * x[R - 1];
  }
  /// this −= f x
  ESTGRAPH_INLINE void subtract_scaled(double f, const double* x) {
    const Quad f4 = {f, f, f, f};
    for (int i = 0; i < quads; ++i) {
      Quad v;
      __builtin_memcpy(&v, x + 4 * i, sizeof(Quad));
      q[i] -= f4 * v;
    }
    if constexpr (has_pair) {
      const Pair f2 = {f, f};
      Pair v;
      __builtin_memcpy(&v, x + 4 * quads, sizeof(Pair));
      p -= f2 * v;
    }
    if constexpr (has_single) s -= f * x[R - 1];
  }
  ESTGRAPH_INLINE void scale(double f) {
    const Quad f4 = {f, f, f, f};
    for (int i = 0; i < quads; ++i) q[i] *= f4;
    if constexpr (has_pair) p *= Pair{f, f};
    if constexpr (has_single) s *= f;
  }
};

struct AccumulateArguments {
  const double* a;
  Eigen::Index lda, k;
  const double* b;
  Eigen::Index sj, sl, c;
  double* out;
  Eigen::Index ldc;
};

struct SolveArguments {
  const double* l;
  Eigen::Index ldl, k;
  double* x;
  Eigen::Index ldx;
};

/// C(:, j) = Σ_{l<k} b[j sj + l sl] A(:, l) for j < c, two columns of C at a time.
template <int R>
ESTGRAPH_INLINE void accumulate_fixed(const AccumulateArguments& in) {
  const double* a = in.a;
  Eigen::Index j = 0;
  for (; j + 2 <= in.c; j += 2) {
    Column<R> first, second;
    first.zero();
    second.zero();
    const double* b0 = in.b + j * in.sj;
    const double* b1 = b0 + in.sj;
    for (Eigen::Index l = 0; l < in.k; ++l) {
      const double* al = a + l * in.lda;
      first.add_scaled(b0[l * in.sl], al);
      second.add_scaled(b1[l * in.sl], al);
    }
    first.store(in.out + j * in.ldc);
    second.store(in.out + (j + 1) * in.ldc);
  }
  if (j < in.c) {
    Column<R> column;
    column.zero();
    const double* bj = in.b + j * in.sj;
    for (Eigen::Index l = 0; l < in.k; ++l) column.add_scaled(bj[l * in.sl], a + l * in.lda);
    column.store(in.out + j * in.ldc);
  }
}

/// The lower part of a square C = Σ_l f(j, l) A(:, l) (c = R): column j from row 4⌊j/4⌋ on
/// (whole quads; the rows above are left as they are): four columns of full height, then the
/// same on the trailing (R − 4) x (R − 4) block.
template <int R>
ESTGRAPH_INLINE void accumulate_lower_fixed(const AccumulateArguments& in) {
  AccumulateArguments head = in;
  head.c = in.c < 4 ? in.c : 4;
  accumulate_fixed<R>(head);
  if constexpr (R > 4) {
    if (in.c > 4) {
      AccumulateArguments tail = in;
      tail.a = in.a + 4;
      tail.b = in.b + 4 * in.sj;
      tail.c = in.c - 4;
      tail.out = in.out + 4 + 4 * in.ldc;
      accumulate_lower_fixed<R - 4>(tail);
    }
  }
}

/// X ← X L⁻ᵀ (X Lᵀ = B), left-looking: X(:, i) = (B(:, i) − Σ_{j<i} L(i, j) X(:, j)) / L(i, i).
template <int R>
ESTGRAPH_INLINE void solve_transpose_right_fixed(const SolveArguments& in) {
  for (Eigen::Index i = 0; i < in.k; ++i) {
    Column<R> column;
    double* xi = in.x + i * in.ldx;
    column.load(xi);
    for (Eigen::Index j = 0; j < i; ++j) column.subtract_scaled(in.l[i + j * in.ldl], in.x + j * in.ldx);
    column.scale(1.0 / in.l[i + i * in.ldl]);
    column.store(xi);
  }
}

/// X ← X L⁻¹ (X L = B), backward: X(:, i) = (B(:, i) − Σ_{j>i} L(j, i) X(:, j)) / L(i, i),
/// the sum taken from j = k − 1 down.
template <int R>
ESTGRAPH_INLINE void solve_right_fixed(const SolveArguments& in) {
  for (Eigen::Index i = in.k - 1; i >= 0; --i) {
    Column<R> column;
    double* xi = in.x + i * in.ldx;
    const double* li = in.l + i * in.ldl;
    column.load(xi);
    for (Eigen::Index j = in.k - 1; j > i; --j) column.subtract_scaled(li[j], in.x + j * in.ldx);
    column.scale(1.0 / li[i]);
    column.store(xi);
  }
}

using AccumulateKernel = void (*)(const AccumulateArguments&);
using SolveKernel = void (*)(const SolveArguments&);

template <int R> void accumulate_baseline(const AccumulateArguments& in) { accumulate_fixed<R>(in); }
template <int R> void accumulate_lower_baseline(const AccumulateArguments& in) { accumulate_lower_fixed<R>(in); }
template <int R> void solve_transpose_right_baseline(const SolveArguments& in) { solve_transpose_right_fixed<R>(in); }
template <int R> void solve_right_baseline(const SolveArguments& in) { solve_right_fixed<R>(in); }

#if (defined(__x86_64__) || defined(__i386__)) && (defined(__GNUC__) || defined(__clang__))
#define ESTGRAPH_SMALL_KERNELS_AVX2 1
template <int R> __attribute__((target("avx2"))) void accumulate_avx2(const AccumulateArguments& in) {
  accumulate_fixed<R>(in);
}
template <int R> __attribute__((target("avx2"))) void accumulate_lower_avx2(const AccumulateArguments& in) {
  accumulate_lower_fixed<R>(in);
}
template <int R> __attribute__((target("avx2"))) void solve_transpose_right_avx2(const SolveArguments& in) {
  solve_transpose_right_fixed<R>(in);
}
template <int R> __attribute__((target("avx2"))) void solve_right_avx2(const SolveArguments& in) {
  solve_right_fixed<R>(in);
}
#endif

struct KernelTable {
  AccumulateKernel accumulate[kMaxFixedRows];
  AccumulateKernel accumulate_lower[kMaxFixedRows];
  SolveKernel solve_transpose_right[kMaxFixedRows];
  SolveKernel solve_right[kMaxFixedRows];
};

template <int... R>
constexpr KernelTable baseline_table(std::integer_sequence<int, R...>) {
  return {{&accumulate_baseline<R + 1>...},
          {&accumulate_lower_baseline<R + 1>...},
          {&solve_transpose_right_baseline<R + 1>...},
          {&solve_right_baseline<R + 1>...}};
}
constexpr KernelTable kBaseline = baseline_table(std::make_integer_sequence<int, kMaxFixedRows>{});

#ifdef ESTGRAPH_SMALL_KERNELS_AVX2
template <int... R>
constexpr KernelTable avx2_table(std::integer_sequence<int, R...>) {
  return {{&accumulate_avx2<R + 1>...},
          {&accumulate_lower_avx2<R + 1>...},
          {&solve_transpose_right_avx2<R + 1>...},
          {&solve_right_avx2<R + 1>...}};
}
constexpr KernelTable kAvx2 = avx2_table(std::make_integer_sequence<int, kMaxFixedRows>{});
#endif

bool cpu_has_avx2() {
#ifdef ESTGRAPH_SMALL_KERNELS_AVX2
  return cpu_supports_avx2();
#else
  return false;
#endif
}

std::atomic<bool>& use_avx2() {
  static std::atomic<bool> use{cpu_has_avx2()};
  return use;
}

const KernelTable& kernels() {
#ifdef ESTGRAPH_SMALL_KERNELS_AVX2
  if (use_avx2().load(std::memory_order_relaxed)) return kAvx2;
#endif
  return kBaseline;
}

// Run-time row count (R > 16): the same operations with plain loops.
void accumulate_any(Eigen::Index r, const AccumulateArguments& in) {
  for (Eigen::Index j = 0; j < in.c; ++j) {
    double* __restrict cj = in.out + j * in.ldc;
    for (Eigen::Index i = 0; i < r; ++i) cj[i] = 0.0;
    for (Eigen::Index l = 0; l < in.k; ++l) {
      const double f = in.b[j * in.sj + l * in.sl];
      const double* __restrict al = in.a + l * in.lda;
      for (Eigen::Index i = 0; i < r; ++i) cj[i] += f * al[i];
    }
  }
}

void solve_transpose_right_any(Eigen::Index r, const SolveArguments& in) {
  for (Eigen::Index i = 0; i < in.k; ++i) {
    double* __restrict xi = in.x + i * in.ldx;
    for (Eigen::Index j = 0; j < i; ++j) {
      const double factor = in.l[i + j * in.ldl];
      const double* __restrict xj = in.x + j * in.ldx;
      for (Eigen::Index q = 0; q < r; ++q) xi[q] -= factor * xj[q];
    }
    const double inverse = 1.0 / in.l[i + i * in.ldl];
    for (Eigen::Index q = 0; q < r; ++q) xi[q] *= inverse;
  }
}

void solve_right_any(Eigen::Index r, const SolveArguments& in) {
  for (Eigen::Index i = in.k - 1; i >= 0; --i) {
    double* __restrict xi = in.x + i * in.ldx;
    const double* li = in.l + i * in.ldl;
    for (Eigen::Index j = in.k - 1; j > i; --j) {
      const double factor = li[j];
      const double* __restrict xj = in.x + j * in.ldx;
      for (Eigen::Index q = 0; q < r; ++q) xi[q] -= factor * xj[q];
    }
    const double inverse = 1.0 / li[i];
    for (Eigen::Index q = 0; q < r; ++q) xi[q] *= inverse;
  }
}

/// C (r x c) ← columns Σ_l b[j sj + l sl] A(:, l), A r x k.
void accumulate(Eigen::Index r, const AccumulateArguments& in) {
  if (r == 0 || in.c == 0) return;
  if (r <= kMaxFixedRows)
    kernels().accumulate[static_cast<std::size_t>(r - 1)](in);
  else
    accumulate_any(r, in);
}

}  // namespace

bool small_kernels_avx2_available() { return cpu_has_avx2(); }

bool set_small_kernels_avx2(bool enabled) { return use_avx2().exchange(enabled && cpu_has_avx2()); }

void multiply(const Eigen::Ref<const Eigen::MatrixXd>& A, const Eigen::Ref<const Eigen::MatrixXd>& B,
              Eigen::Ref<Eigen::MatrixXd> C) {
  // f(j, l) = B(l, j)
  accumulate(A.rows(), {A.data(), A.outerStride(), A.cols(), B.data(), B.outerStride(), 1, B.cols(),
                        C.data(), C.outerStride()});
}

void multiply_transposed(const Eigen::Ref<const Eigen::MatrixXd>& A,
                         const Eigen::Ref<const Eigen::MatrixXd>& B, Eigen::Ref<Eigen::MatrixXd> C) {
  // f(j, l) = B(j, l)
  accumulate(A.rows(), {A.data(), A.outerStride(), A.cols(), B.data(), 1, B.outerStride(), B.rows(),
                        C.data(), C.outerStride()});
}

void multiply_lower(const Eigen::Ref<const Eigen::MatrixXd>& A, const Eigen::Ref<const Eigen::MatrixXd>& B,
                    Eigen::Ref<Eigen::MatrixXd> C) {
  const Eigen::Index r = A.rows();
  if (r == 0 || r > kMaxFixedRows) {
    multiply(A, B, C);
    return;
  }
  // f(j, l) = B(l, j); from the diagonal's quad down only.
  kernels().accumulate_lower[static_cast<std::size_t>(r - 1)](
      {A.data(), A.outerStride(), A.cols(), B.data(), B.outerStride(), 1, r, C.data(),
       C.outerStride()});
}

void multiply_transposed_lower(const Eigen::Ref<const Eigen::MatrixXd>& A,
                               const Eigen::Ref<const Eigen::MatrixXd>& B,
                               Eigen::Ref<Eigen::MatrixXd> C) {
  const Eigen::Index r = A.rows();
  if (r == 0 || r > kMaxFixedRows) {
    multiply_transposed(A, B, C);
    return;
  }
  // f(j, l) = B(j, l); from the diagonal's quad down only (about 2/3 of the product).
  kernels().accumulate_lower[static_cast<std::size_t>(r - 1)](
      {A.data(), A.outerStride(), A.cols(), B.data(), 1, B.outerStride(), r, C.data(),
       C.outerStride()});
}

void solve_lower_in_place(const Eigen::Ref<const Eigen::MatrixXd>& L, Eigen::Ref<Eigen::MatrixXd> B) {
  const Eigen::Index k = L.rows(), c = B.cols(), ldl = L.outerStride(), ldb = B.outerStride();
  const double* __restrict l = L.data();
  double* __restrict b = B.data();
  // The reciprocals of the pivots first (independent divisions, off the substitution's
  // critical path), then forward substitution column by column of B (right-looking:
  // contiguous updates).
  constexpr Eigen::Index kStack = 64;
  if (k > kStack) {  // large: a division per pivot (nothing to allocate)
    for (Eigen::Index j = 0; j < c; ++j) {
      double* __restrict bj = b + j * ldb;
      for (Eigen::Index i = 0; i < k; ++i) {
        const double* __restrict li = l + i * ldl;
        const double x = bj[i] / li[i];
        bj[i] = x;
        for (Eigen::Index q = i + 1; q < k; ++q) bj[q] -= x * li[q];
      }
    }
    return;
  }
  double inverse[kStack];
  for (Eigen::Index i = 0; i < k; ++i) inverse[i] = 1.0 / l[i + i * ldl];
  for (Eigen::Index j = 0; j < c; ++j) {
    double* __restrict bj = b + j * ldb;
    for (Eigen::Index i = 0; i < k; ++i) {
      const double* __restrict li = l + i * ldl;
      const double x = bj[i] * inverse[i];
      bj[i] = x;
      for (Eigen::Index q = i + 1; q < k; ++q) bj[q] -= x * li[q];
    }
  }
}

void solve_lower_transpose_right_in_place(const Eigen::Ref<const Eigen::MatrixXd>& L,
                                          Eigen::Ref<Eigen::MatrixXd> X) {
  const Eigen::Index r = X.rows();
  if (r == 0) return;
  const SolveArguments in{L.data(), L.outerStride(), L.rows(), X.data(), X.outerStride()};
  if (r <= kMaxFixedRows)
    kernels().solve_transpose_right[static_cast<std::size_t>(r - 1)](in);
  else
    solve_transpose_right_any(r, in);
}

void solve_lower_right_in_place(const Eigen::Ref<const Eigen::MatrixXd>& L,
                                Eigen::Ref<Eigen::MatrixXd> X) {
  const Eigen::Index r = X.rows();
  if (r == 0) return;
  const SolveArguments in{L.data(), L.outerStride(), L.rows(), X.data(), X.outerStride()};
  if (r <= kMaxFixedRows)
    kernels().solve_right[static_cast<std::size_t>(r - 1)](in);
  else
    solve_right_any(r, in);
}

double cholesky_log_determinant(const Eigen::Ref<const Eigen::MatrixXd>& L) {
  double log_sum = 0.0, product = 1.0;
  for (Eigen::Index i = 0; i < L.rows(); ++i) {
    product *= L(i, i);
    if (!(product <= 1e100 && product >= 1e-100)) {
      log_sum += std::log(product);
      product = 1.0;
    }
  }
  return 2.0 * (log_sum + std::log(product));
}

}  // namespace estgraph::estimation
