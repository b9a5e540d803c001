#include "estgraph/navigation/strapdown_mechanization.hpp"

#include <cmath>
#include <sstream>

#include "estgraph/error.hpp"

namespace estgraph::navigation {

namespace {

/// Largest |latitude| accepted: the NED mechanization is singular at the poles (λ̇ ∝ 1/cos φ).
constexpr double kMaximumLatitude = 89.99 * M_PI / 180.0;

Eigen::Quaterniond pure(const Eigen::Vector3d& v) { return Eigen::Quaterniond(0.0, v.x(), v.y(), v.z()); }

void check_state(const NavigationState& s) {
  const bool finite = std::isfinite(s.latitude) && std::isfinite(s.longitude) &&
                      std::isfinite(s.height) && s.v_n.allFinite() && s.q_b_n.coeffs().allFinite();
  if (!finite) {
    std::ostringstream m;
    m << "strapdown mechanization: the navigation state became non-finite at t = " << s.time
      << " s (check the IMU data around this time)";
    throw NumericalError(m.str());
  }
  if (std::abs(s.latitude) >= kMaximumLatitude) {
    std::ostringstream m;
    m << "strapdown mechanization: latitude " << s.latitude * 180.0 / M_PI << " deg at t = "
      << s.time << " s is beyond +-89.99 deg, where the NED mechanization is singular";
    throw NumericalError(m.str());
  }
}

/// s + a·d (quaternion added componentwise; normalised only at the end of the step).
NavigationState advance(const NavigationState& s, double a, const NavigationDerivative& d) {
  NavigationState out = s;
  out.latitude += a * d.position_rate.x();
  out.longitude += a * d.position_rate.y();
  out.height += a * d.position_rate.z();
  out.v_n += a * d.v_n_rate;
  out.q_b_n.coeffs() += a * d.q_b_n_rate;
  return out;
}

}  // namespace

StrapdownMechanization::StrapdownMechanization(const EarthModel& earth) : earth_(earth) {}

NavigationDerivative StrapdownMechanization::derivative(const NavigationState& s,
                                                        const Eigen::Vector3d& f_b,
                                                        const Eigen::Vector3d& w_ib_b) const {
  return evaluate(s, f_b, w_ib_b, nullptr, nullptr, std::sin(s.latitude), std::cos(s.latitude));
}

NavigationDerivative StrapdownMechanization::evaluate(const NavigationState& s, const Eigen::Vector3d& f_b,
                                                      const Eigen::Vector3d& w_ib_b, NominalSample* terms,
                                                      NormalGravityGrid* grid, double sin_latitude,
                                                      double cos_latitude) const {
  // sin φ and cos φ serve the radii (EarthModel::radii_from_sine), the Earth rate
  // (EarthModel::earth_rate_n), tan φ and 1/cos φ of the transport rate and of λ̇.
  const EarthModel::CurvatureRadii radii = earth_.radii_from_sine(sin_latitude);
  const double inverse_r_north = 1.0 / (radii.meridian + s.height);
  const double inverse_r_east = 1.0 / (radii.prime_vertical + s.height);
  const double inverse_cos = 1.0 / cos_latitude;
  const double omega = earth_.rotation_rate();
  const Eigen::Vector3d w_ie_n(omega * cos_latitude, 0.0, -omega * sin_latitude);
  // Transport rate, EarthModel::transport_rate_n with the radii already at hand.
  const Eigen::Vector3d w_en_n(s.v_n.y() * inverse_r_east, -s.v_n.x() * inverse_r_north,
                               -s.v_n.y() * (sin_latitude * inverse_cos) * inverse_r_east);
  const Eigen::Vector3d g_n =
      grid != nullptr ? grid->gravity_n(s.latitude, s.height) : earth_.gravity_n(s.latitude, s.height);
  // Inside an RK4 step the quaternion is off the unit sphere by O(h²); rotate with its
  // normalised value q̂ = q/|q| (the order of the method is unaffected):
  //   q̂ f q̂* = f + (2/|q|²) (w (u × f) + u × (u × f)),  q = (w, u).
  const Eigen::Vector3d u = s.q_b_n.vec();
  const Eigen::Vector3d t = u.cross(f_b);
  const Eigen::Vector3d f_n = f_b + (2.0 / s.q_b_n.squaredNorm()) * (s.q_b_n.w() * t + u.cross(t));

  NavigationDerivative d;
  d.position_rate = Eigen::Vector3d(s.v_n.x() * inverse_r_north, s.v_n.y() * inverse_r_east * inverse_cos, -s.v_n.z());
  // Groves (2013) eq. 5.54: velocity update in the local navigation frame.
  d.v_n_rate = f_n + g_n - (2.0 * w_ie_n + w_en_n).cross(s.v_n);
  // q̇ = ½ (q ⊗ ω_ib_b − ω_in_n ⊗ q): body rate on the right, frame rate on the left.
  const Eigen::Quaterniond body = s.q_b_n * pure(w_ib_b);
  const Eigen::Quaterniond frame = pure(w_ie_n + w_en_n) * s.q_b_n;
  d.q_b_n_rate = 0.5 * (body.coeffs() - frame.coeffs());
  if (terms != nullptr) {
    terms->meridian_radius = radii.meridian;
    terms->prime_vertical_radius = radii.prime_vertical;
    terms->w_ie_n = w_ie_n;
    terms->w_en_n = w_en_n;
    terms->g_n = g_n;
    terms->f_n = f_n;
  }
  return d;
}

NavigationState StrapdownMechanization::step(const NavigationState& s, const ImuStepInput& u,
                                             Eigen::Vector3d* position_compensation) const {
  NominalSample unused;
  return step(s, u, position_compensation, unused, nullptr);
}

NavigationState StrapdownMechanization::step(const NavigationState& s, const ImuStepInput& u,
                                             Eigen::Vector3d* position_compensation,
                                             NominalSample& start, NormalGravityGrid* grid) const {
  const double h = u.duration;
  // sin φ, cos φ once per step; at the other stages, whose latitude differs by δ ≲ 1e-7 rad,
  // by the addition theorem with the series of sin δ, cos δ (truncation δ⁴/24 < 1e-17 for
  // |δ| < 1e-4, else the library functions): equal to std::sin/std::cos to an ulp or two.
  const double sin_start = std::sin(s.latitude);
  const double cos_start = std::cos(s.latitude);
  auto stage = [&](const NavigationState& x, const Eigen::Vector3d& f_b, const Eigen::Vector3d& w_ib_b) {
    const double d = x.latitude - s.latitude;
    if (!(std::abs(d) < 1e-4)) return evaluate(x, f_b, w_ib_b, nullptr, grid, std::sin(x.latitude), std::cos(x.latitude));
    const double d2 = d * d;
    const double cos_d = 1.0 - d2 * (0.5 - d2 * (1.0 / 24.0));
    const double sin_d = d * (1.0 - d2 * (1.0 / 6.0 - d2 * (1.0 / 120.0)));
    return evaluate(x, f_b, w_ib_b, nullptr, grid, sin_start * cos_d + cos_start * sin_d,
                    cos_start * cos_d - sin_start * sin_d);
  };
  const NavigationDerivative k1 = evaluate(s, u.f_b[0], u.w_ib_b[0], &start, grid, sin_start, cos_start);
  start.state = s;
  start.f_b = u.f_b[0];
  start.w_ib_b = u.w_ib_b[0];
  const NavigationDerivative k2 = stage(advance(s, 0.5 * h, k1), u.f_b[1], u.w_ib_b[1]);
  const NavigationDerivative k3 = stage(advance(s, 0.5 * h, k2), u.f_b[1], u.w_ib_b[1]);
  const NavigationDerivative k4 = stage(advance(s, h, k3), u.f_b[2], u.w_ib_b[2]);
  NavigationDerivative sum;
  sum.position_rate = k1.position_rate + 2.0 * (k2.position_rate + k3.position_rate) + k4.position_rate;
  sum.v_n_rate = k1.v_n_rate + 2.0 * (k2.v_n_rate + k3.v_n_rate) + k4.v_n_rate;
  sum.q_b_n_rate = k1.q_b_n_rate + 2.0 * (k2.q_b_n_rate + k3.q_b_n_rate) + k4.q_b_n_rate;
  const Eigen::Vector3d position_increment = (h / 6.0) * sum.position_rate;
  sum.position_rate.setZero();
  NavigationState next = advance(s, h / 6.0, sum);
  if (position_compensation == nullptr) {
    next.latitude += position_increment.x();
    next.longitude += position_increment.y();
    next.height += position_increment.z();
  } else {
    // Kahan summation: the increments (~1e-7 rad) are far smaller than the position (~1 rad).
    double* position[3] = {&next.latitude, &next.longitude, &next.height};
    Eigen::Vector3d& c = *position_compensation;
    for (int i = 0; i < 3; ++i) {
      const double y = position_increment(i) - c(i);
      const double t = *position[i] + y;
      c(i) = (t - *position[i]) - y;
      *position[i] = t;
    }
  }
  next.q_b_n.normalize();
  next.time = u.start_time + h;
  return next;
}

NominalSample StrapdownMechanization::describe(const NavigationState& s, const Eigen::Vector3d& f_b,
                                               const Eigen::Vector3d& w_ib_b) const {
  NominalSample n;
  evaluate(s, f_b, w_ib_b, &n, nullptr, std::sin(s.latitude), std::cos(s.latitude));
  n.state = s;
  n.f_b = f_b;
  n.w_ib_b = w_ib_b;
  return n;
}

// `slot(k)` gives the storage of sample k, `done(k)` is called once it is filled.
template <typename Slot, typename Done>
void StrapdownMechanization::run_with(const ImuSeries& imu, const NavigationState& initial, Slot&& slot,
                                      Done&& done) const {
  static const std::string what = "strapdown mechanization";
  imu.validate(what);
  const ImuInterpolator interpolator(imu, what);
  const double t0 = imu.time.front();
  if (std::abs(initial.time - t0) > 1e-9 * std::max(1.0, std::abs(t0))) {
    std::ostringstream m;
    m.precision(12);
    m << what << ": the initial state is at t = " << initial.time
      << " s but the IMU series starts at t = " << t0 << " s";
    throw DataError(m.str());
  }
  NormalGravityGrid grid(earth_);
  NavigationState state = initial;
  state.time = t0;
  state.q_b_n.normalize();
  check_state(state);
  ImuStepInput input;
  Eigen::Vector3d position_compensation = Eigen::Vector3d::Zero();
  const int intervals = interpolator.interval_count();
  for (int k = 0; k < intervals; ++k) {
    interpolator.step_input(k, input);
    // The first RK4 stage evaluates exactly the Earth terms of the nominal sample at t_k.
    state = step(state, input, &position_compensation, slot(k), &grid);
    done(k);
    check_state(state);
  }
  NominalSample& last = slot(intervals);
  evaluate(state, input.f_b[2], input.w_ib_b[2], &last, &grid, std::sin(state.latitude), std::cos(state.latitude));
  last.state = state;
  last.f_b = input.f_b[2];
  last.w_ib_b = input.w_ib_b[2];
  done(intervals);
}

void StrapdownMechanization::run(const ImuSeries& imu, const NavigationState& initial,
                                 const std::function<void(int, const NominalSample&)>& visit) const {
  NominalSample sample;
  run_with(imu, initial, [&sample](int) -> NominalSample& { return sample; },
           [&](int k) { visit(k, sample); });
}

void StrapdownMechanization::run(const ImuSeries& imu, const NavigationState& initial,
                                 std::vector<NominalSample>& nominal) const {
  nominal.resize(imu.time.size());
  run_with(imu, initial, [&nominal](int k) -> NominalSample& { return nominal[static_cast<std::size_t>(k)]; },
           [](int) {});
}

std::vector<NominalSample> StrapdownMechanization::run(const ImuSeries& imu,
                                                       const NavigationState& initial) const {
  std::vector<NominalSample> samples;
  run(imu, initial, samples);
  return samples;
}

}  // namespace estgraph::navigation
