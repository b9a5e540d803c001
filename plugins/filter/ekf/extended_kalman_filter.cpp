#include "extended_kalman_filter.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "estgraph/error.hpp"
#include "estgraph/estimation/covariance.hpp"
#include "estgraph/estimation/gaussian.hpp"
#include "estgraph/estimation/numerical_jacobian.hpp"

namespace estgraph::plugins {

namespace {

std::string prefix(const std::string& node) { return node_label("filter.ekf", node); }

}  // namespace

PluginManifest ExtendedKalmanFilter::manifest() {
  PluginManifest m;
  m.name = "filter.ekf";
  m.kind = PluginKind::Filter;
  m.version = "1.0.0";
  m.description =
      "Extended Kalman filter: analytic Jacobians when the model has them, central differences "
      "otherwise; log-likelihood from the innovations";
  m.parameters
      .choice("jacobians", "auto", {"auto", "analytic", "numerical"},
              "Where the Jacobians of f_t and h_t come from: auto = the model's analytic "
              "Jacobians if it provides them, else A_t/H_t of linear models, else central "
              "differences; analytic = require the model's Jacobians; numerical = always "
              "central differences")
      .choice("difference_order", "fourth", {"fourth", "second"},
              "Central-difference stencil: fourth = (8 D_h - D_2h) / 12h, 4n points, error "
              "O(h^4); second = D_h / 2h, 2n points, error O(h^2)")
      .real("difference_step", 0.0, "",
            "Central differences: relative step r, h_i = r x max(|x_i|, sqrt(P_ii)); 0 = the "
            "step that balances truncation and round-off (eps^(1/5) = 7.4e-4 for fourth "
            "order, eps^(1/3) = 6.1e-6 for second)",
            0.0, 1e-1);
  return m;
}

ExtendedKalmanFilter::ExtendedKalmanFilter(const Parameters& params)
    : node_(params.node()),
      order_(params.string("difference_order") == "second" ? estimation::DifferenceOrder::Second
                                                            : estimation::DifferenceOrder::Fourth),
      relative_step_(params.real("difference_step")) {
  if (relative_step_ == 0.0) relative_step_ = estimation::default_relative_difference_step(order_);
  if (!(relative_step_ >= 1e-12))
    params.fail("difference_step", "must be 0 (automatic) or at least 1e-12");
  const std::string& source = params.string("jacobians");
  if (source == "auto") source_ = JacobianSource::Auto;
  else if (source == "analytic") source_ = JacobianSource::Analytic;
  else if (source == "numerical") source_ = JacobianSource::Numerical;
  else params.fail("jacobians", "expected auto, analytic or numerical, got '" + source + "'");
}

void ExtendedKalmanFilter::prepare(int n, int max_measurements) {
  F_.resize(n, n);
  FP_.resize(n, n);
  H_.resize(max_measurements, n);
  PHt_.resize(n, max_measurements);
  whitened_.resize(max_measurements, n);
  whitened_innovation_.resize(max_measurements);
  predicted_measurement_.resize(max_measurements);
  steps_.resize(n);
  scale_.resize(n);
  points_.resize(n, estimation::difference_point_count(n, order_));
  values_.resize(std::max(n, max_measurements), estimation::difference_point_count(n, order_));
  if (innovation_factors_.size() < static_cast<size_t>(max_measurements + 1))
    innovation_factors_.resize(static_cast<size_t>(max_measurements + 1));
}

void ExtendedKalmanFilter::run(const Model& model, const RunContext&, FilterResult& result) {
  const int n = model.state_dimension();
  const int T = model.epoch_count();
  if (n < 1)
    throw ConfigError(prefix(node_) + ": the model has state dimension " + std::to_string(n) +
                      ", expected at least 1");
  int max_measurements = 0;
  for (int t = 1; t <= T; ++t)
    max_measurements = std::max(max_measurements, model.measurement_dimension(t));
  prepare(n, max_measurements);

  const Jacobians* analytic = source_ == JacobianSource::Numerical ? nullptr : model.jacobians();
  if (source_ == JacobianSource::Analytic && analytic == nullptr)
    throw CapabilityError(prefix(node_) +
                          ": jacobians: analytic needs a model with analytic Jacobians (Jacobians "
                          "capability), and this model does not provide them; use jacobians: "
                          "auto or numerical");
  const bool structural = source_ == JacobianSource::Auto && analytic == nullptr;
  const LinearDynamics* linear_dynamics = structural ? model.linear_dynamics() : nullptr;
  const LinearMeasurement* linear_measurement = structural ? model.linear_measurement() : nullptr;
  dynamics_used_ = analytic != nullptr           ? JacobianUsed::Analytic
                   : linear_dynamics != nullptr  ? JacobianUsed::Linear
                                                 : JacobianUsed::Numerical;
  measurement_used_ = analytic != nullptr            ? JacobianUsed::Analytic
                      : linear_measurement != nullptr ? JacobianUsed::Linear
                                                      : JacobianUsed::Numerical;

  result.start(model, "filter.ekf", node_);

  const Eigen::VectorXd no_scale;  // empty: allocates nothing
  for (int t = 1; t <= T; ++t) {
    result.time[t] = model.epoch_time(t);
    const auto x_previous = result.filtered_mean[t - 1];
    const auto P_previous = result.filtered_covariance[t - 1];
    auto x_predicted = result.predicted_mean[t];
    auto P_predicted = result.predicted_covariance[t];

    // --- prediction ------------------------------------------------------------------------
    model.propagate(t, x_previous, x_predicted);
    const Eigen::MatrixXd* F = &F_;
    if (analytic != nullptr) {
      analytic->dynamics_jacobian(t, x_previous, F_);
    } else if (linear_dynamics != nullptr) {
      F = &linear_dynamics->transition_matrix(t);
      if (F->rows() != n || F->cols() != n)
        throw ConfigError(prefix(node_) + ": A_t at epoch " + std::to_string(t) + " is " +
                          std::to_string(F->rows()) + " x " + std::to_string(F->cols()) +
                          ", expected " + std::to_string(n) + " x " + std::to_string(n));
    } else {
      scale_ = P_previous.diagonal().cwiseMax(0.0).cwiseSqrt();
      estimation::central_difference_steps(x_previous, scale_, relative_step_, steps_);
      const auto evaluate = [&model, t](const Eigen::Ref<const Eigen::MatrixXd>& points,
                                        Eigen::Ref<Eigen::MatrixXd> values) {
        model.propagate(t, points, values);
      };
      estimation::central_difference_jacobian(x_previous, steps_, evaluate,
                                              estimation::NoNormalization{}, points_,
                                              values_.topRows(n), F_, order_);
    }
    FP_.noalias() = *F * P_previous;
    P_predicted.noalias() = FP_ * F->transpose();
    estimation::mirror_lower_triangle(P_predicted);
    P_predicted += model.process_noise(t);
    result.cross_covariance[t] = FP_.transpose();  // C = P Fᵀ

    auto x = result.filtered_mean[t];
    auto P = result.filtered_covariance[t];
    const int m = model.measurement_dimension(t);
    if (m == 0) {  // an epoch without measurements: prediction only
      x = x_predicted;
      P = P_predicted;
      continue;
    }
    const Eigen::VectorXd& y = model.measurement(t);
    const Eigen::MatrixXd& R = model.measurement_noise(t);
    if (y.size() != m || R.rows() != m || R.cols() != m)
      throw DataError(prefix(node_) + ": at epoch " + std::to_string(t) + " the model reports " +
                      std::to_string(m) + " measurements but y_t has size " +
                      std::to_string(y.size()) + " and R_t is " + std::to_string(R.rows()) +
                      " x " + std::to_string(R.cols()));

    // --- update ----------------------------------------------------------------------------
    auto y_predicted = predicted_measurement_.head(m);
    model.measure(t, x_predicted, y_predicted);
    const auto normalize = [&model, t](Eigen::Ref<Eigen::MatrixXd> differences) {
      model.normalize_measurement_differences(t, differences);
    };
    auto H_block = H_.topRows(m);
    const Eigen::MatrixXd* H_linear = nullptr;
    if (analytic != nullptr) {
      analytic->measurement_jacobian(t, x_predicted, H_block);
    } else if (linear_measurement != nullptr) {
      H_linear = &linear_measurement->measurement_matrix(t);
      if (H_linear->rows() != m || H_linear->cols() != n)
        throw ConfigError(prefix(node_) + ": H_t at epoch " + std::to_string(t) + " is " +
                          std::to_string(H_linear->rows()) + " x " +
                          std::to_string(H_linear->cols()) + ", expected " + std::to_string(m) +
                          " x " + std::to_string(n));
    } else {
      scale_ = P_predicted.diagonal().cwiseMax(0.0).cwiseSqrt();
      estimation::central_difference_steps(x_predicted, scale_, relative_step_, steps_);
      const auto evaluate = [&model, t](const Eigen::Ref<const Eigen::MatrixXd>& points,
                                        Eigen::Ref<Eigen::MatrixXd> values) {
        model.measure(t, points, values);
      };
      estimation::central_difference_jacobian(x_predicted, steps_, evaluate, normalize, points_,
                                              values_.topRows(m), H_block, order_);
    }
    auto PHt = PHt_.leftCols(m);
    auto S = result.innovation_covariance[t];
    if (H_linear != nullptr) {
      PHt.noalias() = P_predicted * H_linear->transpose();
      S.noalias() = *H_linear * PHt;
    } else {
      PHt.noalias() = P_predicted * H_block.transpose();
      S.noalias() = H_block * PHt;
    }
    estimation::mirror_lower_triangle(S);
    S += R;
    if (result.record_measurement_cross_covariance)
      result.measurement_cross_covariance[t] = PHt;  // P_xy,t = P⁻ Hᵀ, before whitening

    auto innovation = result.innovation[t];
    innovation = y - y_predicted;
    normalize(innovation);
    if (!innovation.allFinite()) {
      Eigen::Index bad = 0;
      for (; bad < m; ++bad)
        if (!std::isfinite(innovation(bad))) break;
      std::ostringstream message;
      message << prefix(node_) << ": at epoch " << t << " measurement " << bad << " ";
      if (!std::isfinite(y(bad))) {
        message << "is " << y(bad) << " in the data (a missing value must be left out of y_t)";
        throw DataError(message.str());
      }
      message << "is predicted as " << y_predicted(bad) << " (the state estimate is not finite)";
      throw NumericalError(message.str());
    }

    estimation::CholeskyFactorization& S_factor = innovation_factors_[static_cast<size_t>(m)];
    try {
      S_factor.compute(S, "innovation covariance S_t", t);
    } catch (const NumericalError& error) {
      throw NumericalError(prefix(node_) + ": " + error.what());
    }
    auto W = whitened_.topRows(m);
    W = PHt.transpose();
    S_factor.solve_lower_in_place(W);
    auto e = whitened_innovation_.head(m);
    e = innovation;
    S_factor.solve_lower_in_place(e);
    x = x_predicted;
    x.noalias() += W.transpose() * e;
    P = P_predicted;
    estimation::subtract_gram(P, W);
    const double term =
        estimation::gaussian_log_density_from_whitened(m, S_factor.log_determinant(), e.squaredNorm());
    result.epoch_log_likelihood[static_cast<std::size_t>(t)] = term;
    result.log_likelihood += term;
  }
}

}  // namespace estgraph::plugins
