#pragma once
/// \file loose_ins_gps_model.hpp
/// `model.loose_ins_gps`: the loosely coupled INS/GNSS error-state model — the INS error state
/// of model.tight_ins_gps without the receiver clock, aided by GNSS position fixes.
///
/// State (n = 9), every error true − INS (navigation/ins_error_dynamics.hpp):
///     X = [δv_n (N, E, D; m/s), ρ (N, E, D; rad), δL (rad), δλ (rad), δh (m)]
/// Θ = [b_a (3, m/s²), b_g (3, rad/s)], the constant IMU biases in body axes.
///
/// Dynamics, eq. (1): X_t = A_t X_{t−1} + u_t − C_t Θ + w_t, exactly the INS block of
/// model.tight_ins_gps — the same navigation::InsErrorStateLinearizer (IMU − Θ_ref → strapdown
/// INS → discretised error model over the fix epochs, through the process-wide
/// InsLinearizationCache), u_t = C_t Θ_ref, `nominal_bias` = bind()'s Θ_ref.
/// Relinearization: relinearize(Θ_ref) equals a fresh bind() with nominal_bias = Θ_ref bit for
/// bit (tests/real_data/test_loose_ins_gps_model.cpp); on an error the previous one stays.
///
/// Measurement: y_t = antenna ECEF position [m] (3 rows; the layout of source.ins_gnss_files
/// and source.gnss_spp with coordinates: ecef: ids {0, 1, 2}, auxiliary = the 3 x 3 ECEF
/// covariance R_t), h_t(X) = g(p_t^INS + δp) + C_n_e C_b_n^INS l_b, with g the geodetic → ECEF
/// map (GeographicLib) and l_b the lever arm IMU → antenna in body axes (the attitude error's
/// effect on the lever arm, |ρ|·|l_b|, is neglected: 1.5 mm for 5 cm and 30 mrad). Epochs in
/// one of the `outages` windows (seconds after t_0) have no measurement: the INS coasts there.
/// R_t = the fix covariance, its north/east/down standard deviations raised to at least
/// `position_sigma_floor` when given (RTK σ of a few mm ignore multipath, antenna phase-centre
/// variation and the IMU-GNSS time alignment; docs/real_data.md).
///
/// Capabilities: LinearDynamics, Jacobians (A_t; the analytic position Jacobian), Relinearization.
/// No truth on real data: true_states() is empty.

#include <Eigen/Core>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "estgraph/model.hpp"
#include "estgraph/navigation/earth_model.hpp"
#include "estgraph/navigation/ins_error_state_linearizer.hpp"
#include "estgraph/navigation/ins_error_state_model.hpp"
#include "estgraph/navigation/ins_model_epochs.hpp"
#include "estgraph/navigation/ins_solution_model.hpp"
#include "estgraph/navigation/navigation_state.hpp"
#include "estgraph/plugin.hpp"

namespace estgraph::plugins {

class LooseInsGpsModel final : public navigation::InsErrorStateModel<navigation::InsModelEpoch> {
 public:
  static constexpr int kStateDimension = 9;
  static constexpr int kParameterDimension = 6;

  static PluginManifest manifest();
  explicit LooseInsGpsModel(const Parameters& params);

  void bind(DataSetPtr data) override;
  const DataSet& data() const override;

  int state_dimension() const override { return kStateDimension; }
  std::vector<std::string> state_names() const override;
  int parameter_dimension() const override { return kParameterDimension; }
  std::vector<std::string> parameter_names() const override;
  Eigen::VectorXd parameters() const override { return theta_; }
  void set_parameters(const Eigen::VectorXd& theta) override;

  void measure(int t, const Eigen::Ref<const Eigen::MatrixXd>& x, Eigen::Ref<Eigen::MatrixXd> y) const override;

  const Eigen::MatrixXd* true_states() const override { return nullptr; }

  void measurement_jacobian(int t, const Eigen::Ref<const Eigen::VectorXd>& x,
                            Eigen::Ref<Eigen::MatrixXd> H) const override;

  Eigen::VectorXd linearization_point() const override { return linearization_point_; }
  void relinearize(const Eigen::VectorXd& theta_reference) override;

  /// The nominal INS at epochs 0..T of the current linearisation point: true ≈ INS + X̂.
  const std::vector<navigation::NavigationState>& ins_solution() const override;
  Eigen::Vector3d antenna_lever_arm() const override { return lever_arm_; }
  const Eigen::Vector3d& lever_arm() const { return lever_arm_; }

 private:
  // Epoch: y = antenna ECEF (empty in an outage), R_t = the fix covariance (floored).
  using Epoch = navigation::InsModelEpoch;

  void read(const DataSet& data);
  void linearize(const DataSetPtr& data, const Eigen::VectorXd& theta_reference);

  std::string node_;
  std::optional<Eigen::Vector3d> lever_arm_parameter_;
  std::optional<Eigen::Vector3d> position_sigma_floor_;
  std::optional<Eigen::Vector3d> prior_position_sigma_, prior_velocity_sigma_, prior_attitude_sigma_;
  Eigen::MatrixXd outages_;  ///< k x 2, seconds after t_0
  Eigen::VectorXd theta_;
  Eigen::VectorXd nominal_bias_;
  bool start_from_alignment_ = false;
  std::optional<double> accelerometer_noise_, gyro_noise_;

  DataSetPtr data_;
  std::string what_;
  Eigen::Vector3d lever_arm_ = Eigen::Vector3d::Zero();
  navigation::InsErrorStateLinearizer linearizer_;
  Eigen::VectorXd linearization_point_;
  std::shared_ptr<const navigation::InsLinearization> linearization_;
};

}  // namespace estgraph::plugins
