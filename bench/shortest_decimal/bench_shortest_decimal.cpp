// Time per number of estgraph::write_shortest_decimal and of std::to_chars (the text it
// equals) on three sets of 4096 doubles:
//   estimates  like a row of sink.estimates_csv (measured on the 20 000-epoch range-bearing
//              run's file: 13 % small integers, 14 % in (0, 1), the rest 16-17 significant
//              digits with the point inside; of 15 numbers per row: the time, 4 means, 4
//              sigmas, 4 true states, NEES, NIS);
//   uniform    values of 1e-5..1e5 spread evenly in log scale (fixed and scientific forms);
//   bits       random bit patterns (every exponent: scientific form, subnormals).
// Counter `per_number` = CPU time / numbers. Instructions per number (load-independent):
//   valgrind --tool=callgrind bench_shortest_decimal --benchmark_filter=Shortest/estimates
// and the inclusive cost of write_shortest_decimal divided by its calls.
#include <benchmark/benchmark.h>

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <random>
#include <vector>

#include "estgraph/shortest_decimal.hpp"

namespace {

constexpr int kNumbers = 4096;

std::vector<double> estimates_like() {
  std::mt19937_64 random(12);
  std::normal_distribution<double> position(1000.0, 300.0), velocity(10.0, 5.0);
  std::uniform_real_distribution<double> sigma(0.3, 4.0), nees(0.0, 12.0), unit(0.0, 1.0);
  std::vector<double> values;
  for (int t = 0; values.size() < kNumbers; ++t) {
    values.push_back(t);  // time[s] of a 1 s step
    for (int copy = 0; copy < 2; ++copy) {  // means and true states
      values.push_back(position(random));
      values.push_back(position(random));
      values.push_back(velocity(random));
      values.push_back(velocity(random));
    }
    for (int i = 0; i < 4; ++i) values.push_back(i < 2 ? sigma(random) : unit(random));
    values.push_back(nees(random));
    values.push_back(unit(random) * 3.0);
  }
  values.resize(kNumbers);
  return values;
}

std::vector<double> uniform_in_log_scale() {
  std::mt19937_64 random(13);
  std::uniform_real_distribution<double> exponent(-5.0, 5.0);
  std::vector<double> values(kNumbers);
  for (double& x : values) x = std::pow(10.0, exponent(random));
  return values;
}

std::vector<double> random_bits() {
  std::mt19937_64 random(14);
  std::vector<double> values;
  while (values.size() < kNumbers) {
    const std::uint64_t bits = random();
    double x;
    std::memcpy(&x, &bits, sizeof x);
    if (std::isfinite(x)) values.push_back(x);
  }
  return values;
}

template <typename Write>
void run(benchmark::State& state, const std::vector<double>& values, Write write) {
  char text[estgraph::kShortestDecimalBytes];
  std::size_t characters = 0;
  for (auto _ : state) {
    for (const double x : values) {
      const char* end = write(text, x);
      characters += static_cast<std::size_t>(end - text);
      benchmark::DoNotOptimize(text);
    }
  }
  benchmark::DoNotOptimize(characters);
  state.counters["per_number"] = benchmark::Counter(
      static_cast<double>(state.iterations()) * static_cast<double>(values.size()),
      benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

char* shortest(char* out, double x) { return estgraph::write_shortest_decimal(out, x); }
char* to_chars(char* out, double x) { return std::to_chars(out, out + estgraph::kShortestDecimalBytes, x).ptr; }

void BM_Shortest(benchmark::State& state, std::vector<double> (*values)()) { run(state, values(), shortest); }
void BM_ToChars(benchmark::State& state, std::vector<double> (*values)()) { run(state, values(), to_chars); }

BENCHMARK_CAPTURE(BM_Shortest, estimates, estimates_like);
BENCHMARK_CAPTURE(BM_ToChars, estimates, estimates_like);
BENCHMARK_CAPTURE(BM_Shortest, uniform, uniform_in_log_scale);
BENCHMARK_CAPTURE(BM_ToChars, uniform, uniform_in_log_scale);
BENCHMARK_CAPTURE(BM_Shortest, bits, random_bits);
BENCHMARK_CAPTURE(BM_ToChars, bits, random_bits);

}  // namespace

BENCHMARK_MAIN();
