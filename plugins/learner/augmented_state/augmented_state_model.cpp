#include "augmented_state_model.hpp"

#include "estgraph/error.hpp"

namespace estgraph::plugins {

AugmentedStateModel::AugmentedStateModel(Model& inner, const Eigen::VectorXd& theta_mean,
                                         const Eigen::MatrixXd& theta_covariance)
    : inner_(inner), n_(inner.state_dimension()), p_(inner.parameter_dimension()) {
  if (theta_mean.size() != p_ || theta_covariance.rows() != p_ || theta_covariance.cols() != p_)
    throw ConfigError("augmented state: the prior of Theta must have size p = " + std::to_string(p_));
  initial_mean_.resize(n_ + p_);
  initial_mean_ << inner.initial_mean(), theta_mean;
  initial_covariance_ = Eigen::MatrixXd::Zero(n_ + p_, n_ + p_);
  initial_covariance_.topLeftCorner(n_, n_) = inner.initial_covariance();
  initial_covariance_.bottomRightCorner(p_, p_) = theta_covariance;
  no_parameters_.resize(n_ + p_, 0);
  refresh();
}

void AugmentedStateModel::refresh() {
  inner_dynamics_ = inner_.linear_dynamics();
  const int T = inner_.epoch_count();
  const int N = n_ + p_;
  transition_.assign(static_cast<std::size_t>(T) + 1, Eigen::MatrixXd());
  input_.assign(static_cast<std::size_t>(T) + 1, Eigen::VectorXd());
  noise_.assign(static_cast<std::size_t>(T) + 1, Eigen::MatrixXd::Zero(N, N));
  measurement_matrix_.assign(static_cast<std::size_t>(T) + 1, Eigen::MatrixXd());
  for (int t = 1; t <= T; ++t) {
    const std::size_t k = static_cast<std::size_t>(t);
    noise_[k].topLeftCorner(n_, n_) = inner_.process_noise(t);  // Θ constant: no noise
    if (inner_dynamics_ != nullptr) {
      Eigen::MatrixXd& A = transition_[k];
      A = Eigen::MatrixXd::Identity(N, N);
      A.topLeftCorner(n_, n_) = inner_dynamics_->transition_matrix(t);
      A.topRightCorner(n_, p_) = -inner_dynamics_->parameter_matrix(t);  // eq. (1): − C_t Θ
      input_[k] = Eigen::VectorXd::Zero(N);
      input_[k].head(n_) = inner_dynamics_->known_input(t);
    }
  }
  // The truth is kept, not built per call: true_states() returns a pointer (sinks copy nothing).
  true_states_.reset();
  const Eigen::MatrixXd* inner_truth = inner_.true_states();
  const DataSet& d = inner_.data();
  if (inner_truth != nullptr && d.true_parameters && d.true_parameters->size() == p_) {
    Eigen::MatrixXd& z = true_states_.emplace(N, inner_truth->cols());
    z.topRows(n_) = *inner_truth;
    z.bottomRows(p_) = d.true_parameters->replicate(1, inner_truth->cols());
  }
}

void AugmentedStateModel::bind(DataSetPtr) {
  throw ConfigError("augmented state model: bind the inner model instead (this model follows it)");
}

std::vector<std::string> AugmentedStateModel::state_names() const {
  std::vector<std::string> names = inner_.state_names();
  for (const std::string& p : inner_.parameter_names()) names.push_back("theta." + p);
  return names;
}

void AugmentedStateModel::propagate(int t, const Eigen::Ref<const Eigen::MatrixXd>& z_previous,
                                    Eigen::Ref<Eigen::MatrixXd> z_next) const {
  if (inner_dynamics_ != nullptr) {
    z_next.noalias() = transition_[static_cast<std::size_t>(t)] * z_previous;
    z_next.colwise() += input_[static_cast<std::size_t>(t)];
    return;
  }
  // General f_t(x; Θ): one column at a time with its own Θ.
  const Eigen::VectorXd saved = inner_.parameters();
  try {
    for (Eigen::Index i = 0; i < z_previous.cols(); ++i) {
      inner_.set_parameters(z_previous.col(i).tail(p_));
      inner_.propagate(t, z_previous.col(i).head(n_), z_next.col(i).head(n_));
      z_next.col(i).tail(p_) = z_previous.col(i).tail(p_);
    }
  } catch (...) {
    inner_.set_parameters(saved);
    throw;
  }
  inner_.set_parameters(saved);
}

void AugmentedStateModel::measure(int t, const Eigen::Ref<const Eigen::MatrixXd>& z, Eigen::Ref<Eigen::MatrixXd> y) const {
  inner_.measure(t, z.topRows(n_), y);
}

const Eigen::MatrixXd& AugmentedStateModel::measurement_matrix(int t) const {
  Eigen::MatrixXd& H = measurement_matrix_[static_cast<std::size_t>(t)];
  const Eigen::MatrixXd& inner = inner_.linear_measurement()->measurement_matrix(t);
  if (H.rows() != inner.rows() || H.cols() != n_ + p_) H = Eigen::MatrixXd::Zero(inner.rows(), n_ + p_);
  H.leftCols(n_) = inner;
  return H;
}

void AugmentedStateModel::measurement_jacobian(int t, const Eigen::Ref<const Eigen::VectorXd>& z,
                                               Eigen::Ref<Eigen::MatrixXd> H) const {
  H.setZero();
  inner_.jacobians()->measurement_jacobian(t, z.head(n_), H.leftCols(n_));
}

}  // namespace estgraph::plugins
