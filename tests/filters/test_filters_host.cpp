// The filter configs run THROUGH THE HOST (framework::run_experiment, plugins loaded from the
// build tree):
//  - configs/examples/range_bearing_ukf.yaml, 100 Monte Carlo runs: the UKF's time-averaged
//    NEES and NIS against their two-sided 95 % chi-square bands;
//  - the same file with the one word filter.ukf changed to filter.ekf (no rebuild) runs the EKF;
//  - configs/examples/nonstationary_growth.yaml runs.
#include <gtest/gtest.h>

#include <sys/inotify.h>
#include <unistd.h>

#include <Eigen/Cholesky>
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <regex>
#include <set>
#include <sstream>

#include "estgraph/framework/experiment_runner.hpp"
#include "estgraph/sink.hpp"
#include "consistency_statistics.hpp"

namespace {

const estgraph::ChainResult* find_node(const std::vector<estgraph::ChainResult>& nodes,
                                       const std::string& name) {
  for (const auto& node : nodes)
    if (node.node == name) return &node;
  return nullptr;
}

std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

std::filesystem::path config(const std::string& name) {
  return std::filesystem::path(ESTGRAPH_CONFIG_DIR) / "examples" / name;
}

std::filesystem::path scratch(const std::string& name) {
  const auto path = std::filesystem::temp_directory_path() / ("estgraph_test_filters_" + name);
  std::filesystem::remove_all(path);
  return path;
}

/// Quiet, two threads, plugins from the build tree, results in a fresh scratch folder;
/// runs = 0 keeps the graph's own count.
estgraph::framework::RunOptions host_options(const std::string& name, int runs = 0) {
  estgraph::framework::RunOptions options;
  options.output_directory = scratch(name);
  if (runs > 0) options.runs = runs;
  options.threads = 2;
  options.quiet = true;
  options.plugin_paths = {ESTGRAPH_BUILD_PLUGIN_DIR};
  return options;
}

}  // namespace

TEST(FiltersThroughTheHost, RangeBearingUkfNeesAndNisInsideTheirChiSquareBands) {
  auto options = host_options("range_bearing");
  filter_test::ConsistencyStatistics ukf;
  options.on_run = [&](int, const std::vector<estgraph::ChainResult>& nodes) {
    const estgraph::ChainResult* filter = find_node(nodes, "filter");
    ASSERT_NE(filter, nullptr);
    ASSERT_NE(filter->filter, nullptr);
    ASSERT_NE(filter->model->true_states(), nullptr);
    ukf.add(*filter->filter, *filter->model->true_states());
  };
  const auto result = estgraph::framework::run_experiment(config("range_bearing_ukf.yaml"), options);
  ASSERT_EQ(result.runs_completed, 100);
  ASSERT_EQ(ukf.runs, 100);
  ukf.print("filter.ukf on configs/examples/range_bearing_ukf.yaml (through the host)");
  // The criterion: time-averaged NIS and NEES inside their two-sided 95 % chi-square
  // bands. The NIS band is exact for a consistent filter (white innovations); the NEES band
  // treats the 100 x 100 values as independent, which the config's scenario is chosen to
  // approximate (spread factor 1.18 measured over 4000 runs, so a consistent filter lands
  // inside in about 90 % of campaigns; see consistency_statistics.hpp and docs/filters.md).
  EXPECT_GE(ukf.nis(), ukf.nis_low());
  EXPECT_LE(ukf.nis(), ukf.nis_high());
  EXPECT_GE(ukf.nees(), ukf.nees_low());
  EXPECT_LE(ukf.nees(), ukf.nees_high());
  // Two NEES tests that need no independence in time.
  EXPECT_GE(ukf.epochs_inside(), 88);  // 95 % nominal; P(< 88 of 100 | consistent) < 1 %
  EXPECT_LE(std::abs(ukf.nees() - ukf.n), ukf.run_interval());

  // The config's sink.consistency reports the same tests from its own NEES/NIS computation.
  const std::string table = read_text(options.output_directory / "consistency.csv");
  std::stringstream lines(table);
  std::string header, row;
  std::getline(lines, header);
  bool found = false;
  while (std::getline(lines, row)) {
    std::vector<std::string> cells;
    std::stringstream split(row);
    for (std::string cell; std::getline(split, cell, ',');) cells.push_back(cell);
    ASSERT_EQ(cells.size(), 16u) << row;
    if (cells[0] != "filter") continue;
    found = true;
    EXPECT_EQ(cells[1], "100");
    EXPECT_NEAR(std::stod(cells[4]), ukf.nees(), 1e-12 * ukf.nees());
    EXPECT_NEAR(std::stod(cells[5]), ukf.nees_low(), 1e-12);
    EXPECT_NEAR(std::stod(cells[6]), ukf.nees_high(), 1e-12);
    EXPECT_EQ(cells[7], "1");
    EXPECT_NEAR(std::stod(cells[8]), ukf.nis(), 1e-12 * ukf.nis());
    EXPECT_EQ(cells[11], "1");
    EXPECT_EQ(std::stoi(cells[12]), ukf.epochs_inside());
  }
  EXPECT_TRUE(found) << table;
  const std::string report = read_text(options.output_directory / "consistency.txt");
  EXPECT_NE(report.find("node 'filter': 100 runs"), std::string::npos) << report;
  EXPECT_NE(report.find("node 'smoother': 100 runs"), std::string::npos) << report;
  EXPECT_TRUE(std::filesystem::exists(options.output_directory / "consistency_epochs.csv"));
  if (std::system("command -v gnuplot > /dev/null 2>&1") == 0)
    EXPECT_GT(std::filesystem::file_size(options.output_directory / "consistency_nees.png"), 1000u);
}

TEST(FiltersThroughTheHost, ConsistencySinkWarnsWhenABandIsMissed) {
  // The same graph with the estimator's measurement noise 30 % too small: the UKF becomes
  // overconfident, both time-averaged statistics leave their bands, and the host collects
  // the sink's warnings (it prints them; the numbers are in consistency.txt).
  auto options = host_options("overconfident", 40);
  options.sets = {"model.range_sigma=0.7", "model.bearing_sigma=0.0007"};
  const auto result = estgraph::framework::run_experiment(config("range_bearing_ukf.yaml"), options);
  ASSERT_EQ(result.runs_completed, 40);
  int nees_warnings = 0, nis_warnings = 0;
  for (const std::string& warning : result.warnings) {
    nees_warnings += warning.find("time-averaged NEES") != std::string::npos;
    nis_warnings += warning.find("time-averaged NIS") != std::string::npos;
  }
  EXPECT_EQ(nees_warnings, 2);  // filter and smoother
  EXPECT_EQ(nis_warnings, 2);
  const std::string report = read_text(options.output_directory / "consistency.txt");
  EXPECT_NE(report.find("OUTSIDE"), std::string::npos) << report;
}

TEST(FiltersThroughTheHost, ConsistencySinkReportsEverySweepPoint) {
  // A sweep of the estimator's range sigma (truth: 1 m): the tests run per sweep point, in
  // each sweep-NN folder, and only the mis-tuned point warns.
  std::string graph = read_text(config("range_bearing_ukf.yaml"));
  const auto at = graph.find("  threads: 0");
  ASSERT_NE(at, std::string::npos);
  graph.insert(at, "  sweep: { parameter: model.range_sigma, values: [1.0, 0.5] }\n");
  const auto folder = scratch("sweep_graph");
  std::filesystem::create_directories(folder);
  std::ofstream(folder / "range_bearing_sweep.yaml") << graph;

  auto options = host_options("sweep", 30);
  const auto result = estgraph::framework::run_experiment(folder / "range_bearing_sweep.yaml", options);
  ASSERT_EQ(result.runs_completed, 60);
  for (const char* point : {"sweep-00", "sweep-01"}) {
    const auto report = options.output_directory / point / "consistency.txt";
    ASSERT_TRUE(std::filesystem::exists(report)) << report;
    EXPECT_NE(read_text(report).find("node 'filter'"), std::string::npos);
  }
  EXPECT_EQ(read_text(options.output_directory / "sweep-00" / "consistency.txt").find("OUTSIDE"),
            std::string::npos);
  EXPECT_NE(read_text(options.output_directory / "sweep-01" / "consistency.txt").find("OUTSIDE"),
            std::string::npos);
  int warnings = 0;
  for (const std::string& warning : result.warnings)
    if (warning.find("time-averaged") != std::string::npos) {
      ++warnings;
      EXPECT_NE(warning.find("0.5"), std::string::npos) << warning;  // names the sweep point
    }
  EXPECT_GE(warnings, 2);
}

TEST(FiltersThroughTheHost, ConsistencySinkWithoutTruthWarnsAndWritesNothing) {
  // Measurements from a CSV file without truth columns: no NEES, so nothing to test.
  std::string graph = read_text(config("range_bearing_csv.yaml"));
  ASSERT_NE(graph.find("truth_columns"), std::string::npos);
  graph = std::regex_replace(graph, std::regex("\\n *truth_columns:[^\\n]*"), "");
  graph = std::regex_replace(graph, std::regex("plugin: sink.summary_metrics"), "plugin: sink.consistency");
  graph = std::regex_replace(graph, std::regex("path: data/"),
                             "path: " + (config("data") / "").string());
  const auto folder = scratch("no_truth_graph");
  std::filesystem::create_directories(folder);
  const auto copy = folder / "range_bearing_csv_no_truth.yaml";
  std::ofstream(copy) << graph;
  auto options = host_options("no_truth", 1);
  const auto result = estgraph::framework::run_experiment(copy, options);
  bool warned = false;
  for (const std::string& warning : result.warnings)
    warned |= warning.find("does not know the true states") != std::string::npos;
  EXPECT_TRUE(warned);
  EXPECT_FALSE(std::filesystem::exists(options.output_directory / "consistency.txt"));
}

TEST(FiltersThroughTheHost, SwitchingUkfToEkfIsAOneWordEditWithoutRebuild) {
  const std::string original = read_text(config("range_bearing_ukf.yaml"));
  ASSERT_NE(original.find("plugin: filter.ukf"), std::string::npos);
  std::string edited = original;
  edited.replace(edited.find("filter.ukf }"), std::string("filter.ukf").size(), "filter.ekf");
  // Exactly one word differs ("filter.ukf" -> "filter.ekf": one character of one token).
  ASSERT_EQ(edited.size(), original.size());
  int differing = 0;
  for (size_t i = 0; i < original.size(); ++i) differing += original[i] != edited[i];
  ASSERT_EQ(differing, 1);

  const auto folder = scratch("switch");
  std::filesystem::create_directories(folder);
  const auto edited_path = folder / "range_bearing_ekf.yaml";
  std::ofstream(edited_path) << edited;

  const auto run = [&](const std::filesystem::path& graph, const std::string& out,
                       std::vector<double>& likelihoods, std::vector<double>& first_mean) {
    auto options = host_options(out, 4);
    likelihoods.assign(4, 0.0);
    first_mean.assign(4, 0.0);
    options.on_run = [&](int r, const std::vector<estgraph::ChainResult>& nodes) {
      const auto* smoother = find_node(nodes, "smoother");
      ASSERT_NE(smoother, nullptr);
      ASSERT_NE(smoother->smoother, nullptr);
      likelihoods[static_cast<size_t>(r)] = smoother->filter->log_likelihood;
      first_mean[static_cast<size_t>(r)] = smoother->smoother->smoothed_mean[0](0);
    };
    const auto result = estgraph::framework::run_experiment(graph, options);
    EXPECT_EQ(result.runs_completed, 4);
    return read_text(options.output_directory / "resolved.yaml");
  };
  std::vector<double> ukf_likelihood, ukf_mean, ekf_likelihood, ekf_mean;
  const std::string ukf_resolved = run(config("range_bearing_ukf.yaml"), "switch_ukf", ukf_likelihood, ukf_mean);
  const std::string ekf_resolved = run(edited_path, "switch_ekf", ekf_likelihood, ekf_mean);
  EXPECT_NE(ukf_resolved.find("filter_ukf"), std::string::npos);
  EXPECT_NE(ekf_resolved.find("filter_ekf"), std::string::npos);
  EXPECT_EQ(ekf_resolved.find("filter_ukf"), std::string::npos);
  for (int r = 0; r < 4; ++r) {
    // Same data (same seeds), a different filter: close but not the same numbers.
    EXPECT_NE(ukf_likelihood[r], ekf_likelihood[r]) << r;
    EXPECT_NEAR(ukf_likelihood[r], ekf_likelihood[r], 0.05 * std::abs(ukf_likelihood[r]) + 1.0) << r;
    EXPECT_NEAR(ukf_mean[r], ekf_mean[r], 5.0) << r;
  }
}

TEST(FiltersThroughTheHost, NonstationaryGrowthExampleRuns) {
  auto options = host_options("nonstationary_growth", 10);
  int calls = 0;
  double squared_error = 0.0;
  int samples = 0;
  options.on_run = [&](int, const std::vector<estgraph::ChainResult>& nodes) {
    const auto* filter = find_node(nodes, "filter");
    ASSERT_NE(filter, nullptr);
    const Eigen::MatrixXd truth = *filter->model->true_states();
    for (int t = 1; t <= filter->filter->epoch_count(); ++t) {
      ASSERT_TRUE(filter->filter->filtered_mean[t].allFinite());
      squared_error += std::pow(filter->filter->filtered_mean[t](0) - truth(0, t), 2);
      ++samples;
    }
    EXPECT_TRUE(std::isfinite(filter->filter->log_likelihood));
    ++calls;
  };
  const auto result = estgraph::framework::run_experiment(config("nonstationary_growth.yaml"), options);
  EXPECT_EQ(calls, 10);
  EXPECT_EQ(result.runs_completed, 10);
  std::printf("[nonstationary growth] filter.ukf RMSE over 10 runs x 100 epochs: %.2f\n",
              std::sqrt(squared_error / samples));
  EXPECT_TRUE(std::filesystem::exists(options.output_directory / "runs" / "run-0000" /
                                      "filter_estimates.csv"));
}

TEST(FiltersThroughTheHost, CsvMeasurementsGraphWritesEstimatesWithNeesAndNis) {
  // configs/examples/range_bearing_csv.yaml: source.csv_measurements (empty cells = missing
  // measurements) -> model.range_bearing -> filter.ukf -> smoother.urts -> sink.estimates_csv.
  estgraph::framework::RunOptions options;
  options.output_directory = scratch("range_bearing_csv");
  options.quiet = true;
  options.plugin_paths = {ESTGRAPH_BUILD_PLUGIN_DIR};
  std::vector<double> nees, nis;
  std::vector<int> measurements;
  std::vector<Eigen::VectorXd> sigma;
  options.on_run = [&](int, const std::vector<estgraph::ChainResult>& nodes) {
    const auto* filter = find_node(nodes, "filter");
    ASSERT_NE(filter, nullptr);
    const estgraph::FilterResult& r = *filter->filter;
    ASSERT_EQ(r.epoch_count(), 120);
    const Eigen::MatrixXd truth = *filter->model->true_states();
    for (int t = 0; t <= 120; ++t) {
      const Eigen::VectorXd e = r.filtered_mean[t] - truth.col(t);
      nees.push_back(e.dot(r.filtered_covariance[t].llt().solve(e)));
      measurements.push_back(static_cast<int>(r.innovation[t].size()));
      nis.push_back(measurements.back() == 0
                        ? std::nan("")
                        : r.innovation[t].dot(r.innovation_covariance[t].llt().solve(r.innovation[t])));
      sigma.push_back(r.filtered_covariance[t].diagonal().cwiseSqrt());
    }
  };
  const auto result = estgraph::framework::run_experiment(config("range_bearing_csv.yaml"), options);
  ASSERT_EQ(result.runs_completed, 1);
  ASSERT_EQ(nees.size(), 121u);
  int empty = 0, single = 0;
  for (int t = 1; t <= 120; ++t) {
    empty += measurements[t] == 0;
    single += measurements[t] == 1;
  }
  EXPECT_EQ(empty, 12);   // every 10th epoch of the file has no measurement
  EXPECT_EQ(single, 24);  // and two in ten only one

  // The sink's file: one row per epoch with means, sigmas, truth, NEES, m_t and NIS.
  std::ifstream in(options.output_directory / "runs" / "run-0000" / "filter_estimates.csv");
  ASSERT_TRUE(in.good());
  std::string header;
  std::getline(in, header);
  std::vector<std::string> columns;
  std::stringstream split(header);
  for (std::string cell; std::getline(split, cell, ',');) columns.push_back(cell);
  const auto index = [&](const std::string& name) {
    const auto it = std::find(columns.begin(), columns.end(), name);
    return it == columns.end() ? -1 : static_cast<int>(it - columns.begin());
  };
  ASSERT_GE(index("nees"), 0) << header;
  ASSERT_GE(index("nis"), 0) << header;
  ASSERT_GE(index("sigma_v_y[m/s]"), 0) << header;
  ASSERT_GE(index("measurements"), 0) << header;
  int rows = 0;
  for (std::string line; std::getline(in, line); ++rows) {
    std::vector<std::string> cells;
    std::stringstream fields(line);
    for (std::string cell; std::getline(fields, cell, ',');) cells.push_back(cell);
    ASSERT_EQ(cells.size(), columns.size());
    EXPECT_NEAR(std::stod(cells[index("nees")]), nees[rows], 1e-9 * nees[rows]) << rows;
    EXPECT_EQ(std::stoi(cells[index("measurements")]), measurements[rows]) << rows;
    if (measurements[rows] == 0) EXPECT_EQ(cells[index("nis")], "nan") << rows;
    else EXPECT_NEAR(std::stod(cells[index("nis")]), nis[rows], 1e-9 * nis[rows]) << rows;
    EXPECT_NEAR(std::stod(cells[index("sigma_v_y[m/s]")]), sigma[rows](3), 1e-12 * sigma[rows](3));
  }
  EXPECT_EQ(rows, 121);
}

TEST(FiltersThroughTheHost, AFileSourceIsReadOncePerCampaignAndItsDataSetSharedByTheRuns) {
  // range_bearing_csv.yaml as a 6-run campaign on 2 threads, on a copy of its data file that
  // nothing else opens.
  const auto folder = scratch("read_once");
  std::filesystem::create_directories(folder);
  const auto data = folder / "track.csv";
  std::filesystem::copy_file(config("data/range_bearing_track.csv"), data);
  std::string text = read_text(config("range_bearing_csv.yaml"));
  const auto replace = [&](const std::string& from, const std::string& to) {
    const std::size_t at = text.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
  };
  replace("mode: single", "mode: monte_carlo\n  runs: 6");
  replace("path: data/range_bearing_track.csv", "path: track.csv");
  const auto graph = folder / "graph.yaml";
  std::ofstream(graph) << text;
  // The kernel counts the opens of the data file (inotify), independently of the host. Closes
  // are watched too: inotify merges an event into an identical unread one before it.
  const int watch = ::inotify_init1(IN_NONBLOCK);
  ASSERT_GE(watch, 0);
  ASSERT_GE(::inotify_add_watch(watch, data.c_str(), IN_OPEN | IN_CLOSE_NOWRITE), 0);
  auto options = host_options("read_once_results");
  std::mutex mutex;
  std::set<const estgraph::DataSet*> data_sets;
  std::vector<double> log_likelihoods;
  options.on_run = [&](int, const std::vector<estgraph::ChainResult>& nodes) {
    std::lock_guard<std::mutex> lock(mutex);
    data_sets.insert(find_node(nodes, "data")->data);
    log_likelihoods.push_back(find_node(nodes, "filter")->filter->log_likelihood);
  };
  const auto result = estgraph::framework::run_experiment(graph, options);
  ASSERT_EQ(result.runs_completed, 6);
  int opens = 0;
  alignas(struct inotify_event) char events[4096];
  for (ssize_t got; (got = ::read(watch, events, sizeof events)) > 0;)
    for (char* p = events; p < events + got; p += sizeof(struct inotify_event) + reinterpret_cast<struct inotify_event*>(p)->len)
      opens += (reinterpret_cast<struct inotify_event*>(p)->mask & IN_OPEN) != 0;
  ::close(watch);
  // Validation opens it twice (is it readable, input_file_check.hpp; its header names the
  // columns, check_inputs), the first run reads it whole; the other five share that data set
  // (a read per run made 2 + 6).
  EXPECT_EQ(opens, 3);
  EXPECT_EQ(data_sets.size(), 1u);
  ASSERT_EQ(log_likelihoods.size(), 6u);
  for (double l : log_likelihoods) EXPECT_EQ(l, log_likelihoods.front());
}
