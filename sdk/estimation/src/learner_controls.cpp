#include "estgraph/estimation/learner_controls.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "estgraph/error.hpp"

namespace estgraph::estimation {

void LearnerControls::declare(ParameterSchema& s, const LearnerControls& d) {
  s.integer("max_iterations", d.max_iterations, "", "Stop after this many iterations (then marked unconverged)", 1, 1e7)
      .real("parameter_tolerance", d.parameter_tolerance, "",
            "Converged when max_i |dTheta_i| / |Theta_i| falls below this (0 = never)", 0.0)
      .real("log_likelihood_tolerance", d.log_likelihood_tolerance, "",
            "Converged when the change of log p(Y|Theta) between iterations falls below this (0 = never)", 0.0)
      .integer("relinearize_every", d.relinearize_every, "",
               "Move the model's linearisation point to the current Theta every N iterations (0 = never: the "
               "paper's open-loop linearisation). Needs a model with the Relinearization capability",
               0, 1e7)
      .boolean("relinearize_at_start", d.relinearize_at_start,
               "With relinearize_every > 0: relinearise at the starting Theta before the first pass (false: the "
               "first pass uses the model's own linearisation, e.g. bind()'s, saving one relinearisation of a "
               "far starting point)")
      .optional("initial_parameters", ParameterType::Vector, "",
                "Starting Theta (size p, the model's parameter units); default: the model's initial_parameters")
      .boolean("cramer_rao", d.cramer_rao,
               "Compute the Fisher information and the Cramer-Rao bound at the estimate (and at the true Theta, "
               "linearised there, when the data set knows it), with the observability table")
      .integer("observability_window", d.observability_window, "epochs",
               "Phases of the observability table: this many epochs each (0 = the scenario's trajectory "
               "segments when the data set lists them, else 60 epochs)",
               0, 1e9)
      .real("observability_warning_fraction", d.observability_warning_fraction, "",
            "Warn about every component whose bound sigma exceeds this fraction of |Theta| (0 = never)", 0.0);
}

LearnerControls LearnerControls::read(const Parameters& p) {
  LearnerControls c;
  c.max_iterations = static_cast<int>(p.integer("max_iterations"));
  c.parameter_tolerance = p.real("parameter_tolerance");
  c.log_likelihood_tolerance = p.real("log_likelihood_tolerance");
  c.relinearize_every = static_cast<int>(p.integer("relinearize_every"));
  c.relinearize_at_start = p.boolean("relinearize_at_start");
  if (p.has("initial_parameters")) {
    c.initial_parameters = p.vector("initial_parameters");
    if (!c.initial_parameters->allFinite()) p.fail("initial_parameters", "every entry must be finite");
  }
  c.cramer_rao = p.boolean("cramer_rao");
  c.observability_window = static_cast<int>(p.integer("observability_window"));
  c.observability_warning_fraction = p.real("observability_warning_fraction");
  return c;
}

Eigen::VectorXd LearnerControls::start(const Model& model, const std::string& label) const {
  const int p = model.parameter_dimension();
  if (p < 1)
    throw ConfigError(label + ": the model has no parameters Theta to learn (parameter_dimension() = 0)");
  Eigen::VectorXd theta = initial_parameters ? *initial_parameters : model.parameters();
  if (theta.size() != p)
    throw ConfigError(label + ": initial_parameters has " + std::to_string(theta.size()) +
                      " entries, the model has p = " + std::to_string(p) + " parameters");
  return theta;
}

bool LearnerControls::stop(double change, double change_ll, std::string& reason) const {
  char buffer[160];
  if (parameter_tolerance > 0.0 && change < parameter_tolerance) {
    std::snprintf(buffer, sizeof buffer, "relative change of theta %.3g < %.3g", change, parameter_tolerance);
    reason = buffer;
    return true;
  }
  if (log_likelihood_tolerance > 0.0 && std::abs(change_ll) < log_likelihood_tolerance) {
    std::snprintf(buffer, sizeof buffer, "change of log p(Y|theta) %.3g < %.3g", change_ll, log_likelihood_tolerance);
    reason = buffer;
    return true;
  }
  return false;
}

Relinearization* LearnerControls::relinearization(Model& model, const std::string& label) const {
  Relinearization* relinearization = model.relinearization();
  if (relinearize_every > 0 && relinearization == nullptr)
    throw CapabilityError(label + ": relinearize_every: " + std::to_string(relinearize_every) +
                          " needs a model with the Relinearization capability, and this model does not provide it; "
                          "set relinearize_every: 0");
  return relinearization;
}

LearnerRecorder::LearnerRecorder(const Model& model, const Eigen::VectorXd& theta0, LearnerResult& result)
    : result_(result), start_(std::chrono::steady_clock::now()) {
  result_ = LearnerResult();
  result_.parameter_names = model.parameter_names();
  result_.parameters = theta0;
  result_.parameter_history = theta0.transpose();
  e_steps_at_.assign(1, 0);
}

void LearnerRecorder::iteration(const Eigen::VectorXd& theta) {
  Eigen::MatrixXd& h = result_.parameter_history;
  // Grow geometrically: EM runs thousands of iterations.
  const Eigen::Index rows = result_.iterations + 1;
  if (h.rows() <= rows) h.conservativeResize(std::max<Eigen::Index>(2 * h.rows(), rows + 1), Eigen::NoChange);
  h.row(rows) = theta.transpose();
  ++result_.iterations;
  e_steps_at_.push_back(result_.e_steps);
}

void LearnerRecorder::progress(const RunContext& context, int total, const std::string& extra) const {
  std::string status;
  if (!result_.log_likelihood_history.empty()) {
    char buffer[64];
    std::snprintf(buffer, sizeof buffer, "logL %.6g  ", result_.log_likelihood_history.back());
    status += buffer;
  }
  status += "theta " + format_parameters(result_.parameter_history.row(result_.iterations).transpose());
  if (!extra.empty()) status += "  " + extra;
  context.progress(result_.iterations, total, status);
}

void LearnerRecorder::finish(const Eigen::VectorXd& theta, bool converged, const std::string& termination) {
  result_.parameter_history.conservativeResize(result_.iterations + 1, Eigen::NoChange);
  result_.parameters = theta;
  result_.converged = converged;
  result_.termination = termination;
  result_.wall_time = elapsed();
  Eigen::MatrixXd table(static_cast<Eigen::Index>(e_steps_at_.size()), 2);
  for (std::size_t k = 0; k < e_steps_at_.size(); ++k) table.row(static_cast<Eigen::Index>(k)) << static_cast<double>(k), e_steps_at_[k];
  result_.tables["iterations"] = Table({"iteration", "e_steps"}, std::move(table));
}

double LearnerRecorder::elapsed() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

double relative_change(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  double change = 0.0;
  for (Eigen::Index i = 0; i < a.size(); ++i)
    change = std::max(change, std::abs(b(i) - a(i)) / std::max(std::abs(a(i)), 1e-300));
  return change;
}

std::string format_parameters(const Eigen::VectorXd& theta) {
  std::string out = "[";
  char buffer[32];
  for (Eigen::Index i = 0; i < theta.size(); ++i) {
    std::snprintf(buffer, sizeof buffer, "%s%.4g", i > 0 ? " " : "", theta(i));
    out += buffer;
  }
  return out + "]";
}

}  // namespace estgraph::estimation
