#pragma once
/// \file pseudorange_simulator.hpp
/// Simulated GPS L1 C/A pseudoranges for a receiver trajectory: satellites from a
/// SatelliteSource (broadcast ephemeris or nominal constellation), elevation mask, receiver
/// clock bias and drift as a two-state random walk, white pseudorange noise, optional
/// Klobuchar/Saastamoinen delays. The light-time equation is solved exactly with the Earth's
/// rotation during flight:  c τ = |R_z(Ω̇e τ) r_s(t − τ) − r_r(t)|.
///
/// Pseudorange: P = c τ + b − c·(Δtsv − TGD) + I + T + ε, ε ~ N(0, σ²), so that
/// predicted_pseudorange() (pseudorange_model.hpp) at the true receiver position and clock
/// reproduces P − ε to the first-order Sagnac error (< 1 mm) plus the delays.
/// Epoch times are true GPS time; the receiver clock bias enters the pseudoranges only.

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "estgraph/navigation/gps_ephemeris.hpp"
#include "estgraph/navigation/gps_time.hpp"
#include "estgraph/navigation/saastamoinen_troposphere.hpp"
#include "estgraph/navigation/satellite_source.hpp"
#include "estgraph/navigation/signal_transmission.hpp"
#include "estgraph/random.hpp"

namespace estgraph::navigation {

/// Receiver clock: bias b (m) and drift d (m/s) with  ḃ = d + w_b,  ḋ = w_d, white noises of
/// power spectral densities S_b (m²/s) and S_d (m²/s³) — the two-state clock model of
/// Groves (2013) §9.4.2.2 / Brown & Hwang (2012) §9.3. Discrete step Δt:
///     Q = [[S_b Δt + S_d Δt³/3, S_d Δt²/2], [S_d Δt²/2, S_d Δt]].
/// Defaults: a temperature-compensated crystal oscillator (Groves 2013: S_b ≈ 0.01 m²/s,
/// S_d ≈ 0.04 m²/s³).
struct ReceiverClockParameters {
  double initial_bias = 0.0;   ///< m
  double initial_drift = 0.0;  ///< m/s
  double bias_psd = 0.01;      ///< m²/s
  double drift_psd = 0.04;     ///< m²/s³
};

struct PseudorangeSimulatorOptions {
  double elevation_mask = 10.0 * M_PI / 180.0;  ///< rad
  double noise_sigma = 8.0;                     ///< m (takeoff-510: 8 m)
  ReceiverClockParameters clock;
  /// Add Klobuchar ionospheric delay (requires `klobuchar`).
  bool ionosphere = false;
  std::optional<KlobucharParameters> klobuchar;
  /// Add Saastamoinen tropospheric delay.
  bool troposphere = false;
  SaastamoinenAtmosphere atmosphere;
};

struct SimulatedPseudorange {
  int prn = 0;
  /// Satellite at the true transmit time; r_e in the ECEF frame of the transmit time
  /// (the convention of signal_transmission.hpp), clock_correction = c·(Δtsv − TGD), m.
  SatelliteAtTransmission satellite;
  double elevation = 0.0, azimuth = 0.0;  ///< rad, seen from the true receiver position
  double flight_time = 0.0;               ///< τ, s
  double geometric_range = 0.0;           ///< c τ (exact, with the Earth's rotation), m
  double ionosphere_delay = 0.0;          ///< m
  double troposphere_delay = 0.0;         ///< m
  double noise = 0.0;                     ///< ε, m
  double pseudorange = 0.0;               ///< P, m
};

struct SimulatedGnssEpoch {
  GpsTime time;                     ///< true reception time
  Eigen::Vector3d r_e_receiver = Eigen::Vector3d::Zero();
  double receiver_clock_bias = 0.0;   ///< b, m
  double receiver_clock_drift = 0.0;  ///< d, m/s
  std::vector<SimulatedPseudorange> satellites;  ///< visible ones, ascending PRN
};

class PseudorangeSimulator {
 public:
  /// The source must outlive the simulator. Throws ConfigError for inconsistent options.
  PseudorangeSimulator(const SatelliteSource& source, PseudorangeSimulatorOptions options);

  /// times: T reception times (increasing); r_e_receiver: 3 x T ECEF positions, m.
  /// Draws, in order, for each epoch after the first the clock step (2 normals) and then one
  /// normal per visible satellite in PRN order.
  std::vector<SimulatedGnssEpoch> simulate(const std::vector<GpsTime>& times,
                                           const Eigen::Ref<const Eigen::Matrix3Xd>& r_e_receiver,
                                           Random& random) const;

  /// The noise-free part of simulate(): for every epoch, the satellites above the mask (ascending
  /// PRN) with their geometry — light time, satellite at transmission, elevation, azimuth,
  /// delays — and the receiver position; clock, noise and pseudorange left 0. It draws nothing
  /// and depends only on the times, the positions, the source and the options, so one
  /// computation serves every Monte Carlo run on the same trajectory. Throws as simulate().
  std::vector<SimulatedGnssEpoch> geometry(const std::vector<GpsTime>& times,
                                           const Eigen::Ref<const Eigen::Matrix3Xd>& r_e_receiver) const;
  /// simulate() on geometry() computed beforehand: the same draws in the same order, the same
  /// pseudoranges bit for bit (simulate(times, r, random) is exactly this).
  std::vector<SimulatedGnssEpoch> simulate(const std::vector<SimulatedGnssEpoch>& geometry, Random& random) const;

  /// One epoch with a given receiver clock state (draws one normal per visible satellite).
  SimulatedGnssEpoch simulate_epoch(const GpsTime& time, const Eigen::Vector3d& r_e_receiver,
                                    double clock_bias, double clock_drift, Random& random) const;

  /// The noise-free geometry of one satellite (light-time solution), or nothing when the
  /// source has no data for it. Public for tests and for users who need the exact geometry.
  std::optional<SimulatedPseudorange> geometry(int prn, const GpsTime& time,
                                               const Eigen::Vector3d& r_e_receiver) const;

  const PseudorangeSimulatorOptions& options() const { return options_; }

 private:
  const SatelliteSource& source_;
  PseudorangeSimulatorOptions options_;
};

}  // namespace estgraph::navigation
