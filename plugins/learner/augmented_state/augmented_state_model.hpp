#pragma once
/// \file augmented_state_model.hpp
/// A model with its constant parameters Θ appended to the state, z = [x; Θ] (n + p), with zero
/// process noise on Θ — the classical joint-state baseline the seed paper contrasts EM with:
///
///     z_0 ~ N([m_0; Θ_0], blockdiag(P_0, P_Θ))
///     x_t = f_t(x_{t−1}; Θ) + w_t,   Θ_t = Θ_{t−1},   y_t = h_t(x_t) + v_t.
///
/// With the inner model's LinearDynamics this is linear too: A_z = [[A_t, −C_t], [0, I]],
/// u_z = [u_t; 0] (exact augmented prediction in every filter). Without it, f_t is evaluated
/// one column at a time with the inner model's Θ set to that column's Θ (slow but general).
/// The inner model must stay alive and keeps its own Θ (restored after every propagate()).

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "estgraph/model.hpp"

namespace estgraph::plugins {

class AugmentedStateModel final : public Model, public LinearDynamics, public LinearMeasurement, public Jacobians {
 public:
  /// `theta_mean` (p) and `theta_covariance` (p x p) are the prior of Θ.
  AugmentedStateModel(Model& inner, const Eigen::VectorXd& theta_mean, const Eigen::MatrixXd& theta_covariance);
  /// Recomputes the stored per-epoch matrices and the truth from the inner model (after it was
  /// relinearised).
  void refresh();

  void bind(DataSetPtr data) override;
  const DataSet& data() const override { return inner_.data(); }
  int state_dimension() const override { return n_ + p_; }
  std::vector<std::string> state_names() const override;
  int epoch_count() const override { return inner_.epoch_count(); }
  double epoch_time(int t) const override { return inner_.epoch_time(t); }
  const Eigen::VectorXd& initial_mean() const override { return initial_mean_; }
  const Eigen::MatrixXd& initial_covariance() const override { return initial_covariance_; }
  void propagate(int t, const Eigen::Ref<const Eigen::MatrixXd>& z_previous, Eigen::Ref<Eigen::MatrixXd> z_next) const override;
  const Eigen::MatrixXd& process_noise(int t) const override { return noise_[static_cast<std::size_t>(t)]; }
  int measurement_dimension(int t) const override { return inner_.measurement_dimension(t); }
  const Eigen::VectorXd& measurement(int t) const override { return inner_.measurement(t); }
  void measure(int t, const Eigen::Ref<const Eigen::MatrixXd>& z, Eigen::Ref<Eigen::MatrixXd> y) const override;
  const Eigen::MatrixXd& measurement_noise(int t) const override { return inner_.measurement_noise(t); }
  void normalize_measurement_differences(int t, Eigen::Ref<Eigen::MatrixXd> differences) const override {
    inner_.normalize_measurement_differences(t, differences);
  }
  const LinearDynamics* linear_dynamics() const override { return inner_dynamics_ ? this : nullptr; }
  const LinearMeasurement* linear_measurement() const override { return inner_.linear_measurement() ? this : nullptr; }
  const Jacobians* jacobians() const override { return inner_dynamics_ && inner_.jacobians() ? this : nullptr; }
  const Eigen::MatrixXd* true_states() const override { return true_states_ ? &*true_states_ : nullptr; }

  const Eigen::MatrixXd& transition_matrix(int t) const override { return transition_[static_cast<std::size_t>(t)]; }
  const Eigen::MatrixXd& parameter_matrix(int) const override { return no_parameters_; }
  const Eigen::VectorXd& known_input(int t) const override { return input_[static_cast<std::size_t>(t)]; }
  const Eigen::MatrixXd& measurement_matrix(int t) const override;
  void dynamics_jacobian(int t, const Eigen::Ref<const Eigen::VectorXd>&, Eigen::Ref<Eigen::MatrixXd> F) const override {
    F = transition_[static_cast<std::size_t>(t)];
  }
  void measurement_jacobian(int t, const Eigen::Ref<const Eigen::VectorXd>& z, Eigen::Ref<Eigen::MatrixXd> H) const override;

 private:
  Model& inner_;
  const LinearDynamics* inner_dynamics_ = nullptr;
  int n_ = 0, p_ = 0;
  Eigen::VectorXd initial_mean_;
  Eigen::MatrixXd initial_covariance_;
  std::vector<Eigen::MatrixXd> transition_, noise_;
  std::vector<Eigen::VectorXd> input_;
  mutable std::vector<Eigen::MatrixXd> measurement_matrix_;
  Eigen::MatrixXd no_parameters_;
  std::optional<Eigen::MatrixXd> true_states_;  ///< [x_t; Θ_true], from refresh()
};

}  // namespace estgraph::plugins
