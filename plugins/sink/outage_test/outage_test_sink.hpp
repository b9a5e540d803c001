#pragma once
/// \file outage_test_sink.hpp
/// `sink.outage_test`: GNSS outage test of a loosely coupled INS/GNSS model on real data. In
/// each window [start, end] (seconds after t_0) the fixes are withheld and the INS coasts; the
/// horizontal distance between the coasted antenna position at the window's last epoch and the
/// fix there (the RTK reference the filter did not see) is the drift of that outage.
///
/// Every input chain is one variant, with Θ = the learner's Θ̂ (learner chains) or the model's Θ
/// (filter chains, e.g. a model with Θ = 0). The sink runs its own extended Kalman filter over
/// the chain's model at that Θ (the model's LinearDynamics: x_t = A_t x_{t−1} + u_t − C_t Θ,
/// Q_t; the fixes with their R_t, h linearised at the prediction) with every fix, and from the
/// filtered state at each window's start propagates the mean through the window without fixes —
/// what a filter with that one window removed computes, each outage starting from a converged
/// filter. A chain whose own model leaves fixes out (e.g. `outages` over the second half, to
/// estimate Θ̂ on the first half) is a cross-validation variant: it is evaluated only on the
/// windows whose fixes its model did not use, on the model of the chain `evaluate_on` (which
/// must have every fix).
///
/// Files (run folder): outage_table.md (one row per window, one column per variant, median and
/// worst), outage_table.csv (variant, window, start, end, north, east, up, horizontal error).
/// Metrics: <variant>.median_horizontal_error, <variant>.worst_horizontal_error [m],
/// <variant>.windows.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "estgraph/plugin.hpp"
#include "estgraph/sink.hpp"

namespace estgraph::plugins {

class OutageTestSink final : public Sink {
 public:
  static PluginManifest manifest();
  explicit OutageTestSink(const Parameters& params);
  void consume(const std::vector<ChainResult>& inputs, const RunContext& context, Metrics& metrics) override;

 private:
  Eigen::MatrixXd windows_;  ///< k x 2, s after t_0
  std::string evaluate_on_;
  std::string title_;
};

}  // namespace estgraph::plugins
