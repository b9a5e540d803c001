#include "estgraph/navigation/pseudorange_simulator.hpp"

#include <cmath>

#include "estgraph/error.hpp"
#include "estgraph/navigation/gps_constants.hpp"
#include "estgraph/navigation/klobuchar_ionosphere.hpp"
#include "estgraph/navigation/local_level_frame.hpp"

namespace estgraph::navigation {

PseudorangeSimulator::PseudorangeSimulator(const SatelliteSource& source, PseudorangeSimulatorOptions options)
    : source_(source), options_(std::move(options)) {
  if (!(options_.noise_sigma >= 0.0) || !(options_.clock.bias_psd >= 0.0) || !(options_.clock.drift_psd >= 0.0)) {
    throw ConfigError("pseudorange simulator: expected noise sigma and clock PSDs >= 0 (got sigma " +
                      std::to_string(options_.noise_sigma) + " m, S_b " + std::to_string(options_.clock.bias_psd) +
                      " m^2/s, S_d " + std::to_string(options_.clock.drift_psd) + " m^2/s^3)");
  }
  if (options_.ionosphere && !options_.klobuchar) {
    throw ConfigError("pseudorange simulator: ionosphere is on but no Klobuchar parameters were given");
  }
}

std::optional<SimulatedPseudorange> PseudorangeSimulator::geometry(int prn, const GpsTime& time,
                                                                   const Eigen::Vector3d& r_e_receiver) const {
  // Light-time iteration: τ ← |R_z(Ω̇e τ) r_s(t − τ) − r_r| / c (converges by a factor
  // |v_s|/c ≈ 1e-5 per step).
  double tau = 0.075;
  std::optional<SatelliteState> state;
  Eigen::Vector3d rotated;
  for (int iteration = 0; iteration < 10; ++iteration) {
    state = source_.state(prn, time - tau, time);
    if (!state) return std::nullopt;
    rotated = rotate_to_reception_frame(state->r_e, tau);
    const double next = (rotated - r_e_receiver).norm() / gps::speed_of_light;
    const bool converged = std::fabs(next - tau) < 1e-13;
    tau = next;
    if (converged) break;
  }
  state = source_.state(prn, time - tau, time);
  rotated = rotate_to_reception_frame(state->r_e, tau);
  SimulatedPseudorange s;
  s.prn = prn;
  s.flight_time = tau;
  s.geometric_range = (rotated - r_e_receiver).norm();
  s.satellite.prn = prn;
  s.satellite.transmit_time = time - tau;
  s.satellite.r_e = state->r_e;
  s.satellite.v_e = state->v_e;
  s.satellite.clock_correction = gps::speed_of_light * (state->clock_bias - state->group_delay);
  s.satellite.clock_drift = gps::speed_of_light * state->clock_drift;
  s.satellite.group_delay = gps::speed_of_light * state->group_delay;
  const LocalLevelFrame frame(r_e_receiver);
  const LookAngles angles = frame.look_angles(rotated);
  s.elevation = angles.elevation;
  s.azimuth = angles.azimuth;
  if (options_.ionosphere && frame.defined()) {
    s.ionosphere_delay = klobuchar_delay(*options_.klobuchar, frame.latitude(), frame.longitude(), s.elevation,
                                         s.azimuth, time);
  }
  if (options_.troposphere && frame.defined()) {
    s.troposphere_delay = saastamoinen_delay(frame.latitude(), frame.height(), s.elevation, options_.atmosphere);
  }
  return s;
}

SimulatedGnssEpoch PseudorangeSimulator::simulate_epoch(const GpsTime& time, const Eigen::Vector3d& r_e_receiver,
                                                        double clock_bias, double clock_drift,
                                                        Random& random) const {
  SimulatedGnssEpoch epoch;
  epoch.time = time;
  epoch.r_e_receiver = r_e_receiver;
  epoch.receiver_clock_bias = clock_bias;
  epoch.receiver_clock_drift = clock_drift;
  for (int prn : source_.prns()) {
    std::optional<SimulatedPseudorange> s = geometry(prn, time, r_e_receiver);
    if (!s || s->elevation < options_.elevation_mask) continue;
    s->noise = options_.noise_sigma * random.normal();
    s->pseudorange = s->geometric_range + clock_bias - s->satellite.clock_correction + s->ionosphere_delay +
                     s->troposphere_delay + s->noise;
    epoch.satellites.push_back(*s);
  }
  return epoch;
}

std::vector<SimulatedGnssEpoch> PseudorangeSimulator::geometry(const std::vector<GpsTime>& times,
                                                               const Eigen::Ref<const Eigen::Matrix3Xd>& r_e_receiver) const {
  if (static_cast<Eigen::Index>(times.size()) != r_e_receiver.cols()) {
    throw DataError("pseudorange simulator: expected one receiver position per epoch (got " +
                    std::to_string(times.size()) + " epochs and " + std::to_string(r_e_receiver.cols()) +
                    " positions)");
  }
  std::vector<SimulatedGnssEpoch> epochs(times.size());
  for (std::size_t k = 0; k < times.size(); ++k) {
    if (k > 0 && !(times[k] - times[k - 1] > 0.0)) {
      throw DataError("pseudorange simulator: expected increasing epoch times (epoch " + std::to_string(k) +
                      " at " + times[k].str() + " is not after " + times[k - 1].str() + ")");
    }
    SimulatedGnssEpoch& epoch = epochs[k];
    epoch.time = times[k];
    epoch.r_e_receiver = r_e_receiver.col(static_cast<Eigen::Index>(k));
    for (int prn : source_.prns()) {
      std::optional<SimulatedPseudorange> s = geometry(prn, times[k], epoch.r_e_receiver);
      if (!s || s->elevation < options_.elevation_mask) continue;
      epoch.satellites.push_back(*s);
    }
  }
  return epochs;
}

std::vector<SimulatedGnssEpoch> PseudorangeSimulator::simulate(const std::vector<SimulatedGnssEpoch>& geometry,
                                                               Random& random) const {
  std::vector<SimulatedGnssEpoch> epochs = geometry;
  double bias = options_.clock.initial_bias, drift = options_.clock.initial_drift;
  for (std::size_t k = 0; k < epochs.size(); ++k) {
    if (k > 0) {
      const double dt = epochs[k].time - epochs[k - 1].time;
      if (!(dt > 0.0)) {
        throw DataError("pseudorange simulator: expected increasing epoch times (epoch " + std::to_string(k) +
                        " at " + epochs[k].time.str() + " is not after " + epochs[k - 1].time.str() + ")");
      }
      // Exact discretisation of the two-state clock model; Cholesky factor of Q by hand.
      const double sb = options_.clock.bias_psd, sd = options_.clock.drift_psd;
      const double q11 = sb * dt + sd * dt * dt * dt / 3.0, q12 = sd * dt * dt / 2.0, q22 = sd * dt;
      const double l11 = std::sqrt(q11);
      const double l21 = l11 > 0.0 ? q12 / l11 : 0.0;
      const double l22 = std::sqrt(std::max(0.0, q22 - l21 * l21));
      const double n1 = random.normal(), n2 = random.normal();
      bias += drift * dt + l11 * n1;
      drift += l21 * n1 + l22 * n2;
    }
    // As simulate_epoch(): one normal per visible satellite, in PRN order.
    SimulatedGnssEpoch& epoch = epochs[k];
    epoch.receiver_clock_bias = bias;
    epoch.receiver_clock_drift = drift;
    for (SimulatedPseudorange& s : epoch.satellites) {
      s.noise = options_.noise_sigma * random.normal();
      s.pseudorange = s.geometric_range + bias - s.satellite.clock_correction + s.ionosphere_delay +
                      s.troposphere_delay + s.noise;
    }
  }
  return epochs;
}

std::vector<SimulatedGnssEpoch> PseudorangeSimulator::simulate(const std::vector<GpsTime>& times,
                                                               const Eigen::Ref<const Eigen::Matrix3Xd>& r_e_receiver,
                                                               Random& random) const {
  return simulate(geometry(times, r_e_receiver), random);
}

}  // namespace estgraph::navigation
