#pragma once
/// \file ins_model_epochs.hpp
/// Per-epoch storage of an INS error-state model with linear dynamics, eq. (1) of the seed
/// paper, X_t = A_t X_{t−1} + u_t − C_t Θ + w_t (w_t ~ N(0, Q_t)), and its measurements: what
/// model.tight_ins_gps and model.loose_ins_gps keep per epoch and the Model accessors they
/// answer from it (epoch_time, propagate, process_noise, measurement, …), with one epoch-index
/// check and one message.
///
/// Epoch t = 0..T; entry 0 holds t_0 only (the prior's time), the accessors other than time()
/// take t = 1..T. A model derives its own epoch type from InsModelEpoch when it keeps more per
/// epoch (e.g. the satellites of its pseudoranges) and calls bind_count(T) once the storage is
/// filled (0 = unbound: every accessor throws).

#include <Eigen/Core>
#include <sstream>
#include <string>
#include <vector>

#include "estgraph/error.hpp"
#include "estgraph/navigation/earth_model.hpp"

namespace estgraph::navigation {

struct InsModelEpoch {
  double time = 0.0;                  ///< t, s
  Eigen::MatrixXd transition;         ///< A_t, n x n
  Eigen::MatrixXd parameter_matrix;   ///< C_t, n x 6
  Eigen::VectorXd known_input;        ///< u_t = C_t Θ_ref, n
  Eigen::VectorXd offset;             ///< u_t − C_t Θ, n (update_offsets())
  Eigen::MatrixXd noise;              ///< Q_t, n x n
  GeodeticPosition ins_position;      ///< p_t^INS
  Eigen::Vector3d lever_e = Eigen::Vector3d::Zero();  ///< C_n_e C_b_n^INS l_b at the epoch, m
  Eigen::VectorXd y;                  ///< the m_t measurements (m_t may be 0)
  Eigen::MatrixXd measurement_noise;  ///< R_t, m_t x m_t
};

template <class Epoch = InsModelEpoch>
class InsModelEpochs {
 public:
  /// `plugin` names the model in messages ("model.tight_ins_gps").
  explicit InsModelEpochs(const char* plugin) : plugin_(plugin) {}

  /// The storage, entries 0..T, for filling in bind() / relinearize().
  std::vector<Epoch>& storage() { return epochs_; }
  const std::vector<Epoch>& storage() const { return epochs_; }
  /// Makes epochs 1..T answer (T = storage().size() − 1 after a successful bind, 0 = unbound).
  void bind_count(int T) { count_ = T; }
  int count() const { return count_; }

  /// Epoch t = 1..T; DataError naming `what` otherwise.
  const Epoch& at(int t, const char* what) const {
    check(t, what, false);
    return epochs_[static_cast<std::size_t>(t)];
  }
  double time(int t) const {
    check(t, "epoch_time", true);
    return epochs_[static_cast<std::size_t>(t)].time;
  }

  /// x_next = A_t x_previous + (u_t − C_t Θ), column by column.
  void propagate(int t, const Eigen::Ref<const Eigen::MatrixXd>& x_previous, Eigen::Ref<Eigen::MatrixXd> x_next) const {
    const Epoch& e = at(t, "propagate");
    x_next.noalias() = e.transition * x_previous;
    x_next.colwise() += e.offset;
  }
  const Eigen::MatrixXd& process_noise(int t) const { return at(t, "process_noise").noise; }
  int measurement_dimension(int t) const { return static_cast<int>(at(t, "measurement_dimension").y.size()); }
  const Eigen::VectorXd& measurement(int t) const { return at(t, "measurement").y; }
  const Eigen::MatrixXd& measurement_noise(int t) const { return at(t, "measurement_noise").measurement_noise; }
  const Eigen::MatrixXd& transition_matrix(int t) const { return at(t, "transition_matrix").transition; }
  const Eigen::MatrixXd& parameter_matrix(int t) const { return at(t, "parameter_matrix").parameter_matrix; }
  const Eigen::VectorXd& known_input(int t) const { return at(t, "known_input").known_input; }
  void dynamics_jacobian(int t, Eigen::Ref<Eigen::MatrixXd> F) const { F = at(t, "dynamics_jacobian").transition; }

  /// offset_t = u_t − C_t Θ for t = 1..storage().size() − 1, C_t Θ by the same product as
  /// u_t = C_t Θ_ref, so that Θ = Θ_ref gives an offset of exactly 0. Allocates nothing once
  /// the offsets have their size.
  void update_offsets(const Eigen::VectorXd& theta) {
    for (std::size_t k = 1; k < epochs_.size(); ++k) {
      Epoch& e = epochs_[k];
      scratch_.noalias() = e.parameter_matrix * theta;
      e.offset = e.known_input - scratch_;
    }
  }

 private:
  void check(int t, const char* what, bool allow_zero) const {
    if (t < (allow_zero ? 0 : 1) || t > count_) {
      std::ostringstream message;
      message << plugin_ << ": " << what << " requested for epoch " << t << ", valid epochs are " << (allow_zero ? 0 : 1)
              << ".." << count_ << (count_ == 0 ? " (is the model bound?)" : "");
      throw DataError(message.str());
    }
  }

  const char* plugin_;
  std::vector<Epoch> epochs_;
  int count_ = 0;
  Eigen::VectorXd scratch_;  ///< C_t Θ
};

}  // namespace estgraph::navigation
