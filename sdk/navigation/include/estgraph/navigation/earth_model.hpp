#pragma once
/// \file earth_model.hpp
/// The Earth as the strapdown INS and the trajectory simulator see it: the WGS-84 ellipsoid,
/// its normal gravity field and its rotation, all taken from GeographicLib (Karney). Nothing
/// here re-implements what GeographicLib provides; this class only converts units (GeographicLib
/// works in degrees, estgraph in radians) and frames (GeographicLib's local frame is ENU,
/// estgraph's navigation frame is NED).
///
/// Frames and conventions (used throughout estgraph::navigation):
///   e  ECEF (Earth-centred, Earth-fixed), WGS-84.
///   n  local-level navigation frame NED (north, east, down) at the body's geodetic position.
///   b  body frame (x forward, y right, z down).
///   i  inertial frame (ECEF at t = 0, not rotating).
/// Positions are geodetic: latitude φ and longitude λ in rad, height h in m above the ellipsoid.

#include <Eigen/Core>
#include <GeographicLib/Ellipsoid.hpp>
#include <GeographicLib/Geocentric.hpp>
#include <GeographicLib/NormalGravity.hpp>
#include <cmath>

namespace estgraph::navigation {

/// Geodetic coordinates: latitude [rad], longitude [rad], height above the ellipsoid [m].
struct GeodeticPosition {
  double latitude = 0.0;
  double longitude = 0.0;
  double height = 0.0;
};

class EarthModel {
 public:
  /// WGS-84: a = 6378137 m, f = 1/298.257223563, GM = 3.986004418e14 m^3/s^2,
  /// ω_ie = 7.292115e-5 rad/s (GeographicLib::Constants).
  static const EarthModel& wgs84();

  /// An ellipsoidal Earth with normal gravity (GeographicLib::NormalGravity with f given).
  EarthModel(double equatorial_radius, double flattening, double gravitational_constant,
             double rotation_rate);

  double equatorial_radius() const { return equatorial_radius_; }  ///< a, m
  double flattening() const { return flattening_; }                ///< f
  double eccentricity_squared() const { return eccentricity_squared_; }  ///< e² (GeographicLib)
  double rotation_rate() const { return rotation_rate_; }           ///< ω_ie, rad/s

  /// Meridian radius of curvature R_N(φ) = a(1−e²)/(1−e² sin²φ)^{3/2}, m
  /// (GeographicLib::Ellipsoid::MeridionalCurvatureRadius).
  double meridian_radius(double latitude) const;
  /// Prime-vertical (transverse) radius of curvature R_E(φ) = a/(1−e² sin²φ)^{1/2}, m
  /// (GeographicLib::Ellipsoid::TransverseCurvatureRadius).
  double prime_vertical_radius(double latitude) const;

  /// Both radii of curvature, m, from sin φ when the caller has it already (the strapdown
  /// mechanization and the error model need sin φ and cos φ anyway): the expressions of
  /// GeographicLib::Ellipsoid::MeridionalCurvatureRadius / TransverseCurvatureRadius with this
  /// ellipsoid's a and e², without their degree conversion and second sine. Equal to
  /// meridian_radius() / prime_vertical_radius() to round-off (a few 1e-16 relative).
  struct CurvatureRadii {
    double meridian = 0.0;        ///< R_N, m
    double prime_vertical = 0.0;  ///< R_E, m
  };
  CurvatureRadii radii_from_sine(double sin_latitude) const {
    const double w = 1.0 - eccentricity_squared_ * sin_latitude * sin_latitude;
    const double sqrt_w = std::sqrt(w);
    return CurvatureRadii{equatorial_radius_ * (1.0 - eccentricity_squared_) / (w * sqrt_w),
                          equatorial_radius_ / sqrt_w};
  }

  /// Normal gravity g_n (gravitation + centrifugal acceleration of the rotating Earth, i.e. the
  /// "acceleration due to gravity" of Groves (2013) §2.4.7) at (φ, h), NED components, m/s².
  /// Exact normal field of the level ellipsoid (GeographicLib::NormalGravity::Gravity), so above
  /// the ellipsoid it has a small northward component; the east component is zero.
  Eigen::Vector3d gravity_n(double latitude, double height) const;
  /// Magnitude of normal gravity on the ellipsoid (Somigliana), m/s².
  double surface_gravity(double latitude) const;

  /// Earth rotation rate in NED: ω_ie_n = ω_ie [cos φ, 0, −sin φ], rad/s.
  Eigen::Vector3d earth_rate_n(double latitude) const;
  /// Transport rate (rotation of NED w.r.t. ECEF as the body moves), rad/s (Groves eq. 5.44):
  ///   ω_en_n = [ v_E/(R_E+h), −v_N/(R_N+h), −v_E tan φ/(R_E+h) ].
  /// v_n is the velocity of the body w.r.t. the Earth in NED, m/s.
  Eigen::Vector3d transport_rate_n(double latitude, double height, const Eigen::Vector3d& v_n) const;

  /// Geodetic → ECEF position r_e, m (GeographicLib::Geocentric::Forward).
  Eigen::Vector3d geodetic_to_ecef(double latitude, double longitude, double height) const;
  Eigen::Vector3d geodetic_to_ecef(const GeodeticPosition& p) const {
    return geodetic_to_ecef(p.latitude, p.longitude, p.height);
  }
  /// ECEF → geodetic (GeographicLib::Geocentric::Reverse); longitude in [−π, π].
  GeodeticPosition ecef_to_geodetic(const Eigen::Vector3d& r_e) const;

  /// Rotation NED → ECEF at (φ, λ): v_e = C_n_e v_n; columns are the north, east and down unit
  /// vectors in ECEF (from GeographicLib::Geocentric's ENU rotation matrix).
  Eigen::Matrix3d C_n_e(double latitude, double longitude) const;

  const GeographicLib::Geocentric& geocentric() const { return geocentric_; }
  const GeographicLib::NormalGravity& normal_gravity() const { return normal_gravity_; }
  const GeographicLib::Ellipsoid& ellipsoid() const { return ellipsoid_; }

 private:
  double equatorial_radius_;
  double flattening_;
  double rotation_rate_;
  GeographicLib::Ellipsoid ellipsoid_;
  double eccentricity_squared_;  ///< ellipsoid_.EccentricitySq()
  GeographicLib::Geocentric geocentric_;
  GeographicLib::NormalGravity normal_gravity_;
};

}  // namespace estgraph::navigation
