// Trajectories from recorded samples (issue 11, "Trajectory from a file"):
//   - the natural quintic spline: exact for quadratics, C⁴ at the knots, natural ends;
//   - takeoff-510 sampled at 10 Hz (position + attitude), written to a file and read back,
//     gives IMU outputs within 1e-3 m/s² and 1e-5 rad/s of the analytic ones away from the
//     analytic trajectory's joints, and a strapdown run on them returns the path within 1 m
//     after 510 s;
//   - without attitude columns the attitude follows the track (heading held at rest);
//   - every malformed-file class gives one error naming file:line.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "estgraph/error.hpp"
#include "estgraph/navigation/imu_simulator.hpp"
#include "estgraph/navigation/natural_quintic_spline.hpp"
#include "estgraph/navigation/sampled_trajectory.hpp"
#include "estgraph/navigation/trajectory_text_file.hpp"
#include "estgraph/navigation/ins_data_set.hpp"
#include "ins_gnss_simulator_source.hpp"
#include "navigation_test_support.hpp"
#include "scenario_file.hpp"
#include "../support/test_folder.hpp"

namespace estgraph::navigation {
namespace {

constexpr double kDegree = M_PI / 180.0;

std::filesystem::path temporary(const std::string& name) {
  const auto dir = estgraph::testing::test_folder("estgraph_sampled_trajectory_tests");
  return dir / name;
}

std::string write_file(const std::string& name, const std::string& text) {
  const auto path = temporary(name);
  std::ofstream(path) << text;
  return path.string();
}

const TrajectoryGenerator& takeoff() {
  static const ins_gnss_simulator::Scenario scenario =
      ins_gnss_simulator::read_scenario(testing::scenario_path("takeoff-510"));
  static const TrajectoryGenerator trajectory = testing::make_trajectory(scenario);
  return trajectory;
}

/// The analytic trajectory sampled every `interval` seconds up to `end`, as a CSV file with
/// 17 significant digits (positions to ~1e-9 m).
std::string write_samples(const TrajectoryGenerator& trajectory, double interval, double end, bool attitude,
                          const std::string& name) {
  const auto path = temporary(name);
  std::FILE* f = std::fopen(path.string().c_str(), "w");
  std::fprintf(f, attitude ? "t,lat,lon,h,roll,pitch,yaw\n" : "t,lat,lon,h\n");
  const long n = std::lround((end - trajectory.start_time()) / interval);
  for (long k = 0; k <= n; ++k) {
    const TrajectoryPoint p = trajectory.at(trajectory.start_time() + static_cast<double>(k) * interval);
    const NavigationState& s = p.state;
    std::fprintf(f, "%.10g,%.17g,%.17g,%.17g", s.time, s.latitude / kDegree, s.longitude / kDegree, s.height);
    if (attitude) std::fprintf(f, ",%.17g,%.17g,%.17g", p.euler(0) / kDegree, p.euler(1) / kDegree, p.euler(2) / kDegree);
    std::fprintf(f, "\n");
  }
  std::fclose(f);
  return path.string();
}

TrajectoryTextFormat format_of(std::initializer_list<const char*> columns) {
  TrajectoryTextFormat format;
  for (const char* c : columns) format.columns.push_back(parse_trajectory_column(c));
  format.header_lines = 1;
  return format;
}

/// Distance of t to the nearest breakpoint of the analytic trajectory.
double distance_to_joint(const TrajectoryGenerator& trajectory, double t) {
  double d = std::numeric_limits<double>::infinity();
  for (double b : trajectory.breakpoints()) d = std::min(d, std::abs(t - b));
  return d;
}

// ---- the spline ----

TEST(NaturalQuinticSpline, ReproducesQuadraticsExactly) {
  const std::vector<double> knots = {0.0, 0.3, 1.0, 1.2, 2.0, 3.5};  // uneven on purpose
  Eigen::MatrixXd values(6, 2);
  for (int i = 0; i < 6; ++i) {
    const double t = knots[static_cast<size_t>(i)];
    values.row(i) << 2.0 - 3.0 * t + 0.5 * t * t, 7.0;
  }
  const NaturalQuinticSpline spline(knots, values);
  for (double t = 0.0; t <= 3.5; t += 0.07) {
    const Eigen::MatrixXd e = spline.evaluate(t, 4);
    EXPECT_NEAR(e(0, 0), 2.0 - 3.0 * t + 0.5 * t * t, 1e-12);
    EXPECT_NEAR(e(1, 0), -3.0 + t, 1e-11);
    EXPECT_NEAR(e(2, 0), 1.0, 1e-10);
    EXPECT_NEAR(e(3, 0), 0.0, 1e-9);
    EXPECT_NEAR(e(0, 1), 7.0, 1e-12);
    EXPECT_NEAR(e(1, 1), 0.0, 1e-12);
  }
}

TEST(NaturalQuinticSpline, InterpolatesIsC4AtTheKnotsAndNaturalAtTheEnds) {
  std::vector<double> knots;
  Eigen::MatrixXd values(12, 1);
  for (int i = 0; i < 12; ++i) {
    knots.push_back(0.5 * i + 0.1 * std::sin(i));
    values(i, 0) = std::cos(knots.back());
  }
  const NaturalQuinticSpline spline(knots, values);
  const double eps = 1e-7;
  for (int i = 0; i < 12; ++i) {
    const double t = knots[static_cast<size_t>(i)];
    EXPECT_NEAR(spline.evaluate(t, 0)(0, 0), values(i, 0), 1e-14);
    if (i == 0 || i == 11) {
      const Eigen::MatrixXd e = spline.evaluate(t, 4);
      EXPECT_NEAR(e(3, 0), 0.0, 1e-9) << "knot " << i;
      EXPECT_NEAR(e(4, 0), 0.0, 1e-9) << "knot " << i;
      continue;
    }
    const Eigen::MatrixXd left = spline.evaluate(t - eps, 4), right = spline.evaluate(t + eps, 4);
    for (int k = 1; k <= 4; ++k) EXPECT_NEAR(left(k, 0), right(k, 0), 1e-5) << "knot " << i << " derivative " << k;
  }
  // Away from the ends a smooth function is followed closely (interval 0.5, error ~ h⁶ f⁽⁶⁾).
  EXPECT_NEAR(spline.evaluate(2.77, 0)(0, 0), std::cos(2.77), 1e-4);
}

TEST(NaturalQuinticSpline, RejectsTooFewOrUnorderedKnots) {
  EXPECT_THROW(NaturalQuinticSpline({0.0, 1.0}, Eigen::MatrixXd::Zero(2, 1)), ConfigError);
  EXPECT_THROW(NaturalQuinticSpline({0.0, 1.0, 1.0}, Eigen::MatrixXd::Zero(3, 1)), ConfigError);
}

// ---- takeoff-510 from its own samples ----

struct Reproduction {
  double max_f = 0.0, max_w = 0.0;          // away from joints
  double max_f_all = 0.0, max_w_all = 0.0;  // everywhere
  double worst_f_time = 0.0, worst_w_time = 0.0;
  int compared = 0, excluded = 0;
  testing::ErrorSummary strapdown;
  double seconds_spline = 0.0, seconds_imu = 0.0, seconds_strapdown = 0.0;
};

// Joint exclusion window, s: the analytic motion is only C⁴ at its segment joints and ramp ends
// (degree-9 smoothstep pulses start and stop there), so its 5th and higher derivatives jump, which
// no C⁴ spline through samples reproduces; the spline's error, concentrated at the joint, decays
// by ~0.43 per knot away from it, i.e. below 1e-3 m/s² within 1 s at 10 Hz.
constexpr double kJointWindow = 1.0;

Reproduction reproduce(double interval, double end, const std::string& name) {
  const TrajectoryGenerator& analytic = takeoff();
  const std::string file = write_samples(analytic, interval, end, true, name);
  Reproduction r;
  auto clock = std::chrono::steady_clock::now();
  auto lap = [&] {
    const auto now = std::chrono::steady_clock::now();
    const double s = std::chrono::duration<double>(now - clock).count();
    clock = now;
    return s;
  };
  const SampledTrajectory sampled(
      read_trajectory_text_file(file, format_of({"t", "lat_deg", "lon_deg", "h", "roll_deg", "pitch_deg", "yaw_deg"})),
      {file});
  r.seconds_spline = lap();
  EXPECT_TRUE(sampled.attitude_given());
  EXPECT_DOUBLE_EQ(sampled.end_time(), end);
  const ImuSimulator from_samples(sampled), exact(analytic);
  const ImuSeries imu = from_samples.simulate(100.0, ImuInputKind::Rates);
  r.seconds_imu = lap();
  for (std::size_t k = 0; k < imu.time.size(); ++k) {
    const double t = imu.time[k];
    const ImuRates truth = exact.rates(t);
    const double df = (imu.accelerometer[k] - truth.f_b).norm();
    const double dw = (imu.gyro[k] - truth.w_ib_b).norm();
    r.max_f_all = std::max(r.max_f_all, df);
    r.max_w_all = std::max(r.max_w_all, dw);
    if (distance_to_joint(analytic, t) < kJointWindow) {
      ++r.excluded;
      continue;
    }
    ++r.compared;
    if (df > r.max_f) r.max_f = df, r.worst_f_time = t;
    if (dw > r.max_w) r.max_w = dw, r.worst_w_time = t;
  }
  lap();
  r.strapdown = testing::mechanize_against_truth(analytic, imu);
  r.seconds_strapdown = lap();
  std::printf("takeoff-510 from samples every %.2f s to t = %.0f s: %d IMU rows compared, %d within %.1f s of a joint "
              "excluded\n  away from joints: max |df| = %.3e m/s^2 (t = %.2f s), max |dw| = %.3e rad/s (t = %.2f s)\n"
              "  everywhere:       max |df| = %.3e m/s^2, max |dw| = %.3e rad/s\n"
              "  strapdown on them, final error: horizontal %.3e m, vertical %.3e m, velocity %.3e m/s, attitude "
              "%.3e rad (max horizontal %.3e m)\n  timings: read + spline %.3f s, IMU 100 Hz %.3f s, strapdown %.3f s\n",
              interval, end, r.compared, r.excluded, kJointWindow, r.max_f, r.worst_f_time, r.max_w, r.worst_w_time, r.max_f_all,
              r.max_w_all, r.strapdown.final.horizontal(), r.strapdown.final.vertical(),
              r.strapdown.final.velocity_ned.norm(), r.strapdown.final.attitude.norm(), r.strapdown.max_horizontal,
              r.seconds_spline, r.seconds_imu, r.seconds_strapdown);
  return r;
}

TEST(SampledTrajectory, ReproducesTakeoff510FromItsOwn10HzSamples) {
  const Reproduction r = reproduce(0.1, 510.0, "takeoff-510-10hz.csv");
  EXPECT_EQ(r.compared + r.excluded, 51001);
  EXPECT_GT(r.compared, 40000);
  EXPECT_LT(r.max_f, 1e-3);
  EXPECT_LT(r.max_w, 1e-5);
  // The analytic joints are C⁴ (degree-9 smoothstep), so even there the spline stays close.
  EXPECT_LT(r.max_f_all, 1e-3);
  EXPECT_LT(r.max_w_all, 1e-5);
  EXPECT_LT(r.strapdown.final.horizontal(), 1.0);
  EXPECT_LT(r.strapdown.final.vertical(), 1.0);
}

// The same at 1 Hz, for the documentation's table of how coarse samples may be: the errors grow
// roughly as h⁴ (the spline's order for the second derivative) until the joints dominate.
TEST(SampledTrajectory, Takeoff510From1HzSamplesIsStillClose) {
  const Reproduction r = reproduce(1.0, 510.0, "takeoff-510-1hz.csv");
  EXPECT_LT(r.max_f, 0.1);   // measured 4.3e-2 m/s² (at the rotation, a 4 s segment)
  EXPECT_LT(r.max_w, 0.02);  // measured 6.6e-3 rad/s
  // The IMU is that of the spline's motion, which passes through every sample: the strapdown
  // run still follows the samples.
  EXPECT_LT(r.strapdown.final.horizontal(), 1.0);
}

// ---- attitude from the track ----

TEST(SampledTrajectory, WithoutAttitudeFollowsTheTrackAndHoldsTheHeadingAtRest) {
  // A ground vehicle: at rest, drives off heading 60°, turns right by 90° (no bank), drives on.
  TrajectoryStart start;
  start.latitude = 48.0 * kDegree;
  start.longitude = 11.0 * kDegree;
  start.height = 500.0;
  start.heading = 60.0 * kDegree;
  std::vector<TrajectorySegment> segments(4);
  segments[0].type = SegmentType::Hold;
  segments[0].duration = 10.0;
  segments[1].type = SegmentType::Accelerate;
  segments[1].duration = 10.0;
  segments[1].to_speed = 15.0;
  segments[2].type = SegmentType::Turn;
  segments[2].duration = 20.0;
  segments[2].heading_change = 90.0 * kDegree;
  segments[2].bank = BankMode::None;
  segments[3].type = SegmentType::ConstantVelocity;
  segments[3].duration = 20.0;
  const TrajectoryGenerator analytic(start, segments);
  const std::string file = write_samples(analytic, 0.2, 60.0, false, "drive-positions.csv");
  const SampledTrajectory sampled(read_trajectory_text_file(file, format_of({"t", "lat_deg", "lon_deg", "h"})), {file});
  EXPECT_FALSE(sampled.attitude_given());
  double worst_yaw = 0.0, worst_rest_yaw = 0.0, worst_pitch = 0.0, worst_roll = 0.0;
  for (double t = 0.0; t <= 60.0; t += 0.05) {
    const TrajectoryPoint a = analytic.at(t), s = sampled.at(t);
    const double yaw_error = std::abs(std::remainder(s.euler(2) - a.euler(2), 2.0 * M_PI));
    if (t > 11.0) worst_yaw = std::max(worst_yaw, yaw_error);  // moving faster than 0.5 m/s
    if (t < 10.0) worst_rest_yaw = std::max(worst_rest_yaw, std::abs(s.euler(2) - 60.0 * kDegree));  // held
    worst_pitch = std::max(worst_pitch, std::abs(s.euler(1)));
    worst_roll = std::max(worst_roll, std::abs(s.euler(0)));
  }
  std::printf("attitude from the track (5 Hz positions): max yaw error %.2e rad while moving, %.2e rad at rest, |pitch| <= %.1e, |roll| <= %.1e\n",
              worst_yaw, worst_rest_yaw, worst_pitch, worst_roll);
  EXPECT_LT(worst_rest_yaw, 1e-6);  // the heading of the first sample faster than 0.5 m/s
  EXPECT_LT(worst_yaw, 1e-4);
  EXPECT_LT(worst_pitch, 1e-4);  // level ground
  EXPECT_EQ(worst_roll, 0.0);
  // At rest the IMU measures gravity and Earth rate only.
  const ImuRates r = ImuSimulator(sampled).rates(5.0), truth = ImuSimulator(analytic).rates(5.0);
  EXPECT_LT((r.f_b - truth.f_b).norm(), 1e-9);
  EXPECT_LT((r.w_ib_b - truth.w_ib_b).norm(), 1e-12);
}

TEST(SampledTrajectory, CrossesTheAntimeridianWithAContinuousLongitude) {
  std::vector<TrajectorySample> samples;
  for (int k = 0; k <= 20; ++k) {
    TrajectorySample s;
    s.time = k;
    s.latitude = -17.0 * kDegree;
    s.longitude = std::remainder((179.99 + 0.001 * k) * kDegree, 2.0 * M_PI);  // wraps at k = 10
    s.height = 10.0;
    samples.push_back(s);
  }
  const SampledTrajectory sampled(samples);
  const double before = sampled.state(9.5).longitude, after = sampled.state(10.5).longitude;
  EXPECT_NEAR(after - before, 0.001 * kDegree, 1e-12);
  EXPECT_NEAR(sampled.state(15.0).longitude, 180.005 * kDegree, 1e-12);
}

// ---- bad input ----

std::string error_of(const std::string& text, TrajectoryTextFormat format, const std::string& name = "bad.csv") {
  const std::string path = write_file(name, text);
  try {
    const SampledTrajectory t(read_trajectory_text_file(path, format), {path});
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

const std::string kHeader = "t,lat,lon,h\n";
const std::string kRows = "0,45,7,100\n0.1,45.00001,7,100\n0.2,45.00002,7,100\n";

TEST(TrajectoryTextFile, EveryBadInputGivesOneErrorNamingFileAndLine) {
  const TrajectoryTextFormat format = format_of({"t", "lat_deg", "lon_deg", "h"});
  const std::string dir = temporary("").string();
  EXPECT_EQ(error_of(kHeader + kRows, format), "no error");
  EXPECT_EQ(error_of(kHeader + "0,45,7,100\n0.1,45.00001,7\n0.2,45.00002,7,100\n", format),
            dir + "bad.csv:3: malformed trajectory row: 3 fields, the columns declare 4");
  EXPECT_EQ(error_of(kHeader + "0,45,7,100\n0.1,45.0x,7,100\n0.2,45.00002,7,100\n", format),
            dir + "bad.csv:3: malformed trajectory row: field 2 ('lat') is not a number: '45.0x'");
  EXPECT_EQ(error_of(kHeader + "0,45,7,100\n0.1,45.00001,7,\n", format),
            dir + "bad.csv:3: malformed trajectory row: field 4 ('h') is not a number: ''");
  EXPECT_EQ(error_of(kHeader + kRows + "0.15,45.00003,7,100\n", format),
            dir + "bad.csv:5: trajectory time goes backwards: t = 0.15 s after 0.2 s (" + dir + "bad.csv:4)");
  EXPECT_EQ(error_of(kHeader + kRows + "0.2,45.00003,7,100\n", format),
            dir + "bad.csv:5: duplicate trajectory time stamp t = 0.2 s (also at " + dir + "bad.csv:4)");
  EXPECT_EQ(error_of(kHeader + "0,45,7,100\n# a comment\n\n0.1,45.00001,7,100\n", format),
            dir + "bad.csv: only 2 trajectory samples; a trajectory from samples needs at least 3 (the natural "
                  "quintic spline through them)");
  EXPECT_EQ(error_of(kHeader + "0,95,7,100\n0.1,45.00001,7,100\n0.2,45.00002,7,100\n", format),
            dir + "bad.csv:2: latitude 95 deg is outside (-89.5, 89.5) deg");
  const TrajectoryTextFormat with_attitude = format_of({"t", "lat_deg", "lon_deg", "h", "roll_deg", "pitch_deg", "yaw_deg"});
  EXPECT_EQ(error_of("t,lat,lon,h,r,p,y\n0,45,7,100,0,0,0\n0.1,45.00001,7,100,0,88,0\n0.2,45.00002,7,100,0,0,0\n",
                     with_attitude),
            dir + "bad.csv:3: pitch 88 deg is beyond +-85 deg (Euler-angle interpolation is singular at +-90 deg)");
  try {
    read_trajectory_text_file(dir + "missing.csv", format);
    ADD_FAILURE() << "no error";
  } catch (const DataError& e) {
    EXPECT_EQ(std::string(e.what()), dir + "missing.csv: cannot open the trajectory file (does the file exist?)");
  }
}

TEST(TrajectoryTextFile, ColumnsAreDeclaredWithTheirUnits) {
  EXPECT_EQ(parse_trajectory_column("lat_rad").factor, 1.0);
  EXPECT_EQ(parse_trajectory_column("yaw_deg").factor, kDegree);
  try {
    parse_trajectory_column("lat");
    ADD_FAILURE() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()),
              "trajectory column 'lat' is not one of: t, lat_deg, lat_rad, lon_deg, lon_rad, h, roll_deg, roll_rad, "
              "pitch_deg, pitch_rad, yaw_deg, yaw_rad, - (ignored)");
  }
  auto validation = [](std::initializer_list<const char*> columns) -> std::string {
    try {
      format_of(columns).validate();
    } catch (const ConfigError& e) {
      return e.what();
    }
    return "valid";
  };
  EXPECT_EQ(validation({"t", "lat_deg", "lon_deg", "h", "-"}), "valid");
  EXPECT_EQ(validation({"t", "lat_deg", "h"}),
            "the trajectory columns must name 'lon_deg' or 'lon_rad' exactly once, they do 0 times");
  EXPECT_EQ(validation({"t", "t", "lat_deg", "lon_deg", "h"}),
            "the trajectory columns must name 't' exactly once, they do 2 times");
  EXPECT_EQ(validation({"t", "lat_deg", "lon_deg", "h", "yaw_deg"}),
            "the trajectory columns must name roll, pitch and yaw once each, or none of them");
  // Radians, blank-separated, scaled time.
  TrajectoryTextFormat format = format_of({"-", "t", "lat_rad", "lon_rad", "h"});
  format.delimiter = ' ';
  format.header_lines = 0;
  format.time_scale = 1e-3;
  format.time_offset = 100.0;
  const std::vector<TrajectorySample> samples =
      parse_trajectory_text("x  0 0.7 0.1  5\nx 100   0.7 0.1 5\n", "inline", format);
  ASSERT_EQ(samples.size(), 2u);
  EXPECT_DOUBLE_EQ(samples[1].time, 100.1);
  EXPECT_DOUBLE_EQ(samples[1].latitude, 0.7);
  EXPECT_EQ(samples[1].where, "inline:2");
}

// ---- the scenario file and source.ins_gnss_simulator ----

using ins_gnss_simulator::InsGnssSimulatorSource;
using ins_gnss_simulator::read_scenario;

Parameters simulator_parameters(const std::string& scenario) {
  std::map<std::string, Value> values;
  const PluginManifest manifest = InsGnssSimulatorSource::manifest();  // outlives the loop
  for (const ParameterSpec& spec : manifest.parameters.specs())
    values[spec.name] = spec.default_value.value_or(Value());
  values["scenario"] = Value::string(scenario);
  return Parameters("data", values);
}

TEST(RecordedPathScenario, SimulatesTheImuAlongTheRecordedDrive) {
  const ins_gnss_simulator::Scenario s = read_scenario(testing::scenario_path("recorded-drive"));
  ASSERT_TRUE(s.recorded_trajectory);
  EXPECT_TRUE(s.segments.empty());
  EXPECT_FALSE(s.recorded_trajectory->attitude_given());
  EXPECT_EQ(s.recorded_trajectory->sample_count(), 601u);
  EXPECT_DOUBLE_EQ(s.duration, 120.0);
  EXPECT_NEAR(s.start.latitude, 43.5651 * kDegree, 1e-12);
  EXPECT_NEAR(s.start.heading, 35.0 * kDegree, 1e-3);  // the track heading, held while at rest

  InsGnssSimulatorSource source(simulator_parameters(testing::scenario_path("recorded-drive")));
  RunContext context;
  context.seed = 1;
  const DataSetPtr data = source.generate(context);
  EXPECT_EQ(data->series.at(ins_data::kImuSeries).rows(), 12001);
  EXPECT_EQ(data->series.at(ins_data::kTrajectorySeries).rows(), 12001);
  EXPECT_EQ(data->epochs.size(), 120u);
  EXPECT_EQ(data->attributes.count("trajectory.segment_end_times"), 0u);  // no segments: fixed windows
  // The error-free IMU mechanized from the first sample returns the recorded path.
  const ImuSeries truth = ImuSimulator(*s.recorded_trajectory).simulate(100.0, ImuInputKind::Rates);
  const testing::ErrorSummary e = testing::mechanize_against_truth(*s.recorded_trajectory, truth);
  std::printf("recorded-drive, error-free IMU mechanized: final horizontal %.2e m, vertical %.2e m\n",
              e.final.horizontal(), e.final.vertical());
  EXPECT_LT(e.max_horizontal, 1e-3);
  EXPECT_LT(e.max_vertical, 1e-3);
}

TEST(RecordedPathScenario, AnEditedTrajectoryFileIsNotServedFromTheCache) {
  const std::string scenario = write_file("cached.yaml",
                                          "scenario: 1\ntrajectory:\n  file: cached.csv\n  columns: [t, lat_deg, lon_deg, h]\n"
                                          "imu: { rate_hz: 10 }\n");
  RunContext context;
  write_file("cached.csv", "0,45,7,100\n1,45.0001,7,100\n2,45.0002,7,100\n");
  const std::size_t before = InsGnssSimulatorSource::truths_built();
  const Table first = InsGnssSimulatorSource(simulator_parameters(scenario)).generate(context)->series.at(ins_data::kTrajectorySeries);
  write_file("cached.csv", "0,45,7,100\n1,45.0001,7,100\n2,45.0003,7,100\n");  // same size, other path
  const Table second = InsGnssSimulatorSource(simulator_parameters(scenario)).generate(context)->series.at(ins_data::kTrajectorySeries);
  EXPECT_EQ(InsGnssSimulatorSource::truths_built(), before + 2);
  EXPECT_NE(first.data, second.data);
}

std::string scenario_error(const std::string& trajectory, const std::string& csv = "",
                           const std::string& extra = "") {
  if (!csv.empty()) write_file("path.csv", csv);
  const std::string path = write_file("scenario.yaml", "scenario: 1\n" + extra + "trajectory:\n" + trajectory +
                                                           "imu: { rate_hz: 10 }\n");
  try {
    read_scenario(path);
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

TEST(RecordedPathScenario, BadTrajectorySectionsNameTheFileAndLine) {
  const std::string dir = temporary("").string();
  const std::string csv = "t,lat,lon,h\n0,45,7,100\n1,45.0001,7,100\n2,45.0002,7,100\n";
  const std::string good = "  file: path.csv\n  columns: [t, lat_deg, lon_deg, h]\n  header_lines: 1\n";
  EXPECT_EQ(scenario_error(good, csv), "no error");
  EXPECT_EQ(scenario_error(good, csv, "duration: 3\n"),
            dir + "scenario.yaml:2:11: duration 3 s is longer than the recorded path in " + dir + "path.csv (2 s)");
  EXPECT_EQ(scenario_error(good + "  segments: []\n", csv),
            dir + "scenario.yaml:6:3: unknown key 'segments' in trajectory (from a file; 'start' and 'segments' "
                  "describe an analytic trajectory instead) (allowed: columns, comment, delimiter, file, header_lines, "
                  "minimum_track_speed, time_offset, time_scale)");
  EXPECT_EQ(scenario_error("  file: path.csv\n  columns: [t, lat, lon_deg, h]\n", csv),
            dir + "scenario.yaml:4:16: trajectory column 'lat' is not one of: t, lat_deg, lat_rad, lon_deg, lon_rad, h, "
                  "roll_deg, roll_rad, pitch_deg, pitch_rad, yaw_deg, yaw_rad, - (ignored)");
  EXPECT_EQ(scenario_error("  file: path.csv\n", csv), dir + "scenario.yaml:3:3: trajectory needs the key 'columns'");
  EXPECT_EQ(scenario_error(good, "t,lat,lon,h\n0,45,7,100\n1,45.0001,7,100\n1,45.0002,7,100\n"),
            dir + "path.csv:4: duplicate trajectory time stamp t = 1 s (also at " + dir + "path.csv:3)");
  EXPECT_EQ(scenario_error("  file: nowhere.csv\n  columns: [t, lat_deg, lon_deg, h]\n"),
            dir + "nowhere.csv: cannot open the trajectory file (does the file exist?)");
  // Without `file`, the analytic keys are expected, and the message says how to give a file.
  EXPECT_EQ(scenario_error("  columns: [t]\n", csv, "duration: 2\n"),
            dir + "scenario.yaml:4:3: unknown key 'columns' in trajectory (or give 'file' and 'columns' for a recorded "
                  "path) (allowed: segments, start, step)");
}

}  // namespace
}  // namespace estgraph::navigation
