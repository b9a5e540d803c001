#pragma once
/// \file ins_gnss_simulator_source.hpp
/// `source.ins_gnss_simulator`: simulates a vehicle trajectory, its IMU (with sensor errors
/// drawn from the run's seed) and, when the scenario has a `gnss:` section, the INS initial
/// error and GPS pseudoranges (navigation/gnss_scenario.hpp), from a
/// scenario file (scenario_file.hpp). The data set layout is that of
/// estgraph/navigation/ins_data_set.hpp.
///
/// A scenario whose GNSS epochs no ephemeris of its navigation file covers is refused when the
/// node is created (so `estgraph validate` reports it); epochs partly uncovered give a warning
/// in every run, and no visible satellite at any epoch is a DataError in generate().
///
/// What does not depend on the run — the trajectory, the error-free IMU and its table, the
/// truth trajectory table, and with a `gnss:` section the noise-free satellite geometry of every
/// epoch (navigation::GnssEpochGeometry: visibility, light-time solutions, delays) and the
/// parsed section with its navigation file — is built once per *process* and shared, read-only,
/// by every instance and thread that simulates the same scenario: the host creates a new source
/// per Monte Carlo run, and a campaign now pays for it once instead of once per run. Per run
/// only the sensor errors, the initial INS error, the receiver clock and the pseudorange noise
/// are drawn; the data are bit for bit those of the uncached computation.
///
/// The process-wide cache (a mutex and a map; each entry built once, by the first instance that
/// needs it, while the others wait for that entry only) is keyed by everything that part depends
/// on: the scenario file's canonical path and a 64-bit FNV-1a hash of its contents and of its
/// navigation file's, and the parameters that change it (imu_rate_hz, imu_kind). The sensor-error
/// parameters (biases, noise) do not enter the key. At most kCachedScenarios entries are kept,
/// the least recently used dropped first (an entry lives on while a source holds it).

#include <cstddef>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include "estgraph/navigation/gnss_epoch_simulation.hpp"
#include "estgraph/navigation/gnss_scenario.hpp"
#include "estgraph/navigation/imu_sample.hpp"
#include "estgraph/navigation/navigation_state.hpp"
#include "estgraph/plugin.hpp"
#include "estgraph/source.hpp"
#include "estgraph/table.hpp"
#include "scenario_file.hpp"

namespace estgraph::ins_gnss_simulator {

class InsGnssSimulatorSource : public Source {
 public:
  /// Scenarios kept in the process-wide cache (each ~10 MB for takeoff-510).
  static constexpr std::size_t kCachedScenarios = 8;

  /// The deterministic part of a scenario, shared by all runs.
  struct Truth {
    navigation::ImuSeries imu;            ///< error-free IMU at the IMU rate
    Table imu_table;                      ///< imu.to_table(): series "imu.true"
    Table trajectory;                     ///< series "truth.trajectory", one row per IMU row
    navigation::NavigationState initial;  ///< true state at t_0
    /// Noise-free GNSS geometry of epochs 0..T (scenarios with a gnss: section).
    std::optional<navigation::GnssEpochGeometry> gnss;
  };

  static PluginManifest manifest();
  explicit InsGnssSimulatorSource(const Parameters& params);

  DataSetPtr generate(const RunContext& context) override;

  const Scenario& scenario() const { return scenario_; }

  /// This instance's shared deterministic part (built on first use; the same object for every
  /// instance on the same scenario and parameters).
  std::shared_ptr<const Truth> truth();
  /// Entries in the process-wide cache of deterministic parts (tests).
  static std::size_t cached_scenarios();
  /// Deterministic parts built so far in this process (tests, benchmarks).
  static std::size_t truths_built();

 private:
  /// No ephemeris of the navigation file covers the scenario's epochs: ConfigError when none
  /// is covered, a warning (given to every run) when some are not.
  void check_ephemeris_coverage(const std::string& node);

  Scenario scenario_;
  std::string coverage_warning_;
  std::uint64_t content_hash_ = 0;  ///< of the scenario file and its navigation file
  std::string canonical_file_;
  /// The scenario's `gnss:` section (initial INS error + pseudoranges), shared; null without one.
  std::shared_ptr<const navigation::GnssScenarioSimulator> gnss_;
  std::once_flag truth_once_;
  std::shared_ptr<const Truth> truth_;
};

}  // namespace estgraph::ins_gnss_simulator
