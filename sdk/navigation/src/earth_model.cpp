#include "estgraph/navigation/earth_model.hpp"

#include <GeographicLib/Constants.hpp>
#include <cmath>
#include <vector>

namespace estgraph::navigation {

namespace {
constexpr double kDegree = M_PI / 180.0;
constexpr double kRadian = 180.0 / M_PI;
}  // namespace

const EarthModel& EarthModel::wgs84() {
  static const EarthModel model(GeographicLib::Constants::WGS84_a(),
                                GeographicLib::Constants::WGS84_f(),
                                GeographicLib::Constants::WGS84_GM(),
                                GeographicLib::Constants::WGS84_omega());
  return model;
}

EarthModel::EarthModel(double equatorial_radius, double flattening, double gravitational_constant,
                       double rotation_rate)
    : equatorial_radius_(equatorial_radius),
      flattening_(flattening),
      rotation_rate_(rotation_rate),
      ellipsoid_(equatorial_radius, flattening),
      eccentricity_squared_(ellipsoid_.EccentricitySq()),
      geocentric_(equatorial_radius, flattening),
      // geometricp = true: the fourth argument is the flattening, not J2.
      normal_gravity_(equatorial_radius, gravitational_constant, rotation_rate, flattening, true) {}

double EarthModel::meridian_radius(double latitude) const {
  return ellipsoid_.MeridionalCurvatureRadius(latitude * kRadian);
}

double EarthModel::prime_vertical_radius(double latitude) const {
  return ellipsoid_.TransverseCurvatureRadius(latitude * kRadian);
}

Eigen::Vector3d EarthModel::gravity_n(double latitude, double height) const {
  double gamma_north = 0.0, gamma_up = 0.0;
  normal_gravity_.Gravity(latitude * kRadian, height, gamma_north, gamma_up);
  return Eigen::Vector3d(gamma_north, 0.0, -gamma_up);
}

double EarthModel::surface_gravity(double latitude) const {
  return normal_gravity_.SurfaceGravity(latitude * kRadian);
}

Eigen::Vector3d EarthModel::earth_rate_n(double latitude) const {
  return Eigen::Vector3d(rotation_rate_ * std::cos(latitude), 0.0,
                         -rotation_rate_ * std::sin(latitude));
}

Eigen::Vector3d EarthModel::transport_rate_n(double latitude, double height,
                                             const Eigen::Vector3d& v_n) const {
  const double r_east = prime_vertical_radius(latitude) + height;
  const double r_north = meridian_radius(latitude) + height;
  return Eigen::Vector3d(v_n.y() / r_east, -v_n.x() / r_north,
                         -v_n.y() * std::tan(latitude) / r_east);
}

Eigen::Vector3d EarthModel::geodetic_to_ecef(double latitude, double longitude, double height) const {
  Eigen::Vector3d r;
  geocentric_.Forward(latitude * kRadian, longitude * kRadian, height, r.x(), r.y(), r.z());
  return r;
}

GeodeticPosition EarthModel::ecef_to_geodetic(const Eigen::Vector3d& r_e) const {
  GeodeticPosition p;
  geocentric_.Reverse(r_e.x(), r_e.y(), r_e.z(), p.latitude, p.longitude, p.height);
  p.latitude *= kDegree;
  p.longitude *= kDegree;
  return p;
}

Eigen::Matrix3d EarthModel::C_n_e(double latitude, double longitude) const {
  std::vector<double> m(9);
  double x, y, z;
  geocentric_.Forward(latitude * kRadian, longitude * kRadian, 0.0, x, y, z, m);
  // m is row-major ENU -> ECEF: columns are east, north, up.
  Eigen::Matrix3d C;
  for (int row = 0; row < 3; ++row) {
    C(row, 0) = m[3 * row + 1];   // north
    C(row, 1) = m[3 * row + 0];   // east
    C(row, 2) = -m[3 * row + 2];  // down
  }
  return C;
}

}  // namespace estgraph::navigation
