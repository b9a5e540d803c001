#pragma once
/// \file numerical_jacobian.hpp
/// Central-difference Jacobians of batched model functions: all perturbed points are
/// evaluated in ONE call of the batched function (Model::propagate or Model::measure), so the
/// cost is one virtual call per Jacobian.
///
///   second order (2n points):  J.col(i) = (g(x + h e_i) − g(x − h e_i)) / (2h),  error O(h²)
///   fourth order (4n points):  J.col(i) = (8 D_h − D_2h) / (12 h),
///                              D_h = g(x + h e_i) − g(x − h e_i),               error O(h⁴)
/// (the fourth-order stencil is the Richardson extrapolation (4 J_h − J_2h)/3 of the first).
///
/// Step sizes: h_i = r · max(|x_i|, s_i), with s_i a typical scale of x_i (the filters use
/// √P_ii) and r = ε^{1/3} (second order) or ε^{1/5} (fourth order), which balances truncation
/// against round-off O(ε|g|/h) (Nocedal & Wright 2006, §8.1): relative errors of about
/// ε^{2/3} ≈ 4e-11 and ε^{4/5} ≈ 3e-13. The steps actually taken are the representable
/// differences (x_i ± h_i) − x_i.

#include <Eigen/Core>
#include <cmath>
#include <limits>

#include "estgraph/estimation/difference_normalization.hpp"

namespace estgraph::estimation {

enum class DifferenceOrder { Second = 2, Fourth = 4 };

/// ε^{1/3} ≈ 6.06e-6 (second order) or ε^{1/5} ≈ 7.40e-4 (fourth order) for doubles.
inline double default_relative_difference_step(DifferenceOrder order = DifferenceOrder::Second) {
  const double epsilon = std::numeric_limits<double>::epsilon();
  return order == DifferenceOrder::Fourth ? std::pow(epsilon, 0.2) : std::cbrt(epsilon);
}

/// Columns of the `points` and `values` workspaces: 2n (second order) or 4n (fourth order).
inline Eigen::Index difference_point_count(Eigen::Index n, DifferenceOrder order) {
  return order == DifferenceOrder::Fourth ? 4 * n : 2 * n;
}

/// steps(i) = relative_step · max(|x_i|, scale_i); 1·relative_step when both are zero.
/// `scale` may be empty (then only |x_i| and the fallback are used).
inline void central_difference_steps(const Eigen::Ref<const Eigen::VectorXd>& x,
                                     const Eigen::Ref<const Eigen::VectorXd>& scale,
                                     double relative_step, Eigen::Ref<Eigen::VectorXd> steps) {
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    double typical = std::abs(x(i));
    if (scale.size() == x.size()) typical = std::max(typical, scale(i));
    if (!(typical > 0.0) || !std::isfinite(typical)) typical = 1.0;
    steps(i) = relative_step * typical;
  }
}

/// Central-difference Jacobian (d x n) of a batched function at x (n).
///
/// `evaluate(const Eigen::Ref<const Eigen::MatrixXd>& points /* n x P */,
///           Eigen::Ref<Eigen::MatrixXd> values /* d x P */)` evaluates g column by column, with
/// P = difference_point_count(n, order); `normalize(Eigen::Ref<Eigen::MatrixXd> differences)`
/// maps differences of values to their principal values (wrapped angles). `points` (n x P)
/// and `values` (d x P) are caller workspaces, so nothing allocates.
template <class Evaluate, class Normalize>
void central_difference_jacobian(const Eigen::Ref<const Eigen::VectorXd>& x,
                                 const Eigen::Ref<const Eigen::VectorXd>& steps,
                                 const Evaluate& evaluate, const Normalize& normalize,
                                 Eigen::Ref<Eigen::MatrixXd> points,
                                 Eigen::Ref<Eigen::MatrixXd> values,
                                 Eigen::Ref<Eigen::MatrixXd> jacobian,
                                 DifferenceOrder order = DifferenceOrder::Second) {
  const Eigen::Index n = x.size();
  const bool fourth = order == DifferenceOrder::Fourth;
  const Eigen::Index count = difference_point_count(n, order);
  auto used_points = points.leftCols(count);
  auto used_values = values.leftCols(count);
  used_points.colwise() = x;
  for (Eigen::Index i = 0; i < n; ++i) {
    used_points(i, i) = x(i) + steps(i);
    used_points(i, n + i) = x(i) - steps(i);
    if (fourth) {
      used_points(i, 2 * n + i) = x(i) + 2.0 * steps(i);
      used_points(i, 3 * n + i) = x(i) - 2.0 * steps(i);
    }
  }
  evaluate(used_points, used_values);
  used_values.leftCols(n) -= used_values.middleCols(n, n);  // D_h
  normalize(used_values.leftCols(n));
  if (fourth) {
    used_values.middleCols(2 * n, n) -= used_values.middleCols(3 * n, n);  // D_2h
    normalize(used_values.middleCols(2 * n, n));
  }
  for (Eigen::Index i = 0; i < n; ++i) {
    // The representable steps, not the requested ones (Nocedal & Wright 2006, §8.1).
    const double width = used_points(i, i) - used_points(i, n + i);
    if (!fourth) {
      jacobian.col(i) = used_values.col(i) / width;
    } else {
      const double wide = used_points(i, 2 * n + i) - used_points(i, 3 * n + i);
      jacobian.col(i) = (4.0 / (3.0 * width)) * used_values.col(i) -
                        (1.0 / (3.0 * wide)) * used_values.col(2 * n + i);
    }
  }
}

}  // namespace estgraph::estimation
