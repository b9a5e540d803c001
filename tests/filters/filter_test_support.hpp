#pragma once
// Shared helpers of the filter tests: plugin parameters completed with schema defaults (as the
// host's validator would), a reporter that records warnings and counters, relative
// differences between result series, and a linear-Gaussian fixture with Θ, a known input,
// correlated measurement noise, varying measurement sets and empty epochs.
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "estgraph/error.hpp"
#include "estgraph/parameters.hpp"
#include "estgraph/plugin.hpp"
#include "estgraph/random.hpp"
#include "estgraph/run_context.hpp"
#include "estgraph/value.hpp"

#include "../../plugins/model/linear_gaussian/linear_gaussian_model.hpp"

namespace filter_test {

inline estgraph::Parameters make_parameters(const estgraph::PluginManifest& manifest,
                                            const std::map<std::string, estgraph::Value>& given,
                                            const std::string& node = "test") {
  std::map<std::string, estgraph::Value> values;
  for (const auto& spec : manifest.parameters.specs()) {
    auto it = given.find(spec.name);
    if (it != given.end()) values[spec.name] = it->second;
    else if (spec.default_value) values[spec.name] = *spec.default_value;
    else if (spec.required)
      throw estgraph::ConfigError("test: required parameter '" + spec.name + "' missing");
    else values[spec.name] = estgraph::Value();
  }
  for (const auto& entry : given)
    if (manifest.parameters.find(entry.first) == nullptr)
      throw estgraph::ConfigError("test: unknown parameter '" + entry.first + "'");
  return estgraph::Parameters(node, values);
}

template <class Plugin>
std::unique_ptr<Plugin> make(const std::map<std::string, estgraph::Value>& given = {},
                             const std::string& node = "test") {
  return std::make_unique<Plugin>(make_parameters(Plugin::manifest(), given, node));
}

inline estgraph::Value real(double x) { return estgraph::Value::real(x); }
inline estgraph::Value text(const std::string& s) { return estgraph::Value::string(s); }
inline estgraph::Value integer(std::int64_t i) { return estgraph::Value::integer(i); }
inline estgraph::Value boolean(bool b) { return estgraph::Value::boolean(b); }
inline estgraph::Value names(const std::vector<std::string>& list) {
  estgraph::Value::List items;
  for (const auto& s : list) items.push_back(estgraph::Value::string(s));
  return estgraph::Value::list(items);
}
inline estgraph::Value id_lists(const std::vector<std::vector<int>>& lists) {
  estgraph::Value::List outer;
  for (const auto& list : lists) {
    estgraph::Value::List inner;
    for (int id : list) inner.push_back(estgraph::Value::integer(id));
    outer.push_back(estgraph::Value::list(inner));
  }
  return estgraph::Value::list(outer);
}

/// Records what a plugin reports.
class RecordingReporter final : public estgraph::Reporter {
 public:
  void progress(const std::string&, std::int64_t, std::int64_t, const std::string&) override {}
  void warning(const std::string&, const std::string& message) override {
    warnings.push_back(message);
  }
  void count(const std::string&, const std::string& counter, double increment) override {
    counters[counter] += increment;
  }
  std::vector<std::string> warnings;
  std::map<std::string, double> counters;
};

inline estgraph::RunContext context(estgraph::Reporter& reporter, const std::string& node) {
  estgraph::RunContext c;
  c.reporter = &reporter;
  c.node = node;
  return c;
}

/// max over epochs t >= first of ‖a_t − b_t‖_max / ‖b_t‖_max (per-epoch relative); a, b:
/// std::vector of Eigen vectors/matrices or estgraph::EpochArray (result fields).
template <typename SeriesA, typename SeriesB>
double relative_difference(const SeriesA& a, const SeriesB& b, size_t first = 0) {
  double worst = 0.0;
  if (a.size() != b.size()) return INFINITY;
  for (size_t t = first; t < a.size(); ++t) {
    if (a[t].size() != b[t].size()) return INFINITY;
    if (a[t].size() == 0) continue;
    const double scale = std::max(b[t].cwiseAbs().maxCoeff(), 1e-300);
    worst = std::max(worst, (a[t] - b[t]).cwiseAbs().maxCoeff() / scale);
  }
  return worst;
}

/// max_t ‖a_t − b_t‖_max / max_t ‖b_t‖_max (relative to the largest entry of the series): for
/// quantities that pass near zero at some epochs, such as innovations.
template <typename SeriesA, typename SeriesB>
double relative_to_series(const SeriesA& a, const SeriesB& b) {
  if (a.size() != b.size()) return INFINITY;
  double worst = 0.0, scale = 1e-300;
  for (size_t t = 0; t < a.size(); ++t) {
    if (a[t].size() != b[t].size()) return INFINITY;
    if (a[t].size() == 0) continue;
    worst = std::max(worst, (a[t] - b[t]).cwiseAbs().maxCoeff());
    scale = std::max(scale, b[t].cwiseAbs().maxCoeff());
  }
  return worst / scale;
}

inline double relative_difference(double a, double b) {
  return std::abs(a - b) / std::max(std::abs(b), 1e-300);
}

// --- a linear-Gaussian fixture (model.linear_gaussian) ---------------------------------------

inline estgraph::Value matrix(const Eigen::MatrixXd& M) { return estgraph::Value::from_matrix(M); }
inline estgraph::Value vector(const Eigen::VectorXd& v) { return estgraph::Value::from_vector(v); }

/// A 4-state constant-velocity model with unknown constant acceleration Θ (through B), a
/// known input u and three correlated linear measurements; the measured rows cycle through
/// [all], [0], [], [2, 1], [all], [] so that m_t varies and some epochs are empty.
inline std::map<std::string, estgraph::Value> linear_parameters() {
  const double dt = 0.5;
  Eigen::MatrixXd A = Eigen::MatrixXd::Identity(4, 4);
  A(0, 2) = A(1, 3) = dt;
  Eigen::MatrixXd B = Eigen::MatrixXd::Zero(4, 2);
  B(0, 0) = B(1, 1) = 0.5 * dt * dt;
  B(2, 0) = B(3, 1) = dt;
  Eigen::MatrixXd Q = Eigen::MatrixXd::Zero(4, 4);
  const double q = 0.5;
  for (int axis = 0; axis < 2; ++axis) {
    Q(axis, axis) = q * dt * dt * dt / 3.0;
    Q(axis, axis + 2) = Q(axis + 2, axis) = q * dt * dt / 2.0;
    Q(axis + 2, axis + 2) = q * dt;
  }
  Eigen::MatrixXd H(3, 4);
  H << 1, 0, 0, 0, 0, 1, 0, 0, 0.5, 0.5, 0, 0;
  Eigen::MatrixXd R(3, 3);
  R << 0.4, 0.05, 0.0, 0.05, 0.5, 0.02, 0.0, 0.02, 0.3;
  Eigen::VectorXd P0 = Eigen::Vector4d(4.0, 4.0, 1.0, 1.0);
  return {{"A", matrix(A)},
          {"B", matrix(B)},
          {"theta", vector(Eigen::Vector2d(0.3, -0.2))},
          {"u", vector(Eigen::Vector4d(0.01, 0.0, 0.0, 0.02))},
          {"Q", matrix(Q)},
          {"H", matrix(H)},
          {"R", matrix(R)},
          {"x0", vector(Eigen::Vector4d(3.0, -2.0, 1.0, 0.5))},
          {"P0", matrix(Eigen::MatrixXd(P0.asDiagonal()))},
          {"observed_rows", id_lists({{0, 1, 2}, {0}, {}, {2, 1}, {0, 1, 2}, {}})}};
}

inline std::shared_ptr<estgraph::plugins::LinearGaussianModel> linear_model(
    int T, std::uint64_t seed, std::map<std::string, estgraph::Value> overrides = {}) {
  auto values = linear_parameters();
  for (auto& entry : overrides) values[entry.first] = entry.second;
  auto truth = std::make_shared<estgraph::plugins::LinearGaussianModel>(
      make_parameters(estgraph::plugins::LinearGaussianModel::manifest(), values, "truth"));
  estgraph::Random random(seed);
  estgraph::DataSetPtr data = truth->simulate(T, 0.5, random);
  auto model = std::make_shared<estgraph::plugins::LinearGaussianModel>(
      make_parameters(estgraph::plugins::LinearGaussianModel::manifest(), values, "model"));
  model->bind(data);
  return model;
}

}  // namespace filter_test
