#include "outage_test_sink.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>

#include "estgraph/error.hpp"
#include "estgraph/navigation/earth_model.hpp"
#include "estgraph/output_file.hpp"

namespace estgraph::plugins {

namespace {

constexpr const char* kPlugin = "sink.outage_test";

std::string number(double x, int digits = 10) {
  if (!std::isfinite(x)) return "nan";
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.*g", digits, x);
  return buffer;
}

std::string fixed(double x, int decimals) {
  if (!std::isfinite(x)) return "–";
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, x);
  return buffer;
}

struct OutageError {
  int window = 0;
  Eigen::Vector3d ned = Eigen::Vector3d::Zero();  ///< coasted − fix, m
  double horizontal() const { return std::hypot(ned(0), ned(1)); }
};

struct Variant {
  std::string label;
  Eigen::VectorXd theta;
  std::string evaluated_on;  ///< "" = its own model
  std::vector<OutageError> errors;
};

double median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

bool has_every_fix(const Model& model, const DataSet& data) {
  for (int t = 1; t <= model.epoch_count(); ++t)
    if (data.epoch(t).y.size() > 0 && model.measurement_dimension(t) == 0) return false;
  return true;
}

// Epoch index of the last epoch at or before `seconds` after t_0 (0 if none).
int last_epoch_at_or_before(const Model& model, double seconds) {
  const double t0 = model.epoch_time(0);
  int k = 0;
  for (int t = 1; t <= model.epoch_count(); ++t)
    if (model.epoch_time(t) - t0 <= seconds + 1e-9) k = t;
  return k;
}

// Filtered means x_{t|t}, t = 0..T, of an EKF over the model at Θ with all its fixes.
std::vector<Eigen::VectorXd> filtered_means(const Model& model, const Eigen::VectorXd& theta, const std::string& what) {
  const LinearDynamics& dynamics = *model.linear_dynamics();
  const Jacobians& jacobians = *model.jacobians();
  const int n = model.state_dimension(), T = model.epoch_count();
  std::vector<Eigen::VectorXd> means(static_cast<std::size_t>(T) + 1);
  Eigen::VectorXd x = model.initial_mean();
  Eigen::MatrixXd P = model.initial_covariance();
  means[0] = x;
  Eigen::MatrixXd y_hat(3, 1), H(3, n);
  for (int t = 1; t <= T; ++t) {
    const Eigen::MatrixXd& A = dynamics.transition_matrix(t);
    x = A * x + dynamics.known_input(t) - dynamics.parameter_matrix(t) * theta;
    P = A * P * A.transpose() + model.process_noise(t);
    const int m = model.measurement_dimension(t);
    if (m == 3) {
      model.measure(t, x, y_hat);
      jacobians.measurement_jacobian(t, x, H);
      const Eigen::MatrixXd S = H * P * H.transpose() + model.measurement_noise(t);
      const Eigen::LLT<Eigen::MatrixXd> llt(S);
      if (llt.info() != Eigen::Success)
        throw NumericalError(what + ": the innovation covariance at epoch " + std::to_string(t) +
                             " is not positive definite");
      const Eigen::MatrixXd K = llt.solve(H * P).transpose();
      x += K * (model.measurement(t) - y_hat.col(0));
      P -= K * H * P;
      P = 0.5 * (P + P.transpose());
    } else if (m != 0) {
      throw DataError(what + ": epoch " + std::to_string(t) + " has a measurement of " + std::to_string(m) +
                      " rows; the outage test needs ECEF position fixes (3 rows, e.g. model.loose_ins_gps)");
    }
    means[static_cast<std::size_t>(t)] = x;
  }
  return means;
}

}  // namespace

PluginManifest OutageTestSink::manifest() {
  PluginManifest m;
  m.name = kPlugin;
  m.kind = PluginKind::Sink;
  m.version = "1.0.0";
  m.description =
      "GNSS outage test on real data: fixes withheld in windows, the INS coasts, horizontal error at each window's "
      "end against the withheld fix, per variant (Theta = 0, Theta-hat, cross-validated Theta-hat); median and worst";
  m.parameters
      .required("windows", ParameterType::Matrix, "s", "Outage windows [start, end] in seconds after t_0, one row each")
      .string("evaluate_on", "",
              "Input node whose model (with every fix) filters and coasts the variants whose own model leaves "
              "fixes out (cross-validation)")
      .string("title", "", "Title line of outage_table.md");
  return m;
}

OutageTestSink::OutageTestSink(const Parameters& params) {
  windows_ = params.matrix("windows");
  if (windows_.rows() == 0 || windows_.cols() != 2) params.fail("windows", "expected a list of [start, end] pairs (s)");
  for (Eigen::Index i = 0; i < windows_.rows(); ++i)
    if (!windows_.row(i).allFinite() || windows_(i, 0) < 0.0 || !(windows_(i, 1) > windows_(i, 0)))
      params.fail("windows", "window " + std::to_string(i) + " must have 0 <= start < end (s after t_0), got [" +
                                 number(windows_(i, 0)) + ", " + number(windows_(i, 1)) + "]");
  evaluate_on_ = params.string("evaluate_on");
  title_ = params.string("title");
}

void OutageTestSink::consume(const std::vector<ChainResult>& inputs, const RunContext& context, Metrics& metrics) {
  const std::string me = std::string(kPlugin) + " (node '" + context.node + "')";
  const ChainResult* reference = nullptr;
  if (!evaluate_on_.empty()) {
    for (const ChainResult& c : inputs)
      if (c.node == evaluate_on_) reference = &c;
    if (reference == nullptr) {
      std::string names;
      for (const ChainResult& c : inputs) names += (names.empty() ? "" : ", ") + c.node;
      throw ConfigError(me + ": evaluate_on '" + evaluate_on_ + "' is not one of its inputs (" + names + ")");
    }
  }
  const navigation::EarthModel& earth = navigation::EarthModel::wgs84();
  std::vector<Variant> variants;
  for (const ChainResult& chain : inputs) {
    const std::string what = me + ", input '" + chain.node + "'";
    if (chain.model == nullptr) throw DataError(what + ": no model on this chain (connect a filter or learner)");
    if (chain.model->linear_dynamics() == nullptr || chain.model->jacobians() == nullptr)
      throw CapabilityError(what + ": the model has no LinearDynamics and Jacobians (model.loose_ins_gps has both)");
    const DataSet& data = chain.data != nullptr ? *chain.data : chain.model->data();
    Variant v;
    v.label = chain.node;
    v.theta = chain.learner != nullptr ? chain.learner->parameters : chain.model->parameters();
    const Model* evaluation = chain.model;
    const bool complete = has_every_fix(*chain.model, data);
    if (!complete) {
      if (reference == nullptr)
        throw ConfigError(what + ": its model leaves fixes out (a cross-validation variant); set evaluate_on to "
                          "an input whose model has every fix");
      if (!has_every_fix(*reference->model, data))
        throw ConfigError(me + ": evaluate_on '" + evaluate_on_ + "': its model leaves fixes out as well");
      if (reference->model->epoch_count() != chain.model->epoch_count())
        throw DataError(what + ": evaluate_on '" + evaluate_on_ + "' has " +
                        std::to_string(reference->model->epoch_count()) + " epochs, this chain " +
                        std::to_string(chain.model->epoch_count()) + " (bind both to the same data)");
      evaluation = reference->model;
      v.evaluated_on = evaluate_on_;
    }
    if (v.theta.size() != evaluation->parameter_dimension())
      throw DataError(what + ": Theta has " + std::to_string(v.theta.size()) + " entries, the model " +
                      std::to_string(evaluation->parameter_dimension()));
    const std::vector<Eigen::VectorXd> means = filtered_means(*evaluation, v.theta, what);
    const LinearDynamics& dynamics = *evaluation->linear_dynamics();
    const double t0 = evaluation->epoch_time(0);
    const double last = evaluation->epoch_time(evaluation->epoch_count()) - t0;
    Eigen::MatrixXd y_hat(3, 1);
    for (Eigen::Index w = 0; w < windows_.rows(); ++w) {
      const int k0 = last_epoch_at_or_before(*evaluation, windows_(w, 0));
      const int k1 = last_epoch_at_or_before(*evaluation, windows_(w, 1));
      if (k0 == 0 || windows_(w, 1) > last)
        throw ConfigError(me + ": window " + std::to_string(w) + " [" + number(windows_(w, 0)) + ", " +
                          number(windows_(w, 1)) + "] s is not inside the fixes (" +
                          number(evaluation->epoch_time(1) - t0) + " .. " + number(last) + " s after t_0)");
      if (k1 <= k0 || evaluation->measurement_dimension(k1) != 3) {
        context.warning(what + ": window " + std::to_string(w) + " has no fix at its end; skipped");
        continue;
      }
      if (!complete) {
        bool held_out = true;
        for (int t = k0 + 1; t <= k1 && held_out; ++t) held_out = chain.model->measurement_dimension(t) == 0;
        if (!held_out) continue;  // its Θ̂ has seen these fixes
      }
      Eigen::VectorXd x = means[static_cast<std::size_t>(k0)];
      for (int t = k0 + 1; t <= k1; ++t)
        x = dynamics.transition_matrix(t) * x + dynamics.known_input(t) - dynamics.parameter_matrix(t) * v.theta;
      evaluation->measure(k1, x, y_hat);
      const Eigen::Vector3d fix = evaluation->measurement(k1);
      const navigation::GeodeticPosition at = earth.ecef_to_geodetic(fix);
      OutageError e;
      e.window = static_cast<int>(w);
      e.ned = earth.C_n_e(at.latitude, at.longitude).transpose() * (y_hat.col(0) - fix);
      v.errors.push_back(e);
    }
    if (v.errors.empty())
      context.warning(what + ": none of the windows lies in the part its model left out; no outage evaluated");
    variants.push_back(std::move(v));
  }

  std::ostringstream csv, md;
  csv << "variant,window,start[s],end[s],north[m],east[m],up[m],horizontal[m]\n";
  md << "# " << (title_.empty() ? std::string("GNSS outage test") : title_) << "\n\n"
     << "Horizontal error [m] at the end of each outage (coasted antenna position − withheld fix).\n\n| window [s] |";
  for (const Variant& v : variants) md << " " << v.label << " |";
  md << "\n|---|";
  for (std::size_t i = 0; i < variants.size(); ++i) md << "---|";
  md << "\n";
  std::map<std::pair<std::size_t, int>, double> cell;
  for (std::size_t i = 0; i < variants.size(); ++i)
    for (const OutageError& e : variants[i].errors) {
      cell[{i, e.window}] = e.horizontal();
      csv << variants[i].label << "," << e.window << "," << number(windows_(e.window, 0)) << ","
          << number(windows_(e.window, 1)) << "," << number(e.ned(0)) << "," << number(e.ned(1)) << ","
          << number(-e.ned(2)) << "," << number(e.horizontal()) << "\n";
    }
  for (Eigen::Index w = 0; w < windows_.rows(); ++w) {
    md << "| " << number(windows_(w, 0)) << "–" << number(windows_(w, 1)) << " |";
    for (std::size_t i = 0; i < variants.size(); ++i) {
      auto it = cell.find({i, static_cast<int>(w)});
      md << " " << (it == cell.end() ? std::string("–") : fixed(it->second, 2)) << " |";
    }
    md << "\n";
  }
  std::ostringstream median_row, worst_row, count_row;
  median_row << "| **median** |";
  worst_row << "| **worst** |";
  count_row << "| windows |";
  for (const Variant& v : variants) {
    std::vector<double> h;
    for (const OutageError& e : v.errors) h.push_back(e.horizontal());
    const double med = median(h), worst = h.empty() ? NAN : *std::max_element(h.begin(), h.end());
    median_row << " **" << fixed(med, 2) << "** |";
    worst_row << " **" << fixed(worst, 2) << "** |";
    count_row << " " << h.size() << " |";
    metrics[v.label + ".median_horizontal_error"] = med;
    metrics[v.label + ".worst_horizontal_error"] = worst;
    metrics[v.label + ".windows"] = static_cast<double>(h.size());
  }
  md << median_row.str() << "\n" << worst_row.str() << "\n" << count_row.str() << "\n\nΘ per variant";
  md << " (b_a [m/s²], b_g [rad/s]):\n\n";
  for (const Variant& v : variants) {
    md << "- " << v.label << ": [";
    for (Eigen::Index i = 0; i < v.theta.size(); ++i) md << (i ? ", " : "") << number(v.theta(i), 4);
    md << "]";
    if (!v.evaluated_on.empty())
      md << " — cross-validation: only the windows its estimate did not see, filtered on the model of '"
         << v.evaluated_on << "'";
    md << "\n";
  }
  for (const auto& [name, text] : {std::pair<std::string, std::string>{"outage_table.csv", csv.str()},
                                   std::pair<std::string, std::string>{"outage_table.md", md.str()}}) {
    const auto path = output_file(context, name);
    std::ofstream out(path, std::ios::trunc);
    out << text;
    if (!out) throw Error(me + ": cannot write " + path.string());
  }
}

}  // namespace estgraph::plugins
