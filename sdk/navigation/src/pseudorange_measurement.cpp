// Pseudorange measurement of eq. (2) over batches of INS error states (see the header).
#include "estgraph/navigation/pseudorange_measurement.hpp"

#include <cmath>
#include <sstream>

#include "estgraph/error.hpp"
#include "estgraph/navigation/pseudorange_model.hpp"

namespace estgraph::navigation {
namespace {

Eigen::Index check_shapes(const char* what, const PseudorangeSatellites& satellites,
                          const PseudorangeStateLayout& layout, Eigen::Index state_rows) {
  if (satellites.positions_e == nullptr || satellites.clock_corrections == nullptr) {
    throw DataError(std::string(what) + ": satellite positions and clock corrections are required");
  }
  const Eigen::Index m = satellites.positions_e->rows();
  const bool delays_ok = satellites.delays == nullptr || satellites.delays->size() == m;
  if (satellites.positions_e->cols() != 3 || satellites.clock_corrections->size() != m || !delays_ok ||
      layout.position < 0 || layout.clock_bias < 0 || layout.position + 3 > state_rows ||
      layout.clock_bias >= state_rows) {
    std::ostringstream message;
    message << what << ": expected satellite positions m x 3 with m clock corrections (and 0 or m "
            << "delays) and a state holding δp at " << layout.position << ".." << layout.position + 2
            << " and b at " << layout.clock_bias << "; got satellites " << m << " x "
            << satellites.positions_e->cols() << ", " << satellites.clock_corrections->size()
            << " clock corrections and a state of size " << state_rows;
    throw DataError(message.str());
  }
  return m;
}

// sin δ and cos δ: for |δ| ≤ 1e-2 (the INS position error of every sigma point in practice:
// 1e-2 rad is 64 km) by their Taylor series, whose first omitted terms are below 1e-27 of the
// result, i.e. exact to round-off; std::sin/cos otherwise.
inline void sin_cos_of_small_angle(double d, double& s, double& c) {
  if (!(std::abs(d) <= 1e-2)) {
    s = std::sin(d);
    c = std::cos(d);
    return;
  }
  const double d2 = d * d;
  s = d * (1.0 - d2 / 6.0 * (1.0 - d2 / 20.0 * (1.0 - d2 / 42.0 * (1.0 - d2 / 72.0))));
  c = 1.0 - d2 / 2.0 * (1.0 - d2 / 12.0 * (1.0 - d2 / 30.0 * (1.0 - d2 / 56.0 * (1.0 - d2 / 90.0))));
}

// r_e of geodetic positions near a fixed one (the INS position of an epoch): the sines and
// cosines of the fixed latitude and longitude are formed once and the offsets enter by the
// angle-addition formulas, instead of a GeographicLib Forward (sincosd with its exact degree
// reduction) per sigma point — the same closed form (Groves 2013, eq. (2.112)), equal to it
// to round-off (≈ 1e-9 m, checked in tests/tight_ins_gps/test_ins_error_model.cpp).
class GeodeticToEcefNear {
 public:
  GeodeticToEcefNear(const GeodeticPosition& base, const EarthModel& earth)
      : base_(base),
        a_(earth.equatorial_radius()),
        e2_(earth.eccentricity_squared()),
        sin_latitude_(std::sin(base.latitude)),
        cos_latitude_(std::cos(base.latitude)),
        sin_longitude_(std::sin(base.longitude)),
        cos_longitude_(std::cos(base.longitude)) {}

  Eigen::Vector3d operator()(double d_latitude, double d_longitude, double d_height) const {
    double s, c;
    sin_cos_of_small_angle(d_latitude, s, c);
    const double sin_latitude = sin_latitude_ * c + cos_latitude_ * s;
    const double cos_latitude = cos_latitude_ * c - sin_latitude_ * s;
    sin_cos_of_small_angle(d_longitude, s, c);
    const double sin_longitude = sin_longitude_ * c + cos_longitude_ * s;
    const double cos_longitude = cos_longitude_ * c - sin_longitude_ * s;
    const double height = base_.height + d_height;
    const double R_E = a_ / std::sqrt(1.0 - e2_ * sin_latitude * sin_latitude);
    const double horizontal = (R_E + height) * cos_latitude;
    return Eigen::Vector3d(horizontal * cos_longitude, horizontal * sin_longitude,
                           (R_E * (1.0 - e2_) + height) * sin_latitude);
  }

 private:
  GeodeticPosition base_;
  double a_, e2_;
  double sin_latitude_, cos_latitude_, sin_longitude_, cos_longitude_;
};

}  // namespace

void predict_pseudoranges(const GeodeticPosition& ins_position, const PseudorangeSatellites& satellites,
                          const PseudorangeStateLayout& layout, const Eigen::Ref<const Eigen::MatrixXd>& X,
                          Eigen::Ref<Eigen::MatrixXd> Y) {
  const Eigen::Index m = check_shapes("predict_pseudoranges", satellites, layout, X.rows());
  if (Y.rows() != m || Y.cols() != X.cols()) {
    std::ostringstream message;
    message << "predict_pseudoranges: output must be " << m << " x " << X.cols() << ", got "
            << Y.rows() << " x " << Y.cols();
    throw DataError(message.str());
  }
  const GeodeticToEcefNear to_ecef(ins_position, EarthModel::wgs84());
  const Eigen::MatrixXd& positions = *satellites.positions_e;
  const Eigen::VectorXd& clocks = *satellites.clock_corrections;
  for (Eigen::Index j = 0; j < X.cols(); ++j) {
    Eigen::Vector3d r = to_ecef(X(layout.position, j), X(layout.position + 1, j), X(layout.position + 2, j));
    if (satellites.antenna_offset_e != nullptr) r += *satellites.antenna_offset_e;
    const double clock_bias = X(layout.clock_bias, j);
    for (Eigen::Index i = 0; i < m; ++i) {
      const Eigen::Vector3d r_s = positions.row(i).transpose();
      Y(i, j) = predicted_pseudorange(r, clock_bias, r_s, clocks(i),
                                      satellites.delays != nullptr ? (*satellites.delays)(i) : 0.0);
    }
  }
}

void pseudorange_jacobian(const GeodeticPosition& ins_position, const PseudorangeSatellites& satellites,
                          const PseudorangeStateLayout& layout, const Eigen::Ref<const Eigen::VectorXd>& x,
                          Eigen::Ref<Eigen::MatrixXd> H) {
  const Eigen::Index m = check_shapes("pseudorange_jacobian", satellites, layout, x.size());
  if (H.rows() != m || H.cols() != x.size()) {
    std::ostringstream message;
    message << "pseudorange_jacobian: output must be " << m << " x " << x.size() << ", got "
            << H.rows() << " x " << H.cols();
    throw DataError(message.str());
  }
  const double latitude = ins_position.latitude + x(layout.position);
  const double longitude = ins_position.longitude + x(layout.position + 1);
  const double height = ins_position.height + x(layout.position + 2);
  const EarthModel& earth = EarthModel::wgs84();
  Eigen::Vector3d r = earth.geodetic_to_ecef(latitude, longitude, height);
  if (satellites.antenna_offset_e != nullptr) r += *satellites.antenna_offset_e;

  // ∂r/∂(L, λ, h): columns (R_N + h) n̂, (R_E + h) cos L ê, û (meridian, transverse radii).
  const double R_N = earth.meridian_radius(latitude);
  const double R_E = earth.prime_vertical_radius(latitude);
  const double sinL = std::sin(latitude);
  const double cosL = std::cos(latitude);
  const double sinl = std::sin(longitude);
  const double cosl = std::cos(longitude);
  Eigen::Matrix3d dr_dp;
  dr_dp.col(0) = (R_N + height) * Eigen::Vector3d(-sinL * cosl, -sinL * sinl, cosL);
  dr_dp.col(1) = (R_E + height) * cosL * Eigen::Vector3d(-sinl, cosl, 0.0);
  dr_dp.col(2) = Eigen::Vector3d(cosL * cosl, cosL * sinl, sinL);

  H.setZero();
  const Eigen::MatrixXd& positions = *satellites.positions_e;
  for (Eigen::Index i = 0; i < m; ++i) {
    const Eigen::Vector3d r_s = positions.row(i).transpose();
    H.block(i, layout.position, 1, 3) = predicted_pseudorange_gradient(r, r_s).transpose() * dr_dp;
    H(i, layout.clock_bias) = 1.0;
  }
}

}  // namespace estgraph::navigation
