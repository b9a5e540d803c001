#include "estgraph/navigation/ins_solution_model.hpp"

#include <cmath>

#include "estgraph/navigation/ins_error_dynamics.hpp"
#include "estgraph/navigation/rotation.hpp"

namespace estgraph::navigation {

InsSolutionModel::~InsSolutionModel() = default;

NavigationState corrected_ins_state(const NavigationState& nominal, const Eigen::Ref<const Eigen::VectorXd>& x) {
  constexpr int v = InsErrorIndex::velocity, a = InsErrorIndex::attitude, p = InsErrorIndex::position;
  NavigationState s = nominal;
  s.v_n += x.segment<3>(v);
  s.q_b_n = (quaternion_from_rotation_vector(x.segment<3>(a)) * nominal.q_b_n).normalized();
  s.latitude += x(p);
  s.longitude += x(p + 1);
  s.height += x(p + 2);
  return s;
}

Eigen::Vector3d antenna_position_ecef(const NavigationState& state, const Eigen::Vector3d& lever_arm,
                                      const EarthModel& earth) {
  return earth.geodetic_to_ecef(state.latitude, state.longitude, state.height) +
         earth.C_n_e(state.latitude, state.longitude) * (state.C_b_n() * lever_arm);
}

Eigen::Matrix3d position_covariance_ned(const NavigationState& at, const Eigen::Ref<const Eigen::MatrixXd>& P,
                                        const EarthModel& earth) {
  constexpr int p = InsErrorIndex::position;
  const Eigen::Vector3d scale(earth.meridian_radius(at.latitude) + at.height,
                              (earth.prime_vertical_radius(at.latitude) + at.height) * std::cos(at.latitude), 1.0);
  return scale.asDiagonal() * P.block<3, 3>(p, p) * scale.asDiagonal();
}

}  // namespace estgraph::navigation
