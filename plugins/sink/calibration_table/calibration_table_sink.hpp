#pragma once
/// \file calibration_table_sink.hpp
/// `sink.calibration_table`: the seed paper's Table 1 and Figs. 1–2 for every learner chain of
/// a graph, over a Monte Carlo campaign.
///
/// Per run and chain (metrics, prefixed "<chain>."): Θ̂ and its error, the CRLB σ at the truth
/// (bound_at_truth, else at Θ̂), E-steps, E-steps to reach ‖Θ̂ − Θ̂*‖ ≤ 0.01 σ per component
/// (Θ̂* = the chain's own final value), wall time, convergence, and the horizontal position
/// MSE of the filtered and smoothed solution against truth, mean over epochs 1..T of
/// e_N² + e_E² (m²). The horizontal states are `horizontal_states` (north, east): "[rad]"
/// states (δL, δλ) are turned into metres with the true trajectory's latitude and height
/// (M + h, (N + h) cos L), "[m]" states are used as they are. Files per run:
/// `<chain>_history.csv` (Θ and log p(Y|Θ) per iteration with E-steps), `<chain>_horizontal_error.csv`,
/// `<chain>_observability.csv`.
///
/// After the campaign, in the results folder: `table1.md` and `table1.csv` — per learner chain
/// and component: truth, mean, variance over the runs, mean CRLB variance, the ratio
/// variance/CRLB with its 95 % χ²(N−1)/(N−1) interval, the pooled ratio over components with
/// its χ²(p(N−1)) interval, the mean error in standard errors (σ_CRLB/√N); the horizontal MSEs
/// next to the Θ-known chain's (`oracle`) and an optional published reference column
/// (`reference`); E-steps and wall time per run. Figures (gnuplot, PNG): `<chain>_estimates.png`
/// (Θ per component against the iteration, log axis, with truth: Figs. 1–2),
/// `horizontal_error.png` (run `figure_run`), `<chain>_observability.png`.

#include <string>
#include <vector>

#include "estgraph/plugin.hpp"
#include "estgraph/sink.hpp"

namespace estgraph::plugins {

class CalibrationTableSink final : public Sink {
 public:
  static PluginManifest manifest();
  explicit CalibrationTableSink(const Parameters& params);

  void consume(const std::vector<ChainResult>& inputs, const RunContext& context, Metrics& metrics) override;
  void summarize(const CampaignSummary& summary, const RunContext& context) override;

 private:
  std::string oracle_;
  std::vector<std::string> horizontal_states_;
  bool figures_ = true;
  int figure_run_ = 0;
  std::string title_;
  Value reference_;
};

}  // namespace estgraph::plugins
