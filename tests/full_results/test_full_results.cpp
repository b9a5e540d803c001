// sink.full_results through the host and driven directly:
//  - a 3-run Monte Carlo campaign on 2 threads (UKF + URTS on simulated range-bearing data)
//    writes both formats; the CSV columns, the HDF5 datasets and the FilterResult /
//    SmootherResult the host handed to the sink (copied in on_run) agree bit for bit, the
//    HDF5 file read back with the C API alone;
//  - a CSV data set with missing measurements: padded innovations, ids, `include` limits;
//  - bad inputs: one clear message each.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "../../plugins/sink/full_results/full_results_sink.hpp"
#include "../support/exception_message.hpp"
#include "estgraph/error.hpp"
#include "estgraph/framework/experiment_runner.hpp"
#include "estgraph/framework/results_folder.hpp"
#include "hdf5_reader.hpp"

namespace fs = std::filesystem;
using full_results_test::Hdf5File;

namespace {

fs::path scratch(const std::string& name) {
  const fs::path path = fs::temp_directory_path() / ("estgraph_test_full_results_" + name);
  fs::remove_all(path);
  fs::create_directories(path);
  return path;
}

void write_file(const fs::path& path, const std::string& text) {
  std::ofstream(path) << text;
}

struct Csv {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  int column(const std::string& name) const {
    for (std::size_t i = 0; i < header.size(); ++i)
      if (header[i] == name) return static_cast<int>(i);
    ADD_FAILURE() << "no column " << name;
    return -1;
  }
  /// The number in a cell (exact: the sink writes shortest round-trip decimals).
  double number(int row, const std::string& name) const {
    const std::string& cell = rows[static_cast<std::size_t>(row)][static_cast<std::size_t>(column(name))];
    EXPECT_FALSE(cell.empty()) << name << " row " << row;
    return std::strtod(cell.c_str(), nullptr);
  }
  bool empty(int row, const std::string& name) const {
    return rows[static_cast<std::size_t>(row)][static_cast<std::size_t>(column(name))].empty();
  }
};

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, ',')) cells.push_back(cell);
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}

Csv read_csv(const fs::path& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in.good()) << path;
  Csv csv;
  std::string line;
  std::getline(in, line);
  csv.header = split(line);
  while (std::getline(in, line)) {
    csv.rows.push_back(split(line));
    EXPECT_EQ(csv.rows.back().size(), csv.header.size()) << path << " row " << csv.rows.size();
  }
  return csv;
}

/// What the host gave the sink in one run (on_run is called while the results still live).
struct RunCopy {
  estgraph::FilterResult filter;
  estgraph::SmootherResult smoother;
  Eigen::MatrixXd truth;
  std::vector<std::vector<int>> ids;  // per epoch 1..T at index 0..T-1
};

const estgraph::ChainResult* find_chain(const std::vector<estgraph::ChainResult>& chains, const std::string& node) {
  for (const auto& c : chains)
    if (c.node == node) return &c;
  return nullptr;
}

estgraph::framework::RunOptions options_for(const fs::path& out, std::map<int, RunCopy>& copies) {
  estgraph::framework::RunOptions options;
  options.output_directory = out;
  options.quiet = true;
  options.plugin_paths = {ESTGRAPH_BUILD_PLUGIN_DIR};
  options.on_run = [&copies](int run, const std::vector<estgraph::ChainResult>& chains) {
    const estgraph::ChainResult* c = find_chain(chains, "smoother");
    if (c == nullptr) c = find_chain(chains, "filter");
    ASSERT_NE(c, nullptr);
    RunCopy& copy = copies[run];
    copy.filter = *c->filter;
    if (c->smoother) copy.smoother = *c->smoother;
    if (auto truth = c->model->true_states()) copy.truth = *truth;
    for (const auto& epoch : c->data->epochs) copy.ids.push_back(epoch.ids);
  };
  return options;
}

const std::vector<std::string> kStates = {"p_x[m]", "p_y[m]", "v_x[m/s]", "v_y[m/s]"};

std::vector<std::string> expected_header(int n, int m, bool ids, bool states) {
  std::vector<std::string> h = {"epoch", "time[s]"};
  auto vector = [&](const std::string& prefix) {
    for (const auto& s : kStates) h.push_back(prefix + "." + s);
  };
  auto upper = [&](const std::string& prefix, int size) {
    for (int i = 0; i < size; ++i)
      for (int j = i; j < size; ++j) h.push_back(prefix + "." + std::to_string(i) + "." + std::to_string(j));
  };
  auto full = [&](const std::string& prefix) {
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) h.push_back(prefix + "." + std::to_string(i) + "." + std::to_string(j));
  };
  if (states) {
    vector("x_filtered"), upper("P_filtered", n);
    vector("x_predicted"), upper("P_predicted", n);
    full("C_predicted");
    vector("x_smoothed"), upper("P_smoothed", n);
    full("P_lag_one");
  }
  h.push_back("m");
  if (ids)
    for (int k = 0; k < m; ++k) h.push_back("id." + std::to_string(k));
  for (int k = 0; k < m; ++k) h.push_back("innovation." + std::to_string(k));
  upper("S", m);
  h.push_back("log_likelihood");
  if (states) vector("x_true");
  return h;
}

/// Every entry of a (T+1) x n x n dataset against the per-epoch matrices, and the CSV cells
/// (upper triangle or all entries) against both. Entries before `first` are NaN / empty.
void expect_matrices(const Hdf5File& h5, const std::string& dataset, const Csv& csv, const std::string& column,
                     const estgraph::EpochMatrices& memory, bool upper_only, int first = 0) {
  const auto a = h5.reals(dataset);
  const std::size_t epochs = memory.size();
  const std::size_t n = static_cast<std::size_t>(memory[epochs - 1].rows());
  ASSERT_EQ(a.dims, (std::vector<hsize_t>{epochs, n, n})) << dataset;
  for (std::size_t t = 0; t < epochs; ++t)
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = 0; j < n; ++j) {
        const double stored = a.values[(t * n + i) * n + j];
        const std::string name = column + "." + std::to_string(i) + "." + std::to_string(j);
        if (static_cast<int>(t) < first) {
          EXPECT_TRUE(std::isnan(stored)) << dataset << " t=" << t;
          if (!upper_only || j >= i) { EXPECT_TRUE(csv.empty(static_cast<int>(t), name)) << name; }
          continue;
        }
        const double expected = memory[t](static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j));
        EXPECT_EQ(stored, expected) << dataset << " t=" << t << " (" << i << "," << j << ")";
        if (!upper_only || j >= i) { EXPECT_EQ(csv.number(static_cast<int>(t), name), stored) << name << " t=" << t; }
      }
}

void expect_vectors(const Hdf5File& h5, const std::string& dataset, const Csv& csv, const std::string& column,
                    const estgraph::EpochVectors& memory) {
  const auto a = h5.reals(dataset);
  const std::size_t epochs = memory.size(), n = kStates.size();
  ASSERT_EQ(a.dims, (std::vector<hsize_t>{epochs, n})) << dataset;
  for (std::size_t t = 0; t < epochs; ++t)
    for (std::size_t i = 0; i < n; ++i) {
      EXPECT_EQ(a.values[t * n + i], memory[t][static_cast<Eigen::Index>(i)]) << dataset << " t=" << t;
      EXPECT_EQ(csv.number(static_cast<int>(t), column + "." + kStates[i]), a.values[t * n + i]);
    }
}

const char* kTracker = R"(
      sensor_positions: [[0, 0]]
      range_sigma: 1.0
      bearing_sigma: 0.001
      acceleration_psd: 10.0
      initial_mean: [1000, 1000, 10, -5]
      initial_covariance: [100, 100, 10, 10])";

}  // namespace

TEST(FullResults, CampaignOnTwoThreadsCsvHdf5AndMemoryAgreeBitForBit) {
  const fs::path dir = scratch("campaign");
  write_file(dir / "graph.yaml", std::string(R"(estgraph: 1
name: full_results_campaign
nodes:
  truth:
    plugin: model.range_bearing
    params: &tracker)") + kTracker + R"(
  data:     { plugin: source.model_simulation, params: { epochs: 40, time_step: 1.0 } }
  model:    { plugin: model.range_bearing, params: *tracker }
  filter:   { plugin: filter.ukf }
  smoother: { plugin: smoother.urts }
  full:     { plugin: sink.full_results, params: { format: both } }
edges:
  - truth -> data -> model -> filter -> smoother -> full
experiment: { mode: monte_carlo, runs: 3, seed: 7, threads: 2 }
)");
  std::map<int, RunCopy> copies;
  auto options = options_for(dir / "out", copies);
  const auto result = estgraph::framework::run_experiment(dir / "graph.yaml", options);
  ASSERT_EQ(result.runs_completed, 3);
  ASSERT_EQ(copies.size(), 3u);

  Hdf5File h5((dir / "out" / "full.h5").string());
  EXPECT_EQ(h5.members("/"), (std::vector<std::string>{"run-0000", "run-0001", "run-0002"}));
  EXPECT_NE(h5.strings("/", "resolved_yaml")[0].find("plugin: sink.full_results"), std::string::npos);
  const int n = 4, epochs = 41;
  for (const auto& [run, copy] : copies) {
    SCOPED_TRACE("run " + std::to_string(run));
    const std::string run_name = estgraph::framework::run_folder_name(run, 3);
    const std::string g = "/" + run_name + "/smoother";
    const Csv csv = read_csv(dir / "out" / "runs" / run_name / "smoother_full_results.csv");
    EXPECT_EQ(csv.header, expected_header(n, 2, true, true));  // the simulation numbers its measurements
    ASSERT_EQ(csv.rows.size(), static_cast<std::size_t>(epochs));

    EXPECT_EQ(h5.strings(g, "state_names"), kStates);
    EXPECT_EQ(h5.strings(g, "state_units"), (std::vector<std::string>{"m", "m", "m/s", "m/s"}));
    EXPECT_EQ(h5.strings(g, "filter_node")[0], "filter");
    EXPECT_EQ(h5.strings(g, "smoother_node")[0], "smoother");
    EXPECT_EQ(h5.strings(g + "/time", "units")[0], "s");
    EXPECT_EQ(h5.real_attribute(g, "log_likelihood")[0], copy.filter.log_likelihood);

    const auto time = h5.reals(g + "/time");
    ASSERT_EQ(time.dims, (std::vector<hsize_t>{epochs}));
    for (int t = 0; t < epochs; ++t) {
      EXPECT_EQ(time.values[static_cast<std::size_t>(t)], copy.filter.time[static_cast<std::size_t>(t)]);
      EXPECT_EQ(csv.number(t, "time[s]"), time.values[static_cast<std::size_t>(t)]);
      EXPECT_EQ(csv.number(t, "epoch"), t);
    }
    expect_vectors(h5, g + "/filtered_mean", csv, "x_filtered", copy.filter.filtered_mean);
    expect_matrices(h5, g + "/filtered_covariance", csv, "P_filtered", copy.filter.filtered_covariance, true);
    expect_vectors(h5, g + "/predicted_mean", csv, "x_predicted", copy.filter.predicted_mean);
    expect_matrices(h5, g + "/predicted_covariance", csv, "P_predicted", copy.filter.predicted_covariance, true);
    expect_matrices(h5, g + "/prediction_cross_covariance", csv, "C_predicted", copy.filter.cross_covariance, false, 1);
    expect_vectors(h5, g + "/smoothed_mean", csv, "x_smoothed", copy.smoother.smoothed_mean);
    expect_matrices(h5, g + "/smoothed_covariance", csv, "P_smoothed", copy.smoother.smoothed_covariance, true);
    expect_matrices(h5, g + "/smoothed_lag_one_covariance", csv, "P_lag_one", copy.smoother.lag_one_covariance, false,
                    1);

    // Innovations: m_t = 2 at every epoch but t = 0.
    const auto m = h5.integers(g + "/measurement_count");
    const auto r = h5.reals(g + "/innovation");
    const auto S = h5.reals(g + "/innovation_covariance");
    const auto l = h5.reals(g + "/epoch_log_likelihood");
    ASSERT_EQ(r.dims, (std::vector<hsize_t>{epochs, 2}));
    ASSERT_EQ(S.dims, (std::vector<hsize_t>{epochs, 2, 2}));
    double log_likelihood = 0;
    for (int t = 0; t < epochs; ++t) {
      const std::size_t k = static_cast<std::size_t>(t);
      EXPECT_EQ(m.values[k], t == 0 ? 0 : 2);
      EXPECT_EQ(csv.number(t, "m"), m.values[k]);
      for (int i = 0; i < 2; ++i) {
        const double ri = r.values[k * 2 + static_cast<std::size_t>(i)];
        if (t == 0) {
          EXPECT_TRUE(std::isnan(ri));
          EXPECT_TRUE(csv.empty(t, "innovation." + std::to_string(i)));
          continue;
        }
        EXPECT_EQ(ri, copy.filter.innovation[k][i]);
        EXPECT_EQ(csv.number(t, "innovation." + std::to_string(i)), ri);
        for (int j = 0; j < 2; ++j) {
          const double sij = S.values[(k * 2 + static_cast<std::size_t>(i)) * 2 + static_cast<std::size_t>(j)];
          EXPECT_EQ(sij, copy.filter.innovation_covariance[k](i, j));
          if (j >= i) { EXPECT_EQ(csv.number(t, "S." + std::to_string(i) + "." + std::to_string(j)), sij); }
        }
      }
      EXPECT_EQ(l.values[k], copy.filter.epoch_log_likelihood[k]);
      EXPECT_EQ(csv.number(t, "log_likelihood"), l.values[k]);
      log_likelihood += l.values[k];
    }
    // The per-epoch terms are the prediction-error decomposition of the total.
    EXPECT_NEAR(log_likelihood, copy.filter.log_likelihood, 1e-12 * std::abs(copy.filter.log_likelihood));

    const auto truth = h5.reals(g + "/true_state");
    ASSERT_EQ(truth.dims, (std::vector<hsize_t>{epochs, 4}));
    for (int t = 0; t < epochs; ++t)
      for (int i = 0; i < n; ++i) {
        const double x = truth.values[static_cast<std::size_t>(t * n + i)];
        EXPECT_EQ(x, copy.truth(i, t));
        EXPECT_EQ(csv.number(t, "x_true." + kStates[static_cast<std::size_t>(i)]), x);
      }
  }
}

TEST(FullResults, MissingMeasurementsArePaddedIdsWrittenAndIncludeLimitsTheOutput) {
  const fs::path dir = scratch("csv_source");
  write_file(dir / "graph.yaml", std::string(R"(estgraph: 1
name: full_results_csv_source
nodes:
  data:
    plugin: source.csv_measurements
    params:
      path: )") + ESTGRAPH_CONFIG_DIR + R"(/examples/data/range_bearing_track.csv
      measurement_columns: [range, bearing]
      truth_columns: [px, py, vx, vy]
  model:
    plugin: model.range_bearing
    params:)" + kTracker + R"(
  filter:   { plugin: filter.ukf }
  smoother: { plugin: smoother.urts }
  full:     { plugin: sink.full_results, params: { format: both, include: [innovations, log_likelihood] } }
edges:
  - data -> model -> filter -> smoother -> full
experiment: { mode: single, seed: 1 }
)");
  std::map<int, RunCopy> copies;
  auto options = options_for(dir / "out", copies);
  const auto result = estgraph::framework::run_experiment(dir / "graph.yaml", options);
  ASSERT_EQ(result.runs_completed, 1);
  const RunCopy& copy = copies.at(0);
  const Csv csv = read_csv(dir / "out" / "runs" / "run-0000" / "smoother_full_results.csv");
  EXPECT_EQ(csv.header, expected_header(4, 2, true, false));
  Hdf5File h5((dir / "out" / "full.h5").string());
  const std::string g = "/run-0000/smoother";
  EXPECT_EQ(h5.members(g), (std::vector<std::string>{"epoch_log_likelihood", "innovation", "innovation_covariance",
                                                     "measurement_count", "measurement_id", "time"}));
  const auto m = h5.integers(g + "/measurement_count");
  const auto id = h5.integers(g + "/measurement_id");
  const auto r = h5.reals(g + "/innovation");
  const auto S = h5.reals(g + "/innovation_covariance");
  const int epochs = static_cast<int>(copy.filter.innovation.size());
  ASSERT_EQ(static_cast<int>(csv.rows.size()), epochs);
  int partial = 0, empty = 0;
  for (int t = 0; t < epochs; ++t) {
    const std::size_t k = static_cast<std::size_t>(t);
    const int mt = static_cast<int>(copy.filter.innovation[k].size());
    partial += mt == 1;
    empty += t > 0 && mt == 0;
    EXPECT_EQ(m.values[k], mt);
    EXPECT_EQ(csv.number(t, "m"), mt);
    for (int i = 0; i < 2; ++i) {
      const std::string c = std::to_string(i);
      if (i >= mt) {  // padding
        EXPECT_EQ(id.values[k * 2 + static_cast<std::size_t>(i)], -1);
        EXPECT_TRUE(std::isnan(r.values[k * 2 + static_cast<std::size_t>(i)]));
        EXPECT_TRUE(csv.empty(t, "id." + c));
        EXPECT_TRUE(csv.empty(t, "innovation." + c));
        for (int j = i; j < 2; ++j) EXPECT_TRUE(csv.empty(t, "S." + c + "." + std::to_string(j)));
        continue;
      }
      const int expected_id = copy.ids[k - 1][static_cast<std::size_t>(i)];
      EXPECT_EQ(id.values[k * 2 + static_cast<std::size_t>(i)], expected_id);
      EXPECT_EQ(csv.number(t, "id." + c), expected_id);
      EXPECT_EQ(r.values[k * 2 + static_cast<std::size_t>(i)], copy.filter.innovation[k][i]);
      EXPECT_EQ(csv.number(t, "innovation." + c), copy.filter.innovation[k][i]);
      for (int j = 0; j < 2; ++j) {
        const double sij = S.values[(k * 2 + static_cast<std::size_t>(i)) * 2 + static_cast<std::size_t>(j)];
        if (j < mt) {
          EXPECT_EQ(sij, copy.filter.innovation_covariance[k](i, j));
          if (j >= i) { EXPECT_EQ(csv.number(t, "S." + c + "." + std::to_string(j)), sij); }
        } else {
          EXPECT_TRUE(std::isnan(sij));
        }
      }
    }
  }
  // The data set exercises every case: full, partial and empty epochs.
  EXPECT_GT(partial, 0);
  EXPECT_GT(empty, 0);
}

TEST(FullResults, SweepPointsShareTheCampaignFile) {
  const fs::path dir = scratch("sweep");
  write_file(dir / "graph.yaml", std::string(R"(estgraph: 1
name: full_results_sweep
nodes:
  truth:
    plugin: model.range_bearing
    params: &tracker)") + kTracker + R"(
  data:   { plugin: source.model_simulation, params: { epochs: 5 } }
  model:  { plugin: model.range_bearing, params: *tracker }
  filter: { plugin: filter.ukf }
  full:   { plugin: sink.full_results, params: { include: [filtered] } }
edges:
  - truth -> data -> model -> filter -> full
experiment:
  mode: monte_carlo
  runs: 2
  seed: 3
  threads: 2
  sweep: { parameter: filter.alpha, values: [0.5, 1.0] }
)");
  std::map<int, RunCopy> copies;
  auto options = options_for(dir / "out", copies);
  ASSERT_EQ(estgraph::framework::run_experiment(dir / "graph.yaml", options).runs_completed, 4);
  Hdf5File h5((dir / "out" / "full.h5").string());
  EXPECT_EQ(h5.members("/"), (std::vector<std::string>{"sweep-00", "sweep-01"}));
  for (const std::string point : {"/sweep-00", "/sweep-01"}) {
    EXPECT_EQ(h5.members(point), (std::vector<std::string>{"run-0000", "run-0001"}));
    EXPECT_EQ(h5.members(point + "/run-0001/filter"), (std::vector<std::string>{"filtered_covariance", "filtered_mean", "time"}));
  }
  // The two sweep points filter the same data with different sigma points.
  EXPECT_NE(h5.reals("/sweep-00/run-0000/filter/filtered_mean").values,
            h5.reals("/sweep-01/run-0000/filter/filtered_mean").values);
}

// --- the plugin driven directly -----------------------------------------------------------

namespace {

estgraph::Parameters sink_parameters(const std::map<std::string, estgraph::Value>& given) {
  std::map<std::string, estgraph::Value> values;
  const estgraph::PluginManifest manifest = estgraph::plugins::FullResultsSink::manifest();
  for (const auto& spec : manifest.parameters.specs()) {
    auto it = given.find(spec.name);
    values[spec.name] = it != given.end() ? it->second : *spec.default_value;
  }
  return estgraph::Parameters("full", values);
}

estgraph::Value strings(const std::vector<std::string>& items) {
  estgraph::Value::List list;
  for (const auto& s : items) list.push_back(estgraph::Value::string(s));
  return estgraph::Value::list(list);
}

/// A one-state filter result over T = 2 epochs, numbers chosen to need all 17 digits.
estgraph::FilterResult tiny_filter_result() {
  estgraph::FilterResult f;
  for (int t = 0; t <= 2; ++t) {
    f.time.push_back(0.1 * t);
    f.filtered_mean.push_back(Eigen::VectorXd::Constant(1, 1.0 / 3.0 + t));
    f.filtered_covariance.push_back(Eigen::MatrixXd::Constant(1, 1, 2.0 / 7.0));
    f.predicted_mean.push_back(Eigen::VectorXd::Constant(1, -1e-300 * t));
    f.predicted_covariance.push_back(Eigen::MatrixXd::Constant(1, 1, 1e300));
    f.cross_covariance.push_back(Eigen::MatrixXd::Constant(1, 1, std::sqrt(2.0)));
    f.innovation.push_back(Eigen::VectorXd::Constant(t == 0 ? 0 : 1, 0.5));
    f.innovation_covariance.push_back(Eigen::MatrixXd::Constant(t == 0 ? 0 : 1, t == 0 ? 0 : 1, 3.0));
    f.epoch_log_likelihood.push_back(t == 0 ? 0.0 : -1.25);
  }
  f.log_likelihood = -2.5;
  return f;
}

class WarningRecorder final : public estgraph::Reporter {
 public:
  void progress(const std::string&, std::int64_t, std::int64_t, const std::string&) override {}
  void warning(const std::string&, const std::string& message) override { warnings.push_back(message); }
  void count(const std::string&, const std::string&, double) override {}
  std::vector<std::string> warnings;
};

struct Direct {
  estgraph::FilterResult filter = tiny_filter_result();
  WarningRecorder reporter;
  estgraph::RunContext context;
  estgraph::ChainResult chain;
  explicit Direct(const fs::path& out) {
    context.node = "full";
    context.reporter = &reporter;
    context.output_directory = out;
    chain.node = "f";
    chain.kind = estgraph::PluginKind::Filter;
    chain.filter = &filter;
    chain.filter_node = "f";
  }
  void consume(const std::map<std::string, estgraph::Value>& params) {
    estgraph::plugins::FullResultsSink sink(sink_parameters(params));
    estgraph::Metrics metrics;
    sink.consume({chain}, context, metrics);
  }
};

}  // namespace

TEST(FullResults, CompressedHdf5ReadsBackTheSameNumbers) {
  const fs::path dir = scratch("compressed");
  Direct d(dir);
  d.consume({{"hdf5_compression", estgraph::Value::integer(6)}});
  Hdf5File h5((dir / "full.h5").string());
  const auto mean = h5.reals("/run-0/f/filtered_mean");
  ASSERT_EQ(mean.dims, (std::vector<hsize_t>{3, 1}));
  for (int t = 0; t <= 2; ++t) EXPECT_EQ(mean.values[static_cast<std::size_t>(t)], d.filter.filtered_mean[static_cast<std::size_t>(t)][0]);
  EXPECT_EQ(h5.reals("/run-0/f/predicted_covariance").values[2], 1e300);
  EXPECT_EQ(h5.strings("/run-0/f", "state_names"), (std::vector<std::string>{"x0"}));
  EXPECT_TRUE(d.reporter.warnings.empty());
}

TEST(FullResults, BadInputsGiveOneClearMessageEach) {
  using test_support::message_of;
  const fs::path dir = scratch("bad");
  write_file(dir / "a_file", "not a folder\n");

  // An unknown `include` item, at validation, with its file position.
  write_file(dir / "graph.yaml", std::string(R"(estgraph: 1
name: bad_include
nodes:
  truth:
    plugin: model.range_bearing
    params: &tracker)") + kTracker + R"(
  data:   { plugin: source.model_simulation, params: { epochs: 5 } }
  model:  { plugin: model.range_bearing, params: *tracker }
  filter: { plugin: filter.ukf }
  full:   { plugin: sink.full_results, params: { include: [filtered, fitered] } }
edges:
  - truth -> data -> model -> filter -> full
)");
  const std::string include_error = message_of<estgraph::ConfigError>(
      [&] { estgraph::framework::load_graph(dir / "graph.yaml", {}, {ESTGRAPH_BUILD_PLUGIN_DIR}); });
  EXPECT_NE(include_error.find("graph.yaml:16:59:"), std::string::npos) << include_error;
  EXPECT_NE(include_error.find("parameter 'include': unknown item 'fitered'; expected all, filtered, predicted, "
                               "smoothed, cross_covariance, innovations, log_likelihood, truth"),
            std::string::npos)
      << include_error;

  // An output folder that cannot be written to (here: a regular file, so that the test also
  // holds when run as root).
  Direct csv(dir / "a_file");
  EXPECT_EQ(message_of<estgraph::DataError>([&] { csv.consume({{"format", estgraph::Value::string("csv")}}); }),
            "cannot write " + (dir / "a_file" / "f_full_results.csv").string() + ": Not a directory");
  EXPECT_EQ(message_of<estgraph::DataError>([&] { csv.consume({{"format", estgraph::Value::string("hdf5")}}); }),
            "cannot write " + (dir / "a_file" / "full.h5").string() + ": Not a directory");

  // A filter result breaking its size contract.
  Direct broken(dir);
  const auto one_but_epoch_1 = [](std::size_t t) { return t == 1 ? 0 : 1; };
  broken.filter.cross_covariance.resize_each(broken.filter.cross_covariance.size(), one_but_epoch_1, one_but_epoch_1);
  EXPECT_EQ(message_of<estgraph::DataError>([&] { broken.consume({}); }),
            "cross_covariance[1] is 0 x 0, expected n x n = 1 x 1");

  // A run group written twice (the file is not this run's to extend).
  Direct twice(dir / "twice");
  fs::create_directories(dir / "twice");
  twice.consume({});
  EXPECT_EQ(message_of<estgraph::DataError>([&] { twice.consume({}); }),
            (dir / "twice" / "full.h5").string() + ": already holds /run-0; every run writes its group once (is the "
                                                   "file another campaign's?)");

  // Named items a chain lacks are reported (and the rest written); a chain without a filter
  // gets one warning.
  Direct partial(dir / "partial");
  fs::create_directories(dir / "partial");
  partial.consume({{"format", estgraph::Value::string("csv")}, {"include", strings({"filtered", "smoothed"})}});
  EXPECT_EQ(partial.reporter.warnings,
            (std::vector<std::string>{"upstream node 'f' has no smoothed estimates (the chain has no smoother); not written"}));
  EXPECT_EQ(read_csv(dir / "partial" / "f_full_results.csv").header,
            (std::vector<std::string>{"epoch", "time[s]", "x_filtered.x0", "P_filtered.0.0"}));
  partial.reporter.warnings.clear();
  partial.chain.filter = nullptr;
  partial.chain.kind = estgraph::PluginKind::Source;
  partial.consume({{"format", estgraph::Value::string("csv")}});
  EXPECT_EQ(partial.reporter.warnings,
            (std::vector<std::string>{"upstream node 'f' has no filter results (the node is a source; connect a "
                                      "filter, smoother or learner); not written"}));
}
