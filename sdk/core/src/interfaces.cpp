// Out-of-line destructors (key functions: RTTI of the interfaces lives in the SDK library, so
// dynamic_cast and catch work across plugin boundaries) and the interfaces' default methods.
#include "estgraph/error.hpp"
#include "estgraph/filter.hpp"
#include "estgraph/learner.hpp"
#include "estgraph/model.hpp"
#include "estgraph/sink.hpp"
#include "estgraph/smoother.hpp"
#include "estgraph/source.hpp"

namespace estgraph {

const char* plugin_kind_name(PluginKind kind) {
  switch (kind) {
    case PluginKind::Source: return "source";
    case PluginKind::Model: return "model";
    case PluginKind::Filter: return "filter";
    case PluginKind::Smoother: return "smoother";
    case PluginKind::Learner: return "learner";
    case PluginKind::Sink: return "sink";
  }
  return "?";
}

Plugin::~Plugin() = default;
void Plugin::check_inputs() const {}
Source::~Source() = default;
Model::~Model() = default;
Filter::~Filter() = default;
Smoother::~Smoother() = default;
Learner::~Learner() = default;
Sink::~Sink() = default;
LinearDynamics::~LinearDynamics() = default;
LinearMeasurement::~LinearMeasurement() = default;
Jacobians::~Jacobians() = default;
GenerativeModel::~GenerativeModel() = default;

bool Source::same_data_every_run() const { return false; }

void Source::set_input_model(std::shared_ptr<const Model>) {
  throw ConfigError("this source takes no model input (remove the edge model -> source)");
}

std::vector<std::string> Model::state_names() const {
  std::vector<std::string> names;
  for (int i = 0; i < state_dimension(); ++i) names.push_back("x" + std::to_string(i));
  return names;
}
int Model::parameter_dimension() const { return 0; }
std::vector<std::string> Model::parameter_names() const {
  std::vector<std::string> names;
  for (int i = 0; i < parameter_dimension(); ++i) names.push_back("theta" + std::to_string(i));
  return names;
}
Eigen::VectorXd Model::parameters() const { return Eigen::VectorXd(0); }
void Model::set_parameters(const Eigen::VectorXd& theta) {
  if (theta.size() != 0)
    throw ConfigError("this model has no constant parameters, got a vector of size " +
                      std::to_string(theta.size()));
}
void Model::normalize_measurement_differences(int, Eigen::Ref<Eigen::MatrixXd>) const {}
const LinearDynamics* Model::linear_dynamics() const { return nullptr; }
const LinearMeasurement* Model::linear_measurement() const { return nullptr; }
const Jacobians* Model::jacobians() const { return nullptr; }
const GenerativeModel* Model::generative() const { return nullptr; }
Relinearization* Model::relinearization() { return nullptr; }
Relinearization::~Relinearization() = default;
const Eigen::MatrixXd* Model::true_states() const {
  const DataSet& d = data();
  if (d.true_states && d.true_states->rows() == state_dimension() &&
      d.true_states->cols() == epoch_count() + 1)
    return &*d.true_states;
  return nullptr;
}

void FilterResult::resize_for(const Model& model) {
  const int n = model.state_dimension();
  const size_t count = static_cast<size_t>(model.epoch_count() + 1);
  time.resize(count);
  filtered_mean.resize(count, n);
  filtered_covariance.resize(count, n, n);
  predicted_mean.resize(count, n);
  predicted_covariance.resize(count, n, n);
  cross_covariance.resize(count, n, n);
  const auto m = [&](size_t t) { return t == 0 ? 0 : model.measurement_dimension(static_cast<int>(t)); };
  const auto one = [](size_t) { return 1; };
  const auto state = [&](size_t) { return n; };
  innovation.resize_each(count, m, one);
  innovation_covariance.resize_each(count, m, m);
  if (record_measurement_cross_covariance) {
    measurement_cross_covariance.resize_each(count, state, m);
    // Zeroed, so that a filter ignoring the request hands the sensitivity recursion zeros (an
    // "untouched parameter" it reports) rather than uninitialised memory.
    measurement_cross_covariance.set_zero();
  } else {
    measurement_cross_covariance.clear();
  }
  epoch_log_likelihood.assign(count, 0.0);
  sigma_points.reset();
  log_likelihood = 0.0;
}

void FilterResult::start(const Model& model, const char* plugin, const std::string& node) {
  const int n = model.state_dimension();
  const Eigen::VectorXd& m0 = model.initial_mean();
  const Eigen::MatrixXd& P0 = model.initial_covariance();
  if (m0.size() != n || P0.rows() != n || P0.cols() != n)
    throw ConfigError(node_label(plugin, node) + ": the model's prior has mean of size " + std::to_string(m0.size()) +
                      " and covariance " + std::to_string(P0.rows()) + " x " + std::to_string(P0.cols()) +
                      ", expected state dimension " + std::to_string(n));
  resize_for(model);
  time[0] = model.epoch_time(0);
  filtered_mean[0] = m0;
  filtered_covariance[0] = P0;
  predicted_mean[0] = m0;
  predicted_covariance[0] = P0;
  cross_covariance[0].setZero();
  log_likelihood = 0.0;
}

void SmootherResult::resize_for(const Model& model) {
  const int n = model.state_dimension();
  const size_t count = static_cast<size_t>(model.epoch_count() + 1);
  smoothed_mean.resize(count, n);
  smoothed_covariance.resize(count, n, n);
  lag_one_covariance.resize(count, n, n);
  gain.resize(count, n, n);
}

void Sink::summarize(const CampaignSummary&, const RunContext&) {}

}  // namespace estgraph
