// estimation::MonteCarloConsistency and chi_square_average_band against published chi-square
// quantiles, hand-computed averages, and simulated NEES sequences (independent: spread factor
// ≈ 1 and the band holds 95 % of the time; AR(1)-correlated: the factor the theory predicts).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <limits>
#include <vector>

#include "estgraph/error.hpp"
#include "estgraph/estimation/monte_carlo_consistency.hpp"
#include "estgraph/random.hpp"
#include "../../plugins/sink/consistency/consistency_sink.hpp"
#include "filter_test_support.hpp"

using estgraph::estimation::chi_square_average_band;
using estgraph::estimation::MonteCarloConsistency;

TEST(ChiSquareAverageBand, MatchesPublishedQuantiles) {
  // NIST/SEMATECH e-Handbook, table 1.3.6.7.4: χ²(10) 0.025 / 0.975 quantiles 3.247 / 20.483,
  // χ²(1) 0.975 quantile 5.024, χ²(100) 0.025 / 0.975 quantiles 74.222 / 129.561.
  const auto ten = chi_square_average_band(10, 1, 0.95);
  EXPECT_NEAR(ten.low, 3.247, 5e-4);
  EXPECT_NEAR(ten.high, 20.483, 5e-4);
  EXPECT_NEAR(chi_square_average_band(1, 1, 0.95).high, 5.024, 5e-4);
  const auto hundred = chi_square_average_band(100, 4, 0.95);  // divided by the count
  EXPECT_NEAR(hundred.low, 74.222 / 4, 2e-4);
  EXPECT_NEAR(hundred.high, 129.561 / 4, 2e-4);
  EXPECT_TRUE(hundred.contains(25.0));
  EXPECT_FALSE(hundred.contains(33.0));
}

TEST(ChiSquareAverageBand, RejectsMeaninglessArguments) {
  EXPECT_THROW(chi_square_average_band(0, 1, 0.95), estgraph::ConfigError);
  EXPECT_THROW(chi_square_average_band(4, 0, 0.95), estgraph::ConfigError);
  EXPECT_THROW(chi_square_average_band(4, 1, 1.0), estgraph::ConfigError);
  EXPECT_THROW(MonteCarloConsistency(0.0), estgraph::ConfigError);
}

TEST(MonteCarloConsistency, HandComputedAverages) {
  // Two runs, T = 3, n = 2; epoch 2 of run 0 has no measurement.
  const double nan = std::numeric_limits<double>::quiet_NaN();
  MonteCarloConsistency tests(0.95);
  tests.add_run({99, 1, 2, 3}, {99, 0.5, nan, 1.5}, {0, 1, 0, 2}, 2);
  tests.add_run({99, 3, 4, 5}, {99, 1.0, 2.0, 3.0}, {0, 1, 2, 1}, 2);
  EXPECT_EQ(tests.runs(), 2);
  EXPECT_DOUBLE_EQ(tests.epochs(), 6);
  EXPECT_DOUBLE_EQ(tests.measurements(), 7);
  EXPECT_DOUBLE_EQ(tests.time_averaged_nees(), 18.0 / 6);
  EXPECT_DOUBLE_EQ(tests.time_averaged_nis(), 8.0 / 6);
  const auto nees_band = tests.time_averaged_nees_band();
  const auto expected = chi_square_average_band(12, 6, 0.95);
  EXPECT_DOUBLE_EQ(nees_band.low, expected.low);
  EXPECT_DOUBLE_EQ(tests.time_averaged_nis_band().high, chi_square_average_band(7, 6, 0.95).high);
  const auto average = tests.epoch_average_nees();
  ASSERT_EQ(average.size(), 4u);
  EXPECT_TRUE(std::isnan(average[0]));
  EXPECT_DOUBLE_EQ(average[1], 2.0);
  EXPECT_DOUBLE_EQ(average[3], 4.0);
  // Run means 2 and 4: t interval half width t_{0.975}(1) · s / √2 = 12.706 · √2 / √2.
  EXPECT_NEAR(tests.run_mean_interval(), 12.7062, 1e-4);
  // A run of another length: the per-epoch test no longer applies.
  tests.add_run({0, 2, 2}, {0, nan, nan}, {0, 0, 0}, 2);
  EXPECT_EQ(tests.epochs_inside(), -1);
  EXPECT_TRUE(tests.epoch_average_nees().empty());
  EXPECT_THROW(tests.add_run({0, 2}, {0, 1}, {0, 1}, 3), estgraph::ConfigError);  // other n
  EXPECT_THROW(tests.add_run({0, nan}, {0, 1}, {0, 1}, 2), estgraph::ConfigError);
  EXPECT_THROW(tests.add_run({0, 1}, {0}, {0, 1}, 2), estgraph::ConfigError);
}

namespace {
/// NEES of a consistent estimator of dimension n whose normalized error is an AR(1) process
/// with coefficient a per component: ε_t = |z_t|², z_t = a z_{t−1} + √(1 − a²) w_t.
std::vector<double> simulated_nees(int T, int n, double a, estgraph::Random& random) {
  std::vector<double> z(static_cast<size_t>(n));
  for (auto& component : z) component = random.normal();
  std::vector<double> nees(static_cast<size_t>(T + 1), 0.0);
  for (int t = 1; t <= T; ++t) {
    double sum = 0.0;
    for (auto& component : z) {
      component = a * component + std::sqrt(1.0 - a * a) * random.normal();
      sum += component * component;
    }
    nees[static_cast<size_t>(t)] = sum;
  }
  return nees;
}
}  // namespace

TEST(MonteCarloConsistency, IndependentNeesMeetsTheBandAtItsConfidence) {
  // 400 campaigns of 50 runs x 40 epochs, n = 3, independent in time: the time-averaged
  // NEES band must hold in 95 % of them (binomial σ 1.1 %: accept 91.5–98.5 %), the spread
  // factor must be 1.
  estgraph::Random random(2026);
  int inside = 0;
  double factor = 0.0;
  const int campaigns = 400;
  for (int c = 0; c < campaigns; ++c) {
    MonteCarloConsistency tests;
    for (int r = 0; r < 50; ++r) {
      const auto nees = simulated_nees(40, 3, 0.0, random);
      tests.add_run(nees, std::vector<double>(nees.size(), 0.0), std::vector<int>(nees.size(), 0), 3);
    }
    inside += tests.time_averaged_nees_band().contains(tests.time_averaged_nees());
    factor += tests.spread_factor() / campaigns;
  }
  std::printf("[consistency] independent NEES: band held in %d of %d campaigns, spread factor %.3f\n",
              inside, campaigns, factor);
  EXPECT_GE(inside, 366);
  EXPECT_LE(inside, 394);
  EXPECT_NEAR(factor, 1.0, 0.03);
}

TEST(MonteCarloConsistency, CorrelatedNeesShowsThePredictedSpreadFactor) {
  // AR(1) with a = 0.8 per component: corr(ε_t, ε_{t+k}) = a^{2k}, so for long runs the
  // variance of the run mean grows by Σ_k a^{2|k|} = (1 + a²)/(1 − a²) = 4.556 (factor 2.134).
  estgraph::Random random(7);
  MonteCarloConsistency tests;
  for (int r = 0; r < 2000; ++r) {
    const auto nees = simulated_nees(400, 2, 0.8, random);
    tests.add_run(nees, std::vector<double>(nees.size(), 0.0), std::vector<int>(nees.size(), 0), 2);
  }
  std::printf("[consistency] AR(1) a = 0.8: spread factor %.3f (theory 2.134 for T -> inf)\n",
              tests.spread_factor());
  EXPECT_NEAR(tests.time_averaged_nees(), 2.0, 0.02);
  EXPECT_NEAR(tests.spread_factor(), 2.134, 0.08);  // finite T and 2000 runs: ±3 %
}

namespace {
std::filesystem::path campaign_folder(const std::string& name,
                                      const std::vector<std::string>& run_files) {
  const auto folder = std::filesystem::temp_directory_path() / ("estgraph_test_consistency_" + name);
  std::filesystem::remove_all(folder);
  for (size_t r = 0; r < run_files.size(); ++r) {
    const auto run = folder / "runs" / ("run-000" + std::to_string(r));
    std::filesystem::create_directories(run);
    std::ofstream(run / "consistency_filter.csv") << run_files[r];
  }
  return folder;
}
}  // namespace

TEST(ConsistencySink, SummarizesTheRunFilesOfAFolder) {
  const std::string header =
      "# sink.consistency: filtered estimates of node 'filter', state_dimension=2\n"
      "epoch,time,nees,nis,m\n0,0,9,nan,0\n";
  const auto folder = campaign_folder(
      "good", {header + "1,1,1,0.5,1\n2,2,3,nan,0\n", header + "1,1,2,1.5,1\n2,2,2,1,1\n"});
  filter_test::RecordingReporter reporter;
  auto ctx = filter_test::context(reporter, "consistency");
  ctx.output_directory = folder;
  auto sink = filter_test::make<estgraph::plugins::ConsistencySink>({{"figure", filter_test::boolean(false)}});
  sink->summarize(estgraph::CampaignSummary{}, ctx);
  std::ifstream in(folder / "consistency.txt");
  std::stringstream text;
  text << in.rdbuf();
  // NEES: (1 + 3 + 2 + 2) / 4 = 2, NIS: (0.5 + 1.5 + 1) / 4 = 0.75 over 3 measurements.
  EXPECT_NE(text.str().find("node 'filter': 2 runs, 4 epochs in all, state dimension n = 2"),
            std::string::npos) << text.str();
  EXPECT_NE(text.str().find("time-averaged NEES 2.0000"), std::string::npos) << text.str();
  EXPECT_NE(text.str().find("time-averaged NIS  0.7500"), std::string::npos) << text.str();
  EXPECT_TRUE(std::filesystem::exists(folder / "consistency_epochs.csv"));
}

TEST(ConsistencySink, AnUnreadableRunFileNamesFileLineAndColumn) {
  const std::string header =
      "# sink.consistency: filtered estimates of node 'filter', state_dimension=2\n"
      "epoch,time,nees,nis,m\n0,0,9,nan,0\n";
  filter_test::RecordingReporter reporter;
  auto ctx = filter_test::context(reporter, "consistency");
  auto sink = filter_test::make<estgraph::plugins::ConsistencySink>();
  const auto expect_error = [&](const std::string& file, const std::string& expected) {
    ctx.output_directory = campaign_folder("bad", {file});
    try {
      sink->summarize(estgraph::CampaignSummary{}, ctx);
      ADD_FAILURE() << "expected DataError for " << expected;
    } catch (const estgraph::DataError& e) {
      EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
    }
  };
  expect_error(header + "1,1,abc,0.5,1\n", "consistency_filter.csv:4: 'abc' is not a number (column 3)");
  expect_error(header + "1,1,2,0.5\n", "consistency_filter.csv:4: expected 5 columns (epoch, time, nees, nis, m), got 4");
  expect_error("epoch,time,nees,nis,m\n0,0,1,nan,0\n", "no '# state_dimension=<n>' line");
}
