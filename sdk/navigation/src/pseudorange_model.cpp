#include "estgraph/navigation/pseudorange_model.hpp"

#include <cmath>

#include "estgraph/error.hpp"
#include "estgraph/navigation/gps_constants.hpp"
#include "estgraph/navigation/signal_transmission.hpp"

namespace estgraph::navigation {

// predicted_pseudorange() is inline (header); taking its address here keeps the library's
// exported symbol of earlier versions for code built against them.
[[gnu::used]] double (*const predicted_pseudorange_symbol)(const Eigen::Vector3d&, double,
                                                           const Eigen::Vector3d&, double,
                                                           double) = &predicted_pseudorange;

Eigen::Vector3d predicted_pseudorange_gradient(const Eigen::Vector3d& r_e_receiver,
                                               const Eigen::Vector3d& r_e_satellite) {
  const Eigen::Vector3d difference = r_e_receiver - r_e_satellite;
  const double k = gps::earth_rotation_rate / gps::speed_of_light;
  return difference / difference.norm() + Eigen::Vector3d(-k * r_e_satellite.y(), k * r_e_satellite.x(), 0.0);
}

void predicted_pseudoranges(const Eigen::Ref<const Eigen::MatrixXd>& r_e_receivers,
                            const Eigen::Ref<const Eigen::VectorXd>& receiver_clock_biases,
                            const Eigen::Ref<const Eigen::MatrixXd>& r_e_satellites,
                            const Eigen::Ref<const Eigen::VectorXd>& satellite_clock_corrections,
                            const Eigen::Ref<const Eigen::VectorXd>& atmospheric_delays,
                            Eigen::MatrixXd& out) {
  const Eigen::Index n = r_e_receivers.cols();
  const Eigen::Index m = r_e_satellites.rows();
  if (r_e_receivers.rows() != 3 || receiver_clock_biases.size() != n || r_e_satellites.cols() != 3 ||
      satellite_clock_corrections.size() != m ||
      (atmospheric_delays.size() != 0 && atmospheric_delays.size() != m)) {
    throw DataError("predicted_pseudoranges: expected receivers 3 x N, N clock biases, satellites m x 3, "
                    "m clock corrections and 0 or m delays (got " +
                    std::to_string(r_e_receivers.rows()) + " x " + std::to_string(n) + ", " +
                    std::to_string(receiver_clock_biases.size()) + ", " + std::to_string(m) + " x " +
                    std::to_string(r_e_satellites.cols()) + ", " +
                    std::to_string(satellite_clock_corrections.size()) + ", " +
                    std::to_string(atmospheric_delays.size()) + ")");
  }
  if (out.rows() != m || out.cols() != n) out.resize(m, n);
  const double k = gps::earth_rotation_rate / gps::speed_of_light;
  for (Eigen::Index j = 0; j < m; ++j) {
    const double xs = r_e_satellites(j, 0), ys = r_e_satellites(j, 1), zs = r_e_satellites(j, 2);
    const double offset = -satellite_clock_corrections(j) +
                          (atmospheric_delays.size() != 0 ? atmospheric_delays(j) : 0.0);
    for (Eigen::Index i = 0; i < n; ++i) {
      const double xr = r_e_receivers(0, i), yr = r_e_receivers(1, i), zr = r_e_receivers(2, i);
      const double dx = xs - xr, dy = ys - yr, dz = zs - zr;
      out(j, i) = std::sqrt(dx * dx + dy * dy + dz * dz) + k * (xs * yr - ys * xr) +
                  receiver_clock_biases(i) + offset;
    }
  }
}

}  // namespace estgraph::navigation
