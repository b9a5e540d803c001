#pragma once
/// \file learner.hpp
/// Estimation of the constant parameters Θ of a model by iterating a filter (and smoother).

#include <Eigen/Core>
#include <map>
#include <string>
#include <vector>

#include "estgraph/smoother.hpp"
#include "estgraph/table.hpp"

namespace estgraph {

/// Fisher information of Θ and its inverse, the Cramér–Rao bound (seed paper §3; Gupta &
/// Mehra 1974), evaluated at one Θ and linearisation point.
struct ParameterBound {
  Eigen::MatrixXd information;     ///< I(Θ) = Σ_t J_tᵀ S_t⁻¹ J_t, p x p (empty: not computed)
  Eigen::MatrixXd covariance;      ///< I(Θ)⁻¹, p x p (the CRLB); empty if I is singular
  Eigen::VectorXd standard_error;  ///< sqrt(diag(I⁻¹)), p, in the parameters' units
  /// Directions of Θ that the data do not determine (eigenvectors of the scaled I with
  /// eigenvalue below the rank tolerance), named by their dominant parameters; empty when
  /// I has full rank.
  std::vector<std::string> unobservable;
  bool empty() const { return information.size() == 0; }
};

struct LearnerResult {
  Eigen::VectorXd parameters;               ///< Θ̂, p
  std::vector<std::string> parameter_names;
  Eigen::MatrixXd parameter_history;        ///< (iterations + 1) x p; row 0 is the initial Θ
  std::vector<double> log_likelihood_history;  ///< log p(y|Θ^k) per iteration, when computed
  int iterations = 0;
  bool converged = false;
  std::string termination;                  ///< why it stopped, e.g. "relative change 3e-9 < 1e-8"
  std::map<std::string, double> diagnostics;  ///< e.g. "condition_number_M"
  std::map<std::string, Table> tables;        ///< extra per-iteration tables
  /// E-steps (filter + smoother passes, or filter + sensitivity passes) the learner ran.
  int e_steps = 0;
  /// Wall time of run(), s (measured by the learner).
  double wall_time = 0.0;
  /// CRLB at Θ̂ (every learner that can compute it).
  ParameterBound bound;
  /// CRLB at the true Θ (and linearised there) when the data set carries true_parameters.
  ParameterBound bound_at_truth;
};

class Learner : public Plugin {
 public:
  ~Learner() override;
  PluginKind kind() const final { return PluginKind::Learner; }
  /// Starts from model.parameters() (or the learner's own initial value) and leaves Θ̂ set on
  /// the model. `smoother` is null when the graph gives the learner none; a learner that needs
  /// one throws ConfigError. Reports progress per iteration through `context`.
  virtual void run(Model& model, Filter& filter, Smoother* smoother, const RunContext& context,
                   LearnerResult& result) = 0;
};

}  // namespace estgraph
