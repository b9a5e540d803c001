#include "estgraph/navigation/natural_quintic_spline.hpp"

#include <Eigen/SparseCore>
#include <Eigen/SparseLU>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "estgraph/error.hpp"

namespace estgraph::navigation {

namespace {

// The quintic on [0, h] with value y, slope d and curvature c given at both ends, as
// p(τ) = y0 + d0 τ + c0 τ²/2 + a3 τ³ + a4 τ⁴ + a5 τ⁵.
struct Quintic {
  double a3, a4, a5;
};
Quintic quintic(double h, double y0, double d0, double c0, double y1, double d1, double c1) {
  const double delta = y1 - y0 - d0 * h - 0.5 * c0 * h * h;
  const double delta_1 = d1 - d0 - c0 * h;
  const double delta_2 = c1 - c0;
  const double h2 = h * h, h3 = h2 * h;
  return {(10.0 * delta - 4.0 * h * delta_1 + 0.5 * h2 * delta_2) / h3,
          (-15.0 * delta + 7.0 * h * delta_1 - h2 * delta_2) / (h3 * h),
          (6.0 * delta - 3.0 * h * delta_1 + 0.5 * h2 * delta_2) / (h3 * h2)};
}

// Third and fourth derivatives at τ = 0 and τ = h as linear forms in (y0, d0, c0, y1, d1, c1):
// rows D3(0), D4(0), D3(h), D4(h).
Eigen::Matrix<double, 4, 6> end_derivative_forms(double h) {
  Eigen::Matrix<double, 4, 6> forms;
  for (int k = 0; k < 6; ++k) {
    double u[6] = {0, 0, 0, 0, 0, 0};
    u[k] = 1.0;
    const Quintic q = quintic(h, u[0], u[1], u[2], u[3], u[4], u[5]);
    forms(0, k) = 6.0 * q.a3;
    forms(1, k) = 24.0 * q.a4;
    forms(2, k) = 6.0 * q.a3 + 24.0 * q.a4 * h + 60.0 * q.a5 * h * h;
    forms(3, k) = 24.0 * q.a4 + 120.0 * q.a5 * h;
  }
  return forms;
}

}  // namespace

NaturalQuinticSpline::NaturalQuinticSpline(std::vector<double> knots, const Eigen::MatrixXd& values)
    : knots_(std::move(knots)), values_(values) {
  const int n = static_cast<int>(knots_.size());
  if (n < 3)
    throw ConfigError("a natural quintic spline needs at least 3 knots, got " + std::to_string(n));
  if (values_.rows() != n)
    throw ConfigError("natural quintic spline: " + std::to_string(values_.rows()) + " value rows for " +
                      std::to_string(n) + " knots");
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(knots_[static_cast<size_t>(i)]) || !values_.row(i).allFinite())
      throw ConfigError("natural quintic spline: knot " + std::to_string(i) + " is not finite");
    if (i > 0 && !(knots_[static_cast<size_t>(i)] > knots_[static_cast<size_t>(i - 1)]))
      throw ConfigError("natural quintic spline: the knots must increase strictly (knot " + std::to_string(i) + ")");
  }
  const int m = static_cast<int>(values_.cols());

  // Unknowns x = [d_0 s_0, c_0 s_0², d_1 s_1, c_1 s_1², …] with s_i the shorter interval at
  // knot i, and equations scaled by s_i³ (third derivative) and s_i⁴ (fourth), so that all
  // entries are of order one whatever the sampling interval.
  std::vector<double> scale(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) {
    double s = std::numeric_limits<double>::infinity();
    if (i > 0) s = std::min(s, knots_[static_cast<size_t>(i)] - knots_[static_cast<size_t>(i - 1)]);
    if (i + 1 < n) s = std::min(s, knots_[static_cast<size_t>(i + 1)] - knots_[static_cast<size_t>(i)]);
    scale[static_cast<size_t>(i)] = s;
  }
  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve(static_cast<size_t>(16 * n));
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(2 * n, m);
  // Adds `weight` × (the D3 and D4 forms `rows` of interval [j, j+1]) to equations eq, eq+1.
  auto add = [&](int eq, int j, const Eigen::Matrix<double, 4, 6>& forms, int first_row, double weight) {
    const double s = scale[static_cast<size_t>(eq / 2)];
    for (int r = 0; r < 2; ++r) {
      const double row_scale = weight * (r == 0 ? s * s * s : s * s * s * s);
      const Eigen::Matrix<double, 1, 6> form = forms.row(first_row + r) * row_scale;
      for (int end = 0; end < 2; ++end) {
        const int knot = j + end;
        const double sk = scale[static_cast<size_t>(knot)];
        entries.emplace_back(eq + r, 2 * knot, form(3 * end + 1) / sk);
        entries.emplace_back(eq + r, 2 * knot + 1, form(3 * end + 2) / (sk * sk));
        rhs.row(eq + r) -= form(3 * end) * values_.row(knot);
      }
    }
  };
  for (int j = 0; j + 1 < n; ++j) {
    const Eigen::Matrix<double, 4, 6> forms =
        end_derivative_forms(knots_[static_cast<size_t>(j + 1)] - knots_[static_cast<size_t>(j)]);
    // Knot j: the interval's start values enter with +1 (the left interval's end values with −1),
    // or alone at the first knot (natural end: D3 = D4 = 0).
    add(2 * j, j, forms, 0, j == 0 ? 1.0 : -1.0);
    add(2 * (j + 1), j, forms, 2, 1.0);
  }
  Eigen::SparseMatrix<double> matrix(2 * n, 2 * n);
  matrix.setFromTriplets(entries.begin(), entries.end());
  Eigen::SparseLU<Eigen::SparseMatrix<double>> lu;
  lu.compute(matrix);
  if (lu.info() != Eigen::Success)
    throw NumericalError("natural quintic spline: the interpolation system is singular (" + lu.lastErrorMessage() + ")");
  const Eigen::MatrixXd x = lu.solve(rhs);
  first_.resize(n, m);
  second_.resize(n, m);
  for (int i = 0; i < n; ++i) {
    const double s = scale[static_cast<size_t>(i)];
    first_.row(i) = x.row(2 * i) / s;
    second_.row(i) = x.row(2 * i + 1) / (s * s);
  }
}

Eigen::MatrixXd NaturalQuinticSpline::evaluate(double t, int derivatives) const {
  derivatives = std::max(0, std::min(derivatives, 4));
  auto it = std::upper_bound(knots_.begin(), knots_.end(), t);
  int i = it == knots_.begin() ? 0 : static_cast<int>(it - knots_.begin()) - 1;
  i = std::min(i, static_cast<int>(knots_.size()) - 2);
  const double h = knots_[static_cast<size_t>(i + 1)] - knots_[static_cast<size_t>(i)];
  const double tau = t - knots_[static_cast<size_t>(i)];
  Eigen::MatrixXd out(derivatives + 1, values_.cols());
  for (int c = 0; c < values_.cols(); ++c) {
    const double y0 = values_(i, c), d0 = first_(i, c), c0 = second_(i, c);
    const Quintic q = quintic(h, y0, d0, c0, values_(i + 1, c), first_(i + 1, c), second_(i + 1, c));
    const double coefficients[6] = {y0, d0, 0.5 * c0, q.a3, q.a4, q.a5};
    for (int k = 0; k <= derivatives; ++k) {
      // Horner on the k-th derivative: Σ_j coefficients[j] j!/(j−k)! τ^(j−k).
      double sum = 0.0;
      for (int j = 5; j >= k; --j) {
        double factor = 1.0;
        for (int f = j; f > j - k; --f) factor *= f;
        sum = sum * tau + coefficients[j] * factor;
      }
      out(k, c) = sum;
    }
  }
  return out;
}

}  // namespace estgraph::navigation
