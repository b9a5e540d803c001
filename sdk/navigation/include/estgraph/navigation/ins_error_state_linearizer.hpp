#pragma once
/// \file ins_error_state_linearizer.hpp
/// The part of an INS error-state model that depends on the linearisation point Θ_ref, shared
/// by model.tight_ins_gps and model.loose_ins_gps (and any third-party model on the same INS
/// error state, ins_error_dynamics.hpp):
///
///   measured IMU − Θ_ref (rates: f̃ − b_a, ω̃ − b_g per sample; increments: Δv − b_a Δt,
///   Δθ − b_g Δt) → strapdown mechanization from the data set's initial INS state → the
///   discretised error model over the aiding epochs t_0..t_T (Φ_k, C_k, Q_k, p_k^INS) and the
///   nominal INS at the epochs,
///
/// through the process-wide InsLinearizationCache (a linearisation of the same data set, noise
/// and Θ_ref is computed once per process and shared, bit for bit). read() takes what does not
/// depend on Θ_ref from the data set once (bind()); linearize() may then be called again and
/// again (relinearize()); once the cache and the per-thread work buffers have their sizes it
/// allocates nothing.

#include <Eigen/Core>
#include <cmath>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "estgraph/data_set.hpp"
#include "estgraph/error.hpp"
#include "estgraph/navigation/imu_sample.hpp"
#include "estgraph/navigation/ins_error_discretization.hpp"
#include "estgraph/navigation/ins_linearization_cache.hpp"
#include "estgraph/navigation/navigation_state.hpp"

namespace estgraph::navigation {

class InsErrorStateLinearizer {
 public:
  /// Reads series "imu" (kind from imu.kind) and the initial.* state of `data`; `times` are the
  /// aiding epochs t_0..t_T (strictly increasing, inside the IMU span); `what` names the model
  /// and data set in messages. Throws DataError as ins_data::read_imu / read_initial_state do.
  void read(const DataSet& data, std::vector<double> times, const ImuWhiteNoise& noise, std::string what);

  /// The linearisation at Θ_ref (size 6), from the cache or computed. Throws DataError /
  /// NumericalError from the mechanization or the discretisation (nothing is cached then).
  std::shared_ptr<const InsLinearization> linearize(const DataSetPtr& data, const Eigen::VectorXd& theta_reference) const;

  const std::vector<double>& times() const { return times_; }
  const NavigationState& initial_state() const { return initial_; }
  const ImuWhiteNoise& noise() const { return noise_; }

 private:
  void compute(const Eigen::VectorXd& theta_reference, InsLinearization& out) const;

  ImuSeries measured_;
  NavigationState initial_;
  std::vector<double> times_;
  ImuWhiteNoise noise_;
  std::string what_;
};

/// Navigation state at time t between rows sorted by time: position and velocity linear,
/// attitude by slerp; `state_of(row)` gives a row's NavigationState. `cursor` advances
/// monotonically (call with increasing t). DataError naming `what` when t lies outside the rows
/// (1 µs tolerance).
template <typename Rows, typename StateOf>
NavigationState interpolate_navigation_state(const Rows& rows, StateOf state_of, double t, std::size_t& cursor,
                                             const std::string& what) {
  constexpr double kTolerance = 1e-6;
  const double first = state_of(rows.front()).time;
  const double last = state_of(rows.back()).time;
  if (t < first - kTolerance || t > last + kTolerance) {
    std::ostringstream message;
    message.precision(12);
    message << what << ": epoch time " << t << " s lies outside [" << first << ", " << last << "] s";
    throw DataError(message.str());
  }
  while (cursor + 1 < rows.size() && state_of(rows[cursor + 1]).time <= t + kTolerance) ++cursor;
  const NavigationState& a = state_of(rows[cursor]);
  if (std::abs(a.time - t) <= kTolerance || cursor + 1 == rows.size()) return a;
  const NavigationState& b = state_of(rows[cursor + 1]);
  const double alpha = (t - a.time) / (b.time - a.time);
  NavigationState s;
  s.time = t;
  s.latitude = a.latitude + alpha * (b.latitude - a.latitude);
  s.longitude = a.longitude + alpha * (b.longitude - a.longitude);
  s.height = a.height + alpha * (b.height - a.height);
  s.v_n = a.v_n + alpha * (b.v_n - a.v_n);
  s.q_b_n = a.q_b_n.slerp(alpha, b.q_b_n);
  return s;
}

/// The INS block of an error-state prior: sigmas of [δv_n (3), ρ (3), δL, δλ, δh] from NED
/// metre/metre-per-second/radian sigmas, the position ones turned into radians at `at`.
Eigen::Matrix<double, 9, 1> ins_prior_sigma(const NavigationState& at, const Eigen::Vector3d& position_sigma,
                                            const Eigen::Vector3d& velocity_sigma, const Eigen::Vector3d& attitude_sigma);

}  // namespace estgraph::navigation
