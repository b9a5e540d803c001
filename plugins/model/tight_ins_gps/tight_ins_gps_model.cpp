#include "tight_ins_gps_model.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <sstream>

#include "estgraph/error.hpp"
#include "estgraph/navigation/gnss_epoch_simulation.hpp"
#include "estgraph/navigation/gnss_measurement_columns.hpp"
#include "estgraph/navigation/imu_sample.hpp"
#include "estgraph/navigation/ins_data_set.hpp"
#include "estgraph/navigation/ins_error_discretization.hpp"
#include "estgraph/navigation/ins_error_state_linearizer.hpp"
#include "estgraph/navigation/ins_model_parameters.hpp"
#include "estgraph/navigation/ins_linearization_cache.hpp"
#include "estgraph/navigation/ins_navigation_error.hpp"
#include "estgraph/navigation/pseudorange_measurement.hpp"
#include "estgraph/navigation/strapdown_mechanization.hpp"
#include "estgraph/phase_timer.hpp"

namespace estgraph::plugins {

namespace nav = estgraph::navigation;

namespace {

constexpr double kTimeTolerance = 1e-6;  // s
constexpr int kInsStates = nav::InsErrorIndex::size;
// Receiver clock PSDs when neither the parameters nor the data set give them: the TCXO values
// of the pseudorange simulator (Groves 2013 §9.4.2.2).
constexpr double kDefaultClockBiasPsd = 0.01;   // m²/s
constexpr double kDefaultClockDriftPsd = 0.04;  // m²/s³

using nav::ins_model::optional_real;
using nav::ins_model::optional_sigma3;
using nav::ins_model::parameter_vector;
using nav::ins_model::vector3_attribute;

double resolve(const std::optional<double>& given, const DataSet& data, const std::string& attribute,
               const std::string& node, const std::string& parameter, std::optional<double> fallback) {
  return nav::ins_model::resolve(given, data, attribute, node, parameter, fallback, "model.tight_ins_gps");
}

}  // namespace

PluginManifest TightInsGpsModel::manifest() {
  PluginManifest m;
  m.name = "model.tight_ins_gps";
  m.kind = PluginKind::Model;
  m.version = "1.0.0";
  m.description =
      "Tightly coupled INS/GPS error-state model of the seed paper (eqs. 1-2): phi-angle INS "
      "errors + receiver clock, pseudoranges";
  ParameterSchema& s = m.parameters;
  s.optional("accelerometer_noise", ParameterType::Real, "m/s^2",
                           "Accelerometer white noise sigma per IMU sample; default: the data "
                           "set's attribute imu.accelerometer_noise");
  s.optional("gyro_noise", ParameterType::Real, "rad/s",
                           "Gyro white noise sigma per IMU sample; default: attribute "
                           "imu.gyro_noise");
  s.optional("pseudorange_sigma", ParameterType::Real, "m",
                           "Pseudorange noise sigma (R_t = sigma^2 I); default: attribute "
                           "gnss.pseudorange_sigma");
  s.optional("clock_bias_psd", ParameterType::Real, "m^2/s",
                           "Receiver clock bias white-noise PSD S_b; default: attribute "
                           "gnss.clock.bias_psd, else 0.01 (TCXO)");
  s.optional("clock_drift_psd", ParameterType::Real, "m^2/s^3",
                           "Receiver clock drift white-noise PSD S_d; default: attribute "
                           "gnss.clock.drift_psd, else 0.04 (TCXO)");
  s.optional("prior_position_sigma", ParameterType::Vector, "m",
                           "Prior sigma of the initial INS position error, north/east/down (one "
                           "value or 3); default: attribute initial.error_sigma.position, else 10");
  s.optional("prior_velocity_sigma", ParameterType::Vector, "m/s",
                           "Prior sigma of the initial INS velocity error, NED; default: attribute "
                           "initial.error_sigma.velocity, else 0.1");
  s.optional("prior_attitude_sigma", ParameterType::Vector, "rad",
                           "Prior sigma of the initial INS attitude error rho, NED axes; default: "
                           "attribute initial.error_sigma.attitude, else 1e-3");
  s.optional("prior_clock_bias", ParameterType::Real, "m",
                           "Prior mean of the receiver clock bias; default: attribute "
                           "gnss.clock.initial_bias, else 0");
  s.optional("prior_clock_bias_sigma", ParameterType::Real, "m",
                           "Prior sigma of the receiver clock bias; default: attribute "
                           "gnss.clock.initial_bias_sigma when > 0, else 1e5");
  s.optional("prior_clock_drift_sigma", ParameterType::Real, "m/s",
                           "Prior sigma of the receiver clock drift; default: attribute "
                           "gnss.clock.initial_drift_sigma when > 0, else 10");
  s.vector("initial_parameters", Eigen::VectorXd::Zero(kParameterDimension), "",
           "Theta = [b_a x y z (m/s^2), b_g x y z (rad/s)] used by the dynamics (a learner's "
           "starting point; the true biases for a known-Theta run)");
  s.vector("nominal_bias", Eigen::VectorXd::Zero(kParameterDimension), "",
           "Theta_ref removed from the IMU before the nominal INS is mechanized; u_t = C_t "
           "Theta_ref. 0 = the raw open-loop INS of the paper");
  s.optional("lever_arm", ParameterType::Vector, "m",
             "IMU -> antenna, body axes (forward, right, down): the pseudoranges are ranges from "
             "r_INS + C_n_e C_b_n l_b; default: attribute gnss.lever_arm, else 0");
  s.boolean("start_from_alignment", false,
            "Take the gyro part of initial_parameters and nominal_bias from the data set's "
            "alignment.gyro_bias (the static mean rate), as model.loose_ins_gps");
  s.boolean("atmospheric_corrections", true,
            "Add the ionosphere and troposphere delays of the epoch's auxiliary columns 13-14 "
            "to the predicted pseudoranges");
  return m;
}

TightInsGpsModel::TightInsGpsModel(const Parameters& params) : InsErrorStateModel("model.tight_ins_gps"), node_(params.node()) {
  accelerometer_noise_ = optional_real(params, "accelerometer_noise", false);
  gyro_noise_ = optional_real(params, "gyro_noise", false);
  pseudorange_sigma_ = optional_real(params, "pseudorange_sigma", true);
  clock_bias_psd_ = optional_real(params, "clock_bias_psd", false);
  clock_drift_psd_ = optional_real(params, "clock_drift_psd", false);
  prior_position_sigma_ = optional_sigma3(params, "prior_position_sigma");
  prior_velocity_sigma_ = optional_sigma3(params, "prior_velocity_sigma");
  prior_attitude_sigma_ = optional_sigma3(params, "prior_attitude_sigma");
  if (params.has("prior_clock_bias")) {
    prior_clock_bias_ = params.real("prior_clock_bias");
    if (!std::isfinite(*prior_clock_bias_)) params.fail("prior_clock_bias", "must be finite");
  }
  prior_clock_bias_sigma_ = optional_real(params, "prior_clock_bias_sigma", true);
  prior_clock_drift_sigma_ = optional_real(params, "prior_clock_drift_sigma", true);
  theta_ = parameter_vector(params, "initial_parameters");
  nominal_bias_ = parameter_vector(params, "nominal_bias");
  atmospheric_corrections_ = params.boolean("atmospheric_corrections");
  start_from_alignment_ = params.boolean("start_from_alignment");
  if (params.has("lever_arm")) {
    const Eigen::VectorXd v = params.vector("lever_arm");
    if (v.size() != 3 || !v.allFinite()) params.fail("lever_arm", "must be 3 finite numbers (m)");
    lever_arm_parameter_ = Eigen::Vector3d(v);
  }
}

void TightInsGpsModel::bind(DataSetPtr data) {
  // Unbound until everything below succeeded (a failed bind leaves no half-bound model).
  data_.reset();
  epochs_.bind_count(0);
  if (!data) throw DataError("node '" + node_ + "' (model.tight_ins_gps): bind() got no data set");
  PhaseTimer read_phase("read");  // run profile (phase_timer.hpp)
  read(*data);
  read_phase.stop();
  Eigen::VectorXd theta_reference = nominal_bias_;
  if (start_from_alignment_) {
    const std::optional<Eigen::Vector3d> b_g = vector3_attribute(*data, "alignment.gyro_bias");
    if (!b_g)
      throw DataError(what_ + ": start_from_alignment is set but the data set has no attribute alignment.gyro_bias "
                              "(made by source.ins_gnss_files / source.ins_gnss_rinex)");
    theta_.tail<3>() = *b_g;
    theta_reference.tail<3>() = *b_g;
  }
  linearize(data, theta_reference);
  data_ = std::move(data);
  epochs_.bind_count(static_cast<int>(times_.size()) - 1);
  epochs_.update_offsets(theta_);
}

Eigen::VectorXd TightInsGpsModel::linearization_point() const { return linearization_point_; }

void TightInsGpsModel::relinearize(const Eigen::VectorXd& theta_reference) {
  auto prefix = [this] { return "node '" + node_ + "' (model.tight_ins_gps): relinearize: "; };
  if (!data_) throw DataError(prefix() + "the model is not bound to a data set (call bind() first)");
  if (theta_reference.size() != kParameterDimension) {
    throw ConfigError(prefix() + "Theta_ref must have 6 entries [b_a x, y, z (m/s^2), b_g x, y, z (rad/s)], got " +
                      std::to_string(theta_reference.size()));
  }
  if (!theta_reference.allFinite()) {
    std::ostringstream message;
    message << prefix() << "Theta_ref has a non-finite entry: [" << theta_reference.transpose() << "]";
    throw NumericalError(message.str());
  }
  // The new linearisation is made (or found) before the per-epoch matrices change, so a failure
  // (e.g. NumericalError from an INS driven off the Earth by an absurd Theta_ref) leaves the
  // previous linearisation in place.
  auto at = [&] {
    std::ostringstream message;
    message << prefix() << "at Theta_ref = [" << theta_reference.transpose() << "]: ";
    return message.str();
  };
  try {
    linearize(data_, theta_reference);
  } catch (const NumericalError& e) {
    throw NumericalError(at() + e.what() + " (the previous linearisation is kept)");
  } catch (const DataError& e) {
    throw DataError(at() + e.what() + " (the previous linearisation is kept)");
  }
  epochs_.update_offsets(theta_);
}

void TightInsGpsModel::linearize(const DataSetPtr& data, const Eigen::VectorXd& theta_reference) {
  // Phases of the run profile: the linearizer's "mechanisation" and "discretisation" (unless
  // the process's cache had this linearisation), then these two.
  std::shared_ptr<const nav::InsLinearization> linearization = linearizer_.linearize(data, theta_reference);
  PhaseTimer apply_phase("epoch matrices");
  apply(*linearization, theta_reference);
  apply_phase.stop();
  linearization_ = std::move(linearization);
  linearization_point_ = theta_reference;
  const PhaseTimer truth_phase("truth");
  truth();
}

// --- read: everything that does not depend on Θ_ref, once per bind() -------------------------
void TightInsGpsModel::read(const DataSet& d) {
  what_ = "node '" + node_ + "' (model.tight_ins_gps), data set '" + d.name + "'";
  const std::string& what = what_;
  const int T = d.epoch_count();
  if (T < 1) throw DataError(what + ": the data set has no measurement epochs");

  // Noise levels.
  imu_noise_.accelerometer_sigma =
      resolve(accelerometer_noise_, d, "imu.accelerometer_noise", node_, "accelerometer_noise", std::nullopt);
  imu_noise_.gyro_sigma = resolve(gyro_noise_, d, "imu.gyro_noise", node_, "gyro_noise", std::nullopt);
  const double clock_bias_psd =
      resolve(clock_bias_psd_, d, "gnss.clock.bias_psd", node_, "clock_bias_psd", kDefaultClockBiasPsd);
  const double clock_drift_psd =
      resolve(clock_drift_psd_, d, "gnss.clock.drift_psd", node_, "clock_drift_psd", kDefaultClockDriftPsd);
  bool any_measurement = false;
  for (int t = 1; t <= T; ++t) any_measurement = any_measurement || d.epoch(t).y.size() > 0;
  const double pseudorange_sigma =
      any_measurement ? resolve(pseudorange_sigma_, d, "gnss.pseudorange_sigma", node_, "pseudorange_sigma",
                                std::nullopt)
                      : pseudorange_sigma_.value_or(1.0);
  if (!(pseudorange_sigma > 0.0)) throw DataError(what + ": the pseudorange sigma must be > 0");

  lever_arm_ = lever_arm_parameter_.value_or(vector3_attribute(d, "gnss.lever_arm").value_or(Eigen::Vector3d::Zero()));

  // Epoch times t_0..t_T; the measured IMU (kept: every relinearisation re-mechanises it) and
  // the initial INS state.
  times_.resize(static_cast<std::size_t>(T) + 1);
  times_[0] = d.initial_time;
  for (int t = 1; t <= T; ++t) times_[static_cast<std::size_t>(t)] = d.epoch(t).time;
  linearizer_.read(d, times_, imu_noise_, what_);

  // Per-epoch storage: the clock blocks of A_t and Q_t (Θ_ref does not enter them), zero INS
  // blocks and zero INS–clock couplings (discretise() writes the INS blocks), the measurements.
  const int n = kStateDimension;
  std::vector<Epoch>& epochs = epochs_.storage();
  epochs.assign(static_cast<std::size_t>(T) + 1, Epoch());
  epochs[0].time = times_[0];
  for (int t = 1; t <= T; ++t) {
    const std::size_t k = static_cast<std::size_t>(t);
    Epoch& e = epochs[k];
    e.time = times_[k];
    const double dt = times_[k] - times_[k - 1];
    e.transition = Eigen::MatrixXd::Zero(n, n);
    e.transition(kClockBias, kClockBias) = 1.0;
    e.transition(kClockBias, kClockDrift) = dt;
    e.transition(kClockDrift, kClockDrift) = 1.0;
    e.parameter_matrix = Eigen::MatrixXd::Zero(n, kParameterDimension);
    e.known_input = Eigen::VectorXd::Zero(n);
    e.offset = Eigen::VectorXd::Zero(n);
    e.noise = Eigen::MatrixXd::Zero(n, n);
    // Two-state clock (the pseudorange simulator's model, pseudorange_simulator.hpp).
    e.noise(kClockBias, kClockBias) = clock_bias_psd * dt + clock_drift_psd * dt * dt * dt / 3.0;
    e.noise(kClockBias, kClockDrift) = clock_drift_psd * dt * dt / 2.0;
    e.noise(kClockDrift, kClockBias) = e.noise(kClockBias, kClockDrift);
    e.noise(kClockDrift, kClockDrift) = clock_drift_psd * dt;

    // Measurements: the gnss_measurement_columns layout.
    const MeasurementEpoch& source = d.epoch(t);
    const Eigen::Index m = source.y.size();
    if (m > 0 && source.auxiliary.rows() != m) {
      throw DataError(what + ", epoch " + std::to_string(t) + ": " + std::to_string(m) +
                      " pseudoranges but " + std::to_string(source.auxiliary.rows()) +
                      " auxiliary rows (one satellite row per pseudorange expected)");
    }
    if (m > 0 && source.auxiliary.cols() <= nav::gnss_columns::satellite_clock_correction) {
      throw DataError(what + ", epoch " + std::to_string(t) + ": auxiliary rows have " +
                      std::to_string(source.auxiliary.cols()) +
                      " columns; expected the layout of estgraph/navigation/gnss_measurement_columns.hpp "
                      "(satellite x, y, z, clock correction, ...)");
    }
    e.y = source.y;
    e.satellites = m > 0 ? Eigen::MatrixXd(source.auxiliary.leftCols(3)) : Eigen::MatrixXd(0, 3);
    e.clock_corrections = m > 0 ? Eigen::VectorXd(source.auxiliary.col(nav::gnss_columns::satellite_clock_correction))
                                : Eigen::VectorXd(0);
    e.delays = Eigen::VectorXd::Zero(m);
    if (m > 0 && atmospheric_corrections_ && source.auxiliary.cols() > nav::gnss_columns::troposphere_delay) {
      e.delays = source.auxiliary.col(nav::gnss_columns::ionosphere_delay) +
                 source.auxiliary.col(nav::gnss_columns::troposphere_delay);
    }
    for (Eigen::Index i = 0; i < m; ++i) {
      const bool finite = std::isfinite(e.y(i)) && e.satellites.row(i).allFinite() &&
                          std::isfinite(e.clock_corrections(i)) && std::isfinite(e.delays(i));
      if (!finite) {
        std::ostringstream message;
        message << what << ", epoch " << t << " (t = " << e.time << " s): pseudorange " << i
                << (source.ids.size() == static_cast<std::size_t>(m) ? " (PRN " + std::to_string(source.ids[static_cast<std::size_t>(i)]) + ")" : std::string())
                << " or its satellite data is not finite";
        throw DataError(message.str());
      }
    }
    e.measurement_noise = Eigen::MatrixXd::Identity(m, m) * (pseudorange_sigma * pseudorange_sigma);
  }

  // Prior: sigmas in metres turned into radians at the initial INS position.
  const nav::NavigationState& p0 = linearizer_.initial_state();
  const Eigen::Vector3d position_sigma =
      prior_position_sigma_.value_or(vector3_attribute(d, "initial.error_sigma.position").value_or(Eigen::Vector3d::Constant(10.0)));
  const Eigen::Vector3d velocity_sigma =
      prior_velocity_sigma_.value_or(vector3_attribute(d, "initial.error_sigma.velocity").value_or(Eigen::Vector3d::Constant(0.1)));
  const Eigen::Vector3d attitude_sigma =
      prior_attitude_sigma_.value_or(vector3_attribute(d, "initial.error_sigma.attitude").value_or(Eigen::Vector3d::Constant(1e-3)));
  for (const Eigen::Vector3d* s : {&position_sigma, &velocity_sigma, &attitude_sigma}) {
    if (!(s->array() > 0.0).all())
      throw DataError(what + ": the prior sigmas taken from the data set's initial.error_sigma.* must be > 0 "
                             "(a zero initial error needs an explicit small prior_*_sigma)");
  }
  const double clock_bias_mean = resolve(prior_clock_bias_, d, "gnss.clock.initial_bias", node_, "prior_clock_bias", 0.0);
  double clock_bias_sigma = resolve(prior_clock_bias_sigma_, d, "gnss.clock.initial_bias_sigma", node_,
                                    "prior_clock_bias_sigma", 1e5);
  if (!(clock_bias_sigma > 0.0)) clock_bias_sigma = 1e5;  // documented: attribute 0 means "not drawn"
  double clock_drift_sigma = resolve(prior_clock_drift_sigma_, d, "gnss.clock.initial_drift_sigma", node_,
                                     "prior_clock_drift_sigma", 10.0);
  if (!(clock_drift_sigma > 0.0)) clock_drift_sigma = 10.0;
  Eigen::VectorXd sigma(n);
  sigma << nav::ins_prior_sigma(p0, position_sigma, velocity_sigma, attitude_sigma), clock_bias_sigma,
      clock_drift_sigma;
  initial_mean_ = Eigen::VectorXd::Zero(n);
  initial_mean_(kClockBias) = clock_bias_mean;
  initial_covariance_ = sigma.array().square().matrix().asDiagonal();

  // Truth tables, interpolated at the epochs once (truth() subtracts the INS of each
  // linearisation): the true navigation state and receiver clock at t_0..t_T.
  true_states_.reset();
  true_at_epochs_.clear();
  auto trajectory = d.series.find(nav::ins_data::kTrajectorySeries);
  auto clock = d.series.find(nav::kTrueClockSeries);
  if (trajectory != d.series.end() && clock != d.series.end()) {
    const std::vector<nav::NavigationState> truth =
        nav::ins_data::read_trajectory_table(trajectory->second, what + ", series truth.trajectory");
    const Table& clock_table = clock->second;
    const Eigen::Index time_column = clock_table.column_index("t[s]");
    const Eigen::Index bias_column = clock_table.column_index("clock_bias[m]");
    const Eigen::Index drift_column = clock_table.column_index("clock_drift[m/s]");
    Eigen::MatrixXd states = Eigen::MatrixXd::Zero(n, T + 1);
    true_at_epochs_.resize(static_cast<std::size_t>(T) + 1);
    std::size_t truth_cursor = 0;
    Eigen::Index clock_row = 0;
    auto identity = [](const nav::NavigationState& s) -> const nav::NavigationState& { return s; };
    for (int t = 0; t <= T; ++t) {
      const std::size_t k = static_cast<std::size_t>(t);
      true_at_epochs_[k] = nav::interpolate_navigation_state(truth, identity, times_[k], truth_cursor, what + ", truth");
      while (clock_row < clock_table.rows() && clock_table.data(clock_row, time_column) < times_[k] - kTimeTolerance)
        ++clock_row;
      if (clock_row >= clock_table.rows() ||
          std::abs(clock_table.data(clock_row, time_column) - times_[k]) > kTimeTolerance) {
        std::ostringstream message;
        message.precision(12);
        message << what << ": series truth.clock has no row at epoch " << t << " (t = " << times_[k] << " s)";
        throw DataError(message.str());
      }
      states(kClockBias, t) = clock_table.data(clock_row, bias_column);
      states(kClockDrift, t) = clock_table.data(clock_row, drift_column);
    }
    true_states_ = std::move(states);
  }
}

// A_t, C_t, u_t = C_t Θ_ref, Q_t and p_t^INS from a linearisation (nothing here throws).
void TightInsGpsModel::apply(const nav::InsLinearization& linearization, const Eigen::VectorXd& theta_reference) {
  const std::size_t T = times_.size() - 1;
  for (std::size_t k = 1; k <= T; ++k) {
    const nav::DiscreteInsErrorModel& model = linearization.intervals[k - 1];
    Epoch& e = epochs_.storage()[k];
    e.transition.topLeftCorner<kInsStates, kInsStates>() = model.transition;
    e.parameter_matrix.topRows<kInsStates>() = model.bias_input;
    e.known_input.noalias() = e.parameter_matrix * theta_reference;
    e.noise.topLeftCorner<kInsStates, kInsStates>() = model.noise_covariance;
    e.ins_position = model.ins_position;
    if (!lever_arm_.isZero(0.0)) {
      const nav::NavigationState& ins = linearization.ins_at_epochs[k];
      e.lever_e = nav::EarthModel::wgs84().C_n_e(ins.latitude, ins.longitude) * (ins.C_b_n() * lever_arm_);
    }
  }
}

// --- truth: true − INS at the epochs (the INS part changes with Θ_ref) -----------------------
void TightInsGpsModel::truth() {
  if (!true_states_) return;
  Eigen::MatrixXd& states = *true_states_;
  for (std::size_t k = 0; k < true_at_epochs_.size(); ++k)
    states.col(static_cast<Eigen::Index>(k)).head<kInsStates>() =
        nav::ins_error_state(true_at_epochs_[k], linearization_->ins_at_epochs[k]);
}

const std::vector<nav::NavigationState>& TightInsGpsModel::ins_solution() const {
  if (!linearization_)
    throw DataError("node '" + node_ + "' (model.tight_ins_gps): ins_solution(): the model is not bound to a data set");
  return linearization_->ins_at_epochs;
}

const DataSet& TightInsGpsModel::data() const {
  if (!data_) throw DataError("node '" + node_ + "' (model.tight_ins_gps): the model is not bound to a data set");
  return *data_;
}

std::vector<std::string> TightInsGpsModel::state_names() const {
  return {"dv_n[m/s]", "dv_e[m/s]", "dv_d[m/s]", "rho_n[rad]", "rho_e[rad]", "rho_d[rad]",
          "dlat[rad]", "dlon[rad]", "dh[m]",     "clock_bias[m]", "clock_drift[m/s]"};
}

std::vector<std::string> TightInsGpsModel::parameter_names() const {
  return {"b_a_x[m/s^2]", "b_a_y[m/s^2]", "b_a_z[m/s^2]", "b_g_x[rad/s]", "b_g_y[rad/s]", "b_g_z[rad/s]"};
}

void TightInsGpsModel::set_parameters(const Eigen::VectorXd& theta) {
  if (theta.size() != kParameterDimension) {
    throw ConfigError("node '" + node_ + "' (model.tight_ins_gps): Theta must have 6 entries [b_a (3), b_g (3)], got " +
                      std::to_string(theta.size()));
  }
  if (!theta.allFinite()) throw NumericalError("node '" + node_ + "' (model.tight_ins_gps): Theta has a non-finite entry");
  theta_ = theta;
  epochs_.update_offsets(theta_);
}

void TightInsGpsModel::measure(int t, const Eigen::Ref<const Eigen::MatrixXd>& x, Eigen::Ref<Eigen::MatrixXd> y) const {
  const Epoch& e = epochs_.at(t, "measure");
  if (e.y.size() == 0) return;
  const nav::PseudorangeSatellites satellites{&e.satellites, &e.clock_corrections, &e.delays,
                                              lever_arm_.isZero(0.0) ? nullptr : &e.lever_e};
  nav::predict_pseudoranges(e.ins_position, satellites, nav::PseudorangeStateLayout{nav::InsErrorIndex::position, kClockBias},
                            x, y);
}

void TightInsGpsModel::measurement_jacobian(int t, const Eigen::Ref<const Eigen::VectorXd>& x,
                                            Eigen::Ref<Eigen::MatrixXd> H) const {
  const Epoch& e = epochs_.at(t, "measurement_jacobian");
  if (e.y.size() == 0) return;
  const nav::PseudorangeSatellites satellites{&e.satellites, &e.clock_corrections, &e.delays,
                                              lever_arm_.isZero(0.0) ? nullptr : &e.lever_e};
  nav::pseudorange_jacobian(e.ins_position, satellites,
                            nav::PseudorangeStateLayout{nav::InsErrorIndex::position, kClockBias}, x, H);
}

}  // namespace estgraph::plugins
