#pragma once
// Shared helpers of the navigation tests: the reference scenario, a simulated INS run, and
// error statistics along a whole trajectory.
#include <string>
#include <vector>

#include "estgraph/navigation/imu_sample.hpp"
#include "estgraph/navigation/navigation_error.hpp"
#include "estgraph/navigation/strapdown_mechanization.hpp"
#include "estgraph/navigation/trajectory_generator.hpp"
#include "scenario_file.hpp"

namespace estgraph::navigation::testing {

/// configs/scenarios/<name>.yaml
std::string scenario_path(const std::string& name);
/// The trajectory of a scenario file.
TrajectoryGenerator make_trajectory(const ins_gnss_simulator::Scenario& scenario);

/// Largest errors along a run and the error at its end.
struct ErrorSummary {
  NavigationError final;
  double max_horizontal = 0.0, max_vertical = 0.0, max_attitude = 0.0, max_velocity = 0.0;
};
/// Mechanizes `imu` from the truth at its first time and compares with the truth at every row.
ErrorSummary mechanize_against_truth(const Trajectory& trajectory, const ImuSeries& imu);

}  // namespace estgraph::navigation::testing
