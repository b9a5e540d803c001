#include "estgraph/estimation/chain_statistics.hpp"

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "estgraph/error.hpp"
#include "estgraph/estimation/cholesky_factorization.hpp"
#include "squared_mahalanobis.hpp"

namespace estgraph::estimation {

EstimateChoice estimate_choice(const Parameters& params, const std::string& name) {
  const std::string& choice = params.string(name);
  if (choice == "filtered") return EstimateChoice::Filtered;
  if (choice == "smoothed") return EstimateChoice::Smoothed;
  if (choice == "auto") return EstimateChoice::Automatic;
  params.fail(name, "expected auto, filtered or smoothed, got '" + choice + "'");
}

std::optional<EstimateSeries> select_estimates(const ChainResult& chain, EstimateChoice choice) {
  const bool smoothed_available = chain.smoother != nullptr && !chain.smoother->smoothed_mean.empty();
  const bool filtered_available = chain.filter != nullptr && !chain.filter->filtered_mean.empty();
  const bool use_smoothed =
      choice == EstimateChoice::Smoothed ||
      (choice == EstimateChoice::Automatic && smoothed_available);
  if (use_smoothed) {
    if (!smoothed_available) return std::nullopt;
    return EstimateSeries{&chain.smoother->smoothed_mean, &chain.smoother->smoothed_covariance,
                          "smoothed"};
  }
  if (!filtered_available) return std::nullopt;
  return EstimateSeries{&chain.filter->filtered_mean, &chain.filter->filtered_covariance,
                        "filtered"};
}

namespace {

/// eᵀ P⁻¹ e where the fast loop refused P: CholeskyFactorization throws the message naming
/// `what` and the epoch, or, for a borderline P Eigen's LLT still accepts, gives the factor
/// (allocating; failure path only).
double squared_mahalanobis_checked(const Eigen::Ref<const Eigen::MatrixXd>& P, const double* e, const char* what,
                                   int epoch) {
  CholeskyFactorization factor;
  factor.compute(P, what, epoch);
  Eigen::VectorXd whitened = Eigen::Map<const Eigen::VectorXd>(e, P.rows());
  factor.solve_lower_in_place(whitened);
  return whitened.squaredNorm();
}

/// " of node '<node>'" for messages, so that a sink with several inputs says which one failed.
std::string of_node(const ChainResult& chain) {
  return chain.node.empty() ? std::string() : " of node '" + chain.node + "'";
}

[[noreturn]] void throw_wrong_size(const std::string& what, int epoch, Eigen::Index rows, Eigen::Index cols,
                                   Eigen::Index expected) {
  throw DataError(what + " at epoch " + std::to_string(epoch) + " is " + std::to_string(rows) + " x " +
                  std::to_string(cols) + ", expected " + std::to_string(expected) + " x " + std::to_string(expected));
}

}  // namespace

ChainStatistics compute_chain_statistics(const ChainResult& chain, const EstimateSeries& estimates,
                                         StatisticsParts parts, EpochSeries series) {
  ChainStatistics stats;
  const auto& mean = *estimates.mean;
  const auto& covariance = *estimates.covariance;
  const int count = static_cast<int>(mean.size());
  if (count == 0) return stats;
  const Eigen::Index n = mean[0].size();
  const bool keep_series = series == EpochSeries::Kept;
  if (keep_series) {
    if (chain.filter != nullptr && chain.filter->time.size() == mean.size())
      stats.time = chain.filter->time;
    else if (chain.model != nullptr && chain.model->epoch_count() + 1 == count)
      for (int t = 0; t < count; ++t) stats.time.push_back(chain.model->epoch_time(t));
    else
      for (int t = 0; t < count; ++t) stats.time.push_back(t);
  }

  std::vector<double> scratch;  // for sizes above the unrolled ones
  const Eigen::MatrixXd* truth = chain.model != nullptr ? chain.model->true_states() : nullptr;
  if (truth != nullptr && truth->rows() == n && truth->cols() == count) {
    stats.has_truth = true;
    if (keep_series) stats.nees.resize(static_cast<size_t>(count));
    stats.rmse = Eigen::VectorXd::Zero(n);
    const std::string what = estimates.label + " covariance" + of_node(chain);
    if (static_cast<int>(covariance.size()) != count)
      throw DataError(what + " has " + std::to_string(covariance.size()) + " entries, expected " +
                      std::to_string(count) + " (one per mean)");
    Eigen::VectorXd error(n);
    double sum = 0.0;
    for (int t = 0; t < count; ++t) {
      const auto x = mean[static_cast<size_t>(t)];
      const auto P = covariance[static_cast<size_t>(t)];
      if (x.size() != n)
        throw DataError(estimates.label + " mean" + of_node(chain) + " at epoch " + std::to_string(t) + " has size " +
                        std::to_string(x.size()) + ", expected " + std::to_string(n) + " (the size at epoch 0)");
      if (P.rows() != n || P.cols() != n) throw_wrong_size(what, t, P.rows(), P.cols(), n);
      error = x - truth->col(t);
      stats.rmse += error.cwiseAbs2();
      double nees;
      if (!detail::squared_mahalanobis(P.data(), error.data(), static_cast<int>(n), scratch, nees))
        nees = squared_mahalanobis_checked(P, error.data(), what.c_str(), t);
      if (keep_series) stats.nees[static_cast<size_t>(t)] = nees;
      sum += nees;
    }
    stats.rmse = (stats.rmse / count).cwiseSqrt();
    stats.mean_nees = sum / count;
  }

  if (parts == StatisticsParts::All && chain.filter != nullptr &&
      static_cast<int>(chain.filter->innovation.size()) == count) {
    const FilterResult& filter = *chain.filter;
    const std::string what = "innovation covariance S_t" + of_node(chain);
    if (static_cast<int>(filter.innovation_covariance.size()) != count)
      throw DataError(what + " has " + std::to_string(filter.innovation_covariance.size()) +
                      " entries, expected " + std::to_string(count) + " (one per innovation)");
    stats.has_innovations = true;
    if (keep_series) {
      stats.nis.assign(static_cast<size_t>(count), std::numeric_limits<double>::quiet_NaN());
      stats.measurement_count.assign(static_cast<size_t>(count), 0);
    }
    double sum = 0.0;
    long measured_epochs = 0, measurements = 0;
    for (int t = 1; t < count; ++t) {
      const auto r = filter.innovation[static_cast<size_t>(t)];
      const int m = static_cast<int>(r.size());
      if (keep_series) stats.measurement_count[static_cast<size_t>(t)] = m;
      if (m == 0) continue;
      const auto S = filter.innovation_covariance[static_cast<size_t>(t)];
      if (S.rows() != m || S.cols() != m) throw_wrong_size(what, t, S.rows(), S.cols(), m);
      double nis;
      if (!detail::squared_mahalanobis(S.data(), r.data(), m, scratch, nis))
        nis = squared_mahalanobis_checked(S, r.data(), what.c_str(), t);
      if (keep_series) stats.nis[static_cast<size_t>(t)] = nis;
      sum += nis;
      ++measured_epochs;
      measurements += m;
    }
    stats.mean_nis = measured_epochs > 0 ? sum / measured_epochs
                                         : std::numeric_limits<double>::quiet_NaN();
    stats.nis_per_measurement =
        measurements > 0 ? sum / measurements : std::numeric_limits<double>::quiet_NaN();
  }
  return stats;
}

}  // namespace estgraph::estimation
