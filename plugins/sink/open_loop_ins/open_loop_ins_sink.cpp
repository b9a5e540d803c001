#include "open_loop_ins_sink.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

#include "estgraph/error.hpp"
#include "estgraph/gnuplot_figure.hpp"
#include "estgraph/navigation/ins_data_set.hpp"
#include "estgraph/navigation/rotation.hpp"
#include "estgraph/navigation/strapdown_mechanization.hpp"

namespace estgraph::open_loop_ins {

namespace nav = estgraph::navigation;

namespace {

/// Draws the three error panels; returns an empty string or the reason it could not.
std::string draw_figure(const std::filesystem::path& csv, const std::filesystem::path& png) {
  std::ostringstream gp;
  gp << "set datafile separator ','\n"
     << "set termoption noenhanced\n"
     << "set autoscale xfix\n"
     << "set key autotitle columnhead\n"
     << "set multiplot layout 3,1 title 'Open-loop INS error (estimate - truth)'\n"
     << "set grid\nset xlabel 't [s]'\n"
     << "set ylabel 'position [m]'\n"
     << "plot for [c=2:4] '" << csv.filename().string() << "' using 1:c with lines\n"
     << "set ylabel 'velocity [m/s]'\n"
     << "plot for [c=5:7] '" << csv.filename().string() << "' using 1:c with lines\n"
     << "set ylabel 'attitude [rad]'\n"
     << "plot for [c=8:10] '" << csv.filename().string() << "' using 1:c with lines\n"
     << "unset multiplot\n";
  return draw_gnuplot_figure(png, gp.str(), 1000, 900);
}

}  // namespace

std::vector<nav::NavigationError> open_loop_ins_errors(const DataSet& data,
                                                       const OpenLoopInsOptions& options) {
  const nav::ImuSeries imu = nav::ins_data::read_imu(data, options.series);
  const std::vector<nav::NavigationState> truth = nav::ins_data::read_trajectory_table(
      data.require_series(nav::ins_data::kTrajectorySeries),
      "data set '" + data.name + "', series '" + nav::ins_data::kTrajectorySeries + "'");
  if (truth.size() != imu.time.size())
    throw DataError("data set '" + data.name + "': series '" + nav::ins_data::kTrajectorySeries +
                    "' has " + std::to_string(truth.size()) + " rows but '" + options.series + "' has " +
                    std::to_string(imu.time.size()) + "; the open-loop INS compares them row by row");
  const nav::EarthModel& earth = nav::EarthModel::wgs84();

  // Initial state: the truth at t_0 plus the requested error (navigation_error.hpp signs) —
  // not the data set's "initial.*" INS state, which a scenario's gnss: section perturbs.
  nav::NavigationState initial = truth.front();
  const double r_north = earth.meridian_radius(initial.latitude) + initial.height;
  const double r_east = earth.prime_vertical_radius(initial.latitude) + initial.height;
  const double cos_latitude = std::cos(initial.latitude);  // of the truth, as in navigation_error()
  initial.latitude += options.initial_position_error.x() / r_north;
  initial.longitude += options.initial_position_error.y() / (r_east * cos_latitude);
  initial.height -= options.initial_position_error.z();
  initial.v_n += options.initial_velocity_error;
  initial.q_b_n = nav::quaternion_from_rotation_vector(options.initial_attitude_error) * initial.q_b_n;

  int every = 1;
  if (options.output_rate_hz > 0.0 && imu.size() > 1) {
    const double imu_rate = (imu.size() - 1) / (imu.time.back() - imu.time.front());
    every = std::max(1, static_cast<int>(std::lround(imu_rate / options.output_rate_hz)));
  }
  std::vector<nav::NavigationError> errors;
  const int last = imu.size() - 1;
  const nav::StrapdownMechanization ins(earth);
  ins.run(imu, initial, [&](int k, const nav::NominalSample& sample) {
    if (k % every != 0 && k != last) return;
    const nav::NavigationState& t = truth[static_cast<size_t>(k)];
    if (std::abs(t.time - sample.state.time) > 1e-6) {
      std::ostringstream m;
      m.precision(12);
      m << "data set '" << data.name << "': truth row " << k << " is at t = " << t.time
        << " s but IMU row " << k << " at t = " << sample.state.time << " s";
      throw DataError(m.str());
    }
    errors.push_back(nav::navigation_error(sample.state, t, earth));
  });
  return errors;
}

void write_error_csv(const std::filesystem::path& file, const std::vector<nav::NavigationError>& errors) {
  std::ofstream out(file);
  if (!out) throw Error("sink.open_loop_ins: cannot write " + file.string());
  out << "t[s],dp_n[m],dp_e[m],dp_d[m],dv_n[m/s],dv_e[m/s],dv_d[m/s],dpsi_n[rad],dpsi_e[rad],"
         "dpsi_d[rad],dlat[rad],dlon[rad],dh[m]\n";
  out.precision(12);
  for (const auto& e : errors) {
    out << e.time;
    for (const Eigen::Vector3d* v : {&e.position_ned, &e.velocity_ned, &e.attitude, &e.geodetic})
      out << ',' << v->x() << ',' << v->y() << ',' << v->z();
    out << '\n';
  }
  if (!out) throw Error("sink.open_loop_ins: writing " + file.string() + " failed");
}

PluginManifest OpenLoopInsSink::manifest() {
  PluginManifest m;
  m.name = "sink.open_loop_ins";
  m.kind = PluginKind::Sink;
  m.version = "1.0.0";
  m.description = "Open-loop strapdown INS on the data set's IMU: error against truth (CSV, figure)";
  m.parameters.string("series", "imu", "IMU series to mechanize ('imu' measured, 'imu.true' error-free)")
      .vector("initial_position_error", Eigen::Vector3d::Zero(), "m", "Initial position error, NED")
      .vector("initial_velocity_error", Eigen::Vector3d::Zero(), "m/s", "Initial velocity error, NED")
      .vector("initial_attitude_error", Eigen::Vector3d::Zero(), "rad",
              "Initial attitude error delta-psi (NED rotation vector, estimate = Exp(dpsi) truth)")
      .real("output_rate_hz", 10.0, "Hz", "Rate of the CSV rows (0: every IMU row)", 0.0)
      .boolean("figure", true, "Draw open_loop_ins_error.png with gnuplot when it is on PATH");
  return m;
}

OpenLoopInsSink::OpenLoopInsSink(const Parameters& params) {
  options_.series = params.string("series");
  auto vector3 = [&](const std::string& name) {
    const Eigen::VectorXd v = params.vector(name);
    if (v.size() != 3) params.fail(name, "must be a list of 3 numbers (NED)");
    return Eigen::Vector3d(v);
  };
  options_.initial_position_error = vector3("initial_position_error");
  options_.initial_velocity_error = vector3("initial_velocity_error");
  options_.initial_attitude_error = vector3("initial_attitude_error");
  options_.output_rate_hz = params.real("output_rate_hz");
  if (!(options_.output_rate_hz >= 0.0)) params.fail("output_rate_hz", "must be >= 0");
  figure_ = params.boolean("figure");
}

void OpenLoopInsSink::consume(const std::vector<ChainResult>& inputs, const RunContext& context,
                              Metrics& metrics) {
  if (inputs.empty()) throw ConfigError("sink.open_loop_ins needs an upstream node with a data set");
  for (const ChainResult& input : inputs) {
    if (input.data == nullptr)
      throw ConfigError("sink.open_loop_ins: upstream node '" + input.node + "' provides no data set");
    const std::vector<nav::NavigationError> errors = open_loop_ins_errors(*input.data, options_);
    const std::string stem = inputs.size() == 1 ? "open_loop_ins_error" : "open_loop_ins_error_" + input.node;
    const std::string prefix = inputs.size() == 1 ? "" : input.node + ".";
    std::filesystem::create_directories(context.output_directory);
    const std::filesystem::path csv = context.output_directory / (stem + ".csv");
    write_error_csv(csv, errors);
    const nav::NavigationError& final = errors.back();
    double max_horizontal = 0.0;
    for (const auto& e : errors) max_horizontal = std::max(max_horizontal, e.horizontal());
    metrics[prefix + "final_horizontal_error_m"] = final.horizontal();
    metrics[prefix + "final_vertical_error_m"] = final.vertical();
    metrics[prefix + "final_velocity_error_m_s"] = final.velocity_ned.norm();
    metrics[prefix + "final_attitude_error_rad"] = final.attitude.norm();
    metrics[prefix + "max_horizontal_error_m"] = max_horizontal;
    if (figure_) {
      const std::string problem = draw_figure(csv, context.output_directory / (stem + ".png"));
      if (!problem.empty()) context.warning(problem);
    }
  }
}

}  // namespace estgraph::open_loop_ins
