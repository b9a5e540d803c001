#pragma once
/// \file navigation_solution_sink.hpp
/// `sink.navigation_solution`: the INS/GNSS solution of every input chain whose model is an INS
/// error-state model (navigation::InsSolutionModel: model.loose_ins_gps, ...) in formats a user
/// opens elsewhere. Position = nominal INS + the smoothed (else filtered) error-state mean, at
/// the antenna (default) or the IMU; σ from the error-state covariance.
///
/// Files per chain (run folder, names through output_file()):
///   <chain>_solution.pos   RTKLIB position file (rtkplot): GPST date/time, latitude, longitude,
///                          ellipsoidal height, Q (1 = an epoch with a measurement, 2 = INS
///                          coasting, as the upstream GNSS_IMU tools mark coasts), ns (rows of
///                          the measurement used), sdn/sde/sdu [m]
///   <chain>_solution.kml   the track as a KML LineString (Google Earth), and the data set's
///                          reference track (series gnss.solution) when present; clamped to
///                          the ground (KML heights are above the geoid, ours ellipsoidal)
///   <chain>_track.png      the track against the reference, east/north metres (gnuplot)
///   <chain>_theta.md/.csv  learner chains: Θ̂ with the Cramér–Rao standard errors
/// Needs the data set's attribute gnss.week (GPST week of the epoch times; source.ins_gnss_files
/// writes it).

#include <string>

#include "estgraph/plugin.hpp"
#include "estgraph/sink.hpp"

namespace estgraph::plugins {

class NavigationSolutionSink final : public Sink {
 public:
  static PluginManifest manifest();
  explicit NavigationSolutionSink(const Parameters& params);
  void consume(const std::vector<ChainResult>& inputs, const RunContext& context, Metrics& metrics) override;

 private:
  std::string estimate_;
  bool antenna_ = true;
  bool figure_ = true;
};

}  // namespace estgraph::plugins
