#include "template_ranges_model.hpp"

#include <cmath>
#include <estgraph/error.hpp>
#include <string>

namespace estgraph_template {

estgraph::PluginManifest TemplateRangesModel::manifest() {
  estgraph::PluginManifest m;
  m.name = "model.template_ranges";
  m.kind = estgraph::PluginKind::Model;
  m.version = "1.0.0";
  m.description = "2-D constant-velocity target observed by ranges to fixed anchors (estgraph plugin template)";
  Eigen::VectorXd x0 = Eigen::VectorXd::Zero(4), p0 = Eigen::VectorXd::Constant(4, 100.0);
  m.parameters
      .matrix("anchors", Eigen::MatrixXd::Zero(1, 2), "m",
              "Anchor positions, K x 2 (rows [a_x, a_y]); a range with id k is to anchor k. Inline or { file: PATH }")
      .real("range_sigma", 1.0, "m", "Standard deviation of the range noise", 0.0)
      .real("acceleration_psd", 0.1, "m^2/s^3", "Power spectral density q of the white-noise acceleration", 0.0)
      .vector("initial_mean", x0, "m, m, m/s, m/s", "Prior mean [p_x, p_y, v_x, v_y]")
      .vector("initial_variances", p0, "m^2, m^2, m^2/s^2, m^2/s^2", "Prior variances (diagonal P_0)");
  return m;
}

TemplateRangesModel::TemplateRangesModel(const estgraph::Parameters& parameters)
    : DataBoundModel("model.template_ranges", parameters.node()),
      anchors_(parameters.matrix("anchors")),
      range_sigma_(parameters.real("range_sigma")),
      acceleration_psd_(parameters.real("acceleration_psd")),
      x0_(parameters.vector("initial_mean")),
      no_input_(Eigen::VectorXd::Zero(4)),
      no_parameters_(4, 0) {
  // Parameters::fail names the graph file, line and column of the parameter.
  if (anchors_.cols() != 2 || anchors_.rows() < 1 || !anchors_.allFinite())
    parameters.fail("anchors", "must be K x 2 finite positions, got " + std::to_string(anchors_.rows()) + " x " +
                                   std::to_string(anchors_.cols()));
  if (!(range_sigma_ > 0.0)) parameters.fail("range_sigma", "must be > 0");
  if (x0_.size() != 4) parameters.fail("initial_mean", "must have 4 entries [p_x, p_y, v_x, v_y]");
  const Eigen::VectorXd variances = parameters.vector("initial_variances");
  if (variances.size() != 4 || !(variances.array() > 0.0).all())
    parameters.fail("initial_variances", "must be 4 positive variances");
  P0_ = variances.asDiagonal();
}

void TemplateRangesModel::bind(estgraph::DataSetPtr data) {
  detach();  // a bind that throws leaves the model unbound
  A_.clear();
  Q_.clear();
  R_by_size_.clear();
  R_.clear();
  anchors_from_side_data_ = data->epoch_count() > 0 && data->epoch(1).auxiliary.cols() == 2;
  double previous_time = data->initial_time;
  for (int t = 1; t <= data->epoch_count(); ++t) {
    const estgraph::MeasurementEpoch& epoch = data->epoch(t);
    const double dt = epoch.time - previous_time;
    previous_time = epoch.time;
    if (!(dt > 0.0))
      throw estgraph::DataError(label() + ": epoch " + std::to_string(t) + " does not follow the previous one in time");
    if (anchors_from_side_data_ && (epoch.auxiliary.cols() != 2 || epoch.auxiliary.rows() != epoch.y.size()))
      throw estgraph::DataError(label() + ": epoch " + std::to_string(t) +
                                " lacks the side data [a_x, a_y] of its ranges that epoch 1 has");
    if (!anchors_from_side_data_ && epoch.ids.size() != static_cast<std::size_t>(epoch.y.size()))
      throw estgraph::DataError(label() + ": epoch " + std::to_string(t) +
                                " has no anchor id for its ranges (give the CSV source an id column: layout: long)");
    for (int id : epoch.ids)
      if (!anchors_from_side_data_ && (id < 0 || id >= anchors_.rows()))
        throw estgraph::DataError(label() + ": epoch " + std::to_string(t) + " has a range to anchor " +
                                  std::to_string(id) + ", but 'anchors' has " + std::to_string(anchors_.rows()) +
                                  " rows (ids 0.." + std::to_string(anchors_.rows() - 1) + ")");
    Eigen::MatrixXd A = Eigen::MatrixXd::Identity(4, 4);
    A.topRightCorner(2, 2).diagonal().setConstant(dt);
    Eigen::MatrixXd Q = Eigen::MatrixXd::Zero(4, 4);
    for (int axis = 0; axis < 2; ++axis) {  // continuous white-noise acceleration, per axis
      Q(axis, axis) = acceleration_psd_ * dt * dt * dt / 3.0;
      Q(axis, axis + 2) = Q(axis + 2, axis) = acceleration_psd_ * dt * dt / 2.0;
      Q(axis + 2, axis + 2) = acceleration_psd_ * dt;
    }
    A_.push_back(std::move(A));
    Q_.push_back(std::move(Q));
    const int m = static_cast<int>(epoch.y.size());
    auto R = R_by_size_.find(m);  // std::map entries stay where they are: R_ may point at them
    if (R == R_by_size_.end())
      R = R_by_size_.emplace(m, Eigen::MatrixXd(Eigen::MatrixXd::Identity(m, m) * (range_sigma_ * range_sigma_))).first;
    R_.push_back(&R->second);
  }
  attach(std::move(data));
}

void TemplateRangesModel::propagate(int t, const Eigen::Ref<const Eigen::MatrixXd>& x_previous,
                                    Eigen::Ref<Eigen::MatrixXd> x_next) const {
  x_next.noalias() = transition_matrix(t) * x_previous;  // one call for all sigma points (columns)
}

const Eigen::MatrixXd& TemplateRangesModel::transition_matrix(int t) const {
  check_epoch(t, "transition");
  return A_[static_cast<std::size_t>(t - 1)];
}

const Eigen::MatrixXd& TemplateRangesModel::process_noise(int t) const {
  check_epoch(t, "process noise");
  return Q_[static_cast<std::size_t>(t - 1)];
}

int TemplateRangesModel::measurement_dimension(int t) const {
  return static_cast<int>(data_epoch(t, "measurement dimension").y.size());
}

const Eigen::VectorXd& TemplateRangesModel::measurement(int t) const { return data_epoch(t, "measurement").y; }

void TemplateRangesModel::measure(int t, const Eigen::Ref<const Eigen::MatrixXd>& x,
                                  Eigen::Ref<Eigen::MatrixXd> y) const {
  const estgraph::MeasurementEpoch& epoch = data_epoch(t, "measure");
  for (Eigen::Index row = 0; row < epoch.y.size(); ++row) {
    const auto anchor = anchors_from_side_data_ ? epoch.auxiliary.row(row)
                                                : anchors_.row(epoch.ids[static_cast<std::size_t>(row)]);
    for (Eigen::Index column = 0; column < x.cols(); ++column)
      y(row, column) = std::hypot(x(0, column) - anchor(0), x(1, column) - anchor(1));
  }
}

const Eigen::MatrixXd& TemplateRangesModel::measurement_noise(int t) const {
  check_epoch(t, "measurement noise");
  return *R_[static_cast<std::size_t>(t - 1)];
}

}  // namespace estgraph_template
