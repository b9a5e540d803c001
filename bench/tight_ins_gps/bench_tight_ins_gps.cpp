// model.tight_ins_gps on takeoff-510: what one data set costs to bind, and what one filter
// (+ smoother) pass costs — the EM of the seed paper runs ~1500 such passes per data set.
//   BM_Bind            read the data set, mechanize 51 000 IMU samples (RK4), discretise over
//                      510 GNSS intervals
//   BM_Relinearize     relinearize(Θ_ref) on the bound model: IMU − Θ_ref, mechanize, discretise,
//                      INS at the epochs, true − INS (a learner does this every iteration);
//                      BM_Bind and BM_Relinearize with the InsLinearizationCache off
//   BM_RelinearizeCached  the same point served from the cache (a second learner of the run,
//                      the Cramér–Rao bound at the truth and back)
//   BM_Mechanize       the StrapdownMechanization part alone (output vector reused)
//   BM_Discretize      the discretisation part alone (F at 51 001 samples, Φ/C/Q products;
//                      InsErrorModelDiscretizer with its workspace reused)
// Each is repeated 5 times; the "min" line is the least disturbed repetition on a shared machine.
//   BM_SourceGenerate  one Monte Carlo run's data set: a fresh source.ins_gnss_simulator, generate()
//   BM_UkfPass         filter.ukf (exact linear prediction, 23 sigma points per update)
//   BM_UkfUrtsPass     filter.ukf + smoother.urts
//   BM_EkfPass         filter.ekf with the analytic pseudorange Jacobian
//   BM_UrtsPass        smoother.urts alone on a stored filter.ukf result (default parameters;
//                      linear dynamics: the filter's predicted moments, nothing recomputed)
//   BM_UrtsFromFilterPass  the same with prediction: from_filter
//   BM_UkfUrtsFromFilterPass  filter.ukf + smoother.urts (prediction: from_filter)
//   BM_EkfRtsPass      filter.ekf + smoother.rts (the EM-EKF E-step)
//   BM_Measure23       the batched measurement function on 23 sigma points, one epoch
#include <benchmark/benchmark.h>

#include <algorithm>
#include <map>
#include <string>

#include "estgraph/navigation/ins_linearization_cache.hpp"
#include "estgraph/navigation/ins_data_set.hpp"
#include "estgraph/navigation/ins_error_discretization.hpp"
#include "estgraph/navigation/strapdown_mechanization.hpp"
#include "estgraph/random.hpp"
#include "estgraph/run_context.hpp"
#include "estgraph/source.hpp"
#include "takeoff_scenario.hpp"
#include "tight_ins_gps_model.hpp"

namespace {

using namespace estgraph;

const testing::ScenarioData& scenario() {
  static const testing::ScenarioData data(std::string(ESTGRAPH_CONFIG_DIR) + "/scenarios/takeoff-510.yaml");
  return data;
}

DataSetPtr data_set() {
  static const DataSetPtr data = scenario().generate(510);
  return data;
}

std::unique_ptr<plugins::TightInsGpsModel> bound_model() {
  const DataSetPtr data = data_set();
  auto model = std::make_unique<plugins::TightInsGpsModel>(testing::make_parameters(
      plugins::TightInsGpsModel::manifest(), "model",
      {{"initial_parameters", Value::from_vector(*data->true_parameters)}}));
  model->bind(data);
  return model;
}

// Five repetitions, reported as mean, median, stddev and min (the least disturbed run on a
// shared machine).
void Repeat(benchmark::internal::Benchmark* b) {
  b->Repetitions(5)->ReportAggregatesOnly(true)->ComputeStatistics(
      "min", [](const std::vector<double>& v) { return *std::min_element(v.begin(), v.end()); });
}

RunContext context() {
  static NullReporter reporter;
  RunContext c;
  c.node = "bench";
  c.reporter = &reporter;
  return c;
}

void BM_Bind(benchmark::State& state) {
  // With the InsLinearizationCache off: the full work of a first bind to a data set.
  navigation::InsLinearizationCache& cache = navigation::InsLinearizationCache::instance();
  const std::size_t capacity = cache.capacity();
  cache.set_capacity(0);
  const DataSetPtr data = data_set();
  plugins::TightInsGpsModel model(testing::make_parameters(plugins::TightInsGpsModel::manifest(), "model"));
  for (auto _ : state) {
    model.bind(data);
    benchmark::DoNotOptimize(model.transition_matrix(510).data());
  }
  cache.set_capacity(capacity);
}
BENCHMARK(BM_Bind)->Unit(benchmark::kMillisecond)->Apply(Repeat);

// One relinearisation, as a learner calls it between iterations: the measured IMU minus Θ_ref,
// re-mechanised, re-discretised, the INS at the epochs and true − INS (alternating between
// two points, with the process's InsLinearizationCache off, so that every call does the full
// work; BM_RelinearizeCached: the same with the cache on, every call a hit).
void BM_Relinearize(benchmark::State& state) {
  navigation::InsLinearizationCache& cache = navigation::InsLinearizationCache::instance();
  const std::size_t capacity = cache.capacity();
  cache.set_capacity(0);
  auto model = bound_model();
  const Eigen::VectorXd theta = *data_set()->true_parameters;
  const Eigen::VectorXd points[2] = {theta, 10.0 * theta};
  model->relinearize(points[1]);  // sizes the work buffers once
  int k = 0;
  for (auto _ : state) {
    model->relinearize(points[k ^= 1]);
    benchmark::DoNotOptimize(model->transition_matrix(510).data());
  }
  cache.set_capacity(capacity);
}
BENCHMARK(BM_Relinearize)->Unit(benchmark::kMillisecond)->Apply(Repeat);

void BM_RelinearizeCached(benchmark::State& state) {
  navigation::InsLinearizationCache::instance().clear();
  auto model = bound_model();
  const Eigen::VectorXd theta = *data_set()->true_parameters;
  const Eigen::VectorXd points[2] = {theta, 10.0 * theta};
  model->relinearize(points[0]);
  model->relinearize(points[1]);
  int k = 0;
  for (auto _ : state) {
    model->relinearize(points[k ^= 1]);
    benchmark::DoNotOptimize(model->transition_matrix(510).data());
  }
}
BENCHMARK(BM_RelinearizeCached)->Unit(benchmark::kMillisecond)->Apply(Repeat);

void BM_Mechanize(benchmark::State& state) {
  const DataSetPtr data = data_set();
  const navigation::ImuSeries imu = navigation::ins_data::read_imu(*data);
  const navigation::NavigationState initial = navigation::ins_data::read_initial_state(*data);
  const navigation::StrapdownMechanization mechanization;
  std::vector<navigation::NominalSample> nominal;  // reused, as a relinearised model does
  for (auto _ : state) {
    mechanization.run(imu, initial, nominal);
    benchmark::DoNotOptimize(nominal.back().state.height);
  }
}
BENCHMARK(BM_Mechanize)->Unit(benchmark::kMillisecond)->Apply(Repeat);

void BM_Discretize(benchmark::State& state) {
  const DataSetPtr data = data_set();
  const auto nominal = navigation::StrapdownMechanization().run(navigation::ins_data::read_imu(*data),
                                                                navigation::ins_data::read_initial_state(*data));
  std::vector<double> times{data->initial_time};
  for (const MeasurementEpoch& e : data->epochs) times.push_back(e.time);
  navigation::InsErrorModelDiscretizer discretizer;
  std::vector<navigation::DiscreteInsErrorModel> models;
  for (auto _ : state) {
    discretizer.run(nominal, times, {1e-3, 1e-6}, models);
    benchmark::DoNotOptimize(models.back().transition(0, 0));
  }
}
BENCHMARK(BM_Discretize)->Unit(benchmark::kMillisecond)->Apply(Repeat);

// One Monte Carlo run's data set as the host makes it: a fresh source.ins_gnss_simulator instance
// (the built plugin), then generate(). The deterministic part of the scenario (trajectory, true
// IMU, truth table, GNSS geometry) comes from the plugin's process-wide cache after the first
// run; what remains is the per-run draws (IMU errors, initial INS error, clock, pseudorange
// noise) and the data set's copies.
void BM_SourceGenerate(benchmark::State& state) {
  const std::string file = std::string(ESTGRAPH_CONFIG_DIR) + "/scenarios/takeoff-510.yaml";
  static NullReporter reporter;
  RunContext c;
  c.node = "data";
  c.reporter = &reporter;
  c.seed = 1;
  for (auto _ : state) {
    auto source = std::dynamic_pointer_cast<Source>(
        testing::create_built_plugin("source.ins_gnss_simulator", "data", {{"scenario", Value::string(file)}}));
    const DataSetPtr data = source->generate(c);
    benchmark::DoNotOptimize(data->epochs.back().y.data());
    ++c.seed;
  }
}
BENCHMARK(BM_SourceGenerate)->Unit(benchmark::kMillisecond)->Apply(Repeat);

void BM_UkfPass(benchmark::State& state) {
  auto model = bound_model();
  const auto ukf = testing::create_filter("filter.ukf");
  FilterResult result;
  const RunContext c = context();
  ukf->run(*model, c, result);  // sizes the workspaces once, as in an EM loop
  for (auto _ : state) {
    ukf->run(*model, c, result);
    benchmark::DoNotOptimize(result.log_likelihood);
  }
  state.counters["epochs"] = model->epoch_count();
}
BENCHMARK(BM_UkfPass)->Unit(benchmark::kMillisecond)->Apply(Repeat);

// One E-step: a filter pass and a smoother pass on its result.
void EStep(benchmark::State& state, const std::string& filter, const std::string& smoother,
           const std::map<std::string, Value>& smoother_parameters = {}) {
  auto model = bound_model();
  const auto f = testing::create_filter(filter);
  const auto s = testing::create_smoother(smoother, smoother_parameters);
  FilterResult filtered;
  SmootherResult smoothed;
  const RunContext c = context();
  f->run(*model, c, filtered);  // sizes the workspaces once, as in an EM loop
  s->run(*model, filtered, c, smoothed);
  for (auto _ : state) {
    f->run(*model, c, filtered);
    s->run(*model, filtered, c, smoothed);
    benchmark::DoNotOptimize(smoothed.smoothed_mean[0].data());
  }
}

void BM_UkfUrtsPass(benchmark::State& state) { EStep(state, "filter.ukf", "smoother.urts"); }
BENCHMARK(BM_UkfUrtsPass)->Unit(benchmark::kMillisecond)->Apply(Repeat);

void BM_EkfPass(benchmark::State& state) {
  auto model = bound_model();
  const auto ekf = testing::create_filter("filter.ekf");
  FilterResult result;
  const RunContext c = context();
  ekf->run(*model, c, result);
  for (auto _ : state) {
    ekf->run(*model, c, result);
    benchmark::DoNotOptimize(result.log_likelihood);
  }
}
BENCHMARK(BM_EkfPass)->Unit(benchmark::kMillisecond)->Apply(Repeat);

// The smoother alone on a fixed filter.ukf result.
void UrtsPass(benchmark::State& state, const std::map<std::string, Value>& parameters) {
  auto model = bound_model();
  const auto ukf = testing::create_filter("filter.ukf");
  const auto urts = testing::create_smoother("smoother.urts", parameters);
  FilterResult filtered;
  SmootherResult smoothed;
  const RunContext c = context();
  ukf->run(*model, c, filtered);
  urts->run(*model, filtered, c, smoothed);
  for (auto _ : state) {
    urts->run(*model, filtered, c, smoothed);
    benchmark::DoNotOptimize(smoothed.smoothed_mean[0].data());
  }
}
void BM_UrtsPass(benchmark::State& state) { UrtsPass(state, {}); }
BENCHMARK(BM_UrtsPass)->Unit(benchmark::kMillisecond)->Apply(Repeat);
void BM_UrtsFromFilterPass(benchmark::State& state) {
  UrtsPass(state, {{"prediction", Value::string("from_filter")}});
}
BENCHMARK(BM_UrtsFromFilterPass)->Unit(benchmark::kMillisecond)->Apply(Repeat);

void BM_UkfUrtsFromFilterPass(benchmark::State& state) {
  EStep(state, "filter.ukf", "smoother.urts", {{"prediction", Value::string("from_filter")}});
}
BENCHMARK(BM_UkfUrtsFromFilterPass)->Unit(benchmark::kMillisecond)->Apply(Repeat);

void BM_EkfRtsPass(benchmark::State& state) { EStep(state, "filter.ekf", "smoother.rts"); }
BENCHMARK(BM_EkfRtsPass)->Unit(benchmark::kMillisecond)->Apply(Repeat);

void BM_Measure23(benchmark::State& state) {
  auto model = bound_model();
  const int t = 200;
  const int m = model->measurement_dimension(t);
  Eigen::MatrixXd x = model->true_states()->col(t).replicate(1, 23);
  Random random(1);
  for (Eigen::Index j = 0; j < x.cols(); ++j) x(6, j) += 1e-7 * random.normal();
  Eigen::MatrixXd y(m, 23);
  for (auto _ : state) {
    model->measure(t, x, y);
    benchmark::DoNotOptimize(y.data());
  }
  state.counters["satellites"] = m;
}
BENCHMARK(BM_Measure23)->Unit(benchmark::kMicrosecond)->Apply(Repeat);

}  // namespace

BENCHMARK_MAIN();
