#include "estgraph/navigation/initial_alignment_parameters.hpp"

#include <cmath>

namespace estgraph::navigation {

void add_alignment_parameters(ParameterSchema& s, double default_static_displacement) {
  s.vector("lever_arm", Eigen::Vector3d::Zero(), "m", "IMU -> antenna, body axes (forward, right, down)")
      .optional("static_interval", ParameterType::Vector, "s",
                "[start, end] of the initial static interval, seconds after the first IMU row; detected when absent")
      .real("static_displacement", default_static_displacement, "m",
            "Antenna movement tolerated while static (detection); raise it for single-point fixes", 0.0)
      .optional("initial_heading_deg", ParameterType::Real, "deg", "Initial yaw; default: from the GNSS track")
      .real("heading_baseline", 5.0, "m", "Travel used for the GNSS-track heading", 0.1)
      .real("alignment_accelerometer_bias_sigma", 0.05, "m/s^2",
            "Assumed accelerometer bias size: the levelling tilt sigma includes bias/g", 0.0);
}

AlignmentParameters alignment_parameters(const Parameters& params) {
  AlignmentParameters a;
  const Eigen::VectorXd lever = params.vector("lever_arm");
  if (lever.size() != 3 || !lever.allFinite()) params.fail("lever_arm", "must be 3 finite numbers (m)");
  a.options.lever_arm = lever;
  if (params.has("static_interval")) {
    const Eigen::VectorXd v = params.vector("static_interval");
    if (v.size() != 2 || !(v(1) > v(0)) || v(0) < 0.0)
      params.fail("static_interval", "must be [start, end] seconds after the first IMU row, 0 <= start < end");
    a.static_interval_after_start = std::make_pair(v(0), v(1));
  }
  a.options.static_displacement = params.real("static_displacement");
  if (params.has("initial_heading_deg")) a.options.heading = params.real("initial_heading_deg") * M_PI / 180.0;
  a.options.heading_baseline = params.real("heading_baseline");
  a.options.accelerometer_bias_sigma = params.real("alignment_accelerometer_bias_sigma");
  return a;
}

}  // namespace estgraph::navigation
