#pragma once
/// \file template_ranges_model.hpp
/// model.template_ranges — an example estgraph model plugin (the SDK's plugin template).
///
/// A 2-D constant-velocity target observed by ranges to fixed anchors:
///   state        x = [p_x, p_y, v_x, v_y]  (m, m, m/s, m/s)
///   dynamics     x_t = A x_{t-1} + w_t, A = [[I, Δt I], [0, I]],
///                Q = q [[Δt³/3 I, Δt²/2 I], [Δt²/2 I, Δt I]], Δt = t_t − t_{t−1}
///   measurement  y_i = ‖p − a_k‖ + v_i, v_i ~ N(0, σ²), k = the measurement's id
///
/// What it shows of the SDK: estgraph::DataBoundModel keeps the data set and supplies data(),
/// epoch_count(), epoch_time() and the epoch check; the anchors are a matrix parameter the
/// graph may give inline or as `{ file: anchors.csv }` (the host reads and checks the file);
/// which anchor a range belongs to is the measurement's id (MeasurementEpoch::ids, from the
/// CSV's column or id column), so m_t may change from epoch to epoch. Or the anchor position
/// comes with each measurement as side data, MeasurementEpoch::auxiliary = [a_x, a_y] (e.g.
/// joined from another file by source.csv_measurements' side_data, docs/side_data.md); the
/// model then uses that instead of the anchors parameter.

#include <estgraph/data_bound_model.hpp>
#include <estgraph/plugin.hpp>
#include <map>
#include <string>
#include <vector>

namespace estgraph_template {

class TemplateRangesModel final : public estgraph::DataBoundModel, public estgraph::LinearDynamics {
 public:
  static estgraph::PluginManifest manifest();
  explicit TemplateRangesModel(const estgraph::Parameters& parameters);

  void bind(estgraph::DataSetPtr data) override;
  int state_dimension() const override { return 4; }
  std::vector<std::string> state_names() const override { return {"p_x", "p_y", "v_x", "v_y"}; }
  const Eigen::VectorXd& initial_mean() const override { return x0_; }
  const Eigen::MatrixXd& initial_covariance() const override { return P0_; }
  void propagate(int t, const Eigen::Ref<const Eigen::MatrixXd>& x_previous,
                 Eigen::Ref<Eigen::MatrixXd> x_next) const override;
  const Eigen::MatrixXd& process_noise(int t) const override;
  int measurement_dimension(int t) const override;
  const Eigen::VectorXd& measurement(int t) const override;
  void measure(int t, const Eigen::Ref<const Eigen::MatrixXd>& x, Eigen::Ref<Eigen::MatrixXd> y) const override;
  const Eigen::MatrixXd& measurement_noise(int t) const override;
  const estgraph::LinearDynamics* linear_dynamics() const override { return this; }

  // LinearDynamics: x_t = A x_{t-1} − C Θ + u with no parameters Θ and no input u.
  const Eigen::MatrixXd& transition_matrix(int t) const override;
  const Eigen::MatrixXd& parameter_matrix(int) const override { return no_parameters_; }
  const Eigen::VectorXd& known_input(int) const override { return no_input_; }

 private:
  Eigen::MatrixXd anchors_;  ///< K x 2, m
  double range_sigma_, acceleration_psd_;
  Eigen::VectorXd x0_, no_input_;
  Eigen::MatrixXd P0_, no_parameters_;
  // Precomputed in bind() so that the per-epoch calls allocate nothing.
  std::vector<Eigen::MatrixXd> A_, Q_;        ///< per epoch 1..T at t − 1
  std::map<int, Eigen::MatrixXd> R_by_size_;  ///< σ² I for each m_t seen
  std::vector<const Eigen::MatrixXd*> R_;     ///< per epoch 1..T at t − 1: its entry of R_by_size_
  bool anchors_from_side_data_ = false;       ///< auxiliary = [a_x, a_y] per measurement
};

}  // namespace estgraph_template
