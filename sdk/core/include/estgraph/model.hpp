#pragma once
/// \file model.hpp
/// A state-space model bound to a data set:
///
///     x_0 ~ N(m_0, P_0)
///     x_t = f_t(x_{t-1}; Θ) + w_t,   w_t ~ N(0, Q_t),   t = 1..T
///     y_t = h_t(x_t)        + v_t,   v_t ~ N(0, R_t),   y_t of size m_t >= 0
///
/// Filters, smoothers and learners only see this interface. Functions are evaluated on
/// **batches**: each column of the input matrix is one point (e.g. one sigma point), so one
/// virtual call serves all 2n+1 sigma points of an epoch. Per-epoch matrices are returned by
/// const reference to storage the model owns (computed once in bind(), not per pass).
///
/// Optional structure is offered through capability interfaces (linear_dynamics(),
/// linear_measurement(), jacobians()); an algorithm that needs one and gets nullptr throws
/// CapabilityError naming the model.

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "estgraph/data_set.hpp"
#include "estgraph/plugin_base.hpp"

namespace estgraph {

/// Linear dynamics in the form of eq. (1) of the seed paper:
///     x_t = A_t x_{t-1} + u_t − C_t Θ + w_t
/// (the paper's G_t w_t is the additive w_t here, with Q_t = G_t G_tᵀ = Model::process_noise).
class LinearDynamics {
 public:
  virtual ~LinearDynamics();
  /// A_t, n x n, for t = 1..T.
  virtual const Eigen::MatrixXd& transition_matrix(int t) const = 0;
  /// C_t, n x p (p = parameter dimension), with the sign of eq. (1): x_t = ... − C_t Θ.
  virtual const Eigen::MatrixXd& parameter_matrix(int t) const = 0;
  /// u_t, n: known input independent of Θ (zero for an INS error-state model).
  virtual const Eigen::VectorXd& known_input(int t) const = 0;
};

/// Linear measurement y_t = H_t x_t + v_t.
class LinearMeasurement {
 public:
  virtual ~LinearMeasurement();
  /// H_t, m_t x n, for t = 1..T.
  virtual const Eigen::MatrixXd& measurement_matrix(int t) const = 0;
};

/// Analytic Jacobians of f_t and h_t (EKF, Gauss–Newton).
class Jacobians {
 public:
  virtual ~Jacobians();
  /// F = ∂f_t/∂x at x_previous (n x n).
  virtual void dynamics_jacobian(int t, const Eigen::Ref<const Eigen::VectorXd>& x_previous,
                                 Eigen::Ref<Eigen::MatrixXd> F) const = 0;
  /// H = ∂h_t/∂x at x (m_t x n).
  virtual void measurement_jacobian(int t, const Eigen::Ref<const Eigen::VectorXd>& x,
                                    Eigen::Ref<Eigen::MatrixXd> H) const = 0;
};

/// A model whose linearisation point depends on Θ and can be moved to the current estimate
/// (closed-loop learning; ../docs/learners.md "Linearisation point"). For model.tight_ins_gps the
/// nominal INS is re-mechanised with Θ_ref removed from the IMU and A_t, C_t, u_t = C_t Θ_ref,
/// Q_t and h_t are recomputed; the state becomes the error of the corrected INS. Θ keeps its
/// meaning (the full parameter, not a correction) and its value: set_parameters() is not
/// called, so after relinearize(Θ̂) the offset u_t − C_t Θ̂ is zero.
class Relinearization {
 public:
  virtual ~Relinearization();
  /// Θ_ref of the current linearisation, size p (0 = the raw open-loop linearisation).
  virtual Eigen::VectorXd linearization_point() const = 0;
  /// Moves the linearisation point to Θ_ref (size p) and recomputes everything that depends
  /// on it. Throws ConfigError on a size mismatch, DataError/NumericalError as bind() does.
  virtual void relinearize(const Eigen::VectorXd& theta_reference) = 0;
};

class Random;

/// A model that can draw data from itself — x_0 ~ N(m_0, P_0), x_t = f_t(x_{t-1}; Θ) + w_t,
/// y_t = h_t(x_t) + v_t — without being bound to a data set first. The source
/// `source.model_simulation` uses it: in a graph `truth -> sim -> model`, the node `truth`
/// generates the data the node `model` is then bound to (they may differ: model mismatch).
class GenerativeModel {
 public:
  virtual ~GenerativeModel();
  /// Draws `epochs` epochs at times t_0 + k·time_step, k = 1..epochs. The returned data set
  /// carries true_states (n x (epochs+1)) and true_parameters when Θ is non-empty.
  virtual DataSetPtr simulate(int epochs, double time_step, Random& random) const = 0;
};

class Model : public Plugin {
 public:
  ~Model() override;
  PluginKind kind() const final { return PluginKind::Model; }

  /// Binds the model to a data set and precomputes everything that depends on the data only
  /// (nominal trajectories, per-epoch matrices). Throws DataError if the data set lacks what
  /// the model needs (naming the series/attribute and the source).
  virtual void bind(DataSetPtr data) = 0;
  virtual const DataSet& data() const = 0;

  // --- dimensions and names ---------------------------------------------------------------
  virtual int state_dimension() const = 0;
  /// Names with units, e.g. "dv_n[m/s]". Default: "x0", "x1", ...
  virtual std::vector<std::string> state_names() const;
  /// Number of constant parameters Θ (0 if none).
  virtual int parameter_dimension() const;
  virtual std::vector<std::string> parameter_names() const;
  /// The Θ currently used by f_t. Default: empty.
  virtual Eigen::VectorXd parameters() const;
  /// Sets Θ (size parameter_dimension()); throws ConfigError on a size mismatch.
  virtual void set_parameters(const Eigen::VectorXd& theta);

  /// T: epochs 1..T carry measurements; epoch 0 is the prior.
  virtual int epoch_count() const = 0;
  /// Time of epoch t in 0..T, s.
  virtual double epoch_time(int t) const = 0;

  // --- prior ------------------------------------------------------------------------------
  virtual const Eigen::VectorXd& initial_mean() const = 0;        ///< m_0, n
  virtual const Eigen::MatrixXd& initial_covariance() const = 0;  ///< P_0, n x n

  // --- dynamics ---------------------------------------------------------------------------
  /// x_next.col(i) = f_t(x_previous.col(i); Θ) for t in 1..T; both n x N.
  virtual void propagate(int t, const Eigen::Ref<const Eigen::MatrixXd>& x_previous,
                         Eigen::Ref<Eigen::MatrixXd> x_next) const = 0;
  /// Q_t, n x n, symmetric positive semi-definite.
  virtual const Eigen::MatrixXd& process_noise(int t) const = 0;

  // --- measurement ------------------------------------------------------------------------
  /// m_t >= 0 for t in 1..T.
  virtual int measurement_dimension(int t) const = 0;
  /// y_t, size m_t.
  virtual const Eigen::VectorXd& measurement(int t) const = 0;
  /// y.col(i) = h_t(x.col(i)); x is n x N, y is m_t x N.
  virtual void measure(int t, const Eigen::Ref<const Eigen::MatrixXd>& x,
                       Eigen::Ref<Eigen::MatrixXd> y) const = 0;
  /// R_t, m_t x m_t, symmetric positive definite.
  virtual const Eigen::MatrixXd& measurement_noise(int t) const = 0;
  /// Maps differences of measurements (columns of m_t x N) to their principal values in place,
  /// e.g. wraps bearing residuals to (−π, π]. Default: nothing to do.
  virtual void normalize_measurement_differences(int t, Eigen::Ref<Eigen::MatrixXd> differences) const;

  // --- capabilities -----------------------------------------------------------------------
  virtual const LinearDynamics* linear_dynamics() const;        ///< nullptr unless linear
  virtual const LinearMeasurement* linear_measurement() const;  ///< nullptr unless linear
  virtual const Jacobians* jacobians() const;                   ///< nullptr unless analytic
  virtual const GenerativeModel* generative() const;            ///< nullptr unless it simulates
  /// nullptr unless the linearisation point can be moved (non-const: it changes the model).
  virtual Relinearization* relinearization();

  /// True states n x (T+1) if known (for NEES and error metrics), else nullptr. Points to
  /// storage the model or its data set owns, valid until the next bind() or relinearize(), so
  /// that sinks read the truth of a long run without copying it. Default: the data set's
  /// true_states when they are state_dimension() x (epoch_count() + 1).
  virtual const Eigen::MatrixXd* true_states() const;
};

}  // namespace estgraph
