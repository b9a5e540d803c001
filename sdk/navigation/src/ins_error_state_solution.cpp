#include "estgraph/navigation/ins_error_state_solution.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <limits>

#include "estgraph/error.hpp"
#include "estgraph/navigation/earth_model.hpp"
#include "estgraph/navigation/ins_data_set.hpp"
#include "estgraph/navigation/ins_error_dynamics.hpp"
#include "estgraph/navigation/ins_error_state_linearizer.hpp"
#include "estgraph/navigation/strapdown_mechanization.hpp"

namespace estgraph::navigation {

std::vector<NavigationState> nominal_ins_at(const DataSet& data, const Eigen::VectorXd& theta_reference,
                                            const std::vector<double>& times) {
  if (theta_reference.size() != 0 && theta_reference.size() != InsErrorIndex::parameter_size)
    throw DataError("nominal_ins_at: Theta_ref must have 6 entries [b_a, b_g], got " +
                    std::to_string(theta_reference.size()));
  ImuSeries imu = ins_data::read_imu(data);
  if (theta_reference.size() == InsErrorIndex::parameter_size) {
    // As InsErrorStateLinearizer: rates lose b per sample, increments b Δt per interval.
    const Eigen::Vector3d b_a = theta_reference.head<3>(), b_g = theta_reference.tail<3>();
    for (std::size_t i = 0; i < imu.time.size(); ++i) {
      const double scale = imu.kind == ImuInputKind::Rates ? 1.0 : (i == 0 ? 0.0 : imu.time[i] - imu.time[i - 1]);
      imu.accelerometer[i] -= b_a * scale;
      imu.gyro[i] -= b_g * scale;
    }
  }
  const std::vector<NominalSample> nominal = StrapdownMechanization().run(imu, ins_data::read_initial_state(data));
  std::vector<NavigationState> out;
  out.reserve(times.size());
  std::size_t cursor = 0;
  auto state_of = [](const NominalSample& s) -> const NavigationState& { return s.state; };
  for (double t : times)
    out.push_back(interpolate_navigation_state(nominal, state_of, t, cursor, "data set '" + data.name + "'"));
  return out;
}

CorrectedPosition corrected_antenna_position(const NavigationState& ins, const Eigen::VectorXd& x,
                                             const Eigen::MatrixXd& covariance, const Eigen::Vector3d& lever_arm) {
  constexpr int p = InsErrorIndex::position, a = InsErrorIndex::attitude;
  const EarthModel& earth = EarthModel::wgs84();
  const double latitude = ins.latitude + x(p), longitude = ins.longitude + x(p + 1), height = ins.height + x(p + 2);
  CorrectedPosition out;
  // ρ rotates the INS NED frame onto the true one: C_b_n(true) ≈ exp([ρ×]) C_b_n(INS).
  const Eigen::Vector3d rho = x.segment<3>(a);
  const Eigen::Matrix3d correction =
      rho.norm() > 0.0 ? Eigen::AngleAxisd(rho.norm(), rho.normalized()).toRotationMatrix() : Eigen::Matrix3d::Identity();
  out.r_e = earth.geodetic_to_ecef(latitude, longitude, height) +
            earth.C_n_e(latitude, longitude) * (correction * ins.C_b_n() * lever_arm);
  if (covariance.rows() > p + 2 && covariance.cols() > p + 2) {
    const double r_north = earth.meridian_radius(latitude) + height;
    const double r_east = (earth.prime_vertical_radius(latitude) + height) * std::cos(latitude);
    out.sigma_neu = Eigen::Vector3d(std::sqrt(covariance(p, p)) * r_north, std::sqrt(covariance(p + 1, p + 1)) * r_east,
                                    std::sqrt(covariance(p + 2, p + 2)));
  } else {
    out.sigma_neu.setConstant(std::numeric_limits<double>::quiet_NaN());
  }
  return out;
}

}  // namespace estgraph::navigation
