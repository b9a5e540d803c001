#pragma once
// The drive-0708 data set of source.ins_gnss_files (tests/data/drive-0708, upstream mounting,
// lever arm, time offset and datasheet noise), built once per test process, and plugin
// parameters from a manifest's defaults plus given values.
#include <map>
#include <string>
#include <vector>

#include "estgraph/parameters.hpp"
#include "estgraph/run_context.hpp"
#include "ins_gnss_files_source.hpp"

namespace test_support {

using namespace estgraph;

inline const std::string kData = ESTGRAPH_TEST_DATA_DIR;

inline Value strings(std::vector<std::string> names) {
  Value::List items;
  for (auto& n : names) items.push_back(Value::string(n));
  return Value::list(items);
}

template <typename Plugin>
Parameters make_parameters(const std::map<std::string, Value>& given, const std::string& node = "model") {
  const PluginManifest manifest = Plugin::manifest();
  std::map<std::string, Value> values;
  for (const ParameterSpec& spec : manifest.parameters.specs()) {
    auto it = given.find(spec.name);
    values[spec.name] = it != given.end() ? it->second : spec.default_value.value_or(Value());
  }
  return Parameters(node, values);
}

inline DataSetPtr drive() {
  static DataSetPtr data = [] {
    const std::string d = kData + "/drive-0708/";
    plugins::InsGnssFilesSource source(make_parameters<plugins::InsGnssFilesSource>(
        {{"imu", Value::string(d + "imu_1934.csv")},
         {"imu_fields", strings({"acc_x", "acc_y", "acc_z", "gyro_x", "gyro_y", "gyro_z", "t"})},
         {"imu_kind", Value::string("rates")},
         {"accelerometer_unit", Value::string("g")},
         {"gyro_unit", Value::string("deg/s")},
         {"imu_time_scale", Value::real(1e-3)},
         {"imu_time_tag", Value::string(d + "imu_1934.csv.tag")},
         {"imu_time_offset", Value::real(-0.125)},
         {"mounting_rpy_deg", Value::from_vector(Eigen::Vector3d(180, 0, 180))},
         {"misalignment_rpy_deg", Value::from_vector(Eigen::Vector3d(-0.29, -6.60, 5.35))},
         {"accelerometer_noise_density", Value::real(70.0)},
         {"gyro_noise_density", Value::real(0.0038)},
         {"gnss_solution", Value::string(d + "gnss_1934_sf.pos")},
         {"lever_arm", Value::from_vector(Eigen::Vector3d(0, -0.05, 0))}}));
    NullReporter reporter;
    RunContext context;
    context.reporter = &reporter;
    return source.generate(context);
  }();
  return data;
}

}  // namespace test_support
