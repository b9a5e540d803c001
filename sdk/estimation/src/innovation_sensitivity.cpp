#include "estgraph/estimation/innovation_sensitivity.hpp"

#include <algorithm>
#include <string>

#include "estgraph/error.hpp"
#include "estgraph/estimation/cholesky_factorization.hpp"
#include "estgraph/estimation/covariance.hpp"

namespace estgraph::estimation {

namespace {

const char* const kPrefix = "innovation sensitivity: ";

std::string shape(const Eigen::Ref<const Eigen::MatrixXd>& M) {
  return std::to_string(M.rows()) + " x " + std::to_string(M.cols());
}

[[noreturn]] void throw_shape(int t, const char* what, const Eigen::Ref<const Eigen::MatrixXd>& M, Eigen::Index rows,
                              Eigen::Index cols) {
  throw ConfigError(std::string(kPrefix) + "at epoch " + std::to_string(t) + " " + what + " is " +
                    shape(M) + ", expected " + std::to_string(rows) + " x " +
                    std::to_string(cols));
}

// Small dense kernels (n, m ≲ 20): plain column-oriented loops beat Eigen's blocked
// triangular solvers and GEMM at these sizes (their packing dominates), and allocate nothing.

/// B ← L⁻¹ B; L lower triangular k x k (read on and below the diagonal), B k x c.
void solve_lower(const Eigen::Ref<const Eigen::MatrixXd>& L, Eigen::Ref<Eigen::MatrixXd> B) {
  const Eigen::Index k = L.rows(), ldl = L.outerStride(), ldb = B.outerStride();
  const double* l = L.data();
  // Right-looking: one reciprocal per pivot (a division per entry would be latency-bound).
  for (Eigen::Index i = 0; i < k; ++i) {
    const double* column = l + i * ldl;
    const double inverse = 1.0 / column[i];
    for (Eigen::Index j = 0; j < B.cols(); ++j) {
      double* b = B.data() + j * ldb;
      const double x = b[i] * inverse;
      b[i] = x;
      for (Eigen::Index r = i + 1; r < k; ++r) b[r] -= x * column[r];
    }
  }
}

/// X ← X L⁻ᵀ; L lower triangular k x k, X r x k (X Lᵀ = B solved column by column).
void solve_lower_transpose_right(const Eigen::Ref<const Eigen::MatrixXd>& L,
                                 Eigen::Ref<Eigen::MatrixXd> X) {
  const Eigen::Index k = L.rows(), rows = X.rows(), ldl = L.outerStride(), ldx = X.outerStride();
  const double* l = L.data();
  double* x = X.data();
  for (Eigen::Index i = 0; i < k; ++i) {
    double* xi = x + i * ldx;
    const double inverse = 1.0 / l[i + i * ldl];
    for (Eigen::Index r = 0; r < rows; ++r) xi[r] *= inverse;
    for (Eigen::Index j = i + 1; j < k; ++j) {
      double* xj = x + j * ldx;
      const double factor = l[j + i * ldl];
      for (Eigen::Index r = 0; r < rows; ++r) xj[r] -= factor * xi[r];
    }
  }
}

/// factor_lower_cholesky with the message prefixed (the throw path only).
void factor(const Eigen::Ref<const Eigen::MatrixXd>& P, Eigen::Ref<Eigen::MatrixXd> L, const char* what, int t) {
  try {
    factor_lower_cholesky(P, L, what, t);
  } catch (const NumericalError& error) {
    throw NumericalError(std::string(kPrefix) + error.what());
  }
}

}  // namespace

void InnovationSensitivity::compute(const Model& model, const FilterResult& filtered) {
  const LinearDynamics* dynamics = model.linear_dynamics();
  if (dynamics == nullptr)
    throw CapabilityError(std::string(kPrefix) +
                          "the model does not provide LinearDynamics (A_t, C_t of x_t = A_t "
                          "x_{t-1} + u_t - C_t theta + w_t), which the sensitivity recursion "
                          "D_t = A_t D_{t-1} - C_t needs");
  const int T = filtered.epoch_count();
  const Eigen::Index n = model.state_dimension();
  const Eigen::Index p = model.parameter_dimension();
  const size_t count = static_cast<size_t>(T + 1);
  if (!filtered.record_measurement_cross_covariance ||
      filtered.measurement_cross_covariance.size() != count)
    throw ConfigError(std::string(kPrefix) +
                      "the filter result carries no measurement cross-covariance P_xy,t (" +
                      std::to_string(filtered.measurement_cross_covariance.size()) +
                      " entries for " + std::to_string(count) +
                      " epochs); set FilterResult::record_measurement_cross_covariance = true "
                      "before the filter's run()");
  if (T < 0 || T != model.epoch_count() || filtered.predicted_covariance.size() != count ||
      filtered.innovation.size() != count || filtered.innovation_covariance.size() != count)
    throw ConfigError(std::string(kPrefix) + "the filter result has " + std::to_string(T + 1) +
                      " epochs (predicted covariances " +
                      std::to_string(filtered.predicted_covariance.size()) + ", innovations " +
                      std::to_string(filtered.innovation.size()) + ", innovation covariances " +
                      std::to_string(filtered.innovation_covariance.size()) +
                      ") but the model has " + std::to_string(model.epoch_count() + 1) +
                      " (epochs 0..T): was it run on this model binding?");

  Eigen::Index m_max = 0;
  for (size_t t = 1; t < count; ++t) m_max = std::max(m_max, filtered.innovation[t].size());

  score_.resize(p);
  score_.setZero();
  information_.resize(p, p);
  information_.setZero();
  epoch_information_.resize(count);
  innovation_jacobian_.resize(count);
  for (auto& I_t : epoch_information_) {
    I_t.resize(p, p);
    I_t.setZero();
  }
  innovation_jacobian_[0].resize(0, p);
  D_.resize(n, p);
  D_.setZero();
  D_predicted_.resize(n, p);
  state_lower_.resize(n, n);
  if (innovation_lower_.rows() < m_max) innovation_lower_.resize(m_max, m_max);
  if (whitened_cross_.rows() != n || whitened_cross_.cols() < m_max) whitened_cross_.resize(n, m_max);
  if (whitened_jacobian_.rows() < m_max || whitened_jacobian_.cols() != p)
    whitened_jacobian_.resize(m_max, p);
  if (whitened_innovation_.size() < m_max) whitened_innovation_.resize(m_max);
  log_likelihood_ = filtered.log_likelihood;

  for (int t = 1; t <= T; ++t) {
    const size_t k = static_cast<size_t>(t);
    const Eigen::MatrixXd& A = dynamics->transition_matrix(t);
    const Eigen::MatrixXd& C = dynamics->parameter_matrix(t);
    if (A.rows() != n || A.cols() != n) throw_shape(t, "A_t", A, n, n);
    if (p > 0 && (C.rows() != n || C.cols() != p)) throw_shape(t, "C_t", C, n, p);

    // D⁻_t = A_t D_{t−1} − C_t.
    D_predicted_.noalias() = A.lazyProduct(D_);
    if (p > 0) D_predicted_ -= C;

    const auto innovation = filtered.innovation[k];
    const Eigen::Index m = innovation.size();
    Eigen::MatrixXd& J = innovation_jacobian_[k];
    J.resize(m, p);
    if (m == 0) {  // prediction only: D_t = D⁻_t, I_t = 0
      D_ = D_predicted_;
      continue;
    }
    const auto P_predicted = filtered.predicted_covariance[k];
    const auto S = filtered.innovation_covariance[k];
    const auto P_xy = filtered.measurement_cross_covariance[k];
    if (P_predicted.rows() != n || P_predicted.cols() != n)
      throw_shape(t, "the predicted covariance P_{t|t-1}", P_predicted, n, n);
    if (S.rows() != m || S.cols() != m) throw_shape(t, "the innovation covariance S_t", S, m, m);
    if (P_xy.rows() != n || P_xy.cols() != m)
      throw_shape(t, "the measurement cross-covariance P_xy,t", P_xy, n, m);

    // J_t = −H_t D⁻_t = −(L_P⁻¹ P_xy)ᵀ (L_P⁻¹ D⁻_t), P_{t|t−1} = L_P L_Pᵀ.
    factor(P_predicted, state_lower_, "predicted covariance P_{t|t-1}", t);
    auto whitened_cross = whitened_cross_.leftCols(m);
    whitened_cross = P_xy;
    solve_lower(state_lower_, whitened_cross);
    D_ = D_predicted_;  // D_ is free until the update below: L_P⁻¹ D⁻_t goes there
    solve_lower(state_lower_, D_);
    J.noalias() = -whitened_cross.transpose().lazyProduct(D_);

    // Whitening by S_t = L_S L_Sᵀ: J̃ = L_S⁻¹ J, ν̃ = L_S⁻¹ ν, and W = L_S⁻¹ P_xyᵀ (so that
    // K_t J_t = P_xy S⁻¹ J = Wᵀ J̃).
    auto L_S = innovation_lower_.topLeftCorner(m, m);
    factor(S, L_S, "innovation covariance S_t", t);
    auto Jw = whitened_jacobian_.topRows(m);
    Jw = J;
    solve_lower(L_S, Jw);
    auto e = whitened_innovation_.head(m);
    e = innovation;
    solve_lower(L_S, e);
    auto W_transpose = whitened_cross_.leftCols(m);  // n x m, reused: Wᵀ = P_xy L_S⁻ᵀ
    W_transpose = P_xy;
    solve_lower_transpose_right(L_S, W_transpose);

    // D_t = D⁻_t + K_t J_t.
    D_ = D_predicted_;
    D_.noalias() += W_transpose.lazyProduct(Jw);

    // g −= J̃ᵀ ν̃;  I_t = J̃ᵀ J̃ (exactly symmetric);  I += I_t.
    score_.noalias() -= Jw.transpose() * e;
    Eigen::MatrixXd& I_t = epoch_information_[k];
    I_t.noalias() = Jw.transpose().lazyProduct(Jw);
    mirror_lower_triangle(I_t);  // exactly symmetric
    information_ += I_t;
  }
}

Eigen::MatrixXd InnovationSensitivity::information_between(int first, int last) const {
  const int p = parameter_dimension();
  Eigen::MatrixXd sum = Eigen::MatrixXd::Zero(p, p);
  first = std::max(first, 0);
  last = std::min(last, epoch_count());
  for (int t = first; t <= last; ++t) sum += epoch_information_[static_cast<size_t>(t)];
  return sum;
}

}  // namespace estgraph::estimation
