// sink.estimates_csv and sink.summary_metrics (classes compiled in) on a KF + RTS chain of the
// linear-Gaussian fixture: every written number is recomputed here directly (explicit inverses
// for NEES and NIS, sums for RMSE) and compared.
#include <gtest/gtest.h>

#include <Eigen/LU>
#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>

#include "../../plugins/sink/estimates_csv/estimates_csv_sink.hpp"
#include "../../plugins/sink/summary_metrics/summary_metrics_sink.hpp"
#include "../support/test_folder.hpp"
#include "linear_gaussian_fixture.hpp"

namespace {

std::vector<std::vector<std::string>> read_csv(const std::filesystem::path& path) {
  std::ifstream file(path);
  std::vector<std::vector<std::string>> rows;
  std::string line;
  while (std::getline(file, line)) {
    std::vector<std::string> fields;
    std::stringstream stream(line);
    std::string field;
    while (std::getline(stream, field, ',')) fields.push_back(field);
    rows.push_back(fields);
  }
  return rows;
}

class RecordingReporter final : public estgraph::Reporter {
 public:
  void progress(const std::string&, std::int64_t, std::int64_t, const std::string&) override {}
  void warning(const std::string&, const std::string& message) override {
    warnings.push_back(message);
  }
  void count(const std::string&, const std::string&, double) override {}
  std::vector<std::string> warnings;
};

/// sink.estimates_csv with its default parameters on `chains`.
void write_estimates(const std::vector<estgraph::ChainResult>& chains, const estgraph::RunContext& context) {
  estgraph::plugins::EstimatesCsvSink csv(test_support::make_parameters(
      estgraph::plugins::EstimatesCsvSink::manifest(), {}, "csv"));
  estgraph::Metrics unused;
  csv.consume(chains, context, unused);
}

}  // namespace

TEST(Sinks, EstimatesCsvAndSummaryMetricsMatchDirectComputations) {
  using estgraph::Value;
  auto model = fixture::simulate_and_bind(
      30, 31, {{"observed_rows", Value::list({Value::list({Value::integer(0), Value::integer(2)}),
                                              Value::list({})})}});
  const fixture::Estimates e = fixture::run_kalman_rts(*model);
  const Eigen::MatrixXd truth = *model->data().true_states;

  estgraph::ChainResult kf, rts, source;
  kf.node = "kf";
  kf.kind = estgraph::PluginKind::Filter;
  kf.data = &model->data();
  kf.model = model.get();
  kf.filter = &e.filter;
  rts = kf;
  rts.node = "rts";
  rts.kind = estgraph::PluginKind::Smoother;
  rts.smoother = &e.smoother;
  source.node = "data";
  source.kind = estgraph::PluginKind::Source;
  source.data = &model->data();

  const std::filesystem::path out =
      std::filesystem::temp_directory_path() / "estgraph_test_linear_gaussian_sinks";
  std::filesystem::remove_all(out);
  std::filesystem::create_directories(out);
  RecordingReporter reporter;
  estgraph::RunContext context;
  context.reporter = &reporter;
  context.node = "csv";
  context.output_directory = out;
  write_estimates({kf, rts, source}, context);
  ASSERT_EQ(reporter.warnings.size(), 1u);  // the source has no estimates
  EXPECT_NE(reporter.warnings[0].find("'data'"), std::string::npos);

  for (const auto* chain : {&kf, &rts}) {
    const bool smoothed = chain->smoother != nullptr;
    const auto& mean = smoothed ? e.smoother.smoothed_mean : e.filter.filtered_mean;
    const auto& covariance = smoothed ? e.smoother.smoothed_covariance : e.filter.filtered_covariance;
    const auto rows = read_csv(out / (chain->node + "_estimates.csv"));
    ASSERT_EQ(rows.size(), 32u);  // header + epochs 0..30
    const std::vector<std::string> expected_header = {
        "time[s]", "px[m]", "py[m]", "vx[m/s]", "vy[m/s]", "sigma_px[m]", "sigma_py[m]",
        "sigma_vx[m/s]", "sigma_vy[m/s]", "true_px[m]", "true_py[m]", "true_vx[m/s]",
        "true_vy[m/s]", "nees", "measurements", "nis"};
    EXPECT_EQ(rows[0], expected_header);
    for (int t = 0; t <= 30; ++t) {
      const auto& row = rows[static_cast<size_t>(t + 1)];
      ASSERT_EQ(row.size(), expected_header.size());
      EXPECT_EQ(std::stod(row[0]), t * fixture::dt);
      for (int i = 0; i < 4; ++i) {
        EXPECT_EQ(std::stod(row[static_cast<size_t>(1 + i)]), mean[t][i]);  // exact round trip
        EXPECT_EQ(std::stod(row[static_cast<size_t>(5 + i)]), std::sqrt(covariance[t](i, i)));
        EXPECT_EQ(std::stod(row[static_cast<size_t>(9 + i)]), truth(i, t));
      }
      const Eigen::VectorXd error = mean[t] - truth.col(t);
      const double nees = error.dot(covariance[t].inverse() * error);
      EXPECT_NEAR(std::stod(row[13]), nees, 1e-10 * nees);
      const int m = model->measurement_dimension(t == 0 ? 1 : t) * (t > 0);
      EXPECT_EQ(std::stoi(row[14]), m);
      if (m == 0) {
        EXPECT_EQ(row[15], "nan");
      } else {
        const auto r = e.filter.innovation[t];
        const double nis = r.dot(e.filter.innovation_covariance[t].inverse() * r);
        EXPECT_NEAR(std::stod(row[15]), nis, 1e-10 * nis);
      }
    }
  }

  // Summary metrics, incl. a learner chain with a learned Θ.
  estgraph::LearnerResult learned;
  learned.parameters = Eigen::Vector2d(0.31, -0.18);
  learned.parameter_names = {"ax", "ay"};
  learned.iterations = 12;
  learned.converged = true;
  estgraph::ChainResult em = rts;
  em.node = "em";
  em.kind = estgraph::PluginKind::Learner;
  em.learner = &learned;
  estgraph::plugins::SummaryMetricsSink summary(test_support::make_parameters(
      estgraph::plugins::SummaryMetricsSink::manifest(), {}, "metrics"));
  estgraph::Metrics metrics;
  summary.consume({kf, rts, em}, context, metrics);
  EXPECT_EQ(metrics.at("kf.log_likelihood"), e.filter.log_likelihood);
  const std::vector<std::string> names = {"px[m]", "py[m]", "vx[m/s]", "vy[m/s]"};
  for (const auto* chain : {&kf, &rts}) {
    const auto& mean = chain->smoother ? e.smoother.smoothed_mean : e.filter.filtered_mean;
    const auto& covariance =
        chain->smoother ? e.smoother.smoothed_covariance : e.filter.filtered_covariance;
    double nees = 0.0;
    for (int i = 0; i < 4; ++i) {
      double sum = 0.0;
      for (int t = 0; t <= 30; ++t) sum += std::pow(mean[t][i] - truth(i, t), 2);
      EXPECT_NEAR(metrics.at(chain->node + ".rmse." + names[static_cast<size_t>(i)]),
                  std::sqrt(sum / 31), 1e-12);
    }
    for (int t = 0; t <= 30; ++t) {
      const Eigen::VectorXd error = mean[t] - truth.col(t);
      nees += error.dot(covariance[t].inverse() * error) / 31;
    }
    EXPECT_NEAR(metrics.at(chain->node + ".mean_nees"), nees, 1e-10 * nees);
  }
  double nis = 0.0;
  int measured = 0, measurements = 0;
  for (int t = 1; t <= 30; ++t) {
    const auto r = e.filter.innovation[t];
    if (r.size() == 0) continue;
    nis += r.dot(e.filter.innovation_covariance[t].inverse() * r);
    ++measured;
    measurements += static_cast<int>(r.size());
  }
  EXPECT_EQ(measured, 15);
  EXPECT_NEAR(metrics.at("kf.mean_nis"), nis / measured, 1e-10);
  EXPECT_NEAR(metrics.at("kf.nis_per_measurement"), nis / measurements, 1e-10);
  EXPECT_EQ(metrics.at("em.theta.ax"), 0.31);
  EXPECT_NEAR(metrics.at("em.theta_error.ax"), 0.31 - fixture::theta()[0], 1e-15);
  EXPECT_NEAR(metrics.at("em.theta_error.ay"), -0.18 - fixture::theta()[1], 1e-15);
  EXPECT_EQ(metrics.at("em.iterations"), 12);
  EXPECT_EQ(metrics.at("em.converged"), 1.0);
  std::filesystem::remove_all(out);
}

// A file longer than the sink's write block (256 KiB: ~2 900 rows of this chain), so that rows
// go out in several blocks: byte for byte the text built here from std::to_chars, "nan" for a
// NaN, rows in order, nothing lost or repeated at the blocks' seams.
TEST(Sinks, EstimatesCsvOfALongRunIsTheToCharsTextAcrossWriteBlocksAndThreads) {
  constexpr int kEpochs = 6000;
  auto model = fixture::simulate_and_bind(kEpochs, 32);
  const fixture::Estimates e = fixture::run_kalman_rts(*model);
  const Eigen::MatrixXd truth = *model->data().true_states;
  estgraph::ChainResult rts;
  rts.node = "rts";
  rts.kind = estgraph::PluginKind::Smoother;
  rts.data = &model->data();
  rts.model = model.get();
  rts.filter = &e.filter;
  rts.smoother = &e.smoother;

  const std::filesystem::path out = estgraph::testing::test_folder("estgraph_test_linear_gaussian_sinks");
  RecordingReporter reporter;
  estgraph::RunContext context;
  context.reporter = &reporter;
  context.node = "csv";
  context.output_directory = out;

  const estgraph::estimation::ChainStatistics stats = estgraph::estimation::compute_chain_statistics(
      rts, *estgraph::estimation::select_estimates(rts, estgraph::estimation::EstimateChoice::Smoothed));
  std::string expected =
      "time[s],px[m],py[m],vx[m/s],vy[m/s],sigma_px[m],sigma_py[m],sigma_vx[m/s],sigma_vy[m/s],"
      "true_px[m],true_py[m],true_vx[m/s],true_vy[m/s],nees,measurements,nis\n";
  const auto append = [&](double x) {
    char text[64];
    if (std::isnan(x)) expected += "nan";
    else expected.append(text, std::to_chars(text, text + sizeof text, x).ptr);
  };
  for (int t = 0; t <= kEpochs; ++t) {
    append(t * fixture::dt);
    for (int i = 0; i < 4; ++i) expected += ',', append(e.smoother.smoothed_mean[t][i]);
    for (int i = 0; i < 4; ++i) expected += ',', append(std::sqrt(e.smoother.smoothed_covariance[t](i, i)));
    for (int i = 0; i < 4; ++i) expected += ',', append(truth(i, t));
    expected += ',', append(stats.nees[static_cast<size_t>(t)]);
    expected += ',' + std::to_string(stats.measurement_count[static_cast<size_t>(t)]) + ',';
    append(stats.nis[static_cast<size_t>(t)]);
    expected += '\n';
  }
  ASSERT_GT(expected.size(), 3u * 256 * 1024);
  // On 1 thread in 256 KiB blocks; on 2 and 3 (RunContext::threads) in blocks of 4 096 rows
  // formatted at once: the same bytes.
  for (const int threads : {1, 2, 3}) {
    SCOPED_TRACE("threads " + std::to_string(threads));
    context.threads = threads;
    write_estimates({rts}, context);
    std::ifstream file(out / "rts_estimates.csv", std::ios::binary);
    const std::string written((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
    ASSERT_EQ(written.size(), expected.size());
    EXPECT_TRUE(written == expected) << "first difference at byte "
                                     << std::mismatch(written.begin(), written.end(), expected.begin()).first - written.begin();
  }
}
