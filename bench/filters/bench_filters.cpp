// Time per epoch of filter.ukf, filter.ukf + smoother.urts and filter.ekf + smoother.rts
// (plugin classes compiled in), T = 1000 epochs per pass:
//   n = 4   model.range_bearing, 1 sensor (m = 2: range + bearing) and 4 sensors (m = 8);
//   n = 11, 20  the synthetic range network (8 pseudorange-like measurements), once with the
//           dynamics hidden from the filters (sigma-point prediction) and once declared
//           linear (exact prediction in filter.ukf and smoother.urts).
// Counter `us_per_epoch` = wall time of one pass / T in µs. Report medians:
//   bench_filters --benchmark_repetitions=9 --benchmark_report_aggregates_only=true
//
// Scoring (Fisher scoring / CRLB, estimation/innovation_sensitivity.hpp), on the range
// network with n = 11, m = 8, p = 6 IMU-bias-like offsets and linear dynamics declared, over
// T = 510 epochs (the length of takeoff-510):
//   ScoringFilterPass/filter:0|1/record:0|1   filter.ukf (0) or filter.ekf (1), P_xy recorded
//                                             or not;
//   ScoringSensitivity/filter:0|1             the sensitivity recursion alone on that result.
// The cost of one scoring E-step is filter pass (record 1) + sensitivity; compare medians:
//   bench_filters --benchmark_filter=Scoring --benchmark_repetitions=9 \
//       --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <memory>

#include "../../plugins/filter/ekf/extended_kalman_filter.hpp"
#include "../../plugins/filter/ukf/unscented_kalman_filter.hpp"
#include "../../plugins/model/range_bearing/range_bearing_model.hpp"
#include "../../plugins/smoother/rts/rts_smoother.hpp"
#include "../../plugins/smoother/urts/unscented_rts_smoother.hpp"
#include "estgraph/estimation/innovation_sensitivity.hpp"
#include "estgraph/random.hpp"
#include "estgraph/run_context.hpp"
#include "range_network_model.hpp"

namespace {

constexpr int kEpochs = 1000;

estgraph::Parameters with_defaults(const estgraph::PluginManifest& manifest,
                                   std::map<std::string, estgraph::Value> given) {
  std::map<std::string, estgraph::Value> values;
  for (const auto& spec : manifest.parameters.specs()) {
    auto it = given.find(spec.name);
    values[spec.name] = it != given.end() ? it->second
                        : spec.default_value ? *spec.default_value
                                             : estgraph::Value();
  }
  return estgraph::Parameters("bench", values);
}

std::shared_ptr<estgraph::Model> make_model(int n, int sensors_or_measurements, bool linear) {
  if (n == 4) {
    Eigen::MatrixXd sensors(sensors_or_measurements, 2);
    for (int k = 0; k < sensors_or_measurements; ++k)
      sensors.row(k) << -300.0 * k, 150.0 * (k % 2);
    auto params = with_defaults(estgraph::plugins::RangeBearingModel::manifest(),
                                {{"sensor_positions", estgraph::Value::from_matrix(sensors)}});
    estgraph::plugins::RangeBearingModel truth(params);
    estgraph::Random random(11);
    auto data = truth.simulate(kEpochs, 1.0, random);
    auto model = std::make_shared<estgraph::plugins::RangeBearingModel>(params);
    model->bind(data);
    return model;
  }
  auto model = std::make_shared<bench::RangeNetworkModel>(n, sensors_or_measurements, linear);
  model->simulate_and_bind(kEpochs, 13);
  return model;
}

struct Setup {
  std::shared_ptr<estgraph::Model> model;
  estgraph::NullReporter reporter;
  estgraph::RunContext context;
  std::unique_ptr<estgraph::plugins::UnscentedKalmanFilter> ukf;
  std::unique_ptr<estgraph::plugins::UnscentedRauchTungStriebelSmoother> urts;
  estgraph::plugins::ExtendedKalmanFilter ekf{
      with_defaults(estgraph::plugins::ExtendedKalmanFilter::manifest(), {})};
  estgraph::plugins::RtsSmoother rts{estgraph::Parameters("rts", {})};
  estgraph::FilterResult filtered;
  estgraph::SmootherResult smoothed;

  Setup(int n, int m, bool linear) {
    model = make_model(n, m, linear);
    context.reporter = &reporter;
    context.node = "bench";
    const std::string prediction = linear ? "auto" : "off";
    ukf = std::make_unique<estgraph::plugins::UnscentedKalmanFilter>(
        with_defaults(estgraph::plugins::UnscentedKalmanFilter::manifest(),
                      {{"linear_prediction", estgraph::Value::string(prediction)}}));
    urts = std::make_unique<estgraph::plugins::UnscentedRauchTungStriebelSmoother>(
        with_defaults(estgraph::plugins::UnscentedRauchTungStriebelSmoother::manifest(),
                      {{"linear_prediction", estgraph::Value::string(prediction)}}));
    ukf->run(*model, context, filtered);  // first pass sizes all storage
    urts->run(*model, filtered, context, smoothed);
  }
};

void report(benchmark::State& state) {
  state.counters["us_per_epoch"] = benchmark::Counter(
      static_cast<double>(kEpochs) * 1e-6,
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

// Arguments: n, sensors (n = 4) or measurements (n > 4), linear (0/1).
void UKF(benchmark::State& state) {
  Setup s(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)), state.range(2) != 0);
  for (auto _ : state) {
    s.ukf->run(*s.model, s.context, s.filtered);
    benchmark::DoNotOptimize(s.filtered.log_likelihood);
  }
  report(state);
}

void UKF_URTS(benchmark::State& state) {
  Setup s(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)), state.range(2) != 0);
  for (auto _ : state) {
    s.ukf->run(*s.model, s.context, s.filtered);
    s.urts->run(*s.model, s.filtered, s.context, s.smoothed);
    benchmark::DoNotOptimize(s.smoothed.smoothed_mean[0].data());
  }
  report(state);
}

// The smoothers alone, on the UKF's result.
void URTS(benchmark::State& state) {
  Setup s(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)), state.range(2) != 0);
  for (auto _ : state) {
    s.urts->run(*s.model, s.filtered, s.context, s.smoothed);
    benchmark::DoNotOptimize(s.smoothed.smoothed_mean[0].data());
  }
  report(state);
}

// UKF + URTS with prediction: from_filter (the filter's stored predicted moments).
void UKF_URTS_from_filter(benchmark::State& state) {
  Setup s(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)), state.range(2) != 0);
  estgraph::plugins::UnscentedRauchTungStriebelSmoother urts(
      with_defaults(estgraph::plugins::UnscentedRauchTungStriebelSmoother::manifest(),
                    {{"linear_prediction", estgraph::Value::string(state.range(2) ? "auto" : "off")},
                     {"prediction", estgraph::Value::string("from_filter")}}));
  urts.run(*s.model, s.filtered, s.context, s.smoothed);
  for (auto _ : state) {
    s.ukf->run(*s.model, s.context, s.filtered);
    urts.run(*s.model, s.filtered, s.context, s.smoothed);
    benchmark::DoNotOptimize(s.smoothed.smoothed_mean[0].data());
  }
  report(state);
}

void RTS(benchmark::State& state) {
  Setup s(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)), state.range(2) != 0);
  s.rts.run(*s.model, s.filtered, s.context, s.smoothed);
  for (auto _ : state) {
    s.rts.run(*s.model, s.filtered, s.context, s.smoothed);
    benchmark::DoNotOptimize(s.smoothed.smoothed_mean[0].data());
  }
  report(state);
}

void EKF_RTS(benchmark::State& state) {
  Setup s(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)), state.range(2) != 0);
  s.ekf.run(*s.model, s.context, s.filtered);
  s.rts.run(*s.model, s.filtered, s.context, s.smoothed);
  for (auto _ : state) {
    s.ekf.run(*s.model, s.context, s.filtered);
    s.rts.run(*s.model, s.filtered, s.context, s.smoothed);
    benchmark::DoNotOptimize(s.smoothed.smoothed_mean[0].data());
  }
  report(state);
}

void arguments(benchmark::internal::Benchmark* b) {
  b->ArgNames({"n", "m_or_sensors", "linear"});
  b->Args({4, 1, 1});   // range-bearing, 1 sensor: m = 2
  b->Args({4, 4, 1});   // range-bearing, 4 sensors: m = 8
  b->Args({11, 8, 0});  // range network, sigma-point prediction
  b->Args({11, 8, 1});  // range network, exact linear prediction
  b->Args({20, 8, 0});
  b->Args({20, 8, 1});
  b->Unit(benchmark::kMillisecond);
}

// --- scoring: filter pass with / without P_xy, sensitivity recursion -----------------------
constexpr int kScoringEpochs = 510;

struct ScoringSetup {
  bench::RangeNetworkModel model{11, 8, true, 6};
  estgraph::NullReporter reporter;
  estgraph::RunContext context;
  std::unique_ptr<estgraph::Filter> filter;
  estgraph::FilterResult filtered;
  estgraph::estimation::InnovationSensitivity sensitivity;

  ScoringSetup(bool ekf, bool record) {
    model.simulate_and_bind(kScoringEpochs, 17);
    context.reporter = &reporter;
    context.node = "bench";
    if (ekf)
      filter = std::make_unique<estgraph::plugins::ExtendedKalmanFilter>(
          with_defaults(estgraph::plugins::ExtendedKalmanFilter::manifest(), {}));
    else
      filter = std::make_unique<estgraph::plugins::UnscentedKalmanFilter>(
          with_defaults(estgraph::plugins::UnscentedKalmanFilter::manifest(), {}));
    filtered.record_measurement_cross_covariance = record;
    filter->run(model, context, filtered);  // first pass sizes all storage
    if (record) sensitivity.compute(model, filtered);
  }
};

void scoring_report(benchmark::State& state) {
  state.counters["us_per_epoch"] = benchmark::Counter(
      static_cast<double>(kScoringEpochs) * 1e-6,
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

void ScoringFilterPass(benchmark::State& state) {
  ScoringSetup s(state.range(0) != 0, state.range(1) != 0);
  for (auto _ : state) {
    s.filter->run(s.model, s.context, s.filtered);
    benchmark::DoNotOptimize(s.filtered.log_likelihood);
  }
  scoring_report(state);
}

void ScoringSensitivity(benchmark::State& state) {
  ScoringSetup s(state.range(0) != 0, true);
  for (auto _ : state) {
    s.sensitivity.compute(s.model, s.filtered);
    benchmark::DoNotOptimize(s.sensitivity.information().data());
  }
  scoring_report(state);
}

BENCHMARK(ScoringFilterPass)
    ->ArgNames({"filter", "record"})
    ->Args({0, 0})
    ->Args({0, 1})
    ->Args({1, 0})
    ->Args({1, 1})
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(ScoringSensitivity)->ArgNames({"filter"})->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

BENCHMARK(UKF)->Apply(arguments);
BENCHMARK(UKF_URTS)->Apply(arguments);
BENCHMARK(EKF_RTS)->Apply(arguments);
BENCHMARK(URTS)->Apply(arguments);
BENCHMARK(UKF_URTS_from_filter)->Apply(arguments);
BENCHMARK(RTS)->Apply(arguments);

}  // namespace

BENCHMARK_MAIN();
