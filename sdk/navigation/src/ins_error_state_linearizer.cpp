#include "estgraph/navigation/ins_error_state_linearizer.hpp"

#include "estgraph/navigation/earth_model.hpp"
#include "estgraph/navigation/ins_data_set.hpp"
#include "estgraph/navigation/strapdown_mechanization.hpp"
#include "estgraph/phase_timer.hpp"

namespace estgraph::navigation {

namespace {
// Work buffers of compute(), per thread: ≈ 15 MB on takeoff-510 that a new model instance (one
// per run and learner) would otherwise allocate and page in again.
struct LinearizationWorkspace {
  ImuSeries corrected_imu;              // measured IMU − Θ_ref
  std::vector<NominalSample> nominal;  // its strapdown solution, every IMU row
  InsErrorModelDiscretizer discretizer;
};
LinearizationWorkspace& workspace() {
  thread_local LinearizationWorkspace w;
  return w;
}
}  // namespace

void InsErrorStateLinearizer::read(const DataSet& data, std::vector<double> times, const ImuWhiteNoise& noise,
                                   std::string what) {
  measured_ = ins_data::read_imu(data);
  initial_ = ins_data::read_initial_state(data);
  times_ = std::move(times);
  noise_ = noise;
  what_ = std::move(what);
}

std::shared_ptr<const InsLinearization> InsErrorStateLinearizer::linearize(const DataSetPtr& data,
                                                                           const Eigen::VectorXd& theta_reference) const {
  return InsLinearizationCache::instance().find_or_compute(
      data, noise_, theta_reference, [&](InsLinearization& out) { compute(theta_reference, out); });
}

void InsErrorStateLinearizer::compute(const Eigen::VectorXd& theta_reference, InsLinearization& linearization) const {
  LinearizationWorkspace& w = workspace();
  PhaseTimer mechanisation_phase("mechanisation");  // run profile (phase_timer.hpp)
  // The measured IMU minus Θ_ref (rates: b per sample; increments: b Δt per interval, row 0
  // stays zero).
  const Eigen::Vector3d b_a = theta_reference.head<3>();
  const Eigen::Vector3d b_g = theta_reference.tail<3>();
  const ImuSeries& measured = measured_;
  ImuSeries& imu = w.corrected_imu;
  const std::size_t rows = measured.time.size();
  imu.kind = measured.kind;
  imu.time = measured.time;
  imu.accelerometer.resize(rows);
  imu.gyro.resize(rows);
  if (measured.kind == ImuInputKind::Rates) {
    for (std::size_t i = 0; i < rows; ++i) {
      imu.accelerometer[i] = measured.accelerometer[i] - b_a;
      imu.gyro[i] = measured.gyro[i] - b_g;
    }
  } else {
    imu.accelerometer[0] = measured.accelerometer[0];
    imu.gyro[0] = measured.gyro[0];
    for (std::size_t i = 1; i < rows; ++i) {
      const double dt = measured.time[i] - measured.time[i - 1];
      imu.accelerometer[i] = measured.accelerometer[i] - b_a * dt;
      imu.gyro[i] = measured.gyro[i] - b_g * dt;
    }
  }
  const StrapdownMechanization mechanization;
  mechanization.run(imu, initial_, w.nominal);
  mechanisation_phase.stop();

  const PhaseTimer discretisation_phase("discretisation");
  w.discretizer.run(w.nominal, times_, noise_, linearization.intervals);
  const std::size_t T = times_.size() - 1;
  linearization.ins_at_epochs.resize(T + 1);
  std::size_t cursor = 0;
  auto nominal_state = [](const NominalSample& s) -> const NavigationState& { return s.state; };
  for (std::size_t k = 0; k <= T; ++k)
    linearization.ins_at_epochs[k] = interpolate_navigation_state(w.nominal, nominal_state, times_[k], cursor, what_);
}

Eigen::Matrix<double, 9, 1> ins_prior_sigma(const NavigationState& p0, const Eigen::Vector3d& position_sigma,
                                            const Eigen::Vector3d& velocity_sigma, const Eigen::Vector3d& attitude_sigma) {
  const EarthModel& earth = EarthModel::wgs84();
  const double r_north = earth.meridian_radius(p0.latitude) + p0.height;
  const double r_east = (earth.prime_vertical_radius(p0.latitude) + p0.height) * std::cos(p0.latitude);
  Eigen::Matrix<double, 9, 1> sigma;
  sigma << velocity_sigma, attitude_sigma, position_sigma.x() / r_north, position_sigma.y() / r_east,
      position_sigma.z();
  return sigma;
}

}  // namespace estgraph::navigation
