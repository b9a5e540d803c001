#include "estgraph/estimation/cramer_rao_bound.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <sstream>

#include "estgraph/error.hpp"
#include "estgraph/estimation/parameter_information.hpp"

namespace estgraph::estimation {

namespace {

// The rank tolerance of the bound: scaled eigenvalues below 1e-12 of the largest.
constexpr double kRankTolerance = 1e-12;

const Value* attribute(const DataSet& data, const char* name) {
  auto it = data.attributes.find(name);
  return it == data.attributes.end() ? nullptr : &it->second;
}

}  // namespace

ParameterBound CramerRaoBound::evaluate(const Model& model, Filter& filter, const RunContext& context) {
  if (model.linear_dynamics() == nullptr)
    throw CapabilityError("the Cramer-Rao bound needs a model with linear dynamics (LinearDynamics: A_t, C_t for the "
                          "sensitivity recursion), and this model does not provide it");
  filtered_.record_measurement_cross_covariance = true;
  filter.run(model, context, filtered_);
  sensitivity_.compute(model, filtered_);
  return parameter_bound(sensitivity_.information(), model.parameter_names(), kRankTolerance);
}

ParameterBound CramerRaoBound::evaluate_at(Model& model, Filter& filter, const RunContext& context,
                                           const Eigen::VectorXd& theta) {
  const Eigen::VectorXd saved = model.parameters();
  Relinearization* relinearization = model.relinearization();
  const Eigen::VectorXd saved_point = relinearization ? relinearization->linearization_point() : Eigen::VectorXd();
  auto restore = [&] {
    if (relinearization) relinearization->relinearize(saved_point);
    model.set_parameters(saved);
  };
  try {
    if (relinearization) relinearization->relinearize(theta);
    model.set_parameters(theta);
    ParameterBound bound = evaluate(model, filter, context);
    restore();
    return bound;
  } catch (...) {
    restore();
    throw;
  }
}

std::vector<ObservabilityPhase> observability_phases(const Model& model, int window) {
  const int T = model.epoch_count();
  std::vector<ObservabilityPhase> phases;
  const DataSet& data = model.data();
  const Value* ends = window > 0 ? nullptr : attribute(data, "trajectory.segment_end_times");
  if (ends != nullptr) {
    const Eigen::VectorXd end_times = ends->as_vector();
    std::vector<std::string> types;
    if (const Value* t = attribute(data, "trajectory.segment_types"))
      for (const Value& v : t->as_list()) types.push_back(v.as_string());
    int first = 1;
    for (Eigen::Index s = 0; s < end_times.size() && first <= T; ++s) {
      int last = first - 1;
      while (last + 1 <= T && model.epoch_time(last + 1) <= end_times(s) + 1e-6) ++last;
      if (s + 1 == end_times.size()) last = T;
      if (last < first) continue;  // a segment shorter than an epoch interval
      std::ostringstream name;
      name << s + 1;
      if (static_cast<std::size_t>(s) < types.size()) name << " " << types[static_cast<std::size_t>(s)];
      phases.push_back({name.str(), first, last});
      first = last + 1;
    }
    if (!phases.empty()) return phases;
  }
  const int size = window > 0 ? window : 60;
  for (int first = 1, k = 1; first <= T; first += size, ++k)
    phases.push_back({"window " + std::to_string(k), first, std::min(T, first + size - 1)});
  return phases;
}

Table observability_table(const Model& model, const InnovationSensitivity& sensitivity,
                          const std::vector<ObservabilityPhase>& phases) {
  const int p = sensitivity.parameter_dimension();
  const std::vector<std::string> names = model.parameter_names();
  std::vector<std::string> columns = {"phase", "t_start[s]", "t_end[s]", "epochs"};
  for (const std::string& n : names) columns.push_back("share." + n);
  for (const std::string& n : names) columns.push_back("sigma_after." + n);
  columns.push_back("min_eigenvalue_scaled");
  columns.push_back("max_eigenvalue_scaled");
  const Eigen::MatrixXd& total = sensitivity.information();
  Eigen::VectorXd scale = total.diagonal().cwiseMax(0.0).cwiseSqrt();
  for (int i = 0; i < p; ++i)
    if (!(scale(i) > 0.0)) scale(i) = 1.0;
  Eigen::MatrixXd data(static_cast<Eigen::Index>(phases.size()), static_cast<Eigen::Index>(columns.size()));
  Eigen::MatrixXd cumulative = Eigen::MatrixXd::Zero(p, p);
  for (std::size_t k = 0; k < phases.size(); ++k) {
    const ObservabilityPhase& phase = phases[k];
    const Eigen::MatrixXd contribution = sensitivity.information_between(phase.first, phase.last);
    cumulative += contribution;
    const Eigen::Index r = static_cast<Eigen::Index>(k);
    data(r, 0) = static_cast<double>(k + 1);
    data(r, 1) = model.epoch_time(phase.first - 1);
    data(r, 2) = model.epoch_time(phase.last);
    data(r, 3) = phase.last - phase.first + 1;
    for (int i = 0; i < p; ++i)
      data(r, 4 + i) = total(i, i) > 0.0 ? contribution(i, i) / total(i, i) : 0.0;
    const Eigen::VectorXd sigma = ParameterInformation(cumulative, names, kRankTolerance).bound().standard_error;
    for (int i = 0; i < p; ++i) data(r, 4 + p + i) = sigma(i);
    const Eigen::MatrixXd scaled = scale.cwiseInverse().asDiagonal() * cumulative * scale.cwiseInverse().asDiagonal();
    const Eigen::VectorXd lambda = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(scaled, Eigen::EigenvaluesOnly).eigenvalues();
    data(r, 4 + 2 * p) = lambda.minCoeff();
    data(r, 5 + 2 * p) = lambda.maxCoeff();
  }
  return Table(std::move(columns), std::move(data));
}

void complete_learner_result(Model& model, Filter& filter, const RunContext& context, const LearnerControls& controls,
                             const std::string& me, LearnerResult& result, const InnovationSensitivity* at_estimate) {
  const bool missing_final = static_cast<int>(result.log_likelihood_history.size()) < result.iterations + 1;
  if (!controls.cramer_rao || model.linear_dynamics() == nullptr) {
    if (controls.cramer_rao)
      context.warning(me + ": no Cramer-Rao bound: the model has no linear dynamics (LinearDynamics) for the "
                           "sensitivity recursion");
    if (missing_final) {
      FilterResult filtered;
      filter.run(model, context, filtered);
      result.log_likelihood_history.push_back(filtered.log_likelihood);
    }
    return;
  }
  CramerRaoBound evaluation;
  double log_likelihood = 0.0;
  if (at_estimate != nullptr) {
    result.bound = parameter_bound(at_estimate->information(), model.parameter_names(), kRankTolerance);
    log_likelihood = at_estimate->log_likelihood();
  } else {
    result.bound = evaluation.evaluate(model, filter, context);
    log_likelihood = evaluation.filtered().log_likelihood;
  }
  if (missing_final) result.log_likelihood_history.push_back(log_likelihood);
  result.diagnostics["log_likelihood"] = log_likelihood;
  const std::vector<std::string> names = model.parameter_names();
  const int p = model.parameter_dimension();
  Eigen::VectorXd reference = model.parameters();

  const DataSet& data = model.data();
  const bool truth = data.true_parameters && data.true_parameters->size() == p;
  if (truth) {
    reference = *data.true_parameters;
    result.bound_at_truth = evaluation.evaluate_at(model, filter, context, reference);
  }
  // The observability table from the last evaluation (at the truth when known).
  const std::vector<ObservabilityPhase> phases = observability_phases(model, controls.observability_window);
  result.tables["observability"] =
      observability_table(model, truth || at_estimate == nullptr ? evaluation.sensitivity() : *at_estimate, phases);

  const ParameterBound& bound = truth ? result.bound_at_truth : result.bound;
  if (!bound.unobservable.empty()) {
    std::string directions;
    for (const std::string& d : bound.unobservable) directions += (directions.empty() ? "" : "; ") + d;
    context.warning(me + ": the Fisher information is singular: the data do not determine " + directions);
  }
  if (controls.observability_warning_fraction > 0.0 && bound.standard_error.size() == p) {
    std::ostringstream weak;
    weak.precision(3);
    int count = 0;
    for (int i = 0; i < p; ++i) {
      const double sigma = bound.standard_error(i);
      const double value = std::abs(reference(i));
      if (!(sigma <= controls.observability_warning_fraction * value)) {
        // Names only, so that the host folds the same warning of many runs into one line; the
        // numbers are in the observability table.
        weak << (count++ ? ", " : "") << names[static_cast<std::size_t>(i)];
      }
    }
    if (count > 0) {
      std::ostringstream fraction;
      fraction << controls.observability_warning_fraction;
      context.warning(me + ": weakly observable (Cramer-Rao sigma above " + fraction.str() + " x |theta|, see the "
                           "observability table): " + weak.str());
    }
  }
}

}  // namespace estgraph::estimation
