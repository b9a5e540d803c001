#include "consistency_sink.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>

#include "estgraph/error.hpp"
#include "estgraph/estimation/monte_carlo_consistency.hpp"
#include "estgraph/gnuplot_figure.hpp"

namespace estgraph::plugins {

namespace fs = std::filesystem;

namespace {

const std::string kFilePrefix = "consistency_";
const std::string kFileSuffix = ".csv";

std::string number(double x, int digits = 17) {
  if (std::isnan(x)) return "nan";
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.*g", digits, x);
  return buffer;
}

std::string fixed(double x, int decimals) {
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, x);
  return buffer;
}

/// One run's consistency_<node>.csv read back.
struct RunSeries {
  int state_dimension = 0;
  std::vector<double> time, nees, nis;
  std::vector<int> measurements;
};

RunSeries read_run_series(const fs::path& file) {
  std::ifstream in(file);
  if (!in) throw DataError("sink.consistency: cannot read " + file.string());
  RunSeries series;
  std::string line;
  int line_number = 0;
  while (std::getline(in, line)) {
    ++line_number;
    if (line.empty()) continue;
    if (line[0] == '#') {  // "# state_dimension=<n>"
      const auto at = line.find("state_dimension=");
      if (at != std::string::npos) series.state_dimension = std::atoi(line.c_str() + at + 16);
      continue;
    }
    if (line.compare(0, 5, "epoch") == 0) continue;  // header
    std::stringstream cells(line);
    std::string cell;
    std::vector<double> values;
    while (std::getline(cells, cell, ',')) {
      char* end = nullptr;
      const double value = std::strtod(cell.c_str(), &end);
      if (cell.empty() || end != cell.c_str() + cell.size())
        throw DataError(file.string() + ":" + std::to_string(line_number) + ": '" + cell +
                        "' is not a number (column " + std::to_string(values.size() + 1) + ")");
      values.push_back(value);
    }
    if (values.size() != 5)
      throw DataError(file.string() + ":" + std::to_string(line_number) +
                      ": expected 5 columns (epoch, time, nees, nis, m), got " +
                      std::to_string(values.size()));
    series.time.push_back(values[1]);
    series.nees.push_back(values[2]);
    series.nis.push_back(values[3]);
    series.measurements.push_back(static_cast<int>(values[4]));
  }
  if (series.state_dimension < 1)
    throw DataError(file.string() + ": no '# state_dimension=<n>' line");
  return series;
}

std::string inside_word(bool inside) { return inside ? "inside" : "OUTSIDE"; }

}  // namespace

PluginManifest ConsistencySink::manifest() {
  PluginManifest m;
  m.name = "sink.consistency";
  m.kind = PluginKind::Sink;
  m.version = "1.0.0";
  m.description =
      "Monte Carlo consistency tests (Bar-Shalom 2001): time-averaged NEES/NIS against their "
      "chi-square bands, per-epoch N-run NEES band, t-interval of E[NEES]; report, CSV, figure";
  m.parameters
      .choice("estimates", "auto", {"auto", "filtered", "smoothed"},
              "Which estimates the NEES uses: auto = smoothed when the chain has a smoother, "
              "else filtered (the NIS always comes from the filter's innovations)")
      .real("confidence", 0.95, "", "Two-sided confidence of every band and interval", 0.5, 0.9999)
      .boolean("figure", true, "Draw consistency_nees.png with gnuplot when it is on PATH");
  return m;
}

ConsistencySink::ConsistencySink(const Parameters& params)
    : choice_(estimation::estimate_choice(params)),
      confidence_(params.real("confidence")),
      figure_(params.boolean("figure")) {
  if (!(confidence_ > 0.0 && confidence_ < 1.0))
    params.fail("confidence", "must be between 0 and 1 (exclusive)");
}

void ConsistencySink::consume(const std::vector<ChainResult>& inputs, const RunContext& context,
                              Metrics& metrics) {
  for (const ChainResult& chain : inputs) {
    const auto estimates = estimation::select_estimates(chain, choice_);
    if (!estimates) {
      context.warning("sink.consistency: upstream node '" + chain.node + "' (a " +
                      plugin_kind_name(chain.kind) +
                      ") has no estimates to test; connect a filter or smoother");
      continue;
    }
    const estimation::ChainStatistics stats = estimation::compute_chain_statistics(chain, *estimates);
    if (!stats.has_truth) {
      context.warning("sink.consistency: the model of node '" + chain.node +
                      "' does not know the true states; no NEES, nothing to test");
      continue;
    }
    const int T = static_cast<int>(stats.nees.size()) - 1;
    const int n = static_cast<int>(chain.model->state_dimension());
    std::ostringstream csv;
    csv << "# sink.consistency: " << estimates->label << " estimates of node '" << chain.node
        << "', state_dimension=" << n << "\n"
        << "epoch,time,nees,nis,m\n";
    double nees_sum = 0.0, nis_sum = 0.0;
    for (int t = 0; t <= T; ++t) {
      const size_t i = static_cast<size_t>(t);
      const int m = stats.has_innovations ? stats.measurement_count[i] : 0;
      const double nis = m > 0 ? stats.nis[i] : std::numeric_limits<double>::quiet_NaN();
      csv << t << "," << number(stats.time[i]) << "," << number(stats.nees[i]) << ","
          << number(nis) << "," << m << "\n";
      if (t >= 1) {
        nees_sum += stats.nees[i];
        if (m > 0) nis_sum += nis;
      }
    }
    const fs::path file = context.output_directory / (kFilePrefix + chain.node + kFileSuffix);
    std::ofstream out(file, std::ios::trunc);
    out << csv.str();
    if (!out) throw Error("sink.consistency: cannot write " + file.string());
    if (T >= 1) {
      metrics[chain.node + ".time_averaged_nees"] = nees_sum / T;
      if (stats.has_innovations) metrics[chain.node + ".time_averaged_nis"] = nis_sum / T;
    }
  }
}

void ConsistencySink::summarize(const CampaignSummary& summary, const RunContext& context) {
  const fs::path root = context.output_directory;
  std::error_code ec;
  if (fs::is_directory(root / "runs", ec)) summarize_folder(root, "", context);
  // A sweep: one folder per point, in the order of the points.
  std::vector<fs::path> points;
  for (const auto& entry : fs::directory_iterator(root, ec))
    if (entry.is_directory() && entry.path().filename().string().rfind("sweep-", 0) == 0 &&
        fs::is_directory(entry.path() / "runs"))
      points.push_back(entry.path());
  std::sort(points.begin(), points.end());
  std::vector<std::string> labels;
  for (const std::string& label : summary.labels)
    if (labels.empty() || labels.back() != label) labels.push_back(label);
  for (size_t p = 0; p < points.size(); ++p)
    summarize_folder(points[p], p < labels.size() ? labels[p] : points[p].filename().string(),
                     context);
}

void ConsistencySink::summarize_folder(const fs::path& folder, const std::string& label,
                                       const RunContext& context) const {
  // node -> run series, runs in folder order (run-0000, run-0001, ...).
  std::vector<fs::path> runs;
  for (const auto& entry : fs::directory_iterator(folder / "runs"))
    if (entry.is_directory()) runs.push_back(entry.path());
  std::sort(runs.begin(), runs.end());
  std::map<std::string, std::vector<RunSeries>> series;
  for (const fs::path& run : runs)
    for (const auto& entry : fs::directory_iterator(run)) {
      const std::string name = entry.path().filename().string();
      if (name.size() > kFilePrefix.size() + kFileSuffix.size() &&
          name.compare(0, kFilePrefix.size(), kFilePrefix) == 0 &&
          name.compare(name.size() - kFileSuffix.size(), kFileSuffix.size(), kFileSuffix) == 0)
        series[name.substr(kFilePrefix.size(), name.size() - kFilePrefix.size() - kFileSuffix.size())]
            .push_back(read_run_series(entry.path()));
    }
  if (series.empty()) return;

  const std::string where = label.empty() ? std::string() : " (" + label + ")";
  const std::string percent = fixed(100.0 * confidence_, 1) + " %";
  std::ostringstream report, table;
  table << "node,runs,epochs,state_dimension,time_averaged_nees,nees_low,nees_high,nees_inside,"
           "time_averaged_nis,nis_low,nis_high,nis_inside,epochs_inside,epoch_count,"
           "run_mean_interval,spread_factor\n";
  // The figure shows every node whose per-epoch band is the first plotted node's: same T,
  // N and n (the band depends on N and n only).
  std::vector<std::string> figure_nodes;
  std::vector<std::vector<double>> epoch_averages;
  std::vector<double> epoch_times;
  estimation::ConsistencyBand epoch_band;
  int common_T = 0, figure_runs = 0, figure_dimension = 0;

  for (const auto& [node, run_series] : series) {
    estimation::MonteCarloConsistency tests(confidence_);
    for (const RunSeries& run : run_series)
      tests.add_run(run.nees, run.nis, run.measurements, run.state_dimension);
    const int N = tests.runs(), n = tests.state_dimension();
    const double nees = tests.time_averaged_nees();
    const auto nees_band = tests.time_averaged_nees_band();
    const bool has_nis = tests.measurements() > 0;
    const double nis = tests.time_averaged_nis();
    const auto nis_band = has_nis ? tests.time_averaged_nis_band() : estimation::ConsistencyBand{};
    const double interval = tests.run_mean_interval();
    const double spread = tests.spread_factor();
    const int T = tests.epoch_count();

    report << "node '" << node << "'" << where << ": " << N << " run" << (N == 1 ? "" : "s")
           << ", " << tests.epochs() << " epochs in all, state dimension n = " << n << ", "
           << percent << " two-sided bands\n";
    report << "  time-averaged NEES " << fixed(nees, 4) << "  band [" << fixed(nees_band.low, 4)
           << ", " << fixed(nees_band.high, 4) << "]  " << inside_word(nees_band.contains(nees))
           << "  (the band treats NEES as independent in time; observed spread factor "
           << (std::isnan(spread) ? std::string("n/a") : fixed(spread, 2)) << ")\n";
    if (has_nis)
      report << "  time-averaged NIS  " << fixed(nis, 4) << "  band [" << fixed(nis_band.low, 4)
             << ", " << fixed(nis_band.high, 4) << "]  " << inside_word(nis_band.contains(nis))
             << "  (mean m_t = " << fixed(tests.measurements() / tests.epochs(), 3) << ")\n";
    if (T > 0) {
      const auto band = tests.epoch_average_nees_band();
      report << "  per-epoch " << N << "-run average NEES inside [" << fixed(band.low, 3) << ", "
             << fixed(band.high, 3) << "]: " << tests.epochs_inside() << " of " << T
             << " epochs (" << percent << " expected)\n";
    }
    if (N >= 2)
      report << "  E[NEES] from the run means: " << fixed(nees, 4) << " +- " << fixed(interval, 4)
             << " (t interval), " << (std::abs(nees - n) <= interval ? "contains" : "EXCLUDES")
             << " n = " << n << "\n";
    report << "\n";

    table << node << "," << N << "," << tests.epochs() << "," << n << "," << number(nees) << ","
          << number(nees_band.low) << "," << number(nees_band.high) << ","
          << nees_band.contains(nees) << "," << number(has_nis ? nis : std::nan("")) << ","
          << number(has_nis ? nis_band.low : std::nan("")) << ","
          << number(has_nis ? nis_band.high : std::nan("")) << ","
          << (has_nis ? nis_band.contains(nis) : 0) << "," << tests.epochs_inside() << "," << T
          << "," << number(interval) << "," << number(spread) << "\n";

    if (!nees_band.contains(nees))
      context.warning("estimates of '" + node + "'" + where + ": time-averaged NEES " +
                      fixed(nees, 4) + " outside its " + percent + " band [" +
                      fixed(nees_band.low, 4) + ", " + fixed(nees_band.high, 4) +
                      "] (spread factor " + fixed(spread, 2) + "; see consistency.txt)");
    if (has_nis && !nis_band.contains(nis))
      context.warning("estimates of '" + node + "'" + where + ": time-averaged NIS " +
                      fixed(nis, 4) + " outside its " + percent + " band [" +
                      fixed(nis_band.low, 4) + ", " + fixed(nis_band.high, 4) + "]");

    if (T > 0 && (figure_nodes.empty() ||
                  (T == common_T && N == figure_runs && n == figure_dimension))) {
      common_T = T;
      figure_runs = N;
      figure_dimension = n;
      epoch_band = tests.epoch_average_nees_band();
      figure_nodes.push_back(node);
      epoch_averages.push_back(tests.epoch_average_nees());
      epoch_times = run_series.front().time;
    }
  }

  const auto write = [](const fs::path& path, const std::string& text) {
    std::ofstream out(path, std::ios::trunc);
    out << text;
    if (!out) throw Error("sink.consistency: cannot write " + path.string());
  };
  write(folder / "consistency.txt", report.str());
  write(folder / "consistency.csv", table.str());
  if (figure_nodes.empty()) return;

  std::ostringstream epochs;
  epochs << "epoch,time";
  for (const std::string& node : figure_nodes) epochs << "," << node << ".average_nees";
  epochs << ",band_low,band_high\n";
  for (int t = 1; t <= common_T; ++t) {
    epochs << t << "," << number(epoch_times[static_cast<size_t>(t)]);
    for (const auto& average : epoch_averages) epochs << "," << number(average[static_cast<size_t>(t)]);
    epochs << "," << number(epoch_band.low) << "," << number(epoch_band.high) << "\n";
  }
  write(folder / "consistency_epochs.csv", epochs.str());
  if (!figure_) return;

  const size_t columns = figure_nodes.size();
  std::ostringstream gp;
  gp << "set datafile separator ','\n"
     << "set termoption noenhanced\n"
     << "set key autotitle columnhead outside bottom center horizontal\n"
     << "set grid\nset autoscale xfix\n"
     << "set xlabel 'time [s]'\nset ylabel 'NEES'\n"
     << "set title '" << figure_runs << "-run average NEES per epoch" << where << " and its " << percent
     << " band'\n"
     << "plot for [c=3:" << 2 + columns << "] 'consistency_epochs.csv' using 2:c with lines lw 1.5, "
     << "'' using 2:" << 3 + columns << " with lines dt 2 lc rgb 'black' title 'band', "
     << "'' using 2:" << 4 + columns << " with lines dt 2 lc rgb 'black' notitle, "
     << figure_dimension << " with lines lc rgb 'gray' title 'n = " << figure_dimension << "'\n";
  const std::string problem = draw_gnuplot_figure(folder / "consistency_nees.png", gp.str(), 1000, 600);
  if (!problem.empty()) context.warning("sink.consistency: " + problem);
}

}  // namespace estgraph::plugins
