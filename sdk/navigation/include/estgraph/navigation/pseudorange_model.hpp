#pragma once
/// \file pseudorange_model.hpp
/// The GPS L1 C/A pseudorange predicted for a receiver state — the measurement function a
/// tightly coupled model uses (seed paper eq. (2), with the satellite clock and the Earth's
/// rotation that the paper leaves implicit):
///
///     P = |r_s − r_r| + Ω̇e (x_s y_r − y_s x_r)/c + b − c·(Δtsv − TGD) + I + T
///
/// r_r: receiver antenna ECEF position at reception, m; b = c·δt_r receiver clock bias, m;
/// r_s: satellite ECEF position at transmit time in the frame of transmit time (aux columns
/// of source.gnss_rinex and of the simulator), m; c·(Δtsv − TGD): satellite clock correction
/// (column satellite_clock_correction), m; I, T: ionospheric and tropospheric delays, m
/// (zero if not modelled).

#include <Eigen/Core>

#include "estgraph/navigation/gps_constants.hpp"

namespace estgraph::navigation {

/// Predicted pseudorange, m. Inline: a filter evaluates it for every satellite and sigma point
/// of an epoch (pseudorange_measurement.hpp), where a call per pair costs more than the
/// arithmetic. The geometric range is geometric_range() of signal_transmission.hpp, written
/// out with the same operations in the same order (so the same value bit for bit).
inline double predicted_pseudorange(const Eigen::Vector3d& r_e_receiver, double receiver_clock_bias,
                                    const Eigen::Vector3d& r_e_satellite,
                                    double satellite_clock_correction, double atmospheric_delay = 0.0) {
  const double range = (r_e_satellite - r_e_receiver).norm() +
                       gps::earth_rotation_rate *
                           (r_e_satellite.x() * r_e_receiver.y() - r_e_satellite.y() * r_e_receiver.x()) /
                           gps::speed_of_light;
  return range + receiver_clock_bias - satellite_clock_correction + atmospheric_delay;
}

/// ∂P/∂r_e_receiver (the negative unit line of sight plus the Sagnac term's derivative); the
/// derivative with respect to the clock bias is 1.
Eigen::Vector3d predicted_pseudorange_gradient(const Eigen::Vector3d& r_e_receiver,
                                               const Eigen::Vector3d& r_e_satellite);

/// Batched form for sigma points: receiver positions 3 x N, clock biases N (m); satellites
/// m x 3 positions and m clock corrections (m), optional m delays (size 0 = none).
/// Writes m x N predicted pseudoranges into `out` (resized only if its shape differs).
void predicted_pseudoranges(const Eigen::Ref<const Eigen::MatrixXd>& r_e_receivers,
                            const Eigen::Ref<const Eigen::VectorXd>& receiver_clock_biases,
                            const Eigen::Ref<const Eigen::MatrixXd>& r_e_satellites,
                            const Eigen::Ref<const Eigen::VectorXd>& satellite_clock_corrections,
                            const Eigen::Ref<const Eigen::VectorXd>& atmospheric_delays,
                            Eigen::MatrixXd& out);

}  // namespace estgraph::navigation
