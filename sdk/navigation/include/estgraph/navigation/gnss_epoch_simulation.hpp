#pragma once
/// \file gnss_epoch_simulation.hpp
/// Adds simulated GPS pseudoranges to the epochs of an INS data set (ins_data_set.hpp) from its
/// truth trajectory — the GNSS half of `source.ins_gnss_simulator`.
///
/// For every epoch 1..T the true receiver position is read from series "truth.trajectory"
/// (linear interpolation between rows when an epoch falls between them) and handed, with the
/// epoch's GPS time, to PseudorangeSimulator (H5: light-time solution with the Earth's
/// rotation, two-state receiver clock random walk, white noise, optional delays). The epoch
/// gets y = pseudoranges [m], ids = PRNs and auxiliary = the gnss_measurement_columns.hpp
/// layout (one row per satellite). Epoch times stay the data set's times; GPS time is
/// options.start_time + (t − data.initial_time).
///
/// Also written:
///   series "truth.clock"  t[s], clock_bias[m], clock_drift[m/s] at t_0, t_1, …, t_T
///   attributes "gnss.pseudorange_sigma" [m], "gnss.elevation_mask" [rad],
///     "gnss.clock.bias_psd" [m²/s], "gnss.clock.drift_psd" [m²/s³],
///     "gnss.clock.initial_bias" [m], "gnss.clock.initial_bias_sigma" [m],
///     "gnss.clock.initial_drift" [m/s], "gnss.clock.initial_drift_sigma" [m/s],
///     "gnss.start_week", "gnss.start_seconds_of_week" (GPS time of t_0),
///     "gnss.constellation" (SatelliteSource::description()),
///     "gnss.auxiliary_columns" (list of the column names)
/// The models read the noise levels from these attributes by default.
///
/// Random draws, in order: the initial clock bias and drift (one normal each, only when their
/// sigma is > 0), then PseudorangeSimulator::simulate over the times t_0..t_T (the t_0 epoch's
/// satellite noises are drawn and discarded, so that the clock state at t_0 is the initial one).

#include "estgraph/data_set.hpp"
#include "estgraph/navigation/gps_time.hpp"
#include "estgraph/navigation/pseudorange_simulator.hpp"
#include "estgraph/navigation/satellite_source.hpp"
#include "estgraph/random.hpp"

namespace estgraph::navigation {

struct GnssEpochSimulationOptions {
  /// Mask, noise σ, receiver clock (initial values and PSDs), delays.
  PseudorangeSimulatorOptions pseudorange;
  /// The initial receiver clock is drawn: b_0 = clock.initial_bias + σ_b n, d_0 likewise.
  double initial_clock_bias_sigma = 0.0;   ///< m
  double initial_clock_drift_sigma = 0.0;  ///< m/s
  /// GPS time of the data set's t_0 (data.initial_time).
  GpsTime start_time;
};

/// Fills epochs 1..T of `data` (see the file comment). Throws DataError when the data set has
/// no "truth.trajectory", has no epochs, or an epoch lies outside the trajectory.
void simulate_gnss_epochs(DataSet& data, const SatelliteSource& satellites,
                          const GnssEpochSimulationOptions& options, Random& random);

/// The deterministic part of simulate_gnss_epochs(): the epoch times t_0..t_T of a data set,
/// their GPS times and true receiver positions (from "truth.trajectory") and the noise-free
/// satellite geometry (PseudorangeSimulator::geometry: the mask, the light-time solution, the
/// delays). It draws nothing, so the Monte Carlo runs of one scenario can share it.
struct GnssEpochGeometry {
  double initial_time = 0.0;               ///< data.initial_time, s
  std::vector<double> times;               ///< t_0..t_T, s
  std::vector<SimulatedGnssEpoch> epochs;  ///< geometry at t_0..t_T (clock and noise 0)
};
/// Throws as simulate_gnss_epochs().
GnssEpochGeometry gnss_epoch_geometry(const DataSet& data, const SatelliteSource& satellites,
                                      const GnssEpochSimulationOptions& options);
/// simulate_gnss_epochs() on geometry computed beforehand for a data set with the same epochs
/// and truth trajectory: the same draws, the same data bit for bit (simulate_gnss_epochs(data,
/// satellites, options, random) is exactly this with gnss_epoch_geometry(data, …)). Throws
/// DataError when `data`'s epoch times are not those of the geometry.
void simulate_gnss_epochs(DataSet& data, const GnssEpochGeometry& geometry, const SatelliteSource& satellites,
                          const GnssEpochSimulationOptions& options, Random& random);

/// Name of the receiver-clock truth series.
inline const char* const kTrueClockSeries = "truth.clock";

}  // namespace estgraph::navigation
