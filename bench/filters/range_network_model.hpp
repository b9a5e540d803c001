#pragma once
// A synthetic benchmark model for the filter benchmarks: a 3-D position/velocity target with
// receiver clock bias and drift and extra random-walk states, observed by 8 range-like
// measurements (pseudoranges to fixed beacons, h_i = ‖p − s_i‖ + b). Linear dynamics:
//   p += Δt v,  v += Δt b_a (first 3 extra states: accelerometer-bias-like),  b += Δt d,
//   remaining extra states: random walks.
// n = 8 + extra (11: 3 extra, 20: 12 extra). `declare_linear` decides whether the model
// offers its LinearDynamics to the filters (the exact-prediction path) or hides it (every
// prediction goes through sigma points and the batched propagate()).
// `parameters` = p (0 by default; 3 or 6): constant offsets Θ entering as x_t = A x − C Θ + w,
// IMU-bias-like: Θ_0..2 an acceleration offset (C: ½Δt² on p, Δt on v), Θ_3..5 a velocity
// offset on p (C: Δt on p); true Θ = (0.05, 0.05, 0.05, 0.5, 0.5, 0.5), the model starts there.
#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <memory>

#include "estgraph/model.hpp"
#include "estgraph/random.hpp"

namespace bench {

class RangeNetworkModel final : public estgraph::Model,
                                public estgraph::LinearDynamics,
                                public estgraph::Jacobians {
 public:
  RangeNetworkModel(int n, int measurements, bool declare_linear, int parameters = 0)
      : n_(n), m_(measurements), p_(parameters), declare_linear_(declare_linear) {
    const double dt = 1.0;
    A_ = Eigen::MatrixXd::Identity(n, n);
    for (int k = 0; k < 3; ++k) {
      A_(k, 3 + k) = dt;
      if (n >= 11) A_(3 + k, 8 + k) = dt;
    }
    A_(6, 7) = dt;
    Q_ = Eigen::MatrixXd::Zero(n, n);
    const double q = 0.05, q_clock = 0.5;
    for (int k = 0; k < 3; ++k) {
      Q_(k, k) = q * dt * dt * dt / 3;
      Q_(k, 3 + k) = Q_(3 + k, k) = q * dt * dt / 2;
      Q_(3 + k, 3 + k) = q * dt;
    }
    Q_(6, 6) = q_clock * dt * dt * dt / 3;
    Q_(6, 7) = Q_(7, 6) = q_clock * dt * dt / 2;
    Q_(7, 7) = q_clock * dt;
    for (int k = 8; k < n; ++k) Q_(k, k) = 1e-6 * dt;
    C_ = Eigen::MatrixXd::Zero(n, p_);
    theta_ = Eigen::VectorXd::Zero(p_);
    for (int k = 0; k < 3 && k < p_; ++k) {
      C_(k, k) = 0.5 * dt * dt;
      C_(3 + k, k) = dt;
      theta_(k) = 0.05;
    }
    for (int k = 3; k < 6 && k < p_; ++k) {
      C_(k - 3, k) = dt;
      theta_(k) = 0.5;
    }
    offset_ = C_ * theta_;
    u_ = Eigen::VectorXd::Zero(n);
    x0_ = Eigen::VectorXd::Zero(n);
    x0_.head(3) << 100.0, -50.0, 20.0;
    x0_.segment(3, 3) << 5.0, 2.0, -1.0;
    x0_(6) = 300.0;
    P0_ = Eigen::MatrixXd::Identity(n, n);
    P0_.topLeftCorner(3, 3) *= 100.0;
    P0_(6, 6) = 100.0;
    for (int k = 8; k < n; ++k) P0_(k, k) = 1e-4;
    // Beacons spread over a sphere of radius 5 km.
    beacons_.resize(3, m_);
    for (int i = 0; i < m_; ++i) {
      const double azimuth = 2.0 * 3.14159265358979 * i / m_;
      const double elevation = (i % 2 == 0 ? 0.3 : 0.9);
      beacons_.col(i) << 5000.0 * std::cos(elevation) * std::cos(azimuth),
          5000.0 * std::cos(elevation) * std::sin(azimuth), 5000.0 * std::sin(elevation);
    }
    R_ = Eigen::MatrixXd::Identity(m_, m_) * 4.0;  // σ = 2 m
  }

  /// Draws T epochs (Δt = 1 s) and binds them.
  void simulate_and_bind(int T, std::uint64_t seed) {
    estgraph::Random random(seed);
    auto data = std::make_shared<estgraph::DataSet>();
    data->name = "range network";
    data->epochs.resize(T);
    Eigen::MatrixXd truth(n_, T + 1);
    const Eigen::MatrixXd L0 = P0_.llt().matrixL();
    Eigen::VectorXd z(n_);
    random.normal(z);
    truth.col(0) = x0_ + L0 * z;
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(Q_);
    const Eigen::MatrixXd G = solver.eigenvectors() * solver.eigenvalues().cwiseMax(0).cwiseSqrt().asDiagonal();
    Eigen::VectorXd v(m_);
    for (int t = 1; t <= T; ++t) {
      random.normal(z);
      truth.col(t) = A_ * truth.col(t - 1) - offset_ + G * z;
      auto& epoch = data->epochs[t - 1];
      epoch.time = t;
      epoch.y.resize(m_);
      Eigen::Map<Eigen::MatrixXd> y(epoch.y.data(), m_, 1);
      measure_points(truth.col(t), y);
      random.normal(v);
      epoch.y += 2.0 * v;
    }
    data->true_states = truth;
    data_ = data;
  }

  void bind(estgraph::DataSetPtr data) override { data_ = std::move(data); }
  const estgraph::DataSet& data() const override { return *data_; }
  int state_dimension() const override { return n_; }
  int parameter_dimension() const override { return p_; }
  Eigen::VectorXd parameters() const override { return theta_; }
  void set_parameters(const Eigen::VectorXd& theta) override {
    theta_ = theta;
    offset_ = C_ * theta_;
  }
  int epoch_count() const override { return data_->epoch_count(); }
  double epoch_time(int t) const override { return t == 0 ? 0.0 : data_->epochs[t - 1].time; }
  const Eigen::VectorXd& initial_mean() const override { return x0_; }
  const Eigen::MatrixXd& initial_covariance() const override { return P0_; }
  void propagate(int, const Eigen::Ref<const Eigen::MatrixXd>& x_previous,
                 Eigen::Ref<Eigen::MatrixXd> x_next) const override {
    x_next.noalias() = A_ * x_previous;
    if (p_ > 0) x_next.colwise() -= offset_;
  }
  const Eigen::MatrixXd& process_noise(int) const override { return Q_; }
  int measurement_dimension(int) const override { return m_; }
  const Eigen::VectorXd& measurement(int t) const override { return data_->epochs[t - 1].y; }
  void measure(int, const Eigen::Ref<const Eigen::MatrixXd>& x,
               Eigen::Ref<Eigen::MatrixXd> y) const override {
    measure_points(x, y);
  }
  const Eigen::MatrixXd& measurement_noise(int) const override { return R_; }
  const estgraph::LinearDynamics* linear_dynamics() const override {
    return declare_linear_ ? this : nullptr;
  }
  const estgraph::Jacobians* jacobians() const override { return this; }

  const Eigen::MatrixXd& transition_matrix(int) const override { return A_; }
  const Eigen::MatrixXd& parameter_matrix(int) const override { return C_; }
  const Eigen::VectorXd& known_input(int) const override { return u_; }

  void dynamics_jacobian(int, const Eigen::Ref<const Eigen::VectorXd>&,
                         Eigen::Ref<Eigen::MatrixXd> F) const override {
    F = A_;
  }
  void measurement_jacobian(int, const Eigen::Ref<const Eigen::VectorXd>& x,
                            Eigen::Ref<Eigen::MatrixXd> H) const override {
    H.setZero();
    for (int i = 0; i < m_; ++i) {
      const Eigen::Vector3d d = x.head<3>() - beacons_.col(i);
      H.row(i).head<3>() = d.transpose() / d.norm();
      H(i, 6) = 1.0;
    }
  }

 private:
  void measure_points(const Eigen::Ref<const Eigen::MatrixXd>& x, Eigen::Ref<Eigen::MatrixXd> y) const {
    for (Eigen::Index j = 0; j < x.cols(); ++j) {
      const double px = x(0, j), py = x(1, j), pz = x(2, j), b = x(6, j);
      for (int i = 0; i < m_; ++i) {
        const double dx = px - beacons_(0, i), dy = py - beacons_(1, i), dz = pz - beacons_(2, i);
        y(i, j) = std::sqrt(dx * dx + dy * dy + dz * dz) + b;
      }
    }
  }

  int n_, m_, p_;
  bool declare_linear_;
  Eigen::MatrixXd A_, Q_, C_, P0_, R_, beacons_;
  Eigen::VectorXd u_, x0_, theta_, offset_;
  estgraph::DataSetPtr data_;
};

}  // namespace bench
