#include "estgraph/estimation/chain_statistics.hpp"

#include <cmath>
#include <limits>

#include "estgraph/error.hpp"
#include "estgraph/estimation/cholesky_factorization.hpp"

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

ChainStatistics compute_chain_statistics(const ChainResult& chain, const EstimateSeries& estimates) {
  return compute_chain_statistics(chain, estimates, StatisticsParts::All);
}

ChainStatistics compute_chain_statistics(const ChainResult& chain, const EstimateSeries& estimates,
                                         StatisticsParts parts) {
  ChainStatistics stats;
  const auto& mean = *estimates.mean;
  const auto& covariance = *estimates.covariance;
  const int count = static_cast<int>(mean.size());
  if (count == 0) return stats;
  const Eigen::Index n = mean[0].size();
  if (chain.filter != nullptr && chain.filter->time.size() == mean.size())
    stats.time = chain.filter->time;
  else if (chain.model != nullptr && chain.model->epoch_count() + 1 == count)
    for (int t = 0; t < count; ++t) stats.time.push_back(chain.model->epoch_time(t));
  else
    for (int t = 0; t < count; ++t) stats.time.push_back(t);

  CholeskyFactorization factor;
  Eigen::VectorXd error(n);

  std::optional<Eigen::MatrixXd> truth;
  if (chain.model != nullptr) truth = chain.model->true_states();
  if (truth && truth->rows() == n && truth->cols() == count) {
    stats.has_truth = true;
    stats.nees.resize(static_cast<size_t>(count));
    stats.rmse = Eigen::VectorXd::Zero(n);
    double sum = 0.0;
    const std::string what = estimates.label + " covariance";
    for (int t = 0; t < count; ++t) {
      error = mean[static_cast<size_t>(t)] - truth->col(t);
      stats.rmse += error.cwiseAbs2();
      factor.compute(covariance[static_cast<size_t>(t)], what.c_str(), t);
      factor.solve_lower_in_place(error);
      stats.nees[static_cast<size_t>(t)] = error.squaredNorm();
      sum += stats.nees[static_cast<size_t>(t)];
    }
    stats.rmse = (stats.rmse / count).cwiseSqrt();
    stats.mean_nees = sum / count;
  }

  if (parts == StatisticsParts::All && chain.filter != nullptr &&
      static_cast<int>(chain.filter->innovation.size()) == count) {
    stats.has_innovations = true;
    stats.nis.assign(static_cast<size_t>(count), std::numeric_limits<double>::quiet_NaN());
    stats.measurement_count.assign(static_cast<size_t>(count), 0);
    double sum = 0.0;
    long measured_epochs = 0, measurements = 0;
    Eigen::VectorXd whitened;
    for (int t = 1; t < count; ++t) {
      const auto r = chain.filter->innovation[static_cast<size_t>(t)];
      const int m = static_cast<int>(r.size());
      stats.measurement_count[static_cast<size_t>(t)] = m;
      if (m == 0) continue;
      factor.compute(chain.filter->innovation_covariance[static_cast<size_t>(t)],
                     "innovation covariance S_t", t);
      whitened = r;
      factor.solve_lower_in_place(whitened);
      const double nis = whitened.squaredNorm();
      stats.nis[static_cast<size_t>(t)] = nis;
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
