#include "loose_ins_gps_model.hpp"

#include <cmath>
#include <sstream>

#include "estgraph/error.hpp"
#include "estgraph/navigation/ins_error_dynamics.hpp"
#include "estgraph/navigation/ins_model_parameters.hpp"

namespace estgraph::plugins {

namespace nav = estgraph::navigation;
using nav::ins_model::optional_real;
using nav::ins_model::optional_sigma3;
using nav::ins_model::parameter_vector;
using nav::ins_model::vector3_attribute;

namespace {

constexpr int kInsStates = nav::InsErrorIndex::size;
constexpr const char* kPlugin = "model.loose_ins_gps";

// ∂r_e/∂(L, λ, h) at p: columns (M + h)·north, (N + h) cos L·east, up (ECEF unit vectors).
Eigen::Matrix3d position_jacobian(const nav::EarthModel& earth, const nav::GeodeticPosition& p) {
  const Eigen::Matrix3d C_n_e = earth.C_n_e(p.latitude, p.longitude);
  Eigen::Matrix3d J;
  J.col(0) = C_n_e.col(0) * (earth.meridian_radius(p.latitude) + p.height);
  J.col(1) = C_n_e.col(1) * ((earth.prime_vertical_radius(p.latitude) + p.height) * std::cos(p.latitude));
  J.col(2) = -C_n_e.col(2);
  return J;
}

}  // namespace

PluginManifest LooseInsGpsModel::manifest() {
  PluginManifest m;
  m.name = kPlugin;
  m.kind = PluginKind::Model;
  m.version = "1.0.0";
  m.description =
      "Loosely coupled INS/GNSS error-state model: the INS error state of model.tight_ins_gps without the clock, "
      "aided by GNSS position fixes (with lever arm and outage windows)";
  ParameterSchema& s = m.parameters;
  s.optional("accelerometer_noise", ParameterType::Real, "m/s^2",
             "Accelerometer white noise sigma per IMU sample; default: attribute imu.accelerometer_noise");
  s.optional("gyro_noise", ParameterType::Real, "rad/s",
             "Gyro white noise sigma per IMU sample; default: attribute imu.gyro_noise");
  s.optional("lever_arm", ParameterType::Vector, "m",
             "IMU -> antenna, body axes (forward, right, down); default: attribute gnss.lever_arm, else 0");
  s.optional("position_sigma_floor", ParameterType::Vector, "m",
             "Lower bound of the fix standard deviations, one number (all axes) or [north, east, down]; default: "
             "the fix sigmas as given (sdn/sde/sdu)");
  s.optional("prior_position_sigma", ParameterType::Vector, "m",
             "Prior sigma of the initial position error, NED; default: attribute initial.error_sigma.position, else 10");
  s.optional("prior_velocity_sigma", ParameterType::Vector, "m/s",
             "Prior sigma of the initial velocity error, NED; default: attribute initial.error_sigma.velocity, else 0.1");
  s.optional("prior_attitude_sigma", ParameterType::Vector, "rad",
             "Prior sigma of the initial attitude error rho; default: attribute initial.error_sigma.attitude, else 1e-3");
  s.vector("initial_parameters", Eigen::VectorXd::Zero(kParameterDimension), "",
           "Theta = [b_a x y z (m/s^2), b_g x y z (rad/s)] used by the dynamics (a learner's starting point)");
  s.vector("nominal_bias", Eigen::VectorXd::Zero(kParameterDimension), "",
           "Theta_ref removed from the IMU before the nominal INS is mechanized; u_t = C_t Theta_ref");
  s.boolean("start_from_alignment", false,
            "Take the gyro part of initial_parameters and nominal_bias from the data set's alignment.gyro_bias "
            "(the static mean rate)");
  s.matrix("outages", Eigen::MatrixXd::Zero(0, 2), "s",
           "GNSS outage windows [start, end] in seconds after t_0: fixes inside are not used (the INS coasts)");
  return m;
}

LooseInsGpsModel::LooseInsGpsModel(const Parameters& params) : InsErrorStateModel(kPlugin), node_(params.node()) {
  accelerometer_noise_ = optional_real(params, "accelerometer_noise", false);
  gyro_noise_ = optional_real(params, "gyro_noise", false);
  if (params.has("lever_arm")) {
    const Eigen::VectorXd v = params.vector("lever_arm");
    if (v.size() != 3 || !v.allFinite()) params.fail("lever_arm", "must be 3 finite numbers (m)");
    lever_arm_parameter_ = Eigen::Vector3d(v);
  }
  position_sigma_floor_ = optional_sigma3(params, "position_sigma_floor");
  prior_position_sigma_ = optional_sigma3(params, "prior_position_sigma");
  prior_velocity_sigma_ = optional_sigma3(params, "prior_velocity_sigma");
  prior_attitude_sigma_ = optional_sigma3(params, "prior_attitude_sigma");
  theta_ = parameter_vector(params, "initial_parameters");
  nominal_bias_ = parameter_vector(params, "nominal_bias");
  start_from_alignment_ = params.boolean("start_from_alignment");
  outages_ = params.matrix("outages");
  if (outages_.size() > 0 && outages_.cols() != 2) params.fail("outages", "must be a list of [start, end] pairs (s)");
  for (Eigen::Index i = 0; i < outages_.rows(); ++i)
    if (!(outages_(i, 1) > outages_(i, 0)) || !outages_.row(i).allFinite())
      params.fail("outages", "window " + std::to_string(i) + " must have start < end (s after t_0)");
}

void LooseInsGpsModel::bind(DataSetPtr data) {
  data_.reset();
  epochs_.bind_count(0);
  if (!data) throw DataError("node '" + node_ + "' (" + kPlugin + "): bind() got no data set");
  read(*data);
  Eigen::VectorXd theta_reference = nominal_bias_;
  if (start_from_alignment_) {
    const std::optional<Eigen::Vector3d> b_g = vector3_attribute(*data, "alignment.gyro_bias");
    if (!b_g)
      throw DataError(what_ + ": start_from_alignment is set but the data set has no attribute alignment.gyro_bias");
    theta_.tail<3>() = *b_g;
    theta_reference.tail<3>() = *b_g;
  }
  linearize(data, theta_reference);
  data_ = std::move(data);
  epochs_.bind_count(static_cast<int>(epochs_.storage().size()) - 1);
  epochs_.update_offsets(theta_);
}

void LooseInsGpsModel::relinearize(const Eigen::VectorXd& theta_reference) {
  const std::string prefix = "node '" + node_ + "' (" + kPlugin + "): relinearize: ";
  if (!data_) throw DataError(prefix + "the model is not bound to a data set (call bind() first)");
  if (theta_reference.size() != kParameterDimension)
    throw ConfigError(prefix + "Theta_ref must have 6 entries, got " + std::to_string(theta_reference.size()));
  std::ostringstream at;
  at << prefix << "at Theta_ref = [" << theta_reference.transpose() << "]: ";
  if (!theta_reference.allFinite()) throw NumericalError(at.str() + "a non-finite entry");
  try {
    linearize(data_, theta_reference);
  } catch (const NumericalError& e) {
    throw NumericalError(at.str() + e.what() + " (the previous linearisation is kept)");
  } catch (const DataError& e) {
    throw DataError(at.str() + e.what() + " (the previous linearisation is kept)");
  }
  epochs_.update_offsets(theta_);
}

void LooseInsGpsModel::read(const DataSet& d) {
  what_ = "node '" + node_ + "' (" + kPlugin + "), data set '" + d.name + "'";
  const int T = d.epoch_count();
  if (T < 1) throw DataError(what_ + ": the data set has no measurement epochs");
  nav::ImuWhiteNoise noise;
  noise.accelerometer_sigma = nav::ins_model::resolve(accelerometer_noise_, d, "imu.accelerometer_noise", node_,
                                                      "accelerometer_noise", std::nullopt, kPlugin);
  noise.gyro_sigma =
      nav::ins_model::resolve(gyro_noise_, d, "imu.gyro_noise", node_, "gyro_noise", std::nullopt, kPlugin);
  lever_arm_ = lever_arm_parameter_.value_or(vector3_attribute(d, "gnss.lever_arm").value_or(Eigen::Vector3d::Zero()));

  std::vector<double> times(static_cast<std::size_t>(T) + 1);
  times[0] = d.initial_time;
  for (int t = 1; t <= T; ++t) times[static_cast<std::size_t>(t)] = d.epoch(t).time;
  linearizer_.read(d, times, noise, what_);

  const int n = kStateDimension;
  std::vector<Epoch>& epochs = epochs_.storage();
  epochs.assign(static_cast<std::size_t>(T) + 1, Epoch());
  epochs[0].time = times[0];
  for (int t = 1; t <= T; ++t) {
    Epoch& e = epochs[static_cast<std::size_t>(t)];
    e.time = times[static_cast<std::size_t>(t)];
    e.transition = Eigen::MatrixXd::Zero(n, n);
    e.parameter_matrix = Eigen::MatrixXd::Zero(n, kParameterDimension);
    e.known_input = Eigen::VectorXd::Zero(n);
    e.offset = Eigen::VectorXd::Zero(n);
    e.noise = Eigen::MatrixXd::Zero(n, n);
    const MeasurementEpoch& source = d.epoch(t);
    const double since_start = e.time - times[0];
    bool in_outage = false;
    for (Eigen::Index i = 0; i < outages_.rows(); ++i)
      in_outage = in_outage || (since_start >= outages_(i, 0) && since_start <= outages_(i, 1));
    if (source.y.size() == 0 || in_outage) {
      e.y = Eigen::VectorXd(0);
      e.measurement_noise = Eigen::MatrixXd(0, 0);
      continue;
    }
    const bool ecef_layout = source.y.size() == 3 && source.auxiliary.rows() == 3 && source.auxiliary.cols() == 3 &&
                             (source.ids.empty() || (source.ids.size() == 3 && source.ids[0] == 0 &&
                                                     source.ids[1] == 1 && source.ids[2] == 2));
    if (!ecef_layout) {
      throw DataError(what_ + ", epoch " + std::to_string(t) + ": expected an ECEF position fix (y of 3, ids {0, 1, 2}, "
                      "auxiliary = its 3 x 3 covariance, as source.ins_gnss_files and source.gnss_spp with "
                      "coordinates: ecef write), got y of " + std::to_string(source.y.size()) + " and auxiliary " +
                      std::to_string(source.auxiliary.rows()) + " x " + std::to_string(source.auxiliary.cols()));
    }
    if (!source.y.allFinite() || !source.auxiliary.allFinite())
      throw DataError(what_ + ", epoch " + std::to_string(t) + ": the fix or its covariance is not finite");
    e.y = source.y;
    e.measurement_noise = 0.5 * (source.auxiliary + source.auxiliary.transpose());
    if (position_sigma_floor_) {
      const nav::EarthModel& earth = nav::EarthModel::wgs84();
      const nav::GeodeticPosition at = earth.ecef_to_geodetic(e.y);
      const Eigen::Matrix3d C_n_e = earth.C_n_e(at.latitude, at.longitude);
      Eigen::Matrix3d R_ned = C_n_e.transpose() * e.measurement_noise * C_n_e;
      for (int i = 0; i < 3; ++i) {
        const double floor = (*position_sigma_floor_)(i) * (*position_sigma_floor_)(i);
        if (R_ned(i, i) < floor) R_ned(i, i) = floor;  // adds to the variance: stays positive definite
      }
      e.measurement_noise = C_n_e * R_ned * C_n_e.transpose();
    }
  }

  const nav::NavigationState& p0 = linearizer_.initial_state();
  const Eigen::Vector3d position_sigma =
      prior_position_sigma_.value_or(vector3_attribute(d, "initial.error_sigma.position").value_or(Eigen::Vector3d::Constant(10.0)));
  const Eigen::Vector3d velocity_sigma =
      prior_velocity_sigma_.value_or(vector3_attribute(d, "initial.error_sigma.velocity").value_or(Eigen::Vector3d::Constant(0.1)));
  const Eigen::Vector3d attitude_sigma =
      prior_attitude_sigma_.value_or(vector3_attribute(d, "initial.error_sigma.attitude").value_or(Eigen::Vector3d::Constant(1e-3)));
  for (const Eigen::Vector3d* s : {&position_sigma, &velocity_sigma, &attitude_sigma})
    if (!(s->array() > 0.0).all()) throw DataError(what_ + ": the prior sigmas must be > 0");
  const Eigen::VectorXd sigma = nav::ins_prior_sigma(p0, position_sigma, velocity_sigma, attitude_sigma);
  initial_mean_ = Eigen::VectorXd::Zero(n);
  initial_covariance_ = sigma.array().square().matrix().asDiagonal();
}

void LooseInsGpsModel::linearize(const DataSetPtr& data, const Eigen::VectorXd& theta_reference) {
  std::shared_ptr<const nav::InsLinearization> linearization = linearizer_.linearize(data, theta_reference);
  const nav::EarthModel& earth = nav::EarthModel::wgs84();
  std::vector<Epoch>& epochs = epochs_.storage();
  for (std::size_t k = 1; k < epochs.size(); ++k) {
    const nav::DiscreteInsErrorModel& model = linearization->intervals[k - 1];
    Epoch& e = epochs[k];
    e.transition = model.transition;
    e.parameter_matrix = model.bias_input;
    e.known_input.noalias() = e.parameter_matrix * theta_reference;
    e.noise = model.noise_covariance;
    e.ins_position = model.ins_position;
    const nav::NavigationState& ins = linearization->ins_at_epochs[k];
    e.lever_e = earth.C_n_e(ins.latitude, ins.longitude) * (ins.C_b_n() * lever_arm_);
  }
  linearization_ = std::move(linearization);
  linearization_point_ = theta_reference;
}

const std::vector<nav::NavigationState>& LooseInsGpsModel::ins_solution() const {
  if (!linearization_) throw DataError("node '" + node_ + "' (" + kPlugin + "): the model is not bound to a data set");
  return linearization_->ins_at_epochs;
}

const DataSet& LooseInsGpsModel::data() const {
  if (!data_) throw DataError("node '" + node_ + "' (" + kPlugin + "): the model is not bound to a data set");
  return *data_;
}

std::vector<std::string> LooseInsGpsModel::state_names() const {
  return {"dv_n[m/s]", "dv_e[m/s]", "dv_d[m/s]", "rho_n[rad]", "rho_e[rad]", "rho_d[rad]", "dlat[rad]", "dlon[rad]", "dh[m]"};
}

std::vector<std::string> LooseInsGpsModel::parameter_names() const {
  return {"b_a_x[m/s^2]", "b_a_y[m/s^2]", "b_a_z[m/s^2]", "b_g_x[rad/s]", "b_g_y[rad/s]", "b_g_z[rad/s]"};
}

void LooseInsGpsModel::set_parameters(const Eigen::VectorXd& theta) {
  if (theta.size() != kParameterDimension)
    throw ConfigError("node '" + node_ + "' (" + kPlugin + "): Theta must have 6 entries [b_a (3), b_g (3)], got " +
                      std::to_string(theta.size()));
  if (!theta.allFinite()) throw NumericalError("node '" + node_ + "' (" + kPlugin + "): Theta has a non-finite entry");
  theta_ = theta;
  epochs_.update_offsets(theta_);
}

void LooseInsGpsModel::measure(int t, const Eigen::Ref<const Eigen::MatrixXd>& x, Eigen::Ref<Eigen::MatrixXd> y) const {
  const Epoch& e = epochs_.at(t, "measure");
  if (e.y.size() == 0) return;
  const nav::EarthModel& earth = nav::EarthModel::wgs84();
  constexpr int p = nav::InsErrorIndex::position;
  for (Eigen::Index i = 0; i < x.cols(); ++i) {
    y.col(i) = earth.geodetic_to_ecef(e.ins_position.latitude + x(p, i), e.ins_position.longitude + x(p + 1, i),
                                      e.ins_position.height + x(p + 2, i)) +
               e.lever_e;
  }
}

void LooseInsGpsModel::measurement_jacobian(int t, const Eigen::Ref<const Eigen::VectorXd>& x,
                                            Eigen::Ref<Eigen::MatrixXd> H) const {
  const Epoch& e = epochs_.at(t, "measurement_jacobian");
  if (e.y.size() == 0) return;
  constexpr int p = nav::InsErrorIndex::position;
  const nav::GeodeticPosition at{e.ins_position.latitude + x(p), e.ins_position.longitude + x(p + 1),
                                 e.ins_position.height + x(p + 2)};
  H.setZero();
  H.block<3, 3>(0, p) = position_jacobian(nav::EarthModel::wgs84(), at);
}

}  // namespace estgraph::plugins
