#pragma once
// A 4-state constant-velocity target in 2D (positions, velocities) with an unknown constant
// acceleration Θ (2) entering through B, a known input u, and three linear measurements
// (x, y and their mean): the model the tests run filter.kalman + smoother.rts on.
#include <algorithm>
#include <cmath>
#include <map>
#include <string>

#include "../../plugins/filter/kalman/kalman_filter.hpp"
#include "../../plugins/model/linear_gaussian/linear_gaussian_model.hpp"
#include "../../plugins/smoother/rts/rts_smoother.hpp"
#include "estgraph/random.hpp"
#include "estgraph/run_context.hpp"
#include "reference_solutions.hpp"
#include "test_support.hpp"

namespace fixture {

constexpr double dt = 0.5;

inline Eigen::MatrixXd A() {
  Eigen::MatrixXd A = Eigen::MatrixXd::Identity(4, 4);
  A(0, 2) = dt;
  A(1, 3) = dt;
  return A;
}
inline Eigen::MatrixXd B() {
  Eigen::MatrixXd B = Eigen::MatrixXd::Zero(4, 2);
  B(0, 0) = B(1, 1) = 0.5 * dt * dt;
  B(2, 0) = B(3, 1) = dt;
  return B;
}
inline Eigen::MatrixXd Q() {
  const double q = 0.5;  // m²/s³, white-acceleration spectral density
  Eigen::MatrixXd Q = Eigen::MatrixXd::Zero(4, 4);
  for (int axis = 0; axis < 2; ++axis) {
    Q(axis, axis) = q * dt * dt * dt / 3.0;
    Q(axis, axis + 2) = Q(axis + 2, axis) = q * dt * dt / 2.0;
    Q(axis + 2, axis + 2) = q * dt;
  }
  return Q;
}
inline Eigen::MatrixXd H() {
  Eigen::MatrixXd H(3, 4);
  H << 1, 0, 0, 0,  //
      0, 1, 0, 0,   //
      0.5, 0.5, 0, 0;
  return H;
}
inline Eigen::MatrixXd R() {
  Eigen::MatrixXd R(3, 3);
  R << 0.4, 0.05, 0.0,  //
      0.05, 0.5, 0.02,  //
      0.0, 0.02, 0.3;
  return R;
}
inline Eigen::VectorXd theta() { return Eigen::Vector2d(0.3, -0.2); }
inline Eigen::VectorXd u() { return Eigen::Vector4d(0.01, 0.0, 0.0, 0.02); }
inline Eigen::VectorXd x0() { return Eigen::Vector4d(0.0, 0.0, 1.0, 0.5); }
inline Eigen::MatrixXd P0() { return Eigen::Vector4d(4.0, 4.0, 1.0, 1.0).asDiagonal(); }

inline std::map<std::string, estgraph::Value> parameters() {
  using test_support::matrix;
  using test_support::vector;
  return {{"A", matrix(A(), 1)},   {"B", matrix(B(), 2)},   {"theta", vector(theta(), 3)},
          {"u", vector(u(), 4)},   {"Q", matrix(Q(), 5)},   {"H", matrix(H(), 6)},
          {"R", matrix(R(), 7)},   {"x0", vector(x0(), 8)}, {"P0", matrix(P0(), 9)},
          {"state_names", estgraph::Value::list({estgraph::Value::string("px[m]"),
                                                 estgraph::Value::string("py[m]"),
                                                 estgraph::Value::string("vx[m/s]"),
                                                 estgraph::Value::string("vy[m/s]")})}};
}

inline std::shared_ptr<estgraph::plugins::LinearGaussianModel> make_model(
    std::map<std::string, estgraph::Value> overrides = {}, const std::string& node = "model") {
  auto values = parameters();
  for (auto& entry : overrides) values[entry.first] = entry.second;
  for (auto it = values.begin(); it != values.end();)
    it = it->second.is_null() && overrides.count(it->first) ? values.erase(it) : std::next(it);
  return std::make_shared<estgraph::plugins::LinearGaussianModel>(test_support::make_parameters(
      estgraph::plugins::LinearGaussianModel::manifest(), values, node));
}

/// Draws T epochs from `truth` and binds a fresh model with the same parameters to them.
inline std::shared_ptr<estgraph::plugins::LinearGaussianModel> simulate_and_bind(
    int T, std::uint64_t seed, std::map<std::string, estgraph::Value> overrides = {}) {
  auto truth = make_model(overrides, "truth");
  estgraph::Random random(seed);
  estgraph::DataSetPtr data = truth->simulate(T, dt, random);
  auto model = make_model(overrides, "model");
  model->bind(data);
  return model;
}

struct Estimates {
  estgraph::FilterResult filter;
  estgraph::SmootherResult smoother;
};

inline Estimates run_kalman_rts(const estgraph::Model& model) {
  estgraph::NullReporter reporter;
  estgraph::RunContext context;
  context.reporter = &reporter;
  context.node = "kf";
  estgraph::Parameters none("kf", {});
  estgraph::plugins::KalmanFilter kf(none);
  estgraph::plugins::RtsSmoother rts(none);
  Estimates out;
  kf.run(model, context, out.filter);
  context.node = "rts";
  rts.run(model, out.filter, context, out.smoother);
  return out;
}

/// The smoothing problem of a bound model, built from the YAML matrices and the data set's
/// epochs (rows = epoch.ids) — not from the model plugin's per-epoch matrices.
inline reference::LinearGaussianProblem reference_problem(const estgraph::DataSet& data,
                                                          const Eigen::VectorXd& theta_used) {
  return reference::problem_from_data(A(), B(), theta_used, u(), Q(), H(), R(), x0(), P0(), data);
}

/// max_t ‖a_t − b_t‖_∞ / max_t ‖b_t‖_∞ over all epochs.
/// a, b: std::vector of Eigen vectors/matrices or an estgraph::EpochArray (result fields).
template <typename SeriesA, typename SeriesB>
double relative_difference(const SeriesA& a, const SeriesB& b, size_t first = 0) {
  double difference = 0.0, scale = 0.0;
  for (size_t t = first; t < b.size(); ++t) {
    difference = std::max(difference, (a[t] - b[t]).cwiseAbs().maxCoeff());
    scale = std::max(scale, b[t].cwiseAbs().maxCoeff());
  }
  return difference / scale;
}

}  // namespace fixture
