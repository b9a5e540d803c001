#pragma once
/// \file gnss_scenario.hpp
/// The `gnss:` section of a navigation scenario file (configs/scenarios/*.yaml) and the
/// simulator that applies it to an INS data set: it draws the INS initial error
/// (initial_ins_error.hpp) and adds the pseudorange epochs (gnss_epoch_simulation.hpp).
/// `source.ins_gnss_simulator` calls it after the trajectory and IMU part.
///
/// Section format (all keys optional except start_time and constellation; SI units except
/// where the key says _deg):
///
///     gnss:
///       start_time: "2019-03-28 10:00:00"   # GPST calendar time of the data set's t_0, or
///                                           # { week: 2046, seconds_of_week: 381600 }
///       constellation: broadcast            # broadcast (navigation_file) | nominal (Walker 24/6/1)
///       navigation_file: brdc0870.19n       # RINEX 2/3 GPS nav file, relative to the scenario file
///       elevation_mask_deg: 10
///       pseudorange_sigma: 8.0              # m, white noise, 1 sigma
///       receiver_clock: { initial_bias: 0, initial_bias_sigma: 100, initial_drift: 0,
///                         initial_drift_sigma: 1, bias_psd: 0.01, drift_psd: 0.04 }
///                                           # m, m, m/s, m/s, m²/s, m²/s³ (PseudorangeSimulator)
///       ionosphere: false                   # Klobuchar from the navigation file's header
///       troposphere: false                  # Saastamoinen
///       initial_ins_error: { position: 5.0, velocity: 0.1, attitude_deg: [0.05, 0.05, 0.2] }
///                                           # 1-sigma INS initial error, NED (one value or 3);
///                                           # the INS is aligned with GNSS, so its initial error
///                                           # is part of the aiding scenario
///
/// Unknown keys are errors naming file:line:column (a misspelt key must not fall back to a
/// default silently).

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "estgraph/data_set.hpp"
#include "estgraph/navigation/gnss_epoch_simulation.hpp"
#include "estgraph/navigation/gps_ephemeris.hpp"
#include "estgraph/navigation/initial_ins_error.hpp"
#include "estgraph/navigation/satellite_source.hpp"
#include "estgraph/random.hpp"
#include "estgraph/value.hpp"

namespace estgraph::navigation {

struct GnssScenario {
  GnssEpochSimulationOptions simulation;
  SourceLocation start_time_location;          ///< of gnss.start_time, for messages
  std::string constellation = "broadcast";     ///< "broadcast" | "nominal"
  std::filesystem::path navigation_file;       ///< absolute (resolved) path, broadcast only
  std::optional<InitialInsErrorSigma> initial_ins_error;
};

/// Parses a `gnss:` section; relative paths are resolved against `scenario_directory`.
/// Throws ConfigError("<file>:<line>:<column>: gnss.<key>: ...").
GnssScenario parse_gnss_scenario(const Value& section, const std::filesystem::path& scenario_directory);

class GnssScenarioSimulator {
 public:
  /// Loads the navigation file once (DataError naming file:line when malformed; ConfigError
  /// when ionosphere is asked for and the file has no Klobuchar parameters).
  explicit GnssScenarioSimulator(GnssScenario scenario);
  ~GnssScenarioSimulator();

  /// Draws the initial INS error (9 normals, when the section has initial_ins_error), then
  /// simulates the pseudoranges of every epoch (simulate_gnss_epochs). Deterministic given
  /// `random`'s state; thread-safe (const, no shared mutable state).
  void apply(DataSet& data, Random& random) const;
  /// The noise-free part of apply() for `data`'s epochs and truth trajectory
  /// (gnss_epoch_geometry): compute it once per scenario, then apply(data, random, geometry)
  /// per run.
  GnssEpochGeometry geometry(const DataSet& data) const;
  /// apply() with that geometry (of a data set with the same epochs and truth trajectory): the
  /// same draws and the same data, bit for bit, without the light-time solutions.
  void apply(DataSet& data, Random& random, const GnssEpochGeometry& geometry) const;

  /// Indices of the GPS `times` at which no satellite can be simulated because no broadcast
  /// record is admissible (healthy, toe within EphemerisSelection::max_age = 2 h): the
  /// scenario's date is not covered by its navigation file. Empty for the nominal
  /// constellation. Cheap (record selection only, no orbit): for checks before a run.
  std::vector<std::size_t> epochs_without_ephemeris(const std::vector<GpsTime>& times) const;
  /// "its 412 records have toe from <GpsTime::str> to <...>" for messages ("" for nominal).
  std::string ephemeris_span() const;

  const GnssScenario& scenario() const { return scenario_; }
  const SatelliteSource& satellites() const { return *satellites_; }

 private:
  GnssScenario scenario_;
  std::unique_ptr<GpsEphemerisSet> ephemerides_;
  std::unique_ptr<SatelliteSource> satellites_;
};

}  // namespace estgraph::navigation
