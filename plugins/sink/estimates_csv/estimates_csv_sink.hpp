#pragma once
/// \file estimates_csv_sink.hpp
/// `sink.estimates_csv`: for every upstream filter, smoother or learner node writes
/// `<node>_estimates.csv` into the run's folder, one row per epoch t = 0..T:
///     time[s], <state>..., sigma_<state>..., [true_<state>..., nees], [measurements, nis]
/// (means, square roots of the covariance diagonal, truth and NEES when the model knows the
/// true states, and the filter's NIS with the number of measurements m_t; NIS is "nan" where
/// m_t = 0). Numbers are written in the shortest decimal form that reads back to the same
/// double (the text of std::to_chars: 0.1, 1e-07, 12.345678901234567), so files round-trip
/// exactly.

#include "estgraph/estimation/chain_statistics.hpp"
#include "estgraph/plugin.hpp"
#include "estgraph/sink.hpp"

namespace estgraph::plugins {

class EstimatesCsvSink final : public Sink {
 public:
  static PluginManifest manifest();
  explicit EstimatesCsvSink(const Parameters& params);
  void consume(const std::vector<ChainResult>& inputs, const RunContext& context,
               Metrics& metrics) override;

 private:
  estimation::EstimateChoice choice_ = estimation::EstimateChoice::Automatic;
};

}  // namespace estgraph::plugins
