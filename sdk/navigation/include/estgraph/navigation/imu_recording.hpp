#pragma once
/// \file imu_recording.hpp
/// A real IMU log as a source plugin declares it — file, row layout, units, kind, time scale
/// or RTKLIB time tag, time offset, mounting, noise — read into body axes, SI units and GPST
/// seconds of a GPS week: the shared part of every source that combines an IMU file with GNSS
/// data (source.ins_gnss_files; a tightly coupled RINEX source reuses it).
///
/// Time: without a time tag, t = field × imu_time_scale + imu_time_origin + imu_time_offset
/// (GPST seconds of the GPS week the caller names); with `imu_time_tag`, the time-tag mapping
/// of imu_text_file.hpp (first row = start of the capture, last row = its end) and then
/// + imu_time_offset (e.g. the −0.125 s logging delay of drive-0708).
/// Noise: σ per sample (imu.accelerometer_noise / imu.gyro_noise of ins_data_set.hpp) is
/// given directly (`*_noise_sigma`) or from a white-noise density as datasheets give it
/// (`accelerometer_noise_density` in µg/√Hz, `gyro_noise_density` in deg/s/√Hz):
/// σ = density · √(sample rate), the sample rate being 1 / median step.

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "estgraph/data_set.hpp"
#include "estgraph/parameter_schema.hpp"
#include "estgraph/parameters.hpp"
#include "estgraph/navigation/imu_text_file.hpp"

namespace estgraph::navigation {

struct ImuRecordingOptions {
  std::string path;
  ImuTextFormat format;
  std::optional<std::string> time_tag_path;
  double time_origin = 0.0;  ///< s of week, without a time tag
  double time_offset = 0.0;  ///< s, added last
  Eigen::Vector3d mounting_rpy_deg = Eigen::Vector3d::Zero();
  Eigen::Vector3d misalignment_rpy_deg = Eigen::Vector3d::Zero();
  std::optional<double> accelerometer_sigma, gyro_sigma;      ///< per sample, SI
  std::optional<double> accelerometer_density_ug, gyro_density_deg;  ///< µg/√Hz, deg/s/√Hz
};

struct ImuRecording {
  ImuTextFile file;          ///< series in body axes, SI, GPST seconds of `week`
  int week = 0;
  std::optional<RtklibTimeTag> time_tag;
  Eigen::Matrix3d C_s_b = Eigen::Matrix3d::Identity();
  double rate_hz = 0.0;      ///< 1 / median step
  double accelerometer_sigma = 0.0;  ///< m/s² per sample
  double gyro_sigma = 0.0;           ///< rad/s per sample
  std::vector<std::string> warnings;  ///< for the plugin to report (truncated rows)

  /// Writes series "imu" and the attributes imu.kind, imu.rate_hz, imu.accelerometer_noise,
  /// imu.gyro_noise, imu.file, imu.mounting_rpy_deg, imu.time_offset, imu.truncated_rows.
  void write_to(DataSet& data) const;
};

/// The parameters of an IMU log: imu (path), imu_fields, imu_kind, accelerometer_unit,
/// gyro_unit (all required: nothing about a log is guessed), imu_delimiter, imu_header_lines,
/// imu_skip_first_rows, imu_skip_last_rows, imu_time_scale, imu_time_origin, imu_time_tag,
/// imu_time_offset, imu_max_gap, mounting_rpy_deg, misalignment_rpy_deg,
/// accelerometer_noise_sigma | accelerometer_noise_density, gyro_noise_sigma | gyro_noise_density.
void add_imu_recording_parameters(ParameterSchema& schema);
/// The options those parameters describe; ConfigError (through params.fail) on bad values,
/// e.g. a unit that does not fit the kind or both noise forms given.
ImuRecordingOptions imu_recording_options(const Parameters& params);

/// Reads and converts (see the file comment); `week` is the GPS week of the result's times.
ImuRecording read_imu_recording(const ImuRecordingOptions& options, int week);

}  // namespace estgraph::navigation
