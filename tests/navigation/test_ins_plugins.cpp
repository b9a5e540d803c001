// source.ins_gnss_simulator (scenario parsing, data set layout, seeding) and sink.open_loop_ins
// (CSV, metrics, initial errors), with the plugin classes compiled into the test; and the
// example graph configs/examples/open_loop_ins.yaml through the host when it is built.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "estgraph/error.hpp"
#include "estgraph/navigation/ins_data_set.hpp"
#include "estgraph/navigation/rotation.hpp"
#include "ins_gnss_simulator_source.hpp"
#include "navigation_test_support.hpp"
#include "open_loop_ins_sink.hpp"
#include "scenario_file.hpp"

#ifdef ESTGRAPH_HAVE_FRAMEWORK
#include "estgraph/framework/experiment_runner.hpp"
#include "../support/test_folder.hpp"
#endif

namespace estgraph {
namespace {

namespace nav = estgraph::navigation;
using ins_gnss_simulator::InsGnssSimulatorSource;
using ins_gnss_simulator::read_scenario;
using open_loop_ins::OpenLoopInsSink;

/// The parameters the host would pass: schema defaults overridden by `given`.
Parameters make_parameters(const PluginManifest& manifest, std::map<std::string, Value> given) {
  std::map<std::string, Value> values;
  for (const ParameterSpec& spec : manifest.parameters.specs()) {
    auto it = given.find(spec.name);
    if (it != given.end())
      values[spec.name] = it->second;
    else
      values[spec.name] = spec.default_value.value_or(Value());
  }
  return Parameters("test", values);
}

std::filesystem::path temporary(const std::string& name) {
  const auto dir = estgraph::testing::test_folder("estgraph_navigation_tests");
  std::filesystem::remove_all(dir / name);  // this test's own folder, from an earlier run
  return dir / name;
}

std::filesystem::path write_file(const std::string& name, const std::string& text) {
  const auto path = temporary(name);
  std::ofstream(path) << text;
  return path;
}

const std::string kMinimal =
    "scenario: 1\n"
    "name: minimal\n"
    "duration: 20\n"
    "trajectory:\n"
    "  start: { latitude_deg: 45, longitude_deg: 5, height: 100, heading_deg: 30, speed: 50 }\n"
    "  segments:\n"
    "    - { type: constant_velocity, duration: 10 }\n"
    "    - { type: turn, duration: 10, heading_change_deg: 45, ramp: 2 }\n"
    "imu:\n"
    "  rate_hz: 50\n"
    "  errors: { accelerometer_bias: [1e-2, 2e-2, 3e-2], gyro_bias: 1e-5, accelerometer_noise: 1e-3 }\n";

std::string error_of(const std::string& text) {
  const auto path = write_file("bad.yaml", text);
  try {
    read_scenario(path);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "no error";
}

TEST(ScenarioFile, ReadsTakeoff510) {
  const auto s = read_scenario(nav::testing::scenario_path("takeoff-510"));
  EXPECT_EQ(s.name, "takeoff-510");
  EXPECT_EQ(s.duration, 510.0);
  EXPECT_EQ(s.epoch_rate_hz, 1.0);
  EXPECT_EQ(s.imu_rate_hz, 100.0);
  EXPECT_EQ(s.imu_kind, nav::ImuInputKind::Rates);
  EXPECT_EQ(s.segments.size(), 17u);
  EXPECT_EQ(s.imu_errors.accelerometer_bias, Eigen::Vector3d::Constant(5e-2));
  EXPECT_EQ(s.imu_errors.gyro_bias, Eigen::Vector3d::Constant(5e-5));
  EXPECT_EQ(s.imu_errors.accelerometer_noise, 1e-3);
  EXPECT_EQ(s.imu_errors.gyro_noise, 1e-6);
  EXPECT_NEAR(s.start.latitude, 43.635 * M_PI / 180.0, 1e-15);
  if (!s.gnss.IsNull()) EXPECT_TRUE(s.gnss.IsMap());  // kept for the GNSS simulator
}

TEST(ScenarioFile, AliasesDevicesAndDepthAreBounded) {
  // An alias inside its own anchor (was: endless recursion), even under the kept gnss: section.
  std::string m = error_of(kMinimal + "gnss: &g { more: *g }\n");
  EXPECT_NE(m.find("bad.yaml:12:7: YAML error: an alias refers to its own anchor"), std::string::npos) << m;
  // "Billion laughs" under a key the reader would refuse anyway: stops at the value budget.
  std::string laughs = "gnss:\n  l0: &l0 [a, a, a, a, a, a, a, a, a, a]\n";
  for (int level = 1; level <= 9; ++level) {
    laughs += "  l" + std::to_string(level) + ": &l" + std::to_string(level) + " [";
    for (int k = 0; k < 10; ++k) laughs += (k ? ", *l" : "*l") + std::to_string(level - 1);
    laughs += "]\n";
  }
  m = error_of(kMinimal + laughs);
  EXPECT_NE(m.find("YAML error: the document has more than 1000000 values once its aliases are expanded"),
            std::string::npos) << m;
  m = error_of(kMinimal + "gnss: " + std::string(100, '[') + std::string(100, ']') + "\n");
  EXPECT_NE(m.find("YAML error: nesting deeper than 64 levels"), std::string::npos) << m;
  try {
    read_scenario("/dev/zero");
    FAIL() << "no exception";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()), "/dev/zero: cannot open the scenario file: it is a character device, not a regular file");
  }
}

TEST(ScenarioFile, ErrorsNameFileLineAndColumn) {
  std::string m = error_of(kMinimal + "bogus: 1\n");
  EXPECT_NE(m.find("bad.yaml:12:1"), std::string::npos) << m;
  EXPECT_NE(m.find("unknown key 'bogus'"), std::string::npos) << m;
  std::string text = kMinimal;
  text.replace(text.find("turn,"), 5, "spin,");
  m = error_of(text);
  EXPECT_NE(m.find("bad.yaml:8:"), std::string::npos) << m;
  EXPECT_NE(m.find("unknown segment type 'spin'"), std::string::npos) << m;
  text = kMinimal;
  text.replace(text.find("duration: 20"), 12, "duration: 25");
  m = error_of(text);
  EXPECT_NE(m.find("segments last 20 s but the scenario duration is 25 s"), std::string::npos) << m;
  text = kMinimal;
  text.replace(text.find("rate_hz: 50"), 11, "rate_hz: fast");
  m = error_of(text);
  EXPECT_NE(m.find("bad.yaml:10:12"), std::string::npos) << m;
  EXPECT_NE(m.find("must be a number"), std::string::npos) << m;
  m = error_of(kMinimal + "gnss: [unclosed\n");
  EXPECT_NE(m.find("YAML syntax error"), std::string::npos) << m;
  text = kMinimal;
  text.replace(text.find("heading_change_deg"), 18, "heading_chnage_deg");
  m = error_of(text);
  EXPECT_NE(m.find("unknown key 'heading_chnage_deg'"), std::string::npos) << m;
  EXPECT_THROW(read_scenario(temporary("does_not_exist.yaml")), ConfigError);
  // A segment-level physics error carries the segment's location too.
  text = kMinimal;
  text.replace(text.find("ramp: 2"), 7, "ramp: 6");
  const auto path = write_file("bad_ramp.yaml", text);
  const auto s = read_scenario(path);
  try {
    nav::testing::make_trajectory(s);
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("bad_ramp.yaml:8:7"), std::string::npos) << e.what();
  }
  // The gnss section is kept for the GNSS simulator.
  const auto with_gnss = read_scenario(write_file("gnss.yaml", kMinimal + "gnss: { pseudorange_sigma: 8 }\n"));
  EXPECT_TRUE(with_gnss.gnss.IsMap());
}

TEST(ScenarioFile, SizeIsBoundedByTheStatedMaxima) {
  // Was: `duration: 1e12` (with segments adding up to it) was read and the simulator then ran
  // for ever filling memory. Each count is refused at the duration key with the limit.
  auto error_with = [](const std::vector<std::pair<std::string, std::string>>& replacements, const std::string& extra = "") {
    std::string text = kMinimal;
    for (const auto& [from, to] : replacements) text.replace(text.find(from), from.size(), to);
    const auto path = write_file("big.yaml", text + extra);
    try {
      read_scenario(path);
    } catch (const ConfigError& e) {
      const std::string m = e.what();
      return m.compare(0, path.string().size(), path.string()) == 0 ? m.substr(path.string().size()) : m;
    }
    return std::string("no error");
  };
  EXPECT_EQ(error_with({{"duration: 20", "duration: 1e12"}, {"duration: 10 }", "duration: 5e11 }"},
                        {"duration: 10, heading", "duration: 5e11, heading"}}),
            ":3:11: duration × imu.rate_hz = 1e+12 s × 50 Hz = 5e+13 IMU samples, more than the limit of 5000000 "
            "(docs/limits.md): simulate a shorter span or at a lower IMU rate");
  EXPECT_EQ(error_with({{"rate_hz: 50", "rate_hz: 1e9"}}),
            ":3:11: duration × imu.rate_hz = 20 s × 1e+09 Hz = 2e+10 IMU samples, more than the limit of 5000000 "
            "(docs/limits.md): simulate a shorter span or at a lower IMU rate");
  EXPECT_EQ(error_with({{"trajectory:\n", "trajectory:\n  step: 1.0e-9\n"}}),
            ":3:11: duration / trajectory.step = 20 s / 1e-09 s = 2e+10 position integration steps, more than the "
            "limit of 5000000 (docs/limits.md): simulate a shorter span or with a longer trajectory.step");
  EXPECT_EQ(error_with({}, "epochs: { rate_hz: 1.0e6 }\n"),
            ":3:11: duration × epochs.rate_hz = 20 s × 1e+06 Hz = 2e+07 GNSS epochs, more than the limit of 500000 "
            "(docs/limits.md): simulate a shorter span or at a lower epoch rate");
  // At the limit (100000 s × 50 Hz = 5e6 IMU samples) the IMU count passes; the default
  // 0.01 s step then makes 1e7 integration steps.
  EXPECT_EQ(error_with({{"duration: 20", "duration: 100000"}, {"duration: 10 }", "duration: 99990 }"}}),
            ":3:11: duration / trajectory.step = 100000 s / 0.01 s = 1e+07 position integration steps, more than the "
            "limit of 5000000 (docs/limits.md): simulate a shorter span or with a longer trajectory.step");
  // A recorded path has no duration key: the error is at the rate's key.
  const std::string recorded = "scenario: 1\ntrajectory:\n  file: " + std::filesystem::path(nav::testing::scenario_path("recorded-drive")).parent_path().string() +
                               "/recorded-drive.csv\n  columns: [t, lat_deg, lon_deg, h, -]\n  header_lines: 1\nimu:\n  rate_hz: 1.0e6\n";
  const auto path = write_file("recorded.yaml", recorded);
  try {
    read_scenario(path);
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()), path.string() + ":7:12: duration × imu.rate_hz = 120 s × 1e+06 Hz = 1.2e+08 IMU samples, "
                                                     "more than the limit of 5000000 (docs/limits.md): simulate a shorter "
                                                     "span or at a lower IMU rate");
  }
  // The plugin's imu_rate_hz override is held to the same limit.
  const auto minimal = write_file("minimal_limit.yaml", kMinimal);
  try {
    InsGnssSimulatorSource(make_parameters(InsGnssSimulatorSource::manifest(),
                                           {{"scenario", Value::string(minimal.string())}, {"imu_rate_hz", Value::real(1e9)}}));
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("imu_rate_hz"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("with the scenario " + minimal.string() +
                                         ": duration × imu.rate_hz = 20 s × 1e+09 Hz = 2e+10 IMU samples, more than the "
                                         "limit of 5000000 (docs/limits.md)"),
              std::string::npos)
        << e.what();
  }
}

TEST(InsGnssSimulatorSource, ProducesTheDocumentedDataSet) {
  const auto path = write_file("minimal.yaml", kMinimal);
  InsGnssSimulatorSource source(make_parameters(InsGnssSimulatorSource::manifest(),
                                                {{"scenario", Value::string(path.string())}}));
  RunContext context;
  context.seed = 42;
  const DataSetPtr data = source.generate(context);
  EXPECT_EQ(data->name, "minimal");
  EXPECT_EQ(data->epoch_count(), 20);
  EXPECT_DOUBLE_EQ(data->epoch(20).time, 20.0);
  EXPECT_EQ(data->epoch(1).y.size(), 0);
  ASSERT_TRUE(data->true_parameters.has_value());
  EXPECT_EQ(data->true_parameters->size(), 6);
  EXPECT_EQ((*data->true_parameters)(2), 3e-2);
  EXPECT_EQ((*data->true_parameters)(5), 1e-5);
  for (const char* series : {"imu", "imu.true", "truth.trajectory"}) {
    ASSERT_TRUE(data->series.count(series)) << series;
    EXPECT_EQ(data->series.at(series).rows(), 1001) << series;
  }
  EXPECT_EQ(data->series.count("imu.bias"), 0u);  // no random walk
  EXPECT_EQ(data->attributes.at("imu.kind").as_string(), "rates");
  EXPECT_EQ(data->attributes.at("imu.rate_hz").as_real(), 50.0);
  const nav::ImuSeries measured = nav::ins_data::read_imu(*data);
  const nav::ImuSeries truth = nav::ins_data::read_imu(*data, "imu.true");
  const nav::NavigationState initial = nav::ins_data::read_initial_state(*data);
  EXPECT_NEAR(initial.latitude, 45.0 * M_PI / 180.0, 1e-15);
  EXPECT_NEAR(initial.v_n.norm(), 50.0, 1e-12);
  EXPECT_NEAR(nav::euler_from_dcm(initial.C_b_n()).z(), 30.0 * M_PI / 180.0, 1e-14);
  // measured − true = bias + noise (σ 1e-3 on the accelerometers only).
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (int k = 0; k < truth.size(); ++k) {
    mean += measured.accelerometer[static_cast<size_t>(k)] - truth.accelerometer[static_cast<size_t>(k)];
    EXPECT_LT((measured.gyro[static_cast<size_t>(k)] - truth.gyro[static_cast<size_t>(k)] -
               Eigen::Vector3d::Constant(1e-5)).norm(), 1e-16);
  }
  mean /= truth.size();
  EXPECT_LT((mean - Eigen::Vector3d(1e-2, 2e-2, 3e-2)).norm(), 5.0 * 1e-3 / std::sqrt(1001.0) * std::sqrt(3.0));
  // The nominal trajectory of the error-free IMU follows the truth.
  const auto nominal = nav::ins_data::mechanize(*data, "imu.true");
  ASSERT_EQ(nominal.size(), 1001u);
  EXPECT_LT(nav::navigation_error(nominal.back().state, nav::ins_data::read_trajectory_table(
                                                            data->series.at("truth.trajectory"), "t").back())
                .horizontal(), 1e-6);
  EXPECT_LT((nominal[500].f_n - nominal[500].state.q_b_n * nominal[500].f_b).norm(), 1e-12);
  // The truth table agrees with the trajectory generator.
  const auto states = nav::ins_data::read_trajectory_table(data->series.at("truth.trajectory"), "test");
  const nav::TrajectoryGenerator generator = nav::testing::make_trajectory(source.scenario());
  EXPECT_LT(std::abs(states[700].longitude - generator.state(14.0).longitude), 1e-15);
  // Same seed, same data; another seed, other noise.
  const DataSetPtr again = source.generate(context);
  EXPECT_EQ(again->series.at("imu").data, data->series.at("imu").data);
  context.seed = 43;
  EXPECT_NE(source.generate(context)->series.at("imu").data, data->series.at("imu").data);
}

TEST(InsGnssSimulatorSource, AppliesParameterOverrides) {
  const auto path = write_file("minimal.yaml", kMinimal);
  InsGnssSimulatorSource source(make_parameters(
      InsGnssSimulatorSource::manifest(),
      {{"scenario", Value::string(path.string())},
       {"imu_rate_hz", Value::real(100.0)},
       {"imu_kind", Value::string("increments")},
       {"gyro_bias", Value::from_vector(Eigen::Vector3d(1e-4, 2e-4, 3e-4))},
       {"accelerometer_noise", Value::real(0.0)}}));
  RunContext context;
  const DataSetPtr data = source.generate(context);
  EXPECT_EQ(data->attributes.at("imu.kind").as_string(), "increments");
  EXPECT_EQ(data->series.at("imu").rows(), 2001);
  EXPECT_TRUE(data->series.at("imu").has_column("dtheta_b_z[rad]"));
  EXPECT_EQ((*data->true_parameters)(5), 3e-4);
  EXPECT_THROW(InsGnssSimulatorSource(make_parameters(InsGnssSimulatorSource::manifest(),
                                                      {{"scenario", Value::string(path.string())},
                                                       {"imu_rate_hz", Value::real(0.33)}})),
               ConfigError);  // 20 s is not a whole number of 1/0.33 s periods
  EXPECT_THROW(InsGnssSimulatorSource(make_parameters(InsGnssSimulatorSource::manifest(),
                                                      {{"scenario", Value::string("/nonexistent.yaml")}})),
               ConfigError);
}

TEST(OpenLoopInsSink, ErrorFreeImuGivesNearZeroErrorAndInitialErrorsKeepTheirSigns) {
  const auto path = write_file("minimal.yaml", kMinimal);
  InsGnssSimulatorSource source(make_parameters(InsGnssSimulatorSource::manifest(),
                                                {{"scenario", Value::string(path.string())}}));
  RunContext context;
  const DataSetPtr data = source.generate(context);
  context.output_directory = temporary("open_loop_run");
  std::filesystem::remove_all(context.output_directory);

  OpenLoopInsSink exact(make_parameters(OpenLoopInsSink::manifest(),
                                        {{"series", Value::string("imu.true")}, {"figure", Value::boolean(false)}}));
  ChainResult input;
  input.node = "data";
  input.data = data.get();
  Metrics metrics;
  exact.consume({input}, context, metrics);
  EXPECT_LT(metrics.at("final_horizontal_error_m"), 1e-6);
  EXPECT_LT(metrics.at("final_vertical_error_m"), 1e-6);
  EXPECT_LT(metrics.at("final_attitude_error_rad"), 1e-6);  // 50 Hz, a 45° turn in 10 s
  const auto csv = context.output_directory / "open_loop_ins_error.csv";
  ASSERT_TRUE(std::filesystem::exists(csv));
  std::ifstream in(csv);
  std::string header, line, last;
  std::getline(in, header);
  EXPECT_EQ(header.rfind("t[s],dp_n[m],dp_e[m],dp_d[m],dv_n[m/s]", 0), 0u) << header;
  int rows = 0;
  while (std::getline(in, line)) {
    ++rows;
    last = line;
  }
  EXPECT_EQ(rows, 201);  // 20 s at 10 Hz plus t = 0
  EXPECT_EQ(last.rfind("20,", 0), 0u) << last;

  // Initial errors appear with the documented signs at t = 0.
  open_loop_ins::OpenLoopInsOptions options;
  options.series = "imu.true";
  options.initial_position_error = Eigen::Vector3d(10.0, -5.0, 3.0);
  options.initial_velocity_error = Eigen::Vector3d(0.1, 0.2, -0.3);
  options.initial_attitude_error = Eigen::Vector3d(1e-3, -2e-3, 5e-3);
  const auto errors = open_loop_ins::open_loop_ins_errors(*data, options);
  EXPECT_LT((errors[0].position_ned - options.initial_position_error).norm(), 1e-8);
  EXPECT_LT((errors[0].velocity_ned - options.initial_velocity_error).norm(), 1e-14);
  EXPECT_LT((errors[0].attitude - options.initial_attitude_error).norm(), 1e-14);

  // Measured IMU (biased): large errors, finite metrics; a data set without truth is refused.
  OpenLoopInsSink measured(make_parameters(OpenLoopInsSink::manifest(), {{"figure", Value::boolean(false)}}));
  Metrics biased;
  measured.consume({input}, context, biased);
  EXPECT_GT(biased.at("final_horizontal_error_m"), 1.0);
  DataSet no_truth = *data;
  no_truth.series.erase("truth.trajectory");
  input.data = &no_truth;
  EXPECT_THROW(measured.consume({input}, context, biased), DataError);
  DataSet no_kind = *data;
  no_kind.attributes.erase("imu.kind");
  input.data = &no_kind;
  EXPECT_THROW(measured.consume({input}, context, biased), DataError);
}

#ifdef ESTGRAPH_HAVE_FRAMEWORK
TEST(OpenLoopInsThroughTheHost, ExampleGraphRunsAndWritesTheErrorCsv) {
  const auto graph = std::filesystem::path(ESTGRAPH_CONFIG_DIR) / "examples" / "open_loop_ins.yaml";
  framework::RunOptions options;
  options.output_directory = temporary("open_loop_host");
  std::filesystem::remove_all(options.output_directory);
  options.quiet = true;
  options.sets = {"ins.series=imu.true", "ins.figure=false"};
  const framework::ExperimentResult result = framework::run_experiment(graph, options);
  ASSERT_EQ(result.runs_completed, 1);
  ASSERT_TRUE(result.metrics[0].has_value());
  const Metrics& m = *result.metrics[0];
  // Error-free IMU over takeoff-510: the mechanization reproduces the truth (to ~1e-6 m).
  EXPECT_LT(m.at("ins.final_horizontal_error_m"), 1e-4);
  EXPECT_LT(m.at("ins.final_vertical_error_m"), 1e-4);
  bool found = false;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(options.output_directory))
    found = found || entry.path().filename() == "open_loop_ins_error.csv";
  EXPECT_TRUE(found);
}
#endif

}  // namespace
}  // namespace estgraph
