#pragma once
/// \file normal_gravity_grid.hpp
/// Normal gravity g_n(φ, h) and its gradient along a trajectory, for the IMU-rate loops of the
/// strapdown mechanization and of the error-model discretisation — without calling
/// GeographicLib::NormalGravity (≈ 0.2 µs a call) at every RK4 stage and every sample.
///
/// The field is GeographicLib's (EarthModel::gravity_n), evaluated at the nodes of a fixed
/// grid in latitude and height, φ_i = i Δφ, h_j = j Δh with Δφ = 2⁻¹⁴ rad (≈ 390 m) and
/// Δh = 32 m, and interpolated in between: at (φ, h) the nearest node (φ_i, h_j) and its eight
/// neighbours give the tensor-product quadratic (biquadratic) Lagrange interpolant
///     g(φ, h) = g_ij + P(x, y),   x = φ/Δφ − i,  y = h/Δh − j  (|x|, |y| ≤ ½),
/// written as the node value plus a correction polynomial P with P(0, 0) = 0, so that the
/// correction (≤ 1e-4 m/s²) carries the interpolation and g_ij its full precision. x and y
/// are exact in floating point (Δφ and Δh are powers of two), so is every node position.
///
/// Accuracy against GeographicLib. The interpolation error is at most |f'''| Δ³/16 for
/// |x| ≤ ½ — with |∂³g/∂h³| ≈ 24 g/a³ ≈ 9e-19 m⁻² s⁻² and |∂³g/∂φ³| ≤ 0.21 m/s², about
/// 2e-15 m/s² — which is below the round-off jitter of GeographicLib::NormalGravity itself
/// (≈ 1.4e-14 m/s², g(h) − ½(g(h − 1 mm) + g(h + 1 mm))). Measured: |difference| ≤ 2e-14 m/s²
/// (≈ 11 units in the last place of g) over latitudes 0–86° and heights −100 … 12 000 m
/// (tests/tight_ins_gps/test_navigation_kernels.cpp); a strapdown INS cannot tell them apart.
/// The gradient ∂g/∂(φ, h) is the derivative of the interpolant: truncation |f'''| Δ²/6
/// (1.5e-16 s⁻² in height, 8e-11 m/s²/rad in latitude) plus the node jitter over 2Δ — as
/// accurate as the central differences it replaces (ins_error_dynamics.hpp: jitter over 20 m
/// and 2e-5 rad, 7e-16 s⁻² and 7e-10 m/s²/rad), and exactly the derivative of the field the
/// mechanization integrates.
///
/// Cost: ~20 ns a call instead of 0.2 µs. A grid cell costs 9 GeographicLib evaluations, 3 when
/// it borders a kept cell (its nodes are reused); the last 4 cells are kept (RK4 stages
/// straddle cell edges). Within 2Δφ of a pole the exact field (and central differences) is
/// used instead.
///
/// Not thread-safe (it caches): one object per loop, e.g. per StrapdownMechanization::run()
/// call. Nothing allocates.

#include <Eigen/Core>

#include "estgraph/navigation/earth_model.hpp"

namespace estgraph::navigation {

class NormalGravityGrid {
 public:
  static constexpr double kLatitudeSpacing = 1.0 / 16384.0;  ///< Δφ = 2⁻¹⁴ rad (≈ 390 m)
  static constexpr double kHeightSpacing = 32.0;             ///< Δh, m

  /// Keeps a reference to `earth` (EarthModel::wgs84() is a static).
  explicit NormalGravityGrid(const EarthModel& earth = EarthModel::wgs84());

  /// g_n at (φ [rad], h [m]), NED, m/s² (east component 0, as EarthModel::gravity_n).
  Eigen::Vector3d gravity_n(double latitude, double height);
  /// g_n and its gradient ∂g_n/∂(φ, λ, h): columns per rad, per rad (zero: normal gravity does
  /// not depend on longitude) and per m, rows N, E (zero), D.
  void gravity_n(double latitude, double height, Eigen::Vector3d& g_n, Eigen::Matrix3d& gradient);

  /// GeographicLib evaluations so far (≤ 9 per grid cell entered; tests and benchmarks).
  long evaluations() const { return evaluations_; }

 private:
  struct Cell {
    long i = 0, j = 0;
    bool valid = false;
    double node[2] = {0.0, 0.0};  ///< g_ij: north, down
    double value[2][3][3] = {};   ///< g at the 9 nodes (i−1..i+1, j−1..j+1): north, down
    double c[2][3][3] = {};       ///< P = Σ c[m][n] x^m y^n (north, down); c[.][0][0] = 0
  };
  const Cell& cell(long i, long j);
  bool near_pole(double latitude) const;

  const EarthModel& earth_;
  static constexpr int kCells = 4;
  Cell cells_[kCells];
  int last_ = 0;  ///< most recently used cell
  int next_ = 0;  ///< the cell to replace next (round robin)
  long evaluations_ = 0;
};

}  // namespace estgraph::navigation
