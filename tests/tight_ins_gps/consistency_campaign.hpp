#pragma once
/// \file consistency_campaign.hpp
/// Test support: Monte Carlo runs of UKF + unscented RTS on model.tight_ins_gps over a scenario,
/// with the NEES of the horizontal position (2), the vertical position (1) and the full state
/// (11) per epoch, averaged over runs, against the two-sided 95 % band of the average of N
/// χ²(d) variables [χ²_{0.025}(N d)/N, χ²_{0.975}(N d)/N], and the position RMS.

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "estgraph/filter.hpp"
#include "estgraph/smoother.hpp"
#include "estgraph/value.hpp"
#include "takeoff_scenario.hpp"

namespace estgraph::testing {

struct NeesSeries {
  int dimension = 0;
  std::vector<double> mean;  ///< per epoch 0..T, averaged over runs
  double lower = 0.0, upper = 0.0;  ///< the 95 % band of the run average
  /// Per run: the NEES averaged over epochs 1..T. Successive epochs are strongly correlated
  /// (smoothed errors above all), so these run values — independent draws — are what the
  /// mean NEES is tested with: |mean − d| against their standard error.
  std::vector<double> per_run;
  double fraction_inside() const;   ///< over epochs 1..T
  double time_average() const;      ///< over epochs 1..T and runs
  double standard_error() const;    ///< of time_average(), from the spread of per_run
};

struct EstimateStatistics {
  NeesSeries horizontal, vertical, full;
  double horizontal_rms = 0.0;  ///< m, over runs and epochs 1..T
  double vertical_rms = 0.0;    ///< m
  double final_horizontal_rms = 0.0;  ///< m, at epoch T
  /// Per state i: mean over runs and epochs 1..T of e_i² / P_ii (expected 1).
  std::vector<double> normalized_squared_error;
  /// Per epoch 0..T: RMS over runs of the horizontal and vertical position error, m.
  std::vector<double> horizontal_rms_per_epoch, vertical_rms_per_epoch;
};

struct CampaignResult {
  int runs = 0;
  EstimateStatistics filtered, smoothed;
  double seconds_per_run = 0.0;  ///< wall time of generate + bind + UKF + URTS (for information)
  std::vector<double> times;     ///< epoch times 0..T, s
};

/// Accumulates the statistics of runs given as (model with true_states, filter, smoother)
/// results — from run_ukf_campaign or from the host's on_run callback.
class CampaignAccumulator {
 public:
  CampaignAccumulator();
  ~CampaignAccumulator();
  /// The position error is converted to metres with the radii at the truth trajectory's
  /// latitude and height ("truth.trajectory" of model.data()).
  void add_run(const Model& model, const FilterResult& filtered, const SmootherResult& smoothed);
  CampaignResult finish(double seconds_per_run) const;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

/// Runs `runs` runs with seeds derive(master_seed, r); the model gets `model_parameters`;
/// theta_known sets initial_parameters, compensate_nominal sets nominal_bias to the true Θ.
/// `filter` is the filter plugin (filter.ukf, filter.ekf); the smoother is smoother.urts.
CampaignResult run_ukf_campaign(const ScenarioData& scenario, int runs, std::uint64_t master_seed,
                                const std::map<std::string, Value>& model_parameters,
                                bool theta_known, bool compensate_nominal,
                                const std::string& filter = "filter.ukf");

/// One line per series for the test log.
void print_campaign(const char* title, const CampaignResult& result);

/// Writes `<stem>.csv` (per epoch: run-averaged NEES of horizontal/vertical/full state,
/// filtered and smoothed, their 95 % bands, position RMS) and, when gnuplot is on PATH,
/// `<stem>.png` (three NEES panels with their bands and a position-RMS panel). Returns true
/// when the figure was rendered.
bool write_campaign_figure(const std::string& stem, const std::string& title, const CampaignResult& result);

}  // namespace estgraph::testing
