#include "navigation_test_support.hpp"

#include <algorithm>

namespace estgraph::navigation::testing {

std::string scenario_path(const std::string& name) {
  return std::string(ESTGRAPH_CONFIG_DIR) + "/scenarios/" + name + ".yaml";
}

TrajectoryGenerator make_trajectory(const ins_gnss_simulator::Scenario& scenario) {
  return TrajectoryGenerator(scenario.start, scenario.segments, EarthModel::wgs84(),
                             scenario.trajectory_step);
}

ErrorSummary mechanize_against_truth(const Trajectory& trajectory, const ImuSeries& imu) {
  const StrapdownMechanization ins;
  ErrorSummary summary;
  ins.run(imu, trajectory.state(imu.time.front()), [&](int, const NominalSample& sample) {
    const NavigationError e = navigation_error(sample.state, trajectory.state(sample.state.time));
    summary.max_horizontal = std::max(summary.max_horizontal, e.horizontal());
    summary.max_vertical = std::max(summary.max_vertical, e.vertical());
    summary.max_attitude = std::max(summary.max_attitude, e.attitude.norm());
    summary.max_velocity = std::max(summary.max_velocity, e.velocity_ned.norm());
    summary.final = e;
  });
  return summary;
}

}  // namespace estgraph::navigation::testing
