#include "estgraph/navigation/imu_recording.hpp"

#include <cmath>

#include "estgraph/error.hpp"
#include "estgraph/navigation/ins_data_set.hpp"

namespace estgraph::navigation {

namespace {

constexpr double kMicroG = 9.80665e-6;  // m/s²
constexpr double kDegree = M_PI / 180.0;

Eigen::Vector3d vector3(const Parameters& params, const std::string& name) {
  const Eigen::VectorXd v = params.vector(name);
  if (v.size() != 3 || !v.allFinite()) params.fail(name, "must be 3 finite numbers [roll, pitch, yaw] (deg)");
  return v;
}

std::optional<double> positive(const Parameters& params, const std::string& name) {
  if (!params.has(name)) return std::nullopt;
  const double x = params.real(name);
  if (!std::isfinite(x) || !(x >= 0.0)) params.fail(name, "must be finite and >= 0");
  return x;
}

}  // namespace

void add_imu_recording_parameters(ParameterSchema& s) {
  s.required("imu", ParameterType::InputFile, "", "IMU log (delimited text, one sample per row)")
      .required("imu_fields", ParameterType::StringList, "",
                "What each field of a row holds, in order: t, acc_x, acc_y, acc_z, gyro_x, gyro_y, gyro_z, "
                "or - (ignored)")
      .required("imu_kind", ParameterType::String, "",
                "rates (specific force and angular rate) or increments (delta-v, delta-theta per row)")
      .required("accelerometer_unit", ParameterType::String, "", "g or m/s^2 (rates), m/s (increments)")
      .required("gyro_unit", ParameterType::String, "", "deg/s or rad/s (rates), deg or rad (increments)")
      .string("imu_delimiter", ",", "Field separator (one character)")
      .integer("imu_header_lines", 0, "", "Lines at the top of the file that are not data", 0.0)
      .integer("imu_skip_first_rows", 0, "", "Data rows dropped at the start unconditionally", 0.0)
      .integer("imu_skip_last_rows", 0, "", "Data rows dropped at the end unconditionally", 0.0)
      .real("imu_time_scale", 1.0, "s", "Seconds per unit of the time field (1e-3 for milliseconds)")
      .real("imu_time_origin", 0.0, "s",
            "Without imu_time_tag: GPST seconds of week added to the scaled time field")
      .optional("imu_time_tag", ParameterType::InputFile, "",
                "RTKLIB .tag file mapping the log to GPST (first row = start, last row = end of the capture)")
      .real("imu_time_offset", 0.0, "s", "Added to every IMU time last (logging delay)")
      .real("imu_max_gap", 0.1, "s", "Longest allowed step between IMU rows")
      .vector("mounting_rpy_deg", Eigen::Vector3d::Zero(), "deg",
              "Sensor-to-body rotation as roll, pitch, yaw (Groves Euler_to_CTM: f_b = C f_s)")
      .vector("misalignment_rpy_deg", Eigen::Vector3d::Zero(), "deg",
              "Measured misalignment, added to mounting_rpy_deg")
      .optional("accelerometer_noise_sigma", ParameterType::Real, "m/s^2", "Accelerometer white noise, sigma per sample")
      .optional("accelerometer_noise_density", ParameterType::Real, "ug/sqrt(Hz)",
                "Accelerometer white-noise density (datasheet); sigma = density * sqrt(rate)")
      .optional("gyro_noise_sigma", ParameterType::Real, "rad/s", "Gyro white noise, sigma per sample")
      .optional("gyro_noise_density", ParameterType::Real, "deg/s/sqrt(Hz)",
                "Gyro white-noise density (datasheet); sigma = density * sqrt(rate)");
}

ImuRecordingOptions imu_recording_options(const Parameters& params) {
  ImuRecordingOptions o;
  o.path = params.string("imu");
  ImuTextFormat& f = o.format;
  const std::string& kind = params.string("imu_kind");
  if (kind == "rates") {
    f.kind = ImuInputKind::Rates;
  } else if (kind == "increments") {
    f.kind = ImuInputKind::Increments;
  } else {
    params.fail("imu_kind", "must be 'rates' or 'increments' (declared, never guessed), got '" + kind + "'");
  }
  for (const std::string& name : params.string_list("imu_fields")) {
    try {
      f.fields.push_back(parse_imu_field(name));
    } catch (const ConfigError& e) {
      params.fail("imu_fields", e.what());
    }
  }
  try {
    f.accelerometer_factor = accelerometer_unit_factor(params.string("accelerometer_unit"), f.kind);
  } catch (const ConfigError& e) {
    params.fail("accelerometer_unit", e.what());
  }
  try {
    f.gyro_factor = gyro_unit_factor(params.string("gyro_unit"), f.kind);
  } catch (const ConfigError& e) {
    params.fail("gyro_unit", e.what());
  }
  const std::string& delimiter = params.string("imu_delimiter");
  if (delimiter.size() != 1) params.fail("imu_delimiter", "must be one character, got '" + delimiter + "'");
  f.delimiter = delimiter[0];
  f.header_lines = static_cast<int>(params.integer("imu_header_lines"));
  f.skip_first_rows = static_cast<int>(params.integer("imu_skip_first_rows"));
  f.skip_last_rows = static_cast<int>(params.integer("imu_skip_last_rows"));
  f.time_scale = params.real("imu_time_scale");
  if (!(f.time_scale > 0.0)) params.fail("imu_time_scale", "must be > 0");
  f.max_gap = params.real("imu_max_gap");
  if (!(f.max_gap > 0.0)) params.fail("imu_max_gap", "must be > 0");
  try {
    f.validate();
  } catch (const ConfigError& e) {
    params.fail("imu_fields", e.what());
  }
  if (params.has("imu_time_tag")) o.time_tag_path = params.string("imu_time_tag");
  o.time_origin = params.real("imu_time_origin");
  o.time_offset = params.real("imu_time_offset");
  o.mounting_rpy_deg = vector3(params, "mounting_rpy_deg");
  o.misalignment_rpy_deg = vector3(params, "misalignment_rpy_deg");
  o.accelerometer_sigma = positive(params, "accelerometer_noise_sigma");
  o.accelerometer_density_ug = positive(params, "accelerometer_noise_density");
  o.gyro_sigma = positive(params, "gyro_noise_sigma");
  o.gyro_density_deg = positive(params, "gyro_noise_density");
  if (o.accelerometer_sigma.has_value() == o.accelerometer_density_ug.has_value())
    params.fail("accelerometer_noise_sigma",
                "give exactly one of accelerometer_noise_sigma (per sample) and accelerometer_noise_density");
  if (o.gyro_sigma.has_value() == o.gyro_density_deg.has_value())
    params.fail("gyro_noise_sigma", "give exactly one of gyro_noise_sigma (per sample) and gyro_noise_density");
  return o;
}

ImuRecording read_imu_recording(const ImuRecordingOptions& o, int week) {
  ImuRecording r;
  r.week = week;
  r.file = read_imu_text_file(o.path, o.format);
  ImuSeries& series = r.file.series;
  if (o.time_tag_path) {
    r.time_tag = read_rtklib_time_tag(*o.time_tag_path);
    map_time_tag(series, *r.time_tag, week);
  } else {
    for (double& t : series.time) t += o.time_origin;
  }
  for (double& t : series.time) t += o.time_offset;
  r.C_s_b = sensor_to_body(o.mounting_rpy_deg, o.misalignment_rpy_deg);
  rotate_to_body(series, r.C_s_b);
  const double step = median_time_step(series);
  r.rate_hz = 1.0 / step;
  const double root_rate = std::sqrt(r.rate_hz);
  r.accelerometer_sigma = o.accelerometer_sigma ? *o.accelerometer_sigma : *o.accelerometer_density_ug * kMicroG * root_rate;
  r.gyro_sigma = o.gyro_sigma ? *o.gyro_sigma : *o.gyro_density_deg * kDegree * root_rate;
  if (r.file.truncated_rows > 0) {
    std::string lines;
    for (int line : r.file.truncated_lines) lines += (lines.empty() ? "" : ", ") + std::to_string(line);
    r.warnings.push_back(o.path + ": skipped " + std::to_string(r.file.truncated_rows) +
                         " truncated IMU row(s) at the start/end of the log (line " + lines + ")");
  }
  return r;
}

void ImuRecording::write_to(DataSet& data) const {
  data.series[ins_data::kImuSeries] = file.series.to_table();
  data.attributes[ins_data::kImuKindAttribute] = Value::string(imu_input_kind_name(file.series.kind));
  data.attributes["imu.rate_hz"] = Value::real(rate_hz);
  data.attributes["imu.accelerometer_noise"] = Value::real(accelerometer_sigma);
  data.attributes["imu.gyro_noise"] = Value::real(gyro_sigma);
  data.attributes["imu.file"] = Value::string(file.path);
  data.attributes["imu.truncated_rows"] = Value::integer(file.truncated_rows);
  if (time_tag) data.attributes["imu.time_tag"] = Value::string(time_tag->path);
}

}  // namespace estgraph::navigation
