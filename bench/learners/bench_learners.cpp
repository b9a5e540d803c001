// The learners on takeoff-510 (one data set, 10x initial biases), in E-steps' worth of time:
//   BM_EStep               one E-step: filter.ukf (exact linear prediction) + smoother.urts
//   BM_Relinearize         model.tight_ins_gps re-mechanised and rediscretised at a new Θ
//   BM_CramerRao           one bound evaluation: UKF pass with P_xy + sensitivity recursion
//   BM_ScoringLearner      learner.scoring, relinearised every iteration, to convergence
//                          (estimation only: cramer_rao off); ...FromOpenLoop: the first pass on
//                          bind()'s linearisation (relinearize_at_start: false, as the configs)
//   BM_SquaremLearner      learner.em + SQUAREM, relinearised every cycle (cramer_rao off)
// Counters: e_step_equivalents = learner time / median E-step time of this process.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>

#include "estgraph/estimation/cramer_rao_bound.hpp"
#include "estgraph/navigation/ins_linearization_cache.hpp"
#include "estgraph/random.hpp"
#include "estgraph/run_context.hpp"
#include "expectation_maximization_learner.hpp"
#include "fisher_scoring_learner.hpp"
#include "takeoff_scenario.hpp"
#include "tight_ins_gps_model.hpp"

namespace {

using namespace estgraph;

DataSetPtr data_set() {
  static const testing::ScenarioData scenario(std::string(ESTGRAPH_CONFIG_DIR) + "/scenarios/takeoff-510.yaml");
  static const DataSetPtr data = scenario.generate(510);
  return data;
}

Eigen::VectorXd ten_times() { return 10.0 * *data_set()->true_parameters; }

std::unique_ptr<plugins::TightInsGpsModel> bound_model() {
  auto model = std::make_unique<plugins::TightInsGpsModel>(testing::make_parameters(
      plugins::TightInsGpsModel::manifest(), "model", {{"initial_parameters", Value::from_vector(ten_times())}}));
  model->bind(data_set());
  return model;
}

RunContext context() {
  static NullReporter reporter;
  RunContext c;
  c.node = "bench";
  c.reporter = &reporter;
  return c;
}

void Repeat(benchmark::internal::Benchmark* b) {
  b->Repetitions(5)->ReportAggregatesOnly(true)->Unit(benchmark::kMillisecond);
}

// The median E-step time of this process, measured once (for the e_step_equivalents counters).
double e_step_seconds() {
  static const double seconds = [] {
    auto model = bound_model();
    auto filter = testing::create_filter("filter.ukf");
    auto smoother = testing::create_smoother("smoother.urts");
    FilterResult f;
    SmootherResult s;
    std::vector<double> times;
    for (int k = 0; k < 21; ++k) {
      const auto start = std::chrono::steady_clock::now();
      filter->run(*model, context(), f);
      smoother->run(*model, f, context(), s);
      times.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    }
    std::nth_element(times.begin(), times.begin() + 10, times.end());
    return times[10];
  }();
  return seconds;
}

void BM_EStep(benchmark::State& state) {
  auto model = bound_model();
  auto filter = testing::create_filter("filter.ukf");
  auto smoother = testing::create_smoother("smoother.urts");
  FilterResult f;
  SmootherResult s;
  for (auto _ : state) {
    filter->run(*model, context(), f);
    smoother->run(*model, f, context(), s);
    benchmark::DoNotOptimize(s.smoothed_mean.back().data());
  }
}
BENCHMARK(BM_EStep)->Apply(Repeat);

void BM_Relinearize(benchmark::State& state) {
  // Every call a miss of the process's InsLinearizationCache (capacity 0): the full work.
  navigation::InsLinearizationCache& cache = navigation::InsLinearizationCache::instance();
  const std::size_t capacity = cache.capacity();
  cache.set_capacity(0);
  auto model = bound_model();
  const Eigen::VectorXd a = *data_set()->true_parameters, b = 1.1 * a;
  bool flip = false;
  for (auto _ : state) {
    model->relinearization()->relinearize(flip ? a : b);
    flip = !flip;
  }
  cache.set_capacity(capacity);
}
BENCHMARK(BM_Relinearize)->Apply(Repeat);

void BM_CramerRao(benchmark::State& state) {
  auto model = bound_model();
  auto filter = testing::create_filter("filter.ukf");
  estimation::CramerRaoBound bound;
  for (auto _ : state) benchmark::DoNotOptimize(bound.evaluate(*model, *filter, context()).information.data());
}
BENCHMARK(BM_CramerRao)->Apply(Repeat);

template <typename Learner>
void run_learner(benchmark::State& state, std::map<std::string, Value> given) {
  auto filter = testing::create_filter("filter.ukf");
  auto smoother = testing::create_smoother("smoother.urts");
  given["cramer_rao"] = Value::boolean(false);
  given["relinearize_every"] = Value::integer(1);
  Learner learner(testing::make_parameters(Learner::manifest(), "learner", given));
  LearnerResult result;
  double seconds = 0.0;
  for (auto _ : state) {
    state.PauseTiming();
    // As a new run's data set: no linearisation of an earlier repetition is cached.
    navigation::InsLinearizationCache::instance().clear();
    auto model = bound_model();
    state.ResumeTiming();
    const auto start = std::chrono::steady_clock::now();
    learner.run(*model, *filter, smoother.get(), context(), result);
    seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
  state.counters["e_steps"] = result.e_steps;
  state.counters["iterations"] = result.iterations;
  state.counters["e_step_equivalents"] = seconds / e_step_seconds();
  // The learner's own work: its time minus the model's relinearisations (scoring reports them).
  if (auto it = result.diagnostics.find("time_relinearize_s"); it != result.diagnostics.end())
    state.counters["e_step_equivalents_without_relinearization"] = (seconds - it->second) / e_step_seconds();
  if (auto it = result.diagnostics.find("relinearizations"); it != result.diagnostics.end())
    state.counters["relinearizations"] = it->second;
  state.counters["converged"] = result.converged;
}

void BM_ScoringLearner(benchmark::State& state) { run_learner<plugins::FisherScoringLearner>(state, {}); }
BENCHMARK(BM_ScoringLearner)->Apply(Repeat)->Iterations(1);

// As configs/paper/*.yaml run it: the first pass on bind()'s open-loop linearisation.
void BM_ScoringLearnerFromOpenLoop(benchmark::State& state) {
  run_learner<plugins::FisherScoringLearner>(state, {{"relinearize_at_start", Value::boolean(false)}});
}
BENCHMARK(BM_ScoringLearnerFromOpenLoop)->Apply(Repeat)->Iterations(1);

void BM_SquaremLearner(benchmark::State& state) {
  run_learner<plugins::ExpectationMaximizationLearner>(
      state, {{"acceleration", Value::string("squarem")}, {"max_iterations", Value::integer(300)},
              {"parameter_tolerance", Value::real(1e-9)}});
}
BENCHMARK(BM_SquaremLearner)->Apply(Repeat)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
