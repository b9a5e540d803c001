#include "parameter_m_step.hpp"

#include <Eigen/QR>
#include <Eigen/SVD>
#include <cmath>
#include <sstream>

#include "estgraph/error.hpp"
#include "estgraph/estimation/cholesky_factorization.hpp"
#include "estgraph/estimation/parameter_information.hpp"

namespace estgraph::plugins {

namespace {

// Singular values of the column-scaled stack below this fraction of the largest are treated
// as zero: cond(D⁻¹ M D⁻¹) > 1e20 is beyond what double arithmetic resolves.
constexpr double kRankTolerance = 1e-10;

// Pseudo-inverse of A (rows x cols) from its SVD, singular values below the tolerance dropped.
Eigen::MatrixXd pseudo_inverse(const Eigen::MatrixXd& A) {
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeThinU | Eigen::ComputeThinV);
  const Eigen::VectorXd& s = svd.singularValues();
  Eigen::VectorXd inverse = Eigen::VectorXd::Zero(s.size());
  const double largest = s.size() > 0 ? s(0) : 0.0;
  for (Eigen::Index i = 0; i < s.size(); ++i)
    if (s(i) > kRankTolerance * largest) inverse(i) = 1.0 / s(i);
  return svd.matrixV() * inverse.asDiagonal() * svd.matrixU().transpose();
}

}  // namespace

void ParameterMStep::prepare(const Model& model, const LinearDynamics& dynamics,
                             const std::vector<std::vector<int>>& blocks, const std::vector<std::string>& names) {
  model_ = &model;
  dynamics_ = &dynamics;
  n_ = model.state_dimension();
  p_ = model.parameter_dimension();
  T_ = model.epoch_count();
  blocks_ = blocks;
  const Eigen::Index rows = static_cast<Eigen::Index>(n_) * T_;

  noise_lower_.resize(static_cast<std::size_t>(T_));
  Eigen::MatrixXd stacked(rows, p_);
  for (int t = 1; t <= T_; ++t) {
    Eigen::MatrixXd& L = noise_lower_[static_cast<std::size_t>(t - 1)];
    L.resize(n_, n_);
    // Eq. (7) needs Q_t⁻¹: a singular Q_t (a state without process noise) has no whitening.
    estimation::factor_lower_cholesky(model.process_noise(t), L,
                                      "process noise Q_t (the EM M-step, eq. (7), whitens by it)", t);
    auto block = stacked.middleRows(static_cast<Eigen::Index>(n_) * (t - 1), n_);
    block = dynamics.parameter_matrix(t);
    L.triangularView<Eigen::Lower>().solveInPlace(block);
  }

  column_scale_ = stacked.colwise().norm().transpose();
  unobservable_.clear();
  for (int j = 0; j < p_; ++j)
    if (!(column_scale_(j) > 0.0)) column_scale_(j) = 1.0;  // untouched parameter: zero column
  Eigen::MatrixXd scaled = stacked * column_scale_.cwiseInverse().asDiagonal();
  Eigen::HouseholderQR<Eigen::MatrixXd> qr(scaled);
  orthonormal_ = qr.householderQ() * Eigen::MatrixXd::Identity(rows, p_);
  triangular_ = qr.matrixQR().topRows(p_).triangularView<Eigen::Upper>();

  Eigen::JacobiSVD<Eigen::MatrixXd> svd(triangular_, Eigen::ComputeFullV);
  const Eigen::VectorXd& s = svd.singularValues();
  scaled_condition_ = s(p_ - 1) > 0.0 ? (s(0) / s(p_ - 1)) * (s(0) / s(p_ - 1)) : INFINITY;
  if (!(s(p_ - 1) > kRankTolerance * s(0))) {
    // Name the missing directions as the Fisher-information analysis does, from M itself.
    const Eigen::MatrixXd R = triangular_ * column_scale_.asDiagonal();
    const estimation::ParameterInformation m(R.transpose() * R, names);
    for (const estimation::UnobservableDirection& d : m.unobservable_directions()) unobservable_.push_back(d.text);
  }
  const Eigen::VectorXd raw = Eigen::JacobiSVD<Eigen::MatrixXd>(triangular_ * column_scale_.asDiagonal()).singularValues();
  condition_ = raw(p_ - 1) > 0.0 ? (raw(0) / raw(p_ - 1)) * (raw(0) / raw(p_ - 1)) : INFINITY;

  // Steps are taken from the current Θ, Θ ← Θ + D⁻¹ R_s⁺ (z − R Θ), so that a direction M
  // does not determine keeps its value instead of being set to zero.
  full_solve_ = column_scale_.cwiseInverse().asDiagonal() * pseudo_inverse(triangular_);
  unscaled_triangular_ = triangular_ * column_scale_.asDiagonal();
  block_solve_.clear();
  for (const std::vector<int>& b : blocks_) {
    Eigen::MatrixXd columns(p_, static_cast<Eigen::Index>(b.size()));
    for (std::size_t j = 0; j < b.size(); ++j) columns.col(static_cast<Eigen::Index>(j)) = triangular_.col(b[j]);
    // Θ(B) ← Θ(B) + D_B⁻¹ R_s(:, B)⁺ (z − R Θ): the conditional minimum over the block.
    Eigen::MatrixXd solve = pseudo_inverse(columns);
    for (std::size_t j = 0; j < b.size(); ++j) solve.row(static_cast<Eigen::Index>(j)) /= column_scale_(b[j]);
    block_solve_.push_back(std::move(solve));
  }
  residual_.resize(rows);
  z_.resize(p_);
  epoch_residual_.resize(n_);
}

void ParameterMStep::whiten_residuals(const SmootherResult& smoothed) {
  if (model_ == nullptr) throw ConfigError("ParameterMStep: prepare() was not called");
  if (smoothed.epoch_count() != T_)
    throw ConfigError("EM M-step: the smoother result has " + std::to_string(smoothed.epoch_count()) +
                      " epochs, the model " + std::to_string(T_));
  for (int t = 1; t <= T_; ++t) {
    const std::size_t k = static_cast<std::size_t>(t);
    // e_t = A_t x̂_{t−1|T} + u_t − x̂_{t|T}, eq. (7)
    epoch_residual_.noalias() = dynamics_->transition_matrix(t) * smoothed.smoothed_mean[k - 1];
    epoch_residual_ += dynamics_->known_input(t);
    epoch_residual_ -= smoothed.smoothed_mean[k];
    noise_lower_[k - 1].triangularView<Eigen::Lower>().solveInPlace(epoch_residual_);
    residual_.segment(static_cast<Eigen::Index>(n_) * (t - 1), n_) = epoch_residual_;
  }
  z_.noalias() = orthonormal_.transpose() * residual_;
}

void ParameterMStep::full(const SmootherResult& smoothed, Eigen::VectorXd& theta) {
  whiten_residuals(smoothed);
  z_.noalias() -= unscaled_triangular_ * theta;
  theta.noalias() += full_solve_ * z_;
}

void ParameterMStep::block(int b, const SmootherResult& smoothed, Eigen::VectorXd& theta) {
  whiten_residuals(smoothed);
  z_.noalias() -= unscaled_triangular_ * theta;
  const std::size_t k = static_cast<std::size_t>(b);
  const std::vector<int>& indices = blocks_[k];
  for (std::size_t j = 0; j < indices.size(); ++j)
    theta(indices[j]) += block_solve_[k].row(static_cast<Eigen::Index>(j)).dot(z_);
}

}  // namespace estgraph::plugins
