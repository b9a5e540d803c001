// Unit tests of the INS error model library pieces (sdk/navigation):
//  - F and B against central differences of the *nonlinear* continuous-time navigation
//    equations (an independent reference: the kinematics written here from EarthModel only);
//  - the IMU-step discretisation against matrix exponentials (Van Loan block form);
//  - the pseudorange function against a direct GeographicLib computation, and its Jacobian
//    against central differences;
//  - bad input.
#include <GeographicLib/Geocentric.hpp>
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <unsupported/Eigen/MatrixFunctions>

#include "estgraph/error.hpp"
#include "estgraph/navigation/earth_model.hpp"
#include "estgraph/navigation/gps_constants.hpp"
#include "estgraph/navigation/ins_error_discretization.hpp"
#include "estgraph/navigation/ins_error_dynamics.hpp"
#include "estgraph/navigation/ins_navigation_error.hpp"
#include "estgraph/navigation/pseudorange_measurement.hpp"
#include "estgraph/navigation/rotation.hpp"

namespace nav = estgraph::navigation;

namespace {

// The full navigation state and the IMU input, for the nonlinear reference kinematics.
struct State {
  double L, lambda, h;
  Eigen::Vector3d v;
  Eigen::Matrix3d C;
};

// Time derivative of the NED navigation equations (Groves eqs. 5.46, 5.54, 5.56), written here
// directly from the Earth model — the reference the linear model must linearise.
struct Derivative {
  Eigen::Vector3d v_dot;
  Eigen::Vector3d p_dot;
};

Derivative derivative(const State& s, const Eigen::Vector3d& f_b) {
  const nav::EarthModel& earth = nav::EarthModel::wgs84();
  const Eigen::Vector3d w_ie = earth.earth_rate_n(s.L);
  const Eigen::Vector3d w_en = earth.transport_rate_n(s.L, s.h, s.v);
  Derivative d;
  d.v_dot = s.C * f_b + earth.gravity_n(s.L, s.h) - (2.0 * w_ie + w_en).cross(s.v);
  d.p_dot = Eigen::Vector3d(s.v.x() / (earth.meridian_radius(s.L) + s.h),
                            s.v.y() / ((earth.prime_vertical_radius(s.L) + s.h) * std::cos(s.L)),
                            -s.v.z());
  return d;
}

// Attitude after a short time eps with frozen rates: C(ε) = exp(−ε[ω_in×]) C exp(ε[ω_ib×]).
Eigen::Matrix3d attitude_after(const State& s, const Eigen::Vector3d& w_ib_b, double eps) {
  const nav::EarthModel& earth = nav::EarthModel::wgs84();
  const Eigen::Vector3d w_in = earth.earth_rate_n(s.L) + earth.transport_rate_n(s.L, s.h, s.v);
  const Eigen::Matrix3d left = Eigen::AngleAxisd(-eps * w_in.norm(), w_in.normalized()).toRotationMatrix();
  const Eigen::Vector3d body = eps * w_ib_b;
  const Eigen::Matrix3d right = Eigen::AngleAxisd(body.norm(), body.normalized()).toRotationMatrix();
  return left * s.C * right;
}

State perturbed(const State& ins, const nav::InsErrorVector& dx) {
  State t = ins;
  t.v += dx.segment<3>(0);
  const Eigen::Vector3d rho = dx.segment<3>(3);
  t.C = (rho.norm() > 0 ? Eigen::AngleAxisd(rho.norm(), rho.normalized()).toRotationMatrix()
                        : Eigen::Matrix3d::Identity()) *
        ins.C;
  t.L += dx(6);
  t.lambda += dx(7);
  t.h += dx(8);
  return t;
}

// d/dt (true − INS) for an error dx and biases theta, by the nonlinear equations.
nav::InsErrorVector error_rate(const State& ins, const Eigen::Vector3d& f_meas, const Eigen::Vector3d& w_meas,
                               const nav::InsErrorVector& dx, const Eigen::Matrix<double, 6, 1>& theta) {
  const State truth = perturbed(ins, dx);
  const Eigen::Vector3d f_true = f_meas - theta.head<3>();
  const Eigen::Vector3d w_true = w_meas - theta.tail<3>();
  const Derivative dt = derivative(truth, f_true);
  const Derivative di = derivative(ins, f_meas);
  nav::InsErrorVector rate;
  rate.segment<3>(0) = dt.v_dot - di.v_dot;
  rate.segment<3>(6) = dt.p_dot - di.p_dot;
  const double eps = 1e-2;
  const Eigen::Vector3d rho_plus = nav::rotation_vector_from_dcm(
      attitude_after(truth, w_true, eps) * attitude_after(ins, w_meas, eps).transpose());
  const Eigen::Vector3d rho_minus = nav::rotation_vector_from_dcm(
      attitude_after(truth, w_true, -eps) * attitude_after(ins, w_meas, -eps).transpose());
  rate.segment<3>(3) = (rho_plus - rho_minus) / (2.0 * eps);
  return rate;
}

State example_state() {
  State s;
  s.L = 0.78;  // 44.7°
  s.lambda = -0.01;
  s.h = 1500.0;
  s.v = Eigen::Vector3d(120.0, -80.0, -15.0);
  s.C = nav::dcm_from_euler(0.3, 0.12, 2.1);
  return s;
}

}  // namespace

TEST(InsErrorDynamics, MatchesNonlinearKinematicsColumnByColumn) {
  const State ins = example_state();
  const Eigen::Vector3d f_b(1.5, -0.7, -9.6);
  const Eigen::Vector3d w_b(0.02, -0.05, 0.1);
  nav::InsLinearizationPoint point;
  point.latitude = ins.L;
  point.height = ins.h;
  point.v_eb_n = ins.v;
  const nav::InsErrorMatrix F = nav::ins_error_dynamics(point, ins.C * f_b);
  const nav::InsErrorInputMatrix B = nav::ins_error_input(ins.C);

  // Perturbation sizes of realistic scale for each state.
  const double scales[9] = {1.0, 1.0, 1.0, 1e-3, 1e-3, 1e-3, 1e-4, 1e-4, 500.0};
  const Eigen::Matrix<double, 6, 1> no_bias = Eigen::Matrix<double, 6, 1>::Zero();
  for (int i = 0; i < 9; ++i) {
    nav::InsErrorVector dx = nav::InsErrorVector::Zero();
    dx(i) = scales[i];
    const nav::InsErrorVector numeric =
        (error_rate(ins, f_b, w_b, dx, no_bias) - error_rate(ins, f_b, w_b, -dx, no_bias)) / (2.0 * scales[i]);
    // Tolerance: 1e-6 relative plus the round-off floor of the difference quotient (1e-13 of
    // each row's typical rate, divided by the step).
    const double row_scale[9] = {10, 10, 10, 0.1, 0.1, 0.1, 1e-5, 1e-5, 100};
    for (int r = 0; r < 9; ++r) {
      EXPECT_NEAR(F(r, i), numeric(r), 1e-6 * std::abs(numeric(r)) + 1e-13 * row_scale[r] / scales[i])
          << "F(" << r << ", " << i << ")";
    }
  }
  const double bias_scales[6] = {0.05, 0.05, 0.05, 5e-5, 5e-5, 5e-5};
  for (int i = 0; i < 6; ++i) {
    Eigen::Matrix<double, 6, 1> theta = Eigen::Matrix<double, 6, 1>::Zero();
    theta(i) = bias_scales[i];
    const nav::InsErrorVector numeric =
        (error_rate(ins, f_b, w_b, nav::InsErrorVector::Zero(), theta) -
         error_rate(ins, f_b, w_b, nav::InsErrorVector::Zero(), -theta)) /
        (2.0 * bias_scales[i]);
    for (int r = 0; r < 9; ++r) {
      EXPECT_NEAR(-B(r, i), numeric(r), 1e-6 * std::max(1.0, std::abs(numeric(r)))) << "B(" << r << ", " << i << ")";
    }
  }
}

TEST(InsErrorDiscretization, StepsMatchMatrixExponentials) {
  const State ins = example_state();
  nav::InsLinearizationPoint point;
  point.latitude = ins.L;
  point.height = ins.h;
  point.v_eb_n = ins.v;
  const nav::InsErrorMatrix F = nav::ins_error_dynamics(point, ins.C * Eigen::Vector3d(3.0, 1.0, -9.8));
  const nav::InsErrorInputMatrix B = nav::ins_error_input(ins.C);
  const double dt = 0.01;
  const int steps = 100;
  Eigen::Matrix<double, 6, 1> variance;
  variance << 1e-6, 1e-6, 1e-6, 1e-12, 1e-12, 1e-12;

  nav::InsErrorDiscretization discretization;
  for (int i = 0; i < steps; ++i) discretization.add_step(F, B, dt, variance);

  // Reference: exp([[F, B], [0, 0]] dt) = [[Φ_i, Γ_i], [0, I]] (Van Loan 1978), accumulated.
  Eigen::MatrixXd block = Eigen::MatrixXd::Zero(15, 15);
  block.topLeftCorner(9, 9) = F;
  block.topRightCorner(9, 6) = B;
  const Eigen::MatrixXd E = (block * dt).exp();
  const Eigen::MatrixXd Phi_i = E.topLeftCorner(9, 9);
  const Eigen::MatrixXd Gamma_i = E.topRightCorner(9, 6);
  Eigen::MatrixXd Phi = Eigen::MatrixXd::Identity(9, 9);
  Eigen::MatrixXd C = Eigen::MatrixXd::Zero(9, 6);
  Eigen::MatrixXd Q = Eigen::MatrixXd::Zero(9, 9);
  for (int i = 0; i < steps; ++i) {
    Phi = Phi_i * Phi;
    C = Phi_i * C + Gamma_i;
    Q = Phi_i * Q * Phi_i.transpose() + Gamma_i * variance.asDiagonal() * Gamma_i.transpose();
  }
  EXPECT_LT((discretization.transition() - Phi).cwiseAbs().maxCoeff(), 1e-10);
  EXPECT_LT((discretization.bias_input() - C).cwiseAbs().maxCoeff(), 1e-10);
  EXPECT_LT((discretization.noise_covariance() - Q).cwiseAbs().maxCoeff() / Q.cwiseAbs().maxCoeff(), 1e-9);
  // Also the constant-F interval as a whole: Φ = exp(F · 1 s).
  EXPECT_LT((discretization.transition() - Eigen::MatrixXd((F * (dt * steps)).eval()).exp()).cwiseAbs().maxCoeff(), 1e-10);
  EXPECT_TRUE(discretization.noise_covariance().isApprox(discretization.noise_covariance().transpose(), 0.0));
}

TEST(InsErrorDiscretization, SplitsStepsAtEpochsAndInterpolatesPosition) {
  // A level, constant-velocity nominal trajectory at 100 Hz with epochs off the IMU grid.
  std::vector<nav::NominalSample> nominal;
  const nav::EarthModel& earth = nav::EarthModel::wgs84();
  for (int j = 0; j <= 300; ++j) {
    nav::NominalSample s;
    s.state.time = 10.0 + 0.01 * j;
    s.state.latitude = 0.7 + 1e-7 * j;
    s.state.longitude = 0.1 - 2e-7 * j;
    s.state.height = 200.0 + 0.1 * j;
    s.state.v_n = Eigen::Vector3d(5.0, 1.0, -10.0);
    s.f_b = Eigen::Vector3d(0.0, 0.0, -earth.gravity_n(0.7, 200.0).z());
    nominal.push_back(s);
  }
  const std::vector<double> epochs = {10.0, 10.555, 11.5, 13.0};
  const auto models = nav::discretize_ins_error_model(nominal, epochs, {1e-3, 1e-6});
  ASSERT_EQ(models.size(), 3u);
  EXPECT_NEAR(models[0].ins_position.latitude, 0.7 + 1e-7 * 55.5, 1e-15);
  EXPECT_NEAR(models[0].ins_position.longitude, 0.1 - 2e-7 * 55.5, 1e-15);
  EXPECT_NEAR(models[0].ins_position.height, 200.0 + 0.1 * 55.5, 1e-9);
  EXPECT_NEAR(models[2].ins_position.height, 230.0, 1e-9);
  // Position error grows by the velocity error: δh after 0.555 s of δv_D = 1 m/s is −0.555 m.
  EXPECT_NEAR(models[0].transition(8, 2), -0.555, 1e-6);
  EXPECT_NEAR(models[1].transition(8, 2), -0.945, 1e-6);
  // The bias input of an accelerometer z bias on a level platform: δv_D = −b t (to 1e-5: the
  // vertical-channel instability adds ω_v² t²/6 ≈ 1.1e-6 relative over 1.5 s).
  EXPECT_NEAR(models[2].bias_input(2, 2), 1.5, 1e-5);
  // Velocity random walk: Var(δv) = σ² dt · t (σ = 1e-3 per 10 ms sample).
  EXPECT_NEAR(models[2].noise_covariance(2, 2), 1e-6 * 0.01 * 1.5, 1e-12);

  // Bad input: epoch after the trajectory, non-increasing epochs, too short, NaN.
  EXPECT_THROW(nav::discretize_ins_error_model(nominal, {10.0, 14.0}, {}), estgraph::DataError);
  EXPECT_THROW(nav::discretize_ins_error_model(nominal, {10.0, 11.0, 11.0}, {}), estgraph::DataError);
  EXPECT_THROW(nav::discretize_ins_error_model({nominal[0]}, {10.0, 11.0}, {}), estgraph::DataError);
  auto broken = nominal;
  broken[17].state.height = std::nan("");
  EXPECT_THROW(nav::discretize_ins_error_model(broken, {10.0, 11.0}, {}), estgraph::DataError);
}

TEST(InsErrorState, SignConventionTrueMinusIns) {
  nav::NavigationState truth, ins;
  truth.latitude = 0.5 + 1e-6;
  ins.latitude = 0.5;
  truth.longitude = -3.14159;
  ins.longitude = 3.14159;  // across the antimeridian: the difference is small
  truth.height = 100.0;
  ins.height = 90.0;
  truth.v_n = Eigen::Vector3d(1.0, 2.0, 3.0);
  const Eigen::Vector3d rho(0.01, -0.02, 0.03);
  const Eigen::Matrix3d C_ins = nav::dcm_from_euler(0.1, 0.2, 0.3);
  ins.q_b_n = Eigen::Quaterniond(C_ins);
  truth.q_b_n = Eigen::Quaterniond(Eigen::AngleAxisd(rho.norm(), rho.normalized()).toRotationMatrix() * C_ins);
  const nav::InsErrorVector e = nav::ins_error_state(truth, ins);
  EXPECT_NEAR((e.segment<3>(3) - rho).norm(), 0.0, 1e-14);
  EXPECT_NEAR(e(0), 1.0, 0.0);
  EXPECT_NEAR(e(6), 1e-6, 1e-16);
  EXPECT_NEAR(e(7), 2.0 * M_PI - 2.0 * 3.14159, 1e-12);
  EXPECT_NEAR(e(8), 10.0, 0.0);
}

TEST(PseudorangeMeasurement, MatchesDirectGeometryAndCentralDifferences) {
  const nav::GeodeticPosition ins_position{0.78, -0.01, 1500.0};
  Eigen::MatrixXd satellites(4, 3);
  satellites << 15600e3, 7540e3, 20140e3,  //
      18760e3, 2750e3, 18610e3,            //
      17610e3, 14630e3, 13480e3,           //
      19170e3, 610e3, 18390e3;
  Eigen::VectorXd clocks(4);
  clocks << 12.5, -3.0, 0.0, 150.0;
  const nav::PseudorangeSatellites sats{&satellites, &clocks, nullptr};
  const nav::PseudorangeStateLayout layout{6, 9};

  Eigen::MatrixXd X = Eigen::MatrixXd::Zero(11, 3);
  X.col(1).segment<3>(6) << 2e-4, -1e-4, 3000.0;  // ~1.3 km, 0.6 km, 3 km error
  X(9, 1) = 1.2e5;
  X.col(2).segment<3>(6) << -1e-6, 5e-6, -20.0;
  X(9, 2) = -30.0;
  Eigen::MatrixXd Y(4, 3);
  nav::predict_pseudoranges(ins_position, sats, layout, X, Y);
  for (int j = 0; j < 3; ++j) {
    double x, y, z;
    GeographicLib::Geocentric::WGS84().Forward((0.78 + X(6, j)) * 180.0 / M_PI, (-0.01 + X(7, j)) * 180.0 / M_PI,
                                               1500.0 + X(8, j), x, y, z);
    for (int i = 0; i < 4; ++i) {
      const Eigen::Vector3d d = satellites.row(i).transpose() - Eigen::Vector3d(x, y, z);
      const double sagnac = nav::gps::earth_rotation_rate / nav::gps::speed_of_light *
                            (satellites(i, 0) * y - satellites(i, 1) * x);
      EXPECT_NEAR(Y(i, j), d.norm() + sagnac + X(9, j) - clocks(i), 1e-6) << i << "," << j;
    }
  }

  // Jacobian vs central differences at the perturbed point.
  const Eigen::VectorXd x0 = X.col(1);
  Eigen::MatrixXd H(4, 11);
  nav::pseudorange_jacobian(ins_position, sats, layout, x0, H);
  const double steps[11] = {1, 1, 1, 1, 1, 1, 1e-7, 1e-7, 1.0, 1.0, 1};
  for (int k = 0; k < 11; ++k) {
    Eigen::MatrixXd pair(11, 2);
    pair.col(0) = x0;
    pair.col(1) = x0;
    pair(k, 0) += steps[k];
    pair(k, 1) -= steps[k];
    Eigen::MatrixXd y(4, 2);
    nav::predict_pseudoranges(ins_position, sats, layout, pair, y);
    const Eigen::VectorXd numeric = (y.col(0) - y.col(1)) / (2.0 * steps[k]);
    for (int i = 0; i < 4; ++i) {
      EXPECT_NEAR(H(i, k), numeric(i), 1e-6 * std::max(1.0, std::abs(numeric(i)))) << "H(" << i << ", " << k << ")";
    }
  }

  // The ECEF position of each sigma point (near-point angle addition, small-angle series up to
  // 1e-2 rad, std::sin/cos beyond) against GeographicLib's Forward: position errors from
  // 1e-9 rad to 0.5 rad, every sign.
  {
    const double offsets[] = {1e-9, 3e-6, 2e-4, 9.9e-3, 1.01e-2, 0.5};
    double worst = 0.0;
    for (double d : offsets)
      for (int sign = 0; sign < 4; ++sign) {
        Eigen::MatrixXd one = Eigen::MatrixXd::Zero(11, 1);
        one(6, 0) = (sign & 1 ? -d : d);
        one(7, 0) = (sign & 2 ? d : -d) * 0.7;
        one(8, 0) = 1e3 * d;
        Eigen::MatrixXd y(4, 1);
        nav::predict_pseudoranges(ins_position, sats, layout, one, y);
        double x, yy, z;
        GeographicLib::Geocentric::WGS84().Forward((0.78 + one(6, 0)) * 180.0 / M_PI,
                                                   (-0.01 + one(7, 0)) * 180.0 / M_PI, 1500.0 + one(8, 0), x, yy, z);
        for (int i = 0; i < 4; ++i) {
          const Eigen::Vector3d d_s = satellites.row(i).transpose() - Eigen::Vector3d(x, yy, z);
          const double sagnac = nav::gps::earth_rotation_rate / nav::gps::speed_of_light *
                                (satellites(i, 0) * yy - satellites(i, 1) * x);
          worst = std::max(worst, std::abs(y(i, 0) - (d_s.norm() + sagnac - clocks(i))));
        }
      }
    EXPECT_LT(worst, 2e-8) << "pseudoranges differ from GeographicLib's geodetic -> ECEF by " << worst << " m";
  }

  // Bad shapes.
  Eigen::MatrixXd wrong(3, 3);
  EXPECT_THROW(nav::predict_pseudoranges(ins_position, sats, layout, X, wrong), estgraph::DataError);
  const nav::PseudorangeStateLayout outside{9, 11};
  EXPECT_THROW(nav::predict_pseudoranges(ins_position, sats, outside, X, Y), estgraph::DataError);
}
