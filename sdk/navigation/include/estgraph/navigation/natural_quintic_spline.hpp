#pragma once
/// \file natural_quintic_spline.hpp
/// Interpolation of several channels through common knots t_0 < … < t_{n−1} by the natural
/// quintic spline: on every interval a polynomial of degree 5, C⁴ at the knots, with the third
/// and fourth derivatives zero at both ends. Those end conditions hold exactly for data that
/// start or end at rest or at constant velocity (the typical start and end of a recorded path),
/// so such a start is reproduced exactly. Among all C³ interpolants it minimises ∫ (f''')², i.e.
/// it is the smoothest interpolant in that sense; errors of a local disturbance (a kink in the
/// data) decay by a factor of about 0.43 per knot away from it.
///
/// At least 3 knots (with fewer the conditions do not determine the spline). Solving is one
/// sparse LU factorisation of the 2n × 2n banded system for the first and second derivatives
/// at the knots, shared by all channels.

#include <Eigen/Core>
#include <vector>

namespace estgraph::navigation {

class NaturalQuinticSpline {
 public:
  /// `values`: one row per knot, one column per channel. Throws ConfigError when there are
  /// fewer than 3 knots, the knots do not increase strictly, the sizes disagree or a value
  /// is not finite.
  NaturalQuinticSpline(std::vector<double> knots, const Eigen::MatrixXd& values);

  const std::vector<double>& knots() const { return knots_; }
  int channels() const { return static_cast<int>(values_.cols()); }

  /// Row k (k = 0..derivatives, at most 4) holds the k-th time derivative of every channel at t;
  /// outside the knots the end polynomials are continued.
  Eigen::MatrixXd evaluate(double t, int derivatives) const;

 private:
  std::vector<double> knots_;
  Eigen::MatrixXd values_;  // per knot: value, first and second derivative
  Eigen::MatrixXd first_;
  Eigen::MatrixXd second_;
};

}  // namespace estgraph::navigation
