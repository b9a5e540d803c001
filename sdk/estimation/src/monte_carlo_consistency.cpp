#include "estgraph/estimation/monte_carlo_consistency.hpp"

#include <boost/math/distributions/chi_squared.hpp>
#include <boost/math/distributions/students_t.hpp>
#include <cmath>
#include <limits>
#include <string>

#include "estgraph/error.hpp"

namespace estgraph::estimation {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}

ConsistencyBand chi_square_average_band(double degrees_of_freedom, double count,
                                        double confidence) {
  if (!(degrees_of_freedom > 0.0) || !(count > 0.0) || !(confidence > 0.0 && confidence < 1.0))
    throw ConfigError("chi-square band: needs degrees of freedom > 0 (got " +
                      std::to_string(degrees_of_freedom) + "), count > 0 (got " +
                      std::to_string(count) + ") and 0 < confidence < 1 (got " +
                      std::to_string(confidence) + ")");
  const boost::math::chi_squared distribution(degrees_of_freedom);
  return {boost::math::quantile(distribution, 0.5 * (1.0 - confidence)) / count,
          boost::math::quantile(distribution, 0.5 * (1.0 + confidence)) / count};
}

MonteCarloConsistency::MonteCarloConsistency(double confidence) : confidence_(confidence) {
  if (!(confidence > 0.0 && confidence < 1.0))
    throw ConfigError("consistency tests: confidence must be in (0, 1), got " +
                      std::to_string(confidence));
}

void MonteCarloConsistency::add_run(const std::vector<double>& nees,
                                    const std::vector<double>& nis,
                                    const std::vector<int>& measurement_count,
                                    int state_dimension) {
  const int T = static_cast<int>(nees.size()) - 1;
  const std::string run = "consistency tests, run " + std::to_string(runs()) + ": ";
  if (T < 1) throw ConfigError(run + "needs at least one epoch after the prior");
  if (nis.size() != nees.size() || measurement_count.size() != nees.size())
    throw ConfigError(run + "NEES, NIS and measurement counts must all have T + 1 = " +
                      std::to_string(T + 1) + " entries (got " + std::to_string(nis.size()) +
                      " and " + std::to_string(measurement_count.size()) + ")");
  if (state_dimension < 1 || (n_ != 0 && state_dimension != n_))
    throw ConfigError(run + "state dimension " + std::to_string(state_dimension) +
                      (n_ != 0 ? ", earlier runs had " + std::to_string(n_) : std::string()));
  n_ = state_dimension;
  double run_sum = 0.0;
  for (int t = 1; t <= T; ++t) {
    if (!std::isfinite(nees[static_cast<size_t>(t)]))
      throw ConfigError(run + "NEES at epoch " + std::to_string(t) + " is not finite");
    run_sum += nees[static_cast<size_t>(t)];
    const int m = measurement_count[static_cast<size_t>(t)];
    if (m > 0) {
      if (!std::isfinite(nis[static_cast<size_t>(t)]))
        throw ConfigError(run + "NIS at epoch " + std::to_string(t) + " is not finite");
      nis_sum_ += nis[static_cast<size_t>(t)];
      measurements_ += m;
    }
  }
  if (common_T_ == 0) {
    common_T_ = T;
    epoch_nees_sum_.assign(static_cast<size_t>(T + 1), 0.0);
  } else if (common_T_ != T) {
    common_T_ = -1;
    epoch_nees_sum_.clear();
  }
  if (common_T_ > 0)
    for (int t = 1; t <= T; ++t) epoch_nees_sum_[static_cast<size_t>(t)] += nees[static_cast<size_t>(t)];
  nees_sum_ += run_sum;
  epochs_ += T;
  run_mean_nees_.push_back(run_sum / T);
  run_epochs_.push_back(T);
}

double MonteCarloConsistency::time_averaged_nees() const {
  return epochs_ > 0.0 ? nees_sum_ / epochs_ : kNaN;
}

ConsistencyBand MonteCarloConsistency::time_averaged_nees_band() const {
  return chi_square_average_band(epochs_ * n_, epochs_, confidence_);
}

double MonteCarloConsistency::time_averaged_nis() const {
  return epochs_ > 0.0 ? nis_sum_ / epochs_ : kNaN;
}

ConsistencyBand MonteCarloConsistency::time_averaged_nis_band() const {
  return chi_square_average_band(measurements_, epochs_, confidence_);
}

std::vector<double> MonteCarloConsistency::epoch_average_nees() const {
  if (common_T_ <= 0) return {};
  std::vector<double> average(epoch_nees_sum_.size(), kNaN);
  for (size_t t = 1; t < average.size(); ++t) average[t] = epoch_nees_sum_[t] / runs();
  return average;
}

ConsistencyBand MonteCarloConsistency::epoch_average_nees_band() const {
  return chi_square_average_band(static_cast<double>(runs()) * n_, runs(), confidence_);
}

int MonteCarloConsistency::epochs_inside() const {
  if (common_T_ <= 0) return -1;
  const ConsistencyBand band = epoch_average_nees_band();
  int inside = 0;
  for (int t = 1; t <= common_T_; ++t)
    inside += band.contains(epoch_nees_sum_[static_cast<size_t>(t)] / runs());
  return inside;
}

double MonteCarloConsistency::run_mean_variance() const {
  const int N = runs();
  double mean = 0.0;
  for (double m : run_mean_nees_) mean += m;
  mean /= N;
  double variance = 0.0;
  for (double m : run_mean_nees_) variance += (m - mean) * (m - mean);
  return variance / (N - 1);
}

double MonteCarloConsistency::run_mean_interval() const {
  const int N = runs();
  if (N < 2) return kNaN;
  const boost::math::students_t distribution(N - 1);
  return boost::math::quantile(distribution, 0.5 * (1.0 + confidence_)) *
         std::sqrt(run_mean_variance() / N);
}

double MonteCarloConsistency::spread_factor() const {
  const int N = runs();
  if (N < 2) return kNaN;
  double expected_variance = 0.0;  // of a mean of T independent χ²(n), averaged over runs
  for (double T : run_epochs_) expected_variance += 2.0 * n_ / T;
  expected_variance /= N;
  return std::sqrt(run_mean_variance() / expected_variance);
}

}  // namespace estgraph::estimation
