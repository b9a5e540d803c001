#include "range_bearing_model.hpp"

#include <Eigen/Cholesky>
#include <cmath>
#include <set>
#include <sstream>

#include "estgraph/error.hpp"
#include "estgraph/estimation/model_sampling.hpp"

namespace estgraph::plugins {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kTwoPi = 2.0 * kPi;

/// Principal value in (−π, π].
inline double wrap_angle(double angle) {
  if (angle > -kPi && angle <= kPi) return angle;  // the usual case: nothing to do
  double wrapped = std::remainder(angle, kTwoPi);  // in [−π, π]
  if (wrapped <= -kPi) wrapped += kTwoPi;
  return wrapped;
}

std::string number(double value) {
  std::ostringstream out;
  out.precision(10);
  out << value;
  return out.str();
}

std::vector<std::vector<int>> parse_id_pattern(const Parameters& params, int id_count) {
  std::vector<std::vector<int>> pattern;
  if (!params.has("observed_ids")) return pattern;
  const Value& value = params.value("observed_ids");
  if (value.kind() != Value::Kind::List || value.as_list().empty())
    params.fail("observed_ids",
                "expected a non-empty list of id lists, e.g. [[0, 1], [0], []] (id 2k = range "
                "from sensor k, 2k+1 = its bearing)");
  for (const Value& entry : value.as_list()) {
    if (entry.kind() != Value::Kind::List)
      entry.fail("node '" + params.node() +
                 "', parameter 'observed_ids': each entry must be a list of measurement ids");
    std::vector<int> ids;
    std::set<int> seen;
    for (const Value& item : entry.as_list()) {
      const std::int64_t id = item.as_integer();
      if (id < 0 || id >= id_count)
        item.fail("node '" + params.node() + "', parameter 'observed_ids': id " +
                  std::to_string(id) + " is outside 0.." + std::to_string(id_count - 1) + " (" +
                  std::to_string(id_count / 2) + " sensor(s))");
      if (!seen.insert(static_cast<int>(id)).second)
        item.fail("node '" + params.node() + "', parameter 'observed_ids': id " +
                  std::to_string(id) + " is listed twice");
      ids.push_back(static_cast<int>(id));
    }
    pattern.push_back(ids);
  }
  return pattern;
}

}  // namespace

PluginManifest RangeBearingModel::manifest() {
  PluginManifest m;
  m.name = "model.range_bearing";
  m.kind = PluginKind::Model;
  m.version = "1.0.0";
  m.description =
      "2-D constant-velocity target observed by range and bearing from fixed sensors "
      "(bearing residuals wrapped to (-pi, pi])";
  Eigen::MatrixXd origin = Eigen::MatrixXd::Zero(1, 2);
  Eigen::VectorXd x0(4);
  x0 << 1000.0, 1000.0, 10.0, -5.0;
  Eigen::VectorXd p0(4);
  p0 << 100.0, 100.0, 10.0, 10.0;
  m.parameters
      .matrix("sensor_positions", origin, "m",
              "Fixed sensor positions, K x 2 (rows [s_x, s_y]); measurement id 2k is the range "
              "from sensor k, 2k+1 its bearing")
      .real("range_sigma", 5.0, "m", "Standard deviation of range noise", 0.0)
      .real("bearing_sigma", 0.005, "rad", "Standard deviation of bearing noise", 0.0)
      .real("acceleration_psd", 0.1, "m^2/s^3",
            "Power spectral density q of the white-noise acceleration (Q = q [[dt^3/3, "
            "dt^2/2], [dt^2/2, dt]] per axis)",
            0.0)
      .vector("initial_mean", x0, "m, m, m/s, m/s", "Prior mean [p_x, p_y, v_x, v_y]")
      .matrix("initial_covariance", p0.asDiagonal().toDenseMatrix(), "",
              "Prior covariance, 4 x 4 symmetric positive definite (a vector of 4 is a diagonal)")
      .boolean("analytic_jacobians", true,
               "Offer analytic Jacobians to filters (false: filter.ekf differentiates numerically)")
      .tree("observed_ids",
            "Simulation: list of measurement-id lists, cycled over epochs (epoch t uses entry "
            "(t-1) mod L), e.g. [[0, 1], [0, 1], [0], []]; default all ids every epoch");
  return m;
}

RangeBearingModel::RangeBearingModel(const Parameters& params)
    : DataBoundModel("model.range_bearing", params.node()) {
  sensors_ = params.matrix("sensor_positions");
  if (sensors_.rows() < 1 || sensors_.cols() != 2)
    params.fail("sensor_positions", "must be K x 2 with K >= 1 (one row [s_x, s_y] per sensor), got " +
                                        std::to_string(sensors_.rows()) + "x" +
                                        std::to_string(sensors_.cols()));
  if (!sensors_.allFinite()) params.fail("sensor_positions", "every entry must be finite");
  range_sigma_ = params.real("range_sigma");
  bearing_sigma_ = params.real("bearing_sigma");
  acceleration_psd_ = params.real("acceleration_psd");
  if (!(range_sigma_ > 0.0)) params.fail("range_sigma", "must be > 0");
  if (!(bearing_sigma_ > 0.0)) params.fail("bearing_sigma", "must be > 0");
  if (!(acceleration_psd_ >= 0.0)) params.fail("acceleration_psd", "must be >= 0");
  x0_ = params.vector("initial_mean");
  if (x0_.size() != 4 || !x0_.allFinite())
    params.fail("initial_mean", "must be 4 finite numbers [p_x, p_y, v_x, v_y]");
  P0_ = params.matrix("initial_covariance");
  if (P0_.rows() == 4 && P0_.cols() == 1) P0_ = Eigen::MatrixXd(P0_.col(0).asDiagonal());
  if (P0_.rows() == 1 && P0_.cols() == 4) P0_ = Eigen::MatrixXd(P0_.row(0).transpose().asDiagonal());
  if (P0_.rows() != 4 || P0_.cols() != 4 || !P0_.allFinite())
    params.fail("initial_covariance", "must be a finite 4 x 4 matrix (or 4 variances)");
  if ((P0_ - P0_.transpose()).cwiseAbs().maxCoeff() > 1e-12 * P0_.cwiseAbs().maxCoeff())
    params.fail("initial_covariance", "must be symmetric");
  if (Eigen::LLT<Eigen::MatrixXd>(P0_).info() != Eigen::Success)
    params.fail("initial_covariance", "must be positive definite");
  analytic_jacobians_ = params.boolean("analytic_jacobians");
  const int id_count = 2 * static_cast<int>(sensors_.rows());
  for (int id = 0; id < id_count; ++id) all_ids_.push_back(id);
  id_pattern_ = parse_id_pattern(params, id_count);
  no_parameters_.resize(4, 0);
  no_input_ = Eigen::VectorXd::Zero(4);
}

std::vector<std::string> RangeBearingModel::state_names() const {
  return {"p_x[m]", "p_y[m]", "v_x[m/s]", "v_y[m/s]"};
}

RangeBearingModel::Transition RangeBearingModel::make_transition(double dt) const {
  Transition transition;
  transition.A = Eigen::MatrixXd::Identity(4, 4);
  transition.A(0, 2) = dt;
  transition.A(1, 3) = dt;
  // Bar-Shalom, Li & Kirubarajan (2001) eq. 6.2.2-12: continuous white-noise acceleration.
  const double q = acceleration_psd_;
  transition.Q = Eigen::MatrixXd::Zero(4, 4);
  for (int axis = 0; axis < 2; ++axis) {
    transition.Q(axis, axis) = q * dt * dt * dt / 3.0;
    transition.Q(axis, axis + 2) = q * dt * dt / 2.0;
    transition.Q(axis + 2, axis) = q * dt * dt / 2.0;
    transition.Q(axis + 2, axis + 2) = q * dt;
  }
  return transition;
}

int RangeBearingModel::transition_index(double dt) {
  auto it = transition_lookup_.find(dt);
  if (it != transition_lookup_.end()) return it->second;
  transitions_.push_back(make_transition(dt));
  const int index = static_cast<int>(transitions_.size()) - 1;
  transition_lookup_.emplace(dt, index);
  return index;
}

int RangeBearingModel::selection_index(const std::vector<int>& ids) {
  auto it = selection_lookup_.find(ids);
  if (it != selection_lookup_.end()) return it->second;
  Selection selection;
  selection.ids = ids;
  const Eigen::Index m = static_cast<Eigen::Index>(ids.size());
  selection.R = Eigen::MatrixXd::Zero(m, m);
  for (Eigen::Index r = 0; r < m; ++r) {
    const bool bearing = (ids[static_cast<size_t>(r)] & 1) != 0;
    selection.R(r, r) = bearing ? bearing_sigma_ * bearing_sigma_ : range_sigma_ * range_sigma_;
    if (bearing) selection.bearing_rows.push_back(static_cast<int>(r));
  }
  selections_.push_back(std::move(selection));
  const int index = static_cast<int>(selections_.size()) - 1;
  selection_lookup_.emplace(ids, index);
  return index;
}

void RangeBearingModel::bind(DataSetPtr data) {
  detach();
  if (!data) throw DataError(label() + ": bound to no data set");
  const int id_count = 2 * sensor_count();
  selections_.clear();
  selection_lookup_.clear();
  transitions_.clear();
  transition_lookup_.clear();
  epoch_selection_.assign(static_cast<size_t>(data->epoch_count()), 0);
  epoch_transition_.assign(static_cast<size_t>(data->epoch_count()), 0);
  double previous_time = data->initial_time;
  std::vector<int> ids;
  std::vector<char> seen(static_cast<size_t>(id_count), 0);  // per epoch: ids met so far
  int previous_selection = -1, previous_transition = -1;     // of the previous epoch
  double previous_dt = 0.0;
  for (int t = 1; t <= data->epoch_count(); ++t) {
    const MeasurementEpoch& epoch = data->epoch(t);
    const auto where = [&]() {
      return label() + ": data set '" + data->name + "', epoch " +
             std::to_string(t) + ": ";
    };
    const double dt = epoch.time - previous_time;
    if (!(dt > 0.0) || !std::isfinite(dt))
      throw DataError(where() + "time " + number(epoch.time) + " s does not follow the previous " +
                      number(previous_time) + " s (epoch times must increase)");
    previous_time = epoch.time;
    if (previous_transition < 0 || dt != previous_dt) previous_transition = transition_index(dt);
    previous_dt = dt;
    epoch_transition_[static_cast<size_t>(t - 1)] = previous_transition;

    const Eigen::Index size = epoch.y.size();
    if (epoch.ids.empty()) {
      if (size == id_count) ids = all_ids_;
      else if (size == 0) ids.clear();
      else
        throw DataError(where() + "y has " + std::to_string(size) + " entries without ids; " +
                        "expected 0 or " + std::to_string(id_count) +
                        " (range and bearing per sensor), or ids naming a subset");
    } else {
      if (static_cast<Eigen::Index>(epoch.ids.size()) != size)
        throw DataError(where() + "y has " + std::to_string(size) + " entries but " +
                        std::to_string(epoch.ids.size()) + " ids");
      ids = epoch.ids;
      for (int id : ids) {
        if (id < 0 || id >= id_count)
          throw DataError(where() + "measurement id " + std::to_string(id) +
                          " is not one of 0.." + std::to_string(id_count - 1) +
                          " (2k = range, 2k+1 = bearing of sensor k)");
        if (seen[static_cast<size_t>(id)])
          throw DataError(where() + "measurement id " + std::to_string(id) + " appears twice");
        seen[static_cast<size_t>(id)] = 1;
      }
      for (int id : ids) seen[static_cast<size_t>(id)] = 0;
    }
    for (Eigen::Index i = 0; i < size; ++i)
      if (!std::isfinite(epoch.y[i]))
        throw DataError(where() + "measurement " + std::to_string(i) + " is " + number(epoch.y[i]));
    // Consecutive epochs usually observe the same ids: no lookup then.
    if (previous_selection < 0 || selections_[static_cast<size_t>(previous_selection)].ids != ids)
      previous_selection = selection_index(ids);
    epoch_selection_[static_cast<size_t>(t - 1)] = previous_selection;
  }
  attach(std::move(data));
}

const RangeBearingModel::Selection& RangeBearingModel::selection(int t) const {
  check_epoch(t, "measurement");
  return selections_[static_cast<size_t>(epoch_selection_[static_cast<size_t>(t - 1)])];
}

const Eigen::MatrixXd& RangeBearingModel::transition_matrix(int t) const {
  check_epoch(t, "transition_matrix");
  return transitions_[static_cast<size_t>(epoch_transition_[static_cast<size_t>(t - 1)])].A;
}

const Eigen::MatrixXd& RangeBearingModel::process_noise(int t) const {
  check_epoch(t, "process_noise");
  return transitions_[static_cast<size_t>(epoch_transition_[static_cast<size_t>(t - 1)])].Q;
}

const Eigen::MatrixXd& RangeBearingModel::parameter_matrix(int) const { return no_parameters_; }
const Eigen::VectorXd& RangeBearingModel::known_input(int) const { return no_input_; }

void RangeBearingModel::propagate(int t, const Eigen::Ref<const Eigen::MatrixXd>& x_previous,
                                  Eigen::Ref<Eigen::MatrixXd> x_next) const {
  const Eigen::MatrixXd& A = transition_matrix(t);
  // p += Δt v, exactly as A x (one fused pass over the batch instead of a 4 x 4 product).
  const double dt = A(0, 2);
  x_next = x_previous;
  x_next.topRows(2) += dt * x_previous.bottomRows(2);
}

const std::vector<int>& RangeBearingModel::observed_ids(int t) const { return selection(t).ids; }

int RangeBearingModel::measurement_dimension(int t) const {
  return static_cast<int>(selection(t).ids.size());
}

const Eigen::VectorXd& RangeBearingModel::measurement(int t) const {
  return data_epoch(t, "measurement").y;
}

const Eigen::MatrixXd& RangeBearingModel::measurement_noise(int t) const { return selection(t).R; }

void RangeBearingModel::measure_ids(const std::vector<int>& ids,
                                    const Eigen::Ref<const Eigen::MatrixXd>& x,
                                    Eigen::Ref<Eigen::MatrixXd> y) const {
  const Eigen::Index count = x.cols();
  const Eigen::Index m = static_cast<Eigen::Index>(ids.size());
  for (Eigen::Index r = 0; r < m; ++r) {
    const int id = ids[static_cast<size_t>(r)];
    const double sx = sensors_(id >> 1, 0), sy = sensors_(id >> 1, 1);
    if ((id & 1) == 0) {
      for (Eigen::Index i = 0; i < count; ++i) {
        const double dx = x(0, i) - sx, dy = x(1, i) - sy;
        y(r, i) = std::sqrt(dx * dx + dy * dy);
      }
    } else {
      for (Eigen::Index i = 0; i < count; ++i) y(r, i) = std::atan2(x(1, i) - sy, x(0, i) - sx);
    }
  }
}

void RangeBearingModel::measure(int t, const Eigen::Ref<const Eigen::MatrixXd>& x,
                                Eigen::Ref<Eigen::MatrixXd> y) const {
  const Selection& s = selection(t);
  if (x.rows() != 4 || y.rows() != static_cast<Eigen::Index>(s.ids.size()) || y.cols() != x.cols())
    throw DataError(label() + ": measure at epoch " +
                    std::to_string(t) + " got " + std::to_string(x.rows()) + "x" +
                    std::to_string(x.cols()) + " states and a " + std::to_string(y.rows()) + "x" +
                    std::to_string(y.cols()) + " output, expected 4 x N and " +
                    std::to_string(s.ids.size()) + " x N");
  measure_ids(s.ids, x, y);
}

void RangeBearingModel::normalize_measurement_differences(
    int t, Eigen::Ref<Eigen::MatrixXd> differences) const {
  for (int row : selection(t).bearing_rows)
    for (Eigen::Index i = 0; i < differences.cols(); ++i)
      differences(row, i) = wrap_angle(differences(row, i));
}

void RangeBearingModel::dynamics_jacobian(int t, const Eigen::Ref<const Eigen::VectorXd>&,
                                          Eigen::Ref<Eigen::MatrixXd> F) const {
  F = transition_matrix(t);
}

void RangeBearingModel::measurement_jacobian(int t, const Eigen::Ref<const Eigen::VectorXd>& x,
                                             Eigen::Ref<Eigen::MatrixXd> H) const {
  const Selection& s = selection(t);
  H.setZero();
  for (size_t r = 0; r < s.ids.size(); ++r) {
    const int id = s.ids[r];
    const double dx = x(0) - sensors_(id >> 1, 0), dy = x(1) - sensors_(id >> 1, 1);
    const double range_squared = dx * dx + dy * dy;
    const Eigen::Index row = static_cast<Eigen::Index>(r);
    if ((id & 1) == 0) {
      const double range = std::sqrt(range_squared);
      H(row, 0) = dx / range;
      H(row, 1) = dy / range;
    } else {
      H(row, 0) = -dy / range_squared;
      H(row, 1) = dx / range_squared;
    }
  }
}

const std::vector<int>& RangeBearingModel::simulated_ids(int t) const {
  if (id_pattern_.empty()) return all_ids_;
  return id_pattern_[static_cast<size_t>((t - 1) % static_cast<int>(id_pattern_.size()))];
}

DataSetPtr RangeBearingModel::simulate(int epochs, double time_step, Random& random) const {
  if (!(time_step > 0.0))
    throw ConfigError(label() + ": simulation time step must be > 0, got " +
                      number(time_step));
  const Transition transition = make_transition(time_step);
  auto noise_by_ids = std::make_shared<std::map<std::vector<int>, Eigen::MatrixXd>>();
  estimation::StateSpaceSampler sampler;
  sampler.initial_mean = x0_;
  sampler.initial_covariance = P0_;
  sampler.propagate = [transition](int, double, const Eigen::Ref<const Eigen::VectorXd>& x_previous,
                                   Eigen::Ref<Eigen::VectorXd> x_next) {
    x_next.noalias() = transition.A * x_previous;
  };
  sampler.process_noise = [transition](int) -> const Eigen::MatrixXd& { return transition.Q; };
  sampler.measure = [this](int t, const Eigen::Ref<const Eigen::VectorXd>& x,
                           MeasurementEpoch& epoch) {
    const std::vector<int>& ids = simulated_ids(t);
    epoch.ids = ids;
    epoch.y.resize(static_cast<Eigen::Index>(ids.size()));
    Eigen::Map<Eigen::MatrixXd> y(epoch.y.data(), epoch.y.size(), 1);
    measure_ids(ids, x, y);
  };
  sampler.measurement_noise = [this, noise_by_ids](int, const MeasurementEpoch& epoch)
      -> const Eigen::MatrixXd& {
    auto it = noise_by_ids->find(epoch.ids);
    if (it == noise_by_ids->end()) {
      Eigen::MatrixXd R = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(epoch.ids.size()),
                                                static_cast<Eigen::Index>(epoch.ids.size()));
      for (size_t r = 0; r < epoch.ids.size(); ++r)
        R(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(r)) =
            (epoch.ids[r] & 1) ? bearing_sigma_ * bearing_sigma_ : range_sigma_ * range_sigma_;
      it = noise_by_ids->emplace(epoch.ids, std::move(R)).first;
    }
    return it->second;
  };
  estimation::SamplingOptions options;
  options.epochs = epochs;
  options.time_step = time_step;
  options.name = "model.range_bearing simulation";
  std::shared_ptr<DataSet> data = estimation::sample_state_space_model(sampler, options, random);
  // Noisy bearings are reported as principal values, like a real sensor.
  for (MeasurementEpoch& epoch : data->epochs)
    for (size_t r = 0; r < epoch.ids.size(); ++r)
      if (epoch.ids[r] & 1)
        epoch.y(static_cast<Eigen::Index>(r)) = wrap_angle(epoch.y(static_cast<Eigen::Index>(r)));
  data->attributes["sensor_positions"] = Value::from_matrix(sensors_);
  return data;
}

}  // namespace estgraph::plugins
