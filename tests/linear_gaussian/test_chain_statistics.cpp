// estimation::compute_chain_statistics (NEES, NIS, RMSE of a chain) on random chains of every
// state size the fast path unrolls (1..8) and beyond (the run-time form), against an
// independent reference: eᵀ P⁻¹ e from Eigen's LDLᵀ in long double. Plus the bad inputs it
// reports (non-positive-definite or non-finite covariance, wrong sizes), each with its message.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

#include "../support/exception_message.hpp"
#include "estgraph/error.hpp"
#include "estgraph/estimation/chain_statistics.hpp"
#include "estgraph/model.hpp"

namespace {

using LongMatrix = Eigen::Matrix<long double, Eigen::Dynamic, Eigen::Dynamic>;
using LongVector = Eigen::Matrix<long double, Eigen::Dynamic, 1>;

/// The model side of a chain as compute_chain_statistics reads it: dimensions, epoch times
/// and the truth. The filtering interface is not used by the statistics and throws.
class KnownTruthModel final : public estgraph::Model {
 public:
  KnownTruthModel(Eigen::MatrixXd truth) : truth_(std::move(truth)) {}
  void bind(estgraph::DataSetPtr) override { unused(); }
  const estgraph::DataSet& data() const override { return data_; }
  int state_dimension() const override { return static_cast<int>(truth_.rows()); }
  int epoch_count() const override { return static_cast<int>(truth_.cols()) - 1; }
  double epoch_time(int t) const override { return 0.5 * t; }
  const Eigen::VectorXd& initial_mean() const override { unused(); }
  const Eigen::MatrixXd& initial_covariance() const override { unused(); }
  void propagate(int, const Eigen::Ref<const Eigen::MatrixXd>&, Eigen::Ref<Eigen::MatrixXd>) const override { unused(); }
  const Eigen::MatrixXd& process_noise(int) const override { unused(); }
  int measurement_dimension(int) const override { unused(); }
  const Eigen::VectorXd& measurement(int) const override { unused(); }
  void measure(int, const Eigen::Ref<const Eigen::MatrixXd>&, Eigen::Ref<Eigen::MatrixXd>) const override { unused(); }
  const Eigen::MatrixXd& measurement_noise(int) const override { unused(); }
  const Eigen::MatrixXd* true_states() const override { return &truth_; }

 private:
  [[noreturn]] static void unused() { throw std::logic_error("not used by compute_chain_statistics"); }
  Eigen::MatrixXd truth_;
  estgraph::DataSet data_;
};

/// A random symmetric positive-definite k x k matrix, condition number below ~10³.
Eigen::MatrixXd random_covariance(int k, std::mt19937_64& random) {
  std::normal_distribution<double> normal;
  Eigen::MatrixXd A(k, k);
  for (Eigen::Index i = 0; i < A.size(); ++i) A.data()[i] = normal(random);
  return A * A.transpose() / k + 0.05 * Eigen::MatrixXd::Identity(k, k);
}

Eigen::VectorXd random_vector(int k, double scale, std::mt19937_64& random) {
  std::normal_distribution<double> normal(0.0, scale);
  Eigen::VectorXd v(k);
  for (Eigen::Index i = 0; i < k; ++i) v[i] = normal(random);
  return v;
}

long double reference_squared_mahalanobis(const Eigen::MatrixXd& P, const Eigen::VectorXd& e) {
  const LongMatrix P_long = P.cast<long double>();
  const LongVector e_long = e.cast<long double>();
  const LongVector solved = P_long.ldlt().solve(e_long);
  return e_long.dot(solved);
}

/// A chain of T + 1 epochs of state size n with measurements of size (t mod 11) (0 = none,
/// so that the unrolled sizes and the run-time form all occur).
struct RandomChain {
  RandomChain(int n, int T, std::uint64_t seed) : random(seed) {
    Eigen::MatrixXd states(n, T + 1);
    for (int t = 0; t <= T; ++t) {
      states.col(t) = random_vector(n, 100.0, random);
      filter.time.push_back(0.5 * t);
      const Eigen::MatrixXd P = random_covariance(n, random);
      filter.filtered_covariance.push_back(P);
      filter.filtered_mean.push_back(states.col(t) + random_vector(n, 1.0, random));
      const int m = t == 0 ? 0 : t % 11;
      filter.innovation.push_back(random_vector(m, 3.0, random));
      filter.innovation_covariance.push_back(m == 0 ? Eigen::MatrixXd(0, 0) : random_covariance(m, random));
    }
    model = std::make_unique<KnownTruthModel>(states);
    chain.node = "filter";
    chain.kind = estgraph::PluginKind::Filter;
    chain.model = model.get();
    chain.filter = &filter;
  }
  estgraph::estimation::EstimateSeries estimates() const {
    return {&filter.filtered_mean, &filter.filtered_covariance, "filtered"};
  }

  std::mt19937_64 random;
  estgraph::FilterResult filter;
  std::unique_ptr<KnownTruthModel> model;
  estgraph::ChainResult chain;
};

constexpr double kRelativeTolerance = 1e-12;

/// `series` with entry t replaced by `value` of another shape (assigning to series[t], a Map,
/// cannot change its size).
template <class Plain, class Value>
estgraph::EpochArray<Plain> with_entry(const estgraph::EpochArray<Plain>& series, std::size_t t, const Value& value) {
  estgraph::EpochArray<Plain> out;
  for (std::size_t k = 0; k < series.size(); ++k) {
    if (k == t) out.push_back(value);
    else out.push_back(series[k]);
  }
  return out;
}

}  // namespace

TEST(ChainStatistics, NeesNisAndRmseMatchLongDoubleLdltForEveryStateSize) {
  const int T = 40;
  for (const int n : {1, 2, 3, 4, 5, 6, 7, 8, 9, 12}) {
    SCOPED_TRACE("n = " + std::to_string(n));
    const RandomChain c(n, T, 100 + static_cast<std::uint64_t>(n));
    const auto stats = estgraph::estimation::compute_chain_statistics(c.chain, c.estimates());
    ASSERT_TRUE(stats.has_truth);
    ASSERT_TRUE(stats.has_innovations);
    ASSERT_EQ(stats.nees.size(), static_cast<std::size_t>(T + 1));
    const Eigen::MatrixXd& truth = *c.model->true_states();
    long double nees_sum = 0.0L, nis_sum = 0.0L;
    LongVector squared_error = LongVector::Zero(n);
    long measured = 0, measurements = 0;
    for (int t = 0; t <= T; ++t) {
      const std::size_t k = static_cast<std::size_t>(t);
      const Eigen::VectorXd error = c.filter.filtered_mean[k] - truth.col(t);
      squared_error += error.cast<long double>().cwiseAbs2();
      const long double nees = reference_squared_mahalanobis(c.filter.filtered_covariance[k], error);
      EXPECT_NEAR(stats.nees[k], static_cast<double>(nees), kRelativeTolerance * static_cast<double>(nees)) << "t = " << t;
      nees_sum += nees;
      const int m = static_cast<int>(c.filter.innovation[k].size());
      EXPECT_EQ(stats.measurement_count[k], m);
      EXPECT_DOUBLE_EQ(stats.time[k], 0.5 * t);
      if (m == 0) {
        EXPECT_TRUE(std::isnan(stats.nis[k])) << "t = " << t;
        continue;
      }
      const long double nis = reference_squared_mahalanobis(c.filter.innovation_covariance[k], c.filter.innovation[k]);
      EXPECT_NEAR(stats.nis[k], static_cast<double>(nis), kRelativeTolerance * static_cast<double>(nis)) << "t = " << t;
      nis_sum += nis;
      ++measured;
      measurements += m;
    }
    const double mean_nees = static_cast<double>(nees_sum / (T + 1));
    EXPECT_NEAR(stats.mean_nees, mean_nees, kRelativeTolerance * mean_nees);
    const double mean_nis = static_cast<double>(nis_sum / measured);
    EXPECT_NEAR(stats.mean_nis, mean_nis, kRelativeTolerance * mean_nis);
    const double per_measurement = static_cast<double>(nis_sum / measurements);
    EXPECT_NEAR(stats.nis_per_measurement, per_measurement, kRelativeTolerance * per_measurement);
    for (int i = 0; i < n; ++i) {
      const double rmse = static_cast<double>(std::sqrt(squared_error[i] / (T + 1)));
      EXPECT_NEAR(stats.rmse[i], rmse, kRelativeTolerance * rmse) << "state " << i;
    }
  }
}

TEST(ChainStatistics, WithoutEpochSeriesTheMeansAreTheSameAndTheSeriesEmpty) {
  using estgraph::estimation::EpochSeries;
  using estgraph::estimation::StatisticsParts;
  const RandomChain c(4, 30, 7);
  const auto full = estgraph::estimation::compute_chain_statistics(c.chain, c.estimates());
  const auto summary =
      estgraph::estimation::compute_chain_statistics(c.chain, c.estimates(), StatisticsParts::All, EpochSeries::Omitted);
  EXPECT_TRUE(summary.time.empty());
  EXPECT_TRUE(summary.nees.empty());
  EXPECT_TRUE(summary.nis.empty());
  EXPECT_TRUE(summary.measurement_count.empty());
  EXPECT_EQ(summary.mean_nees, full.mean_nees);
  EXPECT_EQ(summary.mean_nis, full.mean_nis);
  EXPECT_EQ(summary.nis_per_measurement, full.nis_per_measurement);
  EXPECT_EQ(summary.rmse, full.rmse);
  const auto estimates_only = estgraph::estimation::compute_chain_statistics(
      c.chain, c.estimates(), StatisticsParts::EstimatesOnly, EpochSeries::Omitted);
  EXPECT_FALSE(estimates_only.has_innovations);
  EXPECT_EQ(estimates_only.mean_nees, full.mean_nees);
}

TEST(ChainStatistics, ANearlySingularCovarianceStillGivesTheReferenceNees) {
  // Eigenvalues 1e-9 and ~2: positive definite, but only just.
  RandomChain c(2, 3, 11);
  Eigen::MatrixXd P(2, 2);
  P << 1.0, 1.0 - 1e-9, 1.0 - 1e-9, 1.0;
  c.filter.filtered_covariance[2] = P;
  const auto stats = estgraph::estimation::compute_chain_statistics(c.chain, c.estimates());
  const Eigen::VectorXd error = c.filter.filtered_mean[2] - c.model->true_states()->col(2);
  const double reference = static_cast<double>(reference_squared_mahalanobis(P, error));
  EXPECT_NEAR(stats.nees[2], reference, 1e-6 * reference);  // condition number ~2e9
}

TEST(ChainStatistics, ACovarianceThatIsNotPositiveDefiniteNamesTheEpoch) {
  RandomChain c(4, 5, 3);
  Eigen::MatrixXd P = Eigen::MatrixXd::Identity(4, 4);
  P(3, 3) = -2.0;
  c.filter.filtered_covariance[4] = P;
  EXPECT_EQ(test_support::message_of<estgraph::NumericalError>(
                [&] { estgraph::estimation::compute_chain_statistics(c.chain, c.estimates()); }),
            "filtered covariance of node 'filter' at epoch 4 is not positive definite (smallest eigenvalue -2, size 4)");
}

TEST(ChainStatistics, ANonFiniteCovarianceEntryNamesTheEpochAndEntry) {
  RandomChain c(3, 5, 4);
  c.filter.filtered_covariance[2](2, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(test_support::message_of<estgraph::NumericalError>(
                [&] { estgraph::estimation::compute_chain_statistics(c.chain, c.estimates()); }),
            "filtered covariance of node 'filter' at epoch 2 has a non-finite entry (nan at (2, 1), size 3)");
}

TEST(ChainStatistics, AnInnovationCovarianceThatIsNotPositiveDefiniteNamesTheEpoch) {
  RandomChain c(4, 5, 5);
  Eigen::MatrixXd S = Eigen::MatrixXd::Identity(3, 3);  // innovation 3 has 3 entries
  S(1, 1) = 0.0;
  c.filter.innovation_covariance[3] = S;
  EXPECT_EQ(test_support::message_of<estgraph::NumericalError>(
                [&] { estgraph::estimation::compute_chain_statistics(c.chain, c.estimates()); }),
            "innovation covariance S_t of node 'filter' at epoch 3 is not positive definite (smallest eigenvalue 0, size 3)");
}

TEST(ChainStatistics, ACovarianceOfTheWrongSizeNamesTheEpoch) {
  RandomChain c(4, 5, 6);
  c.filter.filtered_covariance = with_entry(c.filter.filtered_covariance, 5, Eigen::MatrixXd::Identity(3, 3));
  EXPECT_EQ(test_support::message_of<estgraph::DataError>(
                [&] { estgraph::estimation::compute_chain_statistics(c.chain, c.estimates()); }),
            "filtered covariance of node 'filter' at epoch 5 is 3 x 3, expected 4 x 4");
}

TEST(ChainStatistics, AMeanOfTheWrongSizeNamesTheEpoch) {
  RandomChain c(4, 5, 8);
  c.filter.filtered_mean = with_entry(c.filter.filtered_mean, 1, Eigen::VectorXd::Zero(5));
  EXPECT_EQ(test_support::message_of<estgraph::DataError>(
                [&] { estgraph::estimation::compute_chain_statistics(c.chain, c.estimates()); }),
            "filtered mean of node 'filter' at epoch 1 has size 5, expected 4 (the size at epoch 0)");
}

TEST(ChainStatistics, AnInnovationCovarianceOfTheWrongSizeNamesTheEpoch) {
  RandomChain c(4, 5, 9);
  // innovation 2 has 2 entries
  c.filter.innovation_covariance = with_entry(c.filter.innovation_covariance, 2, Eigen::MatrixXd::Identity(3, 3));
  EXPECT_EQ(test_support::message_of<estgraph::DataError>(
                [&] { estgraph::estimation::compute_chain_statistics(c.chain, c.estimates()); }),
            "innovation covariance S_t of node 'filter' at epoch 2 is 3 x 3, expected 2 x 2");
}

TEST(ChainStatistics, FewerCovariancesThanMeansIsReported) {
  RandomChain c(2, 5, 10);
  estgraph::EpochMatrices shorter;
  for (int t = 0; t < 5; ++t) shorter.push_back(c.filter.filtered_covariance[static_cast<std::size_t>(t)]);
  c.filter.filtered_covariance = shorter;
  EXPECT_EQ(test_support::message_of<estgraph::DataError>(
                [&] { estgraph::estimation::compute_chain_statistics(c.chain, c.estimates()); }),
            "filtered covariance of node 'filter' has 5 entries, expected 6 (one per mean)");
}

TEST(ChainStatistics, FewerInnovationCovariancesThanInnovationsIsReported) {
  RandomChain c(2, 5, 12);
  estgraph::EpochMatrices shorter;
  for (int t = 0; t < 4; ++t) shorter.push_back(c.filter.innovation_covariance[static_cast<std::size_t>(t)]);
  c.filter.innovation_covariance = shorter;
  EXPECT_EQ(test_support::message_of<estgraph::DataError>(
                [&] { estgraph::estimation::compute_chain_statistics(c.chain, c.estimates()); }),
            "innovation covariance S_t of node 'filter' has 4 entries, expected 6 (one per innovation)");
}
