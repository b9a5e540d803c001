#pragma once
// NEES/NIS consistency statistics of a Monte Carlo campaign for the filter tests: per-epoch
// NEES and NIS of each run computed here, independently of the sinks (Cholesky-free LLT
// solves on the results), and fed to estimation::MonteCarloConsistency (Bar-Shalom, Li &
// Kirubarajan 2001, §5.4.2), which holds the chi-square bands:
//  - time-averaged NEES with the band χ²(N T n)/(N T), time-averaged NIS with χ²(Σ m_t)/(N T).
//    The NIS band is exact (white innovations); the NEES band assumes the T values of a run
//    independent, which they are not (estimation errors are correlated in time) — the
//    range-bearing scenario is chosen so that this nearly holds (spread_factor());
//  - two NEES tests that do not need that assumption: the N-run average at each epoch
//    against χ²(N n)/N, and a Student-t interval for E[ε̄] from the N independent run means.
#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "estgraph/estimation/monte_carlo_consistency.hpp"
#include "estgraph/filter.hpp"

namespace filter_test {

struct ConsistencyStatistics {
  estgraph::estimation::MonteCarloConsistency tests{0.95};
  int runs = 0, n = 0;

  static double quadratic_form(const Eigen::VectorXd& r, const Eigen::MatrixXd& S) {
    return r.dot(S.llt().solve(r));
  }

  void add(const estgraph::FilterResult& r, const Eigen::MatrixXd& truth) {
    const int T = r.epoch_count();
    n = static_cast<int>(truth.rows());
    std::vector<double> nees(static_cast<size_t>(T + 1), 0.0);
    std::vector<double> nis(static_cast<size_t>(T + 1), std::numeric_limits<double>::quiet_NaN());
    std::vector<int> m(static_cast<size_t>(T + 1), 0);
    for (int t = 1; t <= T; ++t) {
      nees[t] = quadratic_form(r.filtered_mean[t] - truth.col(t), r.filtered_covariance[t]);
      m[t] = static_cast<int>(r.innovation[t].size());
      if (m[t] > 0) nis[t] = quadratic_form(r.innovation[t], r.innovation_covariance[t]);
    }
    tests.add_run(nees, nis, m, n);
    ++runs;
  }

  double nees() const { return tests.time_averaged_nees(); }
  double nis() const { return tests.time_averaged_nis(); }
  double nees_low() const { return tests.time_averaged_nees_band().low; }
  double nees_high() const { return tests.time_averaged_nees_band().high; }
  double nis_low() const { return tests.time_averaged_nis_band().low; }
  double nis_high() const { return tests.time_averaged_nis_band().high; }
  double epoch_low() const { return tests.epoch_average_nees_band().low; }
  double epoch_high() const { return tests.epoch_average_nees_band().high; }
  int epochs_inside() const { return tests.epochs_inside(); }
  /// Half width of the 95 % Student-t interval of E[ε̄] from the run means.
  double run_interval() const { return tests.run_mean_interval(); }

  void print(const std::string& label) const {
    const int T = tests.epoch_count();
    std::printf(
        "[consistency] %s, %d runs x %d epochs:\n"
        "  time-averaged NIS  %.4f, chi-square 95%% band [%.4f, %.4f] (mean m_t = %.2f) %s\n"
        "  time-averaged NEES %.4f, chi-square 95%% band [%.4f, %.4f] (n = %d) %s "
        "(band assumes NEES independent in time; spread factor %.2f)\n"
        "  per-epoch %d-run NEES inside its band [%.3f, %.3f]: %d of %d epochs\n"
        "  run means of NEES: %.4f +- %.4f (95%% t-interval, must contain %d)\n",
        label.c_str(), runs, T, nis(), nis_low(), nis_high(), tests.measurements() / tests.epochs(),
        nis() >= nis_low() && nis() <= nis_high() ? "inside" : "OUTSIDE", nees(), nees_low(),
        nees_high(), n, nees() >= nees_low() && nees() <= nees_high() ? "inside" : "OUTSIDE",
        tests.spread_factor(), runs, epoch_low(), epoch_high(), epochs_inside(), T, nees(),
        run_interval(), n);
  }
};

}  // namespace filter_test
