// The fast paths of the navigation library that model.tight_ins_gps relinearises with
// (sdk/navigation), against the straightforward computations they replace:
//  - NormalGravityGrid against GeographicLib (EarthModel::gravity_n) and its gradient against
//    central differences;
//  - StrapdownMechanization::run() (grid gravity, one sine per step) against stepping with the
//    public step() (GeographicLib at every stage) over takeoff-510;
//  - InsErrorDiscretization (backward accumulation, sparse F) against the forward recursion
//    Φ ← Φ_i Φ, C ← Φ_i C + Γ_i, Q ← Φ_i Q Φ_iᵀ + Γ_i S Γ_iᵀ written here with dense products;
//  - its AVX2 and baseline loops give the same numbers bit for bit.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "estgraph/navigation/earth_model.hpp"
#include "estgraph/navigation/ins_data_set.hpp"
#include "estgraph/navigation/ins_error_discretization.hpp"
#include "estgraph/navigation/ins_error_dynamics.hpp"
#include "estgraph/navigation/normal_gravity_grid.hpp"
#include "estgraph/navigation/rotation.hpp"
#include "estgraph/navigation/strapdown_mechanization.hpp"
#include "takeoff_scenario.hpp"

namespace nav = estgraph::navigation;

namespace {

constexpr double kDegree = M_PI / 180.0;

// The forward recursion of the discretisation (the implementation before the backward one).
struct ForwardDiscretization {
  nav::InsErrorMatrix Phi = nav::InsErrorMatrix::Identity();
  nav::InsErrorInputMatrix C = nav::InsErrorInputMatrix::Zero();
  nav::InsErrorMatrix Q = nav::InsErrorMatrix::Zero();
  void add_step(const nav::InsErrorMatrix& F, const nav::InsErrorInputMatrix& B, double dt,
                const Eigen::Matrix<double, 6, 1>& variance) {
    const nav::InsErrorMatrix F2 = F * F;
    const nav::InsErrorMatrix F3 = F2 * F;
    nav::InsErrorMatrix step = F * dt + F2 * (dt * dt / 2.0) + F3 * (dt * dt * dt / 6.0);
    step.diagonal().array() += 1.0;
    nav::InsErrorMatrix integral = F * (dt * dt / 2.0) + F2 * (dt * dt * dt / 6.0) + F3 * (dt * dt * dt * dt / 24.0);
    integral.diagonal().array() += dt;
    const nav::InsErrorInputMatrix Gamma = integral * B;
    Phi = (step * Phi).eval();
    C = (step * C + Gamma).eval();
    Q = (step * Q * step.transpose() + Gamma * variance.asDiagonal() * Gamma.transpose()).eval();
  }
};

// Max over entries of |a − b| / (max |a| over the column): the error relative to each column's
// scale (the entries of Φ span 1e-7 … 10).
template <typename M>
double column_relative(const M& a, const M& b) {
  double worst = 0.0;
  for (Eigen::Index j = 0; j < a.cols(); ++j) {
    const double scale = a.col(j).cwiseAbs().maxCoeff();
    if (scale > 0.0) worst = std::max(worst, (a.col(j) - b.col(j)).cwiseAbs().maxCoeff() / scale);
  }
  return worst;
}

// F and C_b_n along a synthetic manoeuvre (climbing turn, varying specific force).
struct ModelStep {
  nav::InsErrorMatrix F;
  Eigen::Matrix3d C;
};
ModelStep model_step(int i) {
  const double t = 0.01 * i;
  nav::InsLinearizationPoint point;
  point.latitude = 0.76 + 2e-6 * t;
  point.height = 300.0 + 12.0 * t;
  point.v_eb_n = Eigen::Vector3d(120.0 * std::cos(0.1 * t), 120.0 * std::sin(0.1 * t), -12.0);
  ModelStep s;
  s.C = nav::dcm_from_euler(0.3 * std::sin(0.2 * t), 0.1, 0.1 * t);
  s.F = nav::ins_error_dynamics(point, s.C * Eigen::Vector3d(1.0 + std::sin(t), 3.0 * std::cos(0.5 * t), -9.8));
  return s;
}

}  // namespace

TEST(NormalGravityGrid, EqualsGeographicLibToItsOwnRoundOff) {
  const nav::EarthModel& earth = nav::EarthModel::wgs84();
  nav::NormalGravityGrid grid;
  std::mt19937_64 random(20240611);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  double worst = 0.0, worst_height_gradient = 0.0, worst_latitude_gradient = 0.0, jitter = 0.0;
  for (double latitude : {0.0, 17.0, 43.6, 60.0, 86.0}) {
    for (double height : {-100.0, 150.0, 3000.0, 12000.0}) {
      for (int k = 0; k < 400; ++k) {
        const double L = (latitude + 0.05 * uniform(random)) * kDegree;
        const double h = height + 300.0 * uniform(random);
        const Eigen::Vector3d exact = earth.gravity_n(L, h);
        Eigen::Vector3d g;
        Eigen::Matrix3d gradient;
        grid.gravity_n(L, h, g, gradient);
        ASSERT_EQ(g, grid.gravity_n(L, h));
        EXPECT_EQ(g.y(), 0.0);
        EXPECT_EQ(gradient.col(1), Eigen::Vector3d::Zero());
        worst = std::max(worst, (g - exact).cwiseAbs().maxCoeff());
        // GeographicLib's own round-off: its departure from a straight line over ±1 mm.
        jitter = std::max(jitter, std::abs(exact.z() - 0.5 * (earth.gravity_n(L, h - 1e-3).z() +
                                                              earth.gravity_n(L, h + 1e-3).z())));
        // Central differences of GeographicLib (the previous gravity partials of F).
        const Eigen::Vector3d dh = (earth.gravity_n(L, h + 10.0) - earth.gravity_n(L, h - 10.0)) / 20.0;
        const Eigen::Vector3d dL = (earth.gravity_n(L + 1e-5, h) - earth.gravity_n(L - 1e-5, h)) / 2e-5;
        worst_height_gradient = std::max(worst_height_gradient, (gradient.col(2) - dh).cwiseAbs().maxCoeff());
        worst_latitude_gradient = std::max(worst_latitude_gradient, (gradient.col(0) - dL).cwiseAbs().maxCoeff());
      }
    }
  }
  std::printf("NormalGravityGrid - GeographicLib: max |dg| %.2e m/s^2 (GeographicLib jitter %.2e); gradient - "
              "central differences: %.2e 1/s^2 (height), %.2e m/s^2/rad (latitude)\n",
              worst, jitter, worst_height_gradient, worst_latitude_gradient);
  EXPECT_LT(worst, 3e-14);  // ≈ 16 units in the last place of 9.8 m/s²
  EXPECT_LT(worst_height_gradient, 3e-15);   // of ∂g/∂h ≈ 3.1e-6 1/s²
  EXPECT_LT(worst_latitude_gradient, 3e-9);  // of ∂g/∂φ ≈ 0.05 m/s²/rad
}

TEST(NormalGravityGrid, ReusesNodesAlongATrajectoryAndFallsBackNearThePoles) {
  nav::NormalGravityGrid grid;
  // A 3 km climb at constant latitude: ~94 cells of 32 m; after the first, 3 new nodes each.
  for (int k = 0; k <= 3000; ++k) grid.gravity_n(0.7, 100.0 + k);
  EXPECT_LE(grid.evaluations(), 9 + 3 * 100);
  // Within 2Δφ of a pole: GeographicLib itself.
  const double polar = 0.5 * M_PI - 1e-5;
  EXPECT_EQ(grid.gravity_n(polar, 100.0), nav::EarthModel::wgs84().gravity_n(polar, 100.0));
}

TEST(StrapdownMechanizationFastPath, RunEqualsSteppingWithGeographicLibGravity) {
  // takeoff-510's measured IMU (biased, noisy): run() against the public step() loop, which
  // evaluates EarthModel::gravity_n and std::sin/std::cos at every RK4 stage.
  static const estgraph::testing::ScenarioData scenario(std::string(ESTGRAPH_CONFIG_DIR) +
                                                        "/scenarios/takeoff-510.yaml");
  const estgraph::DataSetPtr data = scenario.generate(3);
  const nav::ImuSeries imu = nav::ins_data::read_imu(*data);
  const nav::NavigationState initial = nav::ins_data::read_initial_state(*data);
  const nav::StrapdownMechanization mechanization;
  const std::vector<nav::NominalSample> fast = mechanization.run(imu, initial);
  const nav::ImuInterpolator interpolator(imu, "test");
  nav::NavigationState state = initial;
  state.q_b_n.normalize();
  Eigen::Vector3d compensation = Eigen::Vector3d::Zero();
  nav::ImuStepInput input;
  const nav::EarthModel& earth = nav::EarthModel::wgs84();
  double worst_position = 0.0, worst_velocity = 0.0, worst_attitude = 0.0;
  for (int k = 0; k < interpolator.interval_count(); ++k) {
    interpolator.step_input(k, input);
    state = mechanization.step(state, input, &compensation);
    const nav::NavigationState& other = fast[static_cast<std::size_t>(k + 1)].state;
    const double r = earth.meridian_radius(state.latitude) + state.height;
    worst_position = std::max({worst_position, std::abs(other.latitude - state.latitude) * r,
                               std::abs(other.longitude - state.longitude) * r, std::abs(other.height - state.height)});
    worst_velocity = std::max(worst_velocity, (other.v_n - state.v_n).cwiseAbs().maxCoeff());
    worst_attitude = std::max(worst_attitude, (other.q_b_n.coeffs() - state.q_b_n.coeffs()).cwiseAbs().maxCoeff());
  }
  std::printf("run() - step() loop over 510 s: max %.2e m, %.2e m/s, %.2e (quaternion)\n", worst_position,
              worst_velocity, worst_attitude);
  // The INS drifts ~16 km here; these are round-off of its 51 000 steps.
  EXPECT_LT(worst_position, 1e-8);  // measured 7e-10 m
  EXPECT_LT(worst_velocity, 1e-11);
  EXPECT_LT(worst_attitude, 1e-15);
}

TEST(InsErrorDiscretizationFastPath, EqualsTheForwardRecursionToRoundOff) {
  Eigen::Matrix<double, 6, 1> variance;
  variance << 1e-6, 1e-6, 1e-6, 1e-12, 1e-12, 1e-12;
  nav::InsErrorDiscretization backward;
  nav::InsErrorDiscretization generic;  // the same steps through add_step (patterns checked)
  ForwardDiscretization forward;
  for (int i = 0; i < 100; ++i) {
    const ModelStep a = model_step(i), b = model_step(i + 1);
    const double dt = i == 57 ? 0.004 : 0.01;  // one split step
    backward.add_model_step(a.F, b.F, a.C, b.C, dt, variance);
    const nav::InsErrorMatrix F = 0.5 * (a.F + b.F);
    const nav::InsErrorInputMatrix B = nav::ins_error_input(0.5 * (a.C + b.C));
    generic.add_step(F, B, dt, variance);
    forward.add_step(F, B, dt, variance);
  }
  const double phi = column_relative(forward.Phi, backward.transition());
  const double c = column_relative(forward.C, backward.bias_input());
  const double q = column_relative(forward.Q, backward.noise_covariance());
  std::printf("backward - forward accumulation over 100 steps (relative to each column): Phi %.1e, C %.1e, Q %.1e\n",
              phi, c, q);
  EXPECT_LT(phi, 1e-13);
  EXPECT_LT(c, 1e-13);
  EXPECT_LT(q, 1e-13);
  EXPECT_EQ(backward.transition(), generic.transition());
  EXPECT_EQ(backward.bias_input(), generic.bias_input());
  EXPECT_EQ(backward.noise_covariance(), generic.noise_covariance());
  EXPECT_EQ(backward.noise_covariance(), backward.noise_covariance().transpose());
  EXPECT_EQ(backward.step_count(), 100);

  // An F outside the model's pattern (a longitude column, as another error model might have)
  // takes the general path and still matches.
  nav::InsErrorDiscretization other;
  ForwardDiscretization other_forward;
  for (int i = 0; i < 20; ++i) {
    nav::InsErrorMatrix F = model_step(i).F;
    F(0, 7) = 1e-3;
    F(7, 7) = -2e-4;
    nav::InsErrorInputMatrix B = nav::ins_error_input(model_step(i).C);
    B(8, 5) = 0.5;
    other.add_step(F, B, 0.01, variance);
    other_forward.add_step(F, B, 0.01, variance);
  }
  EXPECT_LT(column_relative(other_forward.Phi, other.transition()), 1e-13);
  EXPECT_LT(column_relative(other_forward.C, other.bias_input()), 1e-13);
  EXPECT_LT(column_relative(other_forward.Q, other.noise_covariance()), 1e-13);
  // Empty interval: Φ = I, C = 0, Q = 0.
  other.reset();
  EXPECT_EQ(other.transition(), nav::InsErrorMatrix::Identity());
  EXPECT_TRUE(other.noise_covariance().isZero(0.0));
}

TEST(InsErrorDiscretizationFastPath, Avx2AndBaselineLoopsAgreeBitForBit) {
  if (!nav::discretization_avx2_available()) GTEST_SKIP() << "this CPU has no AVX2: only the baseline loops run";
  std::vector<nav::NominalSample> nominal;
  for (int j = 0; j <= 400; ++j) {
    nav::NominalSample s;
    const double t = 0.01 * j;
    s.state.time = t;
    s.state.latitude = 0.7 + 2e-6 * t;
    s.state.longitude = 0.1 + 1e-6 * t;
    s.state.height = 200.0 + 10.0 * t;
    s.state.v_n = Eigen::Vector3d(110.0, 20.0 * std::sin(t), -10.0);
    s.state.q_b_n = Eigen::Quaterniond(nav::dcm_from_euler(0.1 * std::sin(t), 0.05, 0.3 * t));
    s.f_b = Eigen::Vector3d(0.5 * std::cos(t), 1.0, -9.8);
    nominal.push_back(s);
  }
  const std::vector<double> epochs = {0.0, 1.0, 2.0, 2.555, 4.0};
  const bool previous = nav::set_discretization_avx2(true);
  const auto with_avx2 = nav::discretize_ins_error_model(nominal, epochs, {1e-3, 1e-6});
  nav::set_discretization_avx2(false);
  const auto baseline = nav::discretize_ins_error_model(nominal, epochs, {1e-3, 1e-6});
  nav::set_discretization_avx2(previous);
  ASSERT_EQ(with_avx2.size(), baseline.size());
  for (std::size_t k = 0; k < baseline.size(); ++k) {
    EXPECT_EQ(with_avx2[k].transition, baseline[k].transition) << k;
    EXPECT_EQ(with_avx2[k].bias_input, baseline[k].bias_input) << k;
    EXPECT_EQ(with_avx2[k].noise_covariance, baseline[k].noise_covariance) << k;
  }
}
