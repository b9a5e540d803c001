#pragma once
/// \file ins_error_state_model.hpp
/// Base of the INS error-state models (model.tight_ins_gps, model.loose_ins_gps): the Model,
/// LinearDynamics and Jacobians accessors they answer from their per-epoch storage
/// (ins_model_epochs.hpp) and their prior, and the capabilities they share (linear dynamics,
/// analytic Jacobians, relinearisation, the INS solution for sinks). A derived model fills
/// `epochs_`, `initial_mean_` and `initial_covariance_` in bind() and implements the rest:
/// its measurement function and Jacobian, data set, parameters, relinearize(), ins_solution().

#include <Eigen/Core>

#include "estgraph/model.hpp"
#include "estgraph/navigation/ins_model_epochs.hpp"
#include "estgraph/navigation/ins_solution_model.hpp"

namespace estgraph::navigation {

template <class Epoch = InsModelEpoch>
class InsErrorStateModel : public Model,
                           public LinearDynamics,
                           public Jacobians,
                           public Relinearization,
                           public InsSolutionModel {
 public:
  int epoch_count() const override { return epochs_.count(); }
  double epoch_time(int t) const override { return epochs_.time(t); }

  const Eigen::VectorXd& initial_mean() const override { return initial_mean_; }
  const Eigen::MatrixXd& initial_covariance() const override { return initial_covariance_; }

  void propagate(int t, const Eigen::Ref<const Eigen::MatrixXd>& x_previous,
                 Eigen::Ref<Eigen::MatrixXd> x_next) const override {
    epochs_.propagate(t, x_previous, x_next);
  }
  const Eigen::MatrixXd& process_noise(int t) const override { return epochs_.process_noise(t); }
  int measurement_dimension(int t) const override { return epochs_.measurement_dimension(t); }
  const Eigen::VectorXd& measurement(int t) const override { return epochs_.measurement(t); }
  const Eigen::MatrixXd& measurement_noise(int t) const override { return epochs_.measurement_noise(t); }

  const LinearDynamics* linear_dynamics() const override { return this; }
  const Jacobians* jacobians() const override { return this; }
  Relinearization* relinearization() override { return this; }

  // LinearDynamics
  const Eigen::MatrixXd& transition_matrix(int t) const override { return epochs_.transition_matrix(t); }
  const Eigen::MatrixXd& parameter_matrix(int t) const override { return epochs_.parameter_matrix(t); }
  const Eigen::VectorXd& known_input(int t) const override { return epochs_.known_input(t); }

  // Jacobians: A_t (the dynamics are linear in X)
  void dynamics_jacobian(int t, const Eigen::Ref<const Eigen::VectorXd>&, Eigen::Ref<Eigen::MatrixXd> F) const override {
    epochs_.dynamics_jacobian(t, F);
  }

 protected:
  /// `plugin` names the model in the epoch-index messages ("model.tight_ins_gps").
  explicit InsErrorStateModel(const char* plugin) : epochs_(plugin) {}

  InsModelEpochs<Epoch> epochs_;   ///< t = 0..T (entry 0: t_0 only)
  Eigen::VectorXd initial_mean_;        ///< m_0
  Eigen::MatrixXd initial_covariance_;  ///< P_0
};

}  // namespace estgraph::navigation
