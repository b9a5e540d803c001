// Normal gravity by biquadratic interpolation on a fixed latitude/height grid (see the header).
#include "estgraph/navigation/normal_gravity_grid.hpp"

#include <algorithm>
#include <cmath>

namespace estgraph::navigation {

namespace {

// Central-difference steps of the exact fallback (those of ins_error_dynamics.cpp).
constexpr double kLatitudeStep = 1e-5;  // rad
constexpr double kHeightStep = 10.0;    // m

// [f(−1), f(0), f(1)] → coefficients of f(0) + a₁ x + a₂ x² (the quadratic through them).
inline void quadratic(double minus, double zero, double plus, double& a0, double& a1, double& a2) {
  a0 = zero;
  a1 = 0.5 * (plus - minus);
  a2 = 0.5 * (plus - 2.0 * zero + minus);
}

}  // namespace

NormalGravityGrid::NormalGravityGrid(const EarthModel& earth) : earth_(earth) {}

bool NormalGravityGrid::near_pole(double latitude) const {
  return !(std::abs(latitude) < 0.5 * M_PI - 2.0 * kLatitudeSpacing);
}

const NormalGravityGrid::Cell& NormalGravityGrid::cell(long i, long j) {
  if (cells_[last_].valid && cells_[last_].i == i && cells_[last_].j == j) return cells_[last_];
  for (int k = 0; k < kCells; ++k) {
    if (cells_[k].valid && cells_[k].i == i && cells_[k].j == j) {
      last_ = k;
      return cells_[k];
    }
  }
  // Node values g(φ_{i+a−1}, h_{j+b−1}), a, b ∈ {0, 1, 2}: from a kept cell that has the node
  // (a neighbour shares 6 or 4 of them), else from GeographicLib.
  double value[2][3][3];
  for (int a = 0; a < 3; ++a) {
    for (int b = 0; b < 3; ++b) {
      const long node_i = i + a - 1, node_j = j + b - 1;
      bool found = false;
      for (int k = 0; k < kCells && !found; ++k) {
        const Cell& other = cells_[k];
        const long da = node_i - other.i + 1, db = node_j - other.j + 1;
        if (other.valid && da >= 0 && da <= 2 && db >= 0 && db <= 2) {
          value[0][a][b] = other.value[0][da][db];
          value[1][a][b] = other.value[1][da][db];
          found = true;
        }
      }
      if (!found) {
        const Eigen::Vector3d g = earth_.gravity_n(static_cast<double>(node_i) * kLatitudeSpacing,
                                                   static_cast<double>(node_j) * kHeightSpacing);
        value[0][a][b] = g.x();
        value[1][a][b] = g.z();
        ++evaluations_;
      }
    }
  }
  Cell& c = cells_[next_];
  last_ = next_;
  next_ = (next_ + 1) % kCells;
  c.i = i;
  c.j = j;
  c.valid = true;
  std::copy(&value[0][0][0], &value[0][0][0] + 18, &c.value[0][0][0]);
  // Differences to the centre node are exact (Sterbenz), so the correction polynomial is free
  // of the node's magnitude.
  for (int component = 0; component < 2; ++component) {
    const double centre = value[component][1][1];
    c.node[component] = centre;
    double d[3][3];
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) d[a][b] = value[component][a][b] - centre;
    // Along x for each height node, then along y for each power of x.
    double e[3][3];  // e[m][b]: coefficient of x^m at height node b
    for (int b = 0; b < 3; ++b) quadratic(d[0][b], d[1][b], d[2][b], e[0][b], e[1][b], e[2][b]);
    for (int m = 0; m < 3; ++m)
      quadratic(e[m][0], e[m][1], e[m][2], c.c[component][m][0], c.c[component][m][1], c.c[component][m][2]);
    c.c[component][0][0] = 0.0;  // exactly: d[1][1] = 0
  }
  return c;
}

Eigen::Vector3d NormalGravityGrid::gravity_n(double latitude, double height) {
  if (near_pole(latitude) || !std::isfinite(height)) return earth_.gravity_n(latitude, height);
  const double u = latitude * (1.0 / kLatitudeSpacing);
  const double v = height * (1.0 / kHeightSpacing);
  const double i = std::nearbyint(u);
  const double j = std::nearbyint(v);
  const double x = u - i;
  const double y = v - j;
  const Cell& c = cell(static_cast<long>(i), static_cast<long>(j));
  double g[2];
  for (int k = 0; k < 2; ++k) {
    const auto& p = c.c[k];
    const double p0 = (p[0][2] * y + p[0][1]) * y;  // p[0][0] = 0
    const double p1 = (p[1][2] * y + p[1][1]) * y + p[1][0];
    const double p2 = (p[2][2] * y + p[2][1]) * y + p[2][0];
    g[k] = c.node[k] + ((p2 * x + p1) * x + p0);
  }
  return Eigen::Vector3d(g[0], 0.0, g[1]);
}

void NormalGravityGrid::gravity_n(double latitude, double height, Eigen::Vector3d& g_n,
                                  Eigen::Matrix3d& gradient) {
  gradient.setZero();
  if (near_pole(latitude) || !std::isfinite(height)) {
    g_n = earth_.gravity_n(latitude, height);
    gradient.col(0) = (earth_.gravity_n(latitude + kLatitudeStep, height) -
                       earth_.gravity_n(latitude - kLatitudeStep, height)) /
                      (2.0 * kLatitudeStep);
    gradient.col(2) = (earth_.gravity_n(latitude, height + kHeightStep) -
                       earth_.gravity_n(latitude, height - kHeightStep)) /
                      (2.0 * kHeightStep);
    return;
  }
  const double u = latitude * (1.0 / kLatitudeSpacing);
  const double v = height * (1.0 / kHeightSpacing);
  const double i = std::nearbyint(u);
  const double j = std::nearbyint(v);
  const double x = u - i;
  const double y = v - j;
  const Cell& c = cell(static_cast<long>(i), static_cast<long>(j));
  const int row[2] = {0, 2};
  for (int k = 0; k < 2; ++k) {
    const auto& p = c.c[k];
    const double p0 = (p[0][2] * y + p[0][1]) * y;
    const double p1 = (p[1][2] * y + p[1][1]) * y + p[1][0];
    const double p2 = (p[2][2] * y + p[2][1]) * y + p[2][0];
    const double dp0 = 2.0 * p[0][2] * y + p[0][1];
    const double dp1 = 2.0 * p[1][2] * y + p[1][1];
    const double dp2 = 2.0 * p[2][2] * y + p[2][1];
    g_n(row[k]) = c.node[k] + ((p2 * x + p1) * x + p0);
    gradient(row[k], 0) = (2.0 * p2 * x + p1) * (1.0 / kLatitudeSpacing);
    gradient(row[k], 2) = ((dp2 * x + dp1) * x + dp0) * (1.0 / kHeightSpacing);
  }
  g_n(1) = 0.0;
}

}  // namespace estgraph::navigation
