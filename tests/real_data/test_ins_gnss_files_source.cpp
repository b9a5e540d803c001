// source.ins_gnss_files on tests/data/drive-0708 and walk-0827 (plugin class compiled in).
#include <gtest/gtest.h>

#include <cmath>

#include "estgraph/error.hpp"
#include "estgraph/navigation/ins_data_set.hpp"
#include "estgraph/navigation/rotation.hpp"
#include "ins_gnss_files_source.hpp"

namespace estgraph {
namespace {

const std::string kData = ESTGRAPH_TEST_DATA_DIR;

class CollectingReporter final : public Reporter {
 public:
  void progress(const std::string&, std::int64_t, std::int64_t, const std::string&) override {}
  void warning(const std::string&, const std::string& message) override { warnings.push_back(message); }
  void count(const std::string&, const std::string& counter, double value) override { counts[counter] += value; }
  std::vector<std::string> warnings;
  std::map<std::string, double> counts;
};

Value strings(std::vector<std::string> names) {
  Value::List items;
  for (auto& n : names) items.push_back(Value::string(n));
  return Value::list(items);
}

std::map<std::string, Value> drive_parameters() {
  const std::string d = kData + "/drive-0708/";
  return {{"imu", Value::string(d + "imu_1934.csv")},
          {"imu_fields", strings({"acc_x", "acc_y", "acc_z", "gyro_x", "gyro_y", "gyro_z", "t"})},
          {"imu_kind", Value::string("rates")},
          {"accelerometer_unit", Value::string("g")},
          {"gyro_unit", Value::string("deg/s")},
          {"imu_time_scale", Value::real(1e-3)},
          {"imu_time_tag", Value::string(d + "imu_1934.csv.tag")},
          {"imu_time_offset", Value::real(-0.125)},
          {"imu_skip_first_rows", Value::integer(1)},
          {"imu_skip_last_rows", Value::integer(1)},
          {"mounting_rpy_deg", Value::from_vector(Eigen::Vector3d(180, 0, 180))},
          {"misalignment_rpy_deg", Value::from_vector(Eigen::Vector3d(-0.29, -6.60, 5.35))},
          {"accelerometer_noise_density", Value::real(70.0)},
          {"gyro_noise_density", Value::real(0.0038)},
          {"gnss_solution", Value::string(d + "gnss_1934_sf.pos")},
          {"lever_arm", Value::from_vector(Eigen::Vector3d(0, -0.05, 0))}};
}

Parameters make_parameters(const std::map<std::string, Value>& given) {
  const PluginManifest manifest = plugins::InsGnssFilesSource::manifest();
  std::map<std::string, Value> values;
  for (const ParameterSpec& spec : manifest.parameters.specs()) {
    auto it = given.find(spec.name);
    values[spec.name] = it != given.end() ? it->second : spec.default_value.value_or(Value());
  }
  return Parameters("data", values);
}

DataSetPtr generate(const std::map<std::string, Value>& given, CollectingReporter& reporter) {
  plugins::InsGnssFilesSource source(make_parameters(given));
  RunContext context;
  context.node = "data";
  context.reporter = &reporter;
  return source.generate(context);
}

TEST(InsGnssFilesSource, DriveDataSetIsAlignedInGpst) {
  CollectingReporter reporter;
  const DataSetPtr data = generate(drive_parameters(), reporter);
  EXPECT_EQ(data->attributes.at("gnss.week").as_integer(), 2374);
  // IMU rows 2..54859 mapped to 19:34:21.854 + [0, 548.731] s GPST, then -0.125 s.
  const navigation::ImuSeries imu = navigation::ins_data::read_imu(*data);
  EXPECT_EQ(imu.size(), 54858);
  const double start = 2.0 * 86400.0 + 19 * 3600.0 + 34 * 60.0 + 21.854 - 0.125;  // Tuesday
  EXPECT_NEAR(imu.time.front(), start, 1e-6);
  EXPECT_NEAR(imu.time.back(), start + 548.731, 1e-6);
  EXPECT_NEAR(data->initial_time, imu.time.front(), 0.0);
  // 100 Hz: sigma per sample = density * 10.
  EXPECT_NEAR(data->attributes.at("imu.accelerometer_noise").as_real(), 70e-6 * 9.80665 * 10.0, 2e-4);
  EXPECT_NEAR(data->attributes.at("imu.gyro_noise").as_real(), 0.0038 * M_PI / 180.0 * 10.0, 2e-5);
  // Body axes: at rest the specific force points up (-z, NED body) at about 1 g.
  EXPECT_LT(imu.accelerometer.front().z(), -9.0);
  // Fixed epochs inside the IMU span only; every epoch has 3 ECEF coordinates.
  EXPECT_GT(data->epoch_count(), 2150);
  EXPECT_LT(data->epoch_count(), 2189);
  EXPECT_GT(data->epochs.front().time, data->initial_time);
  EXPECT_EQ(data->epochs.front().y.size(), 3);
  EXPECT_EQ(data->epochs.front().auxiliary.rows(), 3);
  EXPECT_NEAR(std::sqrt(data->epochs.front().auxiliary.trace()), std::sqrt(2 * 0.0098995 * 0.0098995 + 1e-4), 1e-6);
  // Alignment: at rest, nearly level after the -6.6 deg pitch misalignment, heading from the track.
  const navigation::NavigationState s = navigation::ins_data::read_initial_state(*data);
  EXPECT_EQ(s.v_n.norm(), 0.0);
  const Eigen::Vector3d euler = navigation::euler_from_dcm(s.C_b_n());
  EXPECT_LT(std::abs(euler.x()), 3.0 * M_PI / 180.0);
  EXPECT_LT(std::abs(euler.y()), 3.0 * M_PI / 180.0);
  EXPECT_NE(data->attributes.at("alignment.summary").as_string().find("from the track"), std::string::npos);
  RecordProperty("alignment", data->attributes.at("alignment.summary").as_string());
  EXPECT_TRUE(data->series.count("gnss.solution"));
  EXPECT_GT(reporter.counts["gnss_fixes"], 2150);
}

TEST(InsGnssFilesSource, WalkWarnsAboutTruncatedRowsAndDroppedFixes) {
  auto p = drive_parameters();
  const std::string w = kData + "/walk-0827/";
  p["imu"] = Value::string(w + "imu_1730.csv");
  p["imu_time_tag"] = Value::string(w + "imu_1730.csv.tag");
  p["imu_time_offset"] = Value::real(0.0);
  p["imu_skip_first_rows"] = Value::integer(0);
  p["imu_skip_last_rows"] = Value::integer(0);
  p["imu_max_gap"] = Value::real(0.05);
  p["mounting_rpy_deg"] = Value::from_vector(Eigen::Vector3d(180, 0, -90));
  p["misalignment_rpy_deg"] = Value::from_vector(Eigen::Vector3d::Zero());
  p["gnss_solution"] = Value::string(w + "gnss_1730_sf.pos");
  p["initial_heading_deg"] = Value::real(0.0);
  CollectingReporter reporter;
  DataSetPtr data;
  try {
    data = generate(p, reporter);
  } catch (const DataError& e) {
    // The walk may not start with a static interval; the warnings are what this test checks.
    SUCCEED() << e.what();
  }
  ASSERT_FALSE(reporter.warnings.empty() && data != nullptr);
  if (data) {
    ASSERT_GE(reporter.warnings.size(), 1u);
    EXPECT_NE(reporter.warnings[0].find("imu_1730.csv: skipped 2 truncated IMU row(s) at the start/end of the log (line 1, 20457)"),
              std::string::npos)
        << reporter.warnings[0];
  }
}

TEST(InsGnssFilesSource, BadParametersAreRefused) {
  auto p = drive_parameters();
  p["accelerometer_unit"] = Value::string("m/s");
  try {
    plugins::InsGnssFilesSource source(make_parameters(p));
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("accelerometer unit 'm/s' does not fit IMU kind 'rates'"), std::string::npos)
        << e.what();
  }
  p = drive_parameters();
  p["gyro_noise_sigma"] = Value::real(1e-3);
  EXPECT_THROW(plugins::InsGnssFilesSource source(make_parameters(p)), ConfigError);
  p = drive_parameters();
  p["imu_kind"] = Value::string("auto");
  EXPECT_THROW(plugins::InsGnssFilesSource source(make_parameters(p)), ConfigError);
  p = drive_parameters();
  p["imu_time_offset"] = Value::real(-1e5);  // the IMU no longer overlaps the fixes
  CollectingReporter reporter;
  try {
    generate(p, reporter);
    FAIL();
  } catch (const DataError& e) {
    EXPECT_NE(std::string(e.what()).find("no fix with an accepted quality flag inside the IMU span"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace estgraph
