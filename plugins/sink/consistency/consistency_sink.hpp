#pragma once
/// \file consistency_sink.hpp
/// `sink.consistency`: the Monte Carlo consistency tests of Bar-Shalom, Li & Kirubarajan
/// (2001) §5.4.2 for every upstream filter or smoother chain whose model knows the true
/// states (estgraph/estimation/monte_carlo_consistency.hpp):
///   time-averaged NEES and NIS against their two-sided chi-square bands, the N-run average
///   NEES of every epoch against its band, and a Student-t interval of E[NEES].
///
/// Per run (files in the run folder, metrics aggregated by the host; keys prefixed by the host
/// with this sink's node name):
///   consistency_<node>.csv          epoch, time, NEES_t, NIS_t, m_t for t = 0..T
///   <node>.time_averaged_nees       (1/T) Σ_{t=1..T} NEES_t (expected n)
///   <node>.time_averaged_nis        (1/T) Σ_{t=1..T} NIS_t  (expected mean m_t)
/// After the campaign, in the experiment folder (and in every sweep-NN folder of a sweep), from
/// the runs' consistency_<node>.csv files:
///   consistency.txt                 the tests in words and numbers
///   consistency.csv                 one row per node: statistics, bands, inside (1/0)
///   consistency_epochs.csv          epoch, time, N-run average NEES per node, band
///   consistency_nees.png            that average against its band (gnuplot, when on PATH)
/// A statistic outside its band is also reported as a warning.

#include <filesystem>
#include <string>
#include <vector>

#include "estgraph/estimation/chain_statistics.hpp"
#include "estgraph/plugin.hpp"
#include "estgraph/sink.hpp"

namespace estgraph::plugins {

class ConsistencySink final : public Sink {
 public:
  static PluginManifest manifest();
  explicit ConsistencySink(const Parameters& params);
  void consume(const std::vector<ChainResult>& inputs, const RunContext& context,
               Metrics& metrics) override;
  void summarize(const CampaignSummary& summary, const RunContext& context) override;

 private:
  /// The tests over the runs below one folder holding runs/run-*/.
  void summarize_folder(const std::filesystem::path& folder, const std::string& label,
                        const RunContext& context) const;

  estimation::EstimateChoice choice_ = estimation::EstimateChoice::Automatic;
  double confidence_ = 0.95;
  bool figure_ = true;
};

}  // namespace estgraph::plugins
