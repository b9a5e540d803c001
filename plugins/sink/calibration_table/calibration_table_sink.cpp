#include "calibration_table_sink.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "estgraph/error.hpp"
#include "estgraph/estimation/monte_carlo_consistency.hpp"
#include "estgraph/gnuplot_figure.hpp"
#include "estgraph/navigation/earth_model.hpp"
#include "estgraph/navigation/ins_data_set.hpp"

namespace estgraph::plugins {

namespace fs = std::filesystem;
namespace nav = estgraph::navigation;

namespace {

constexpr const char* kPlugin = "sink.calibration_table";

std::string number(double x, int digits = 10) {
  if (std::isnan(x)) return "nan";
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.*g", digits, x);
  return buffer;
}

std::string short_number(double x) { return number(x, 4); }

void write_file(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::trunc);
  out << text;
  if (!out) throw Error(std::string(kPlugin) + ": cannot write " + path.string());
}

// Horizontal errors (north, east) in metres of a chain's estimates against its truth.
struct HorizontalError {
  std::vector<double> time;
  std::vector<Eigen::Vector2d> filtered, smoothed;  // empty when missing
};

std::optional<HorizontalError> horizontal_error(const ChainResult& chain, const std::vector<std::string>& states) {
  if (chain.model == nullptr || chain.filter == nullptr || states.size() != 2) return std::nullopt;
  const Eigen::MatrixXd* truth = chain.model->true_states();
  if (!truth) return std::nullopt;
  const std::vector<std::string> names = chain.model->state_names();
  int index[2] = {-1, -1};
  for (int k = 0; k < 2; ++k)
    for (std::size_t i = 0; i < names.size(); ++i)
      if (names[i] == states[static_cast<std::size_t>(k)]) index[k] = static_cast<int>(i);
  if (index[0] < 0 || index[1] < 0) return std::nullopt;
  const bool radians = states[0].find("[rad]") != std::string::npos;
  std::vector<nav::NavigationState> trajectory;
  if (radians) {
    auto it = chain.data->series.find(nav::ins_data::kTrajectorySeries);
    if (it == chain.data->series.end()) return std::nullopt;
    trajectory = nav::ins_data::read_trajectory_table(it->second, "series truth.trajectory");
  }
  const nav::EarthModel& earth = nav::EarthModel::wgs84();
  const int T = chain.model->epoch_count();
  HorizontalError out;
  std::size_t cursor = 0;
  for (int t = 1; t <= T; ++t) {
    const std::size_t k = static_cast<std::size_t>(t);
    const double time = chain.filter->time[k];
    double north_scale = 1.0, east_scale = 1.0;
    if (radians) {
      while (cursor + 1 < trajectory.size() && trajectory[cursor + 1].time <= time + 1e-6) ++cursor;
      const nav::NavigationState& s = trajectory[cursor];
      north_scale = earth.meridian_radius(s.latitude) + s.height;
      east_scale = (earth.prime_vertical_radius(s.latitude) + s.height) * std::cos(s.latitude);
    }
    const auto error = [&](const Eigen::VectorXd& estimate) {
      return Eigen::Vector2d((estimate(index[0]) - (*truth)(index[0], t)) * north_scale,
                             (estimate(index[1]) - (*truth)(index[1], t)) * east_scale);
    };
    out.time.push_back(time);
    out.filtered.push_back(error(chain.filter->filtered_mean[k]));
    if (chain.smoother != nullptr) out.smoothed.push_back(error(chain.smoother->smoothed_mean[k]));
  }
  return out;
}

double mean_square(const std::vector<Eigen::Vector2d>& errors) {
  double sum = 0.0;
  for (const Eigen::Vector2d& e : errors) sum += e.squaredNorm();
  return errors.empty() ? NAN : sum / static_cast<double>(errors.size());
}

// Statistics over runs of one metric; NaN entries (a run without it) are skipped.
struct Moments {
  int count = 0;
  double mean = NAN, variance = NAN;
};
Moments moments(const std::vector<double>& values) {
  Moments m;
  double sum = 0.0;
  for (double v : values)
    if (std::isfinite(v)) {
      sum += v;
      ++m.count;
    }
  if (m.count == 0) return m;
  m.mean = sum / m.count;
  double squares = 0.0;
  for (double v : values)
    if (std::isfinite(v)) squares += (v - m.mean) * (v - m.mean);
  m.variance = m.count > 1 ? squares / (m.count - 1) : NAN;
  return m;
}

}  // namespace

PluginManifest CalibrationTableSink::manifest() {
  PluginManifest m;
  m.name = kPlugin;
  m.kind = PluginKind::Sink;
  m.version = "1.0.0";
  m.description =
      "The seed paper's Table 1 per learner chain (mean, variance, CRLB and their ratio per parameter; horizontal "
      "position MSE filtered / smoothed against a Theta-known chain; E-steps, time) as Markdown and CSV, and "
      "Figs. 1-2 (estimates vs iteration), horizontal error and observability figures";
  m.parameters
      .string("oracle", "",
              "Node whose chain runs with Theta known (its MSE is the reference of the learners'); default: the "
              "one input without a learner, if there is exactly one")
      .string_list("horizontal_states", {"dlat[rad]", "dlon[rad]"},
                   "North and east state names for the horizontal position error ([rad]: latitude/longitude "
                   "errors, turned into metres with the true trajectory; [m]: used as they are)")
      .boolean("figures", true, "Draw the PNG figures (needs gnuplot)")
      .integer("figure_run", 0, "", "Run whose estimates and errors the per-run figures show", 0)
      .string("title", "", "Title line of table1.md (default: the graph's results folder name)")
      .tree("reference",
            "A published column to print next to ours: {label: text, mean: [p], variance: [p], "
            "mse_horizontal: m^2, iterations: count} (e.g. the seed paper's Table 1)");
  return m;
}

CalibrationTableSink::CalibrationTableSink(const Parameters& params) {
  oracle_ = params.string("oracle");
  horizontal_states_ = params.string_list("horizontal_states");
  if (horizontal_states_.size() != 2) params.fail("horizontal_states", "expected two names (north, east)");
  figures_ = params.boolean("figures");
  figure_run_ = static_cast<int>(params.integer("figure_run"));
  title_ = params.string("title");
  if (params.has("reference")) {
    reference_ = params.value("reference");
    if (reference_.kind() != Value::Kind::Map) params.fail("reference", "expected a map {label, mean, variance, ...}");
  }
}

void CalibrationTableSink::consume(const std::vector<ChainResult>& inputs, const RunContext& context,
                                   Metrics& metrics) {
  std::string oracle = oracle_;
  if (oracle.empty()) {
    int plain = 0;
    for (const ChainResult& c : inputs)
      if (c.learner == nullptr) {
        ++plain;
        oracle = c.node;
      }
    if (plain != 1) oracle.clear();
  }
  bool any_learner = false;
  for (const ChainResult& chain : inputs) {
    const std::string prefix = chain.node + ".";
    if (const auto errors = horizontal_error(chain, horizontal_states_)) {
      metrics[prefix + "mse_horizontal_filtered"] = mean_square(errors->filtered);
      if (!errors->smoothed.empty()) metrics[prefix + "mse_horizontal_smoothed"] = mean_square(errors->smoothed);
      std::ostringstream csv;
      csv << "t[s],filtered_north[m],filtered_east[m],smoothed_north[m],smoothed_east[m]\n";
      for (std::size_t k = 0; k < errors->time.size(); ++k) {
        csv << number(errors->time[k]) << "," << number(errors->filtered[k](0)) << "," << number(errors->filtered[k](1));
        if (!errors->smoothed.empty())
          csv << "," << number(errors->smoothed[k](0)) << "," << number(errors->smoothed[k](1));
        else
          csv << ",nan,nan";
        csv << "\n";
      }
      write_file(context.output_directory / (chain.node + "_horizontal_error.csv"), csv.str());
    } else if (chain.node == oracle || chain.learner != nullptr) {
      context.warning(std::string(kPlugin) + ": chain '" + chain.node + "' has no truth or no states named " +
                      horizontal_states_[0] + " and " + horizontal_states_[1] + ": no horizontal MSE");
    }
    if (chain.node == oracle) metrics[prefix + "oracle"] = 1.0;
    if (chain.learner == nullptr) continue;
    any_learner = true;
    const LearnerResult& r = *chain.learner;
    const int p = static_cast<int>(r.parameters.size());
    std::vector<std::string> names = r.parameter_names;
    if (static_cast<int>(names.size()) != p) {
      names.clear();
      for (int i = 0; i < p; ++i) names.push_back("theta" + std::to_string(i));
    }
    const ParameterBound& bound = r.bound_at_truth.empty() ? r.bound : r.bound_at_truth;
    const bool truth = chain.data && chain.data->true_parameters && chain.data->true_parameters->size() == p;
    for (int i = 0; i < p; ++i) {
      const std::string& name = names[static_cast<std::size_t>(i)];
      metrics[prefix + "theta." + name] = r.parameters(i);
      if (truth) {
        metrics[prefix + "truth." + name] = (*chain.data->true_parameters)(i);
        metrics[prefix + "theta_error." + name] = r.parameters(i) - (*chain.data->true_parameters)(i);
      }
      if (bound.standard_error.size() == p) metrics[prefix + "crlb_sigma." + name] = bound.standard_error(i);
      if (r.bound.standard_error.size() == p) metrics[prefix + "crlb_sigma_at_estimate." + name] = r.bound.standard_error(i);
    }
    metrics[prefix + "iterations"] = r.iterations;
    metrics[prefix + "e_steps"] = r.e_steps;
    metrics[prefix + "converged"] = r.converged ? 1.0 : 0.0;
    metrics[prefix + "wall_time_s"] = r.wall_time;
    for (const char* key : {"estimation_time_s", "log_likelihood", "condition_number_M", "scaled_condition_number_M",
                            "relinearizations", "log_likelihood_decreases"}) {
      auto it = r.diagnostics.find(key);
      if (it != r.diagnostics.end()) metrics[prefix + key] = it->second;
    }
    // E-steps to reach ‖Θ^k − Θ̂*‖ ≤ 0.01 σ (every component), Θ̂* = this chain's final value.
    auto steps = r.tables.find("iterations");
    if (bound.standard_error.size() == p && steps != r.tables.end() && steps->second.rows() == r.parameter_history.rows()) {
      for (Eigen::Index k = 0; k < r.parameter_history.rows(); ++k) {
        bool close = true;
        for (int i = 0; i < p && close; ++i)
          close = std::abs(r.parameter_history(k, i) - r.parameters(i)) <= 0.01 * bound.standard_error(i);
        if (close) {
          metrics[prefix + "e_steps_to_0.01_sigma"] = steps->second.data(k, 1);
          break;
        }
      }
    }
    // History: iteration, e_steps, Θ..., log-likelihood.
    std::ostringstream csv;
    csv << "iteration,e_steps";
    for (const std::string& name : names) csv << "," << name;
    csv << ",log_likelihood\n";
    for (Eigen::Index k = 0; k < r.parameter_history.rows(); ++k) {
      csv << k << "," << (steps != r.tables.end() && k < steps->second.rows() ? number(steps->second.data(k, 1)) : "nan");
      for (int i = 0; i < p; ++i) csv << "," << number(r.parameter_history(k, i), 12);
      csv << "," << (static_cast<std::size_t>(k) < r.log_likelihood_history.size() ? number(r.log_likelihood_history[static_cast<std::size_t>(k)], 12) : "nan")
          << "\n";
    }
    write_file(context.output_directory / (chain.node + "_history.csv"), csv.str());
    auto observability = r.tables.find("observability");
    if (observability != r.tables.end()) {
      const Table& table = observability->second;
      // The phase names (trajectory segment types) when the data set lists them.
      std::vector<std::string> phase_names;
      if (chain.data != nullptr) {
        auto types = chain.data->attributes.find("trajectory.segment_types");
        if (types != chain.data->attributes.end() && types->second.kind() == Value::Kind::List)
          for (const Value& v : types->second.as_list()) phase_names.push_back(v.as_string());
      }
      const bool named = static_cast<Eigen::Index>(phase_names.size()) == table.rows();
      std::ostringstream o;
      for (std::size_t c = 0; c < table.columns.size(); ++c) o << (c ? "," : "") << table.columns[c];
      o << (named ? ",segment\n" : "\n");
      for (Eigen::Index row = 0; row < table.rows(); ++row) {
        for (Eigen::Index c = 0; c < table.data.cols(); ++c) o << (c ? "," : "") << number(table.data(row, c));
        if (named) o << "," << phase_names[static_cast<std::size_t>(row)];
        o << "\n";
      }
      write_file(context.output_directory / (chain.node + "_observability.csv"), o.str());
    }
  }
  if (!any_learner)
    context.warning(std::string(kPlugin) + ": none of its inputs is a learner chain; the table will be empty");
}

void CalibrationTableSink::summarize(const CampaignSummary& summary, const RunContext& context) {
  // The host hands over this sink's metrics without its node prefix: "<chain>.<what>".
  const std::string own;
  // chain -> parameter names (in metric order is alphabetical; keep the history's order).
  std::vector<std::string> chains, oracles;
  std::map<std::string, std::vector<std::string>> parameters;
  for (const Metrics& run : summary.runs)
    for (const auto& [key, value] : run) {
      if (key.compare(0, own.size(), own) != 0) continue;
      const std::string rest = key.substr(own.size());
      const std::size_t dot = rest.find('.');
      if (dot == std::string::npos) continue;
      const std::string chain = rest.substr(0, dot), what = rest.substr(dot + 1);
      if (what == "oracle" && std::find(oracles.begin(), oracles.end(), chain) == oracles.end()) oracles.push_back(chain);
      if (what.compare(0, 6, "theta.") == 0) {
        if (std::find(chains.begin(), chains.end(), chain) == chains.end()) chains.push_back(chain);
        std::vector<std::string>& names = parameters[chain];
        const std::string name = what.substr(6);
        if (std::find(names.begin(), names.end(), name) == names.end()) names.push_back(name);
      }
    }
  const fs::path folder = context.output_directory;
  std::vector<fs::path> run_folders;
  {
    std::error_code ec;
    if (fs::is_directory(folder / "runs", ec))
      for (const auto& entry : fs::directory_iterator(folder / "runs"))
        if (entry.is_directory()) run_folders.push_back(entry.path());
    std::sort(run_folders.begin(), run_folders.end());
  }
  // Parameter order as the runs' history files give it (metric maps are sorted by name).
  for (const std::string& chain : chains) {
    if (run_folders.empty()) break;
    std::ifstream history(run_folders.front() / (chain + "_history.csv"));
    std::string header;
    std::vector<std::string> ordered;
    if (std::getline(history, header)) {
      std::stringstream cells(header);
      std::string cell;
      while (std::getline(cells, cell, ','))
        if (std::find(parameters[chain].begin(), parameters[chain].end(), cell) != parameters[chain].end())
          ordered.push_back(cell);
    }
    if (ordered.size() == parameters[chain].size()) parameters[chain] = ordered;
  }
  auto series = [&](const std::string& key) {
    std::vector<double> values;
    for (const Metrics& run : summary.runs) {
      auto it = run.find(own + key);
      values.push_back(it == run.end() ? NAN : it->second);
    }
    return values;
  };
  const int N = static_cast<int>(summary.runs.size());

  std::ostringstream md, csv;
  md << "# " << (title_.empty() ? "Calibration results: " + folder.filename().string() : title_) << "\n\n";
  md << N << " runs. Per component: mean and variance of the estimates over the runs, the mean Cramér–Rao "
        "variance σ²_CRLB (at the true Θ, linearised there), their ratio with the 95 % interval of a χ²(N−1)/(N−1) "
        "variable, and the mean error in standard errors z = (mean − truth)/(σ_CRLB/√N). Horizontal MSE = mean "
        "over epochs and runs of e_N² + e_E².\n\n";
  csv << "chain,component,truth,mean,variance,crlb_variance,ratio,ratio_low,ratio_high,z\n";
  std::ostringstream overview;
  overview << "| chain | converged | E-steps / run | E-steps to 0.01 σ | wall s / run | pooled var/CRLB | max |z| | "
              "MSE filtered [m²] | MSE smoothed [m²] |\n|---|---|---|---|---|---|---|---|---|\n";
  const estimation::ConsistencyBand single =
      N > 1 ? estimation::chi_square_average_band(N - 1, N - 1, 0.95) : estimation::ConsistencyBand{NAN, NAN};
  std::string oracle_line;
  for (const std::string& oracle : oracles) {
    const Moments f = moments(series(oracle + ".mse_horizontal_filtered"));
    const Moments s = moments(series(oracle + ".mse_horizontal_smoothed"));
    overview << "| " << oracle << " (Θ known) | – | – | – | – | – | – | " << short_number(f.mean) << " | "
             << short_number(s.mean) << " |\n";
    oracle_line = oracle;
  }
  for (const std::string& chain : chains) {
    const std::vector<std::string>& names = parameters[chain];
    const int p = static_cast<int>(names.size());
    md << "## " << chain << "\n\n| component | truth | mean | variance | σ²_CRLB | var/CRLB | 95 % interval | z |\n"
       << "|---|---|---|---|---|---|---|---|\n";
    double pooled = 0.0, max_z = 0.0;
    int pooled_count = 0;
    for (const std::string& name : names) {
      const Moments estimate = moments(series(chain + ".theta." + name));
      const Moments truth = moments(series(chain + ".truth." + name));
      const std::vector<double> sigma = series(chain + ".crlb_sigma." + name);
      std::vector<double> crlb_variance;
      for (double s : sigma) crlb_variance.push_back(s * s);
      const Moments crlb = moments(crlb_variance);
      const double ratio = estimate.variance / crlb.mean;
      const double z = (estimate.mean - truth.mean) / std::sqrt(crlb.mean / estimate.count);
      if (std::isfinite(ratio)) {
        pooled += ratio;
        ++pooled_count;
      }
      if (std::isfinite(z)) max_z = std::max(max_z, std::abs(z));
      md << "| " << name << " | " << short_number(truth.mean) << " | " << number(estimate.mean, 6) << " | "
         << short_number(estimate.variance) << " | " << short_number(crlb.mean) << " | " << short_number(ratio) << " | "
         << short_number(single.low) << "–" << short_number(single.high) << " | " << short_number(z) << " |\n";
      csv << chain << "," << name << "," << number(truth.mean) << "," << number(estimate.mean) << ","
          << number(estimate.variance) << "," << number(crlb.mean) << "," << number(ratio) << "," << number(single.low)
          << "," << number(single.high) << "," << number(z) << "\n";
    }
    pooled = pooled_count > 0 ? pooled / pooled_count : NAN;
    const estimation::ConsistencyBand pooled_band =
        N > 1 && p > 0 ? estimation::chi_square_average_band(p * (N - 1), p * (N - 1), 0.95)
                       : estimation::ConsistencyBand{NAN, NAN};
    const Moments mse_f = moments(series(chain + ".mse_horizontal_filtered"));
    const Moments mse_s = moments(series(chain + ".mse_horizontal_smoothed"));
    const Moments e_steps = moments(series(chain + ".e_steps"));
    const Moments to_tolerance = moments(series(chain + ".e_steps_to_0.01_sigma"));
    const Moments wall = moments(series(chain + ".wall_time_s"));
    const Moments converged = moments(series(chain + ".converged"));
    const Moments iterations = moments(series(chain + ".iterations"));
    md << "\npooled var/CRLB over the " << p << " components: " << short_number(pooled) << " (95 % interval "
       << short_number(pooled_band.low) << "–" << short_number(pooled_band.high) << "); max |z| " << short_number(max_z)
       << "\n\nhorizontal MSE: filtered " << short_number(mse_f.mean) << " m², smoothed " << short_number(mse_s.mean)
       << " m²";
    if (!oracle_line.empty()) {
      const Moments of = moments(series(oracle_line + ".mse_horizontal_filtered"));
      const Moments os = moments(series(oracle_line + ".mse_horizontal_smoothed"));
      md << " (Θ known, same runs: " << short_number(of.mean) << " / " << short_number(os.mean) << " m²; ratio "
         << short_number(mse_f.mean / of.mean) << " / " << short_number(mse_s.mean / os.mean) << ")";
    }
    md << "\n\niterations " << short_number(iterations.mean) << ", E-steps " << short_number(e_steps.mean)
       << " per run (to 0.01 σ of its own final value: " << short_number(to_tolerance.mean) << "), converged "
       << short_number(converged.mean * converged.count) << "/" << converged.count << ", wall time "
       << short_number(wall.mean) << " s per run\n\n";
    overview << "| " << chain << " | " << short_number(converged.mean * converged.count) << "/" << converged.count << " | "
             << short_number(e_steps.mean) << " | " << short_number(to_tolerance.mean) << " | " << short_number(wall.mean)
             << " | " << short_number(pooled) << " | " << short_number(max_z) << " | " << short_number(mse_f.mean)
             << " | " << short_number(mse_s.mean) << " |\n";
  }
  if (reference_.kind() == Value::Kind::Map) {
    const Value::Map& ref = reference_.as_map();
    auto get = [&](const char* key) -> const Value* {
      for (const auto& [name, value] : ref)
        if (name == key) return &value;
      return nullptr;
    };
    md << "## Published reference: " << (get("label") ? get("label")->as_string() : std::string("reference")) << "\n\n";
    if (get("mean") && get("variance")) {
      const Eigen::VectorXd mean = get("mean")->as_vector(), variance = get("variance")->as_vector();
      md << "| component | mean | variance |\n|---|---|---|\n";
      const std::vector<std::string> names = chains.empty() ? std::vector<std::string>() : parameters[chains.front()];
      for (Eigen::Index i = 0; i < mean.size() && i < variance.size(); ++i)
        md << "| " << (static_cast<std::size_t>(i) < names.size() ? names[static_cast<std::size_t>(i)] : "theta" + std::to_string(i))
           << " | " << short_number(mean(i)) << " | " << short_number(variance(i)) << " |\n";
    }
    if (get("mse_horizontal")) md << "\nhorizontal MSE " << short_number(get("mse_horizontal")->as_real()) << " m²";
    if (get("iterations")) md << ", about " << short_number(get("iterations")->as_real()) << " iterations";
    md << "\n\n";
  }
  md << "## Overview\n\n" << overview.str();
  write_file(folder / "table1.md", md.str());
  write_file(folder / "table1.csv", csv.str());
  if (!figures_) return;

  // Figures from the run figure_run.
  const fs::path run_folder =
      run_folders.empty() ? fs::path()
                          : run_folders[std::min<std::size_t>(run_folders.size() - 1, static_cast<std::size_t>(figure_run_))];
  if (run_folder.empty()) return;
  const std::string relative = fs::relative(run_folder, folder).string() + "/";
  std::vector<std::string> problems;
  for (const std::string& chain : chains) {
    const std::vector<std::string>& names = parameters[chain];
    const int p = static_cast<int>(names.size());
    if (!fs::exists(run_folder / (chain + "_history.csv"))) continue;
    const int columns = p >= 3 ? 3 : p;
    const int rows = (p + columns - 1) / columns;
    std::ostringstream gp;
    gp << "set datafile separator ','\nset termoption noenhanced\nset key off\nset grid\n"
       << "set logscale x\nset autoscale xfix\nset xlabel 'iteration + 1'\n"
       << "set multiplot layout " << rows << "," << columns << " title '" << chain << ": estimates vs iteration ("
       << run_folder.filename().string() << "), dashed = truth'\n";
    for (int i = 0; i < p; ++i) {
      const std::string& name = names[static_cast<std::size_t>(i)];
      const std::vector<double> truth = series(chain + ".truth." + name);
      const std::size_t run = std::min<std::size_t>(truth.size() - 1, static_cast<std::size_t>(figure_run_));
      gp << "set title '" << name << "'\nplot '" << relative << chain << "_history.csv' using ($1+1):" << 3 + i
         << " with lines lw 2";
      if (!truth.empty() && std::isfinite(truth[run])) gp << ", " << number(truth[run], 17) << " with lines dt 2 lc rgb 'black'";
      gp << "\n";
    }
    gp << "unset multiplot\n";
    const std::string problem = draw_gnuplot_figure(folder / (chain + "_estimates.png"), gp.str(), 1200, 350 * rows + 50);
    if (!problem.empty()) problems.push_back(problem);

    if (fs::exists(run_folder / (chain + "_observability.csv"))) {
      std::ostringstream o;
      o << "set datafile separator ','\nset termoption noenhanced\nset key autotitle columnhead outside right\n"
        << "set grid\nset logscale y\nset format y '%.0e'\nset xlabel 'end of phase [s]'\n"
        << "set ylabel 'bound sigma / |theta|'\nset title '" << chain
        << ": Cramer-Rao sigma with the data up to each phase'\nplot ";
      for (int i = 0; i < p; ++i) {
        const std::vector<double> truth = series(chain + ".truth." + names[static_cast<std::size_t>(i)]);
        const std::vector<double> estimate = series(chain + ".theta." + names[static_cast<std::size_t>(i)]);
        const std::size_t run = std::min<std::size_t>(estimate.size() - 1, static_cast<std::size_t>(figure_run_));
        const double value = std::abs(std::isfinite(truth[run]) ? truth[run] : estimate[run]);
        o << (i ? ", " : "") << "'" << relative << chain << "_observability.csv' using 3:($" << 5 + p + i << "/"
          << number(value > 0 ? value : 1.0, 17) << ") with linespoints lw 2 title '" << names[static_cast<std::size_t>(i)] << "'";
      }
      o << "\n";
      const std::string problem2 = draw_gnuplot_figure(folder / (chain + "_observability.png"), o.str(), 1100, 600);
      if (!problem2.empty()) problems.push_back(problem2);
    }
  }
  std::vector<std::string> with_errors = chains;
  for (const std::string& o : oracles) with_errors.push_back(o);
  std::ostringstream h;
  h << "set datafile separator ','\nset termoption noenhanced\nset key outside bottom center horizontal\nset grid\n"
    << "set xlabel 'time [s]'\nset ylabel 'horizontal position error [m]'\nset title 'horizontal error, "
    << run_folder.filename().string() << " (solid: filtered, dashed: smoothed)'\nplot ";
  int plotted = 0;
  for (std::size_t c = 0; c < with_errors.size(); ++c) {
    const std::string file = relative + with_errors[c] + "_horizontal_error.csv";
    if (!fs::exists(folder / file)) continue;
    h << (plotted ? ", " : "") << "'" << file << "' using 1:(sqrt($2**2+$3**2)) with lines lw 1.5 lc " << c + 1
      << " title '" << with_errors[c] << " filtered', '' using 1:(sqrt($4**2+$5**2)) with lines dt 2 lc " << c + 1
      << " title '" << with_errors[c] << " smoothed'";
    ++plotted;
  }
  h << "\n";
  if (plotted > 0) {
    const std::string problem = draw_gnuplot_figure(folder / "horizontal_error.png", h.str(), 1200, 650);
    if (!problem.empty()) problems.push_back(problem);
  }
  if (!problems.empty()) context.warning(std::string(kPlugin) + ": no figure: " + problems.front());
}

}  // namespace estgraph::plugins
