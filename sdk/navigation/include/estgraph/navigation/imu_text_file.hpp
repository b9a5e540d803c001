#pragma once
/// \file imu_text_file.hpp
/// IMU logs in delimited text (CSV and the like) with a declared layout: which field of a row
/// is the time and which are the three accelerometer and three gyro axes, their units, and the
/// kind of the values (rates or increments, declared, never guessed). The result is an
/// ImuSeries in SI units, in the sensor's own axes and the file's own time scale (time column
/// × scale + offset); map_time_tag() and rotate_to_body() take it to GPST and body axes.
///
/// Rules (every error is one DataError naming file:line):
///   - lines of `header_lines` at the top, empty lines and lines starting with `comment` are
///     skipped; then `skip_first_rows` / `skip_last_rows` data rows are dropped unconditionally
///     (for logs known to start or end mid-record, as RTKLIB stream captures do);
///   - the first and last remaining data rows may be truncated (a logger started or stopped in
///     the middle of a record): such a row — wrong field count, a field that is not a number,
///     or, for the last row, no line terminator — is skipped and counted in
///     ImuTextFile::truncated_rows (the caller warns); the same defect anywhere else is an error;
///   - time must increase strictly: a row whose time equals the previous one ("duplicate time
///     stamp") or is earlier ("time goes backwards") is an error, and so is a step longer than
///     `max_gap` seconds ("gap of ... s");
///   - increments: the first kept row only marks t_0 (its increments cover an interval that
///     started before the log), so row 0 of the series holds zero increments (imu_sample.hpp).
/// Reading is one pass over the file held in memory, numbers by std::from_chars.

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "estgraph/navigation/gps_time.hpp"
#include "estgraph/navigation/imu_sample.hpp"

namespace estgraph::navigation {

/// What a field of an IMU row holds.
enum class ImuField { Time, AccelerometerX, AccelerometerY, AccelerometerZ, GyroX, GyroY, GyroZ, Ignored };

/// Field names of a row layout: "t", "acc_x", "acc_y", "acc_z", "gyro_x", "gyro_y", "gyro_z",
/// "-" (ignored). Throws ConfigError listing the names on anything else.
ImuField parse_imu_field(const std::string& name);

/// Factor from a declared unit to SI for `kind`: accelerometer "m/s^2" (1) or "g" (9.80665,
/// standard gravity) for rates, "m/s" (1) for increments; gyro "rad/s" (1) or "deg/s" (π/180)
/// for rates, "rad" (1) or "deg" (π/180) for increments. Throws ConfigError naming the units
/// allowed for the kind.
double accelerometer_unit_factor(const std::string& unit, ImuInputKind kind);
double gyro_unit_factor(const std::string& unit, ImuInputKind kind);

struct ImuTextFormat {
  std::vector<ImuField> fields;  ///< one entry per field of a row; each of the 7 quantities exactly once
  ImuInputKind kind = ImuInputKind::Rates;
  char delimiter = ',';
  char comment = '#';
  int header_lines = 0;
  int skip_first_rows = 0;
  int skip_last_rows = 0;
  double accelerometer_factor = 1.0;  ///< to m/s² (rates) or m/s (increments)
  double gyro_factor = 1.0;           ///< to rad/s (rates) or rad (increments)
  double time_scale = 1.0;            ///< s per unit of the time field
  double time_offset = 0.0;           ///< s, added after scaling
  double max_gap = 1.0;               ///< s, longest allowed step between rows

  /// Throws ConfigError when a quantity is missing or repeated, or a number is out of range.
  void validate() const;
};

struct ImuTextFile {
  std::string path;
  ImuSeries series;            ///< sensor axes, SI, time = field × time_scale + time_offset
  std::vector<int> lines;      ///< file line (1-based) of each series row
  int truncated_rows = 0;      ///< first/last rows skipped as truncated
  std::vector<int> truncated_lines;  ///< their lines
};

/// Reads `path` (see the file comment). At least 2 rows must remain.
ImuTextFile read_imu_text_file(const std::string& path, const ImuTextFormat& format);
/// The same from text in memory (`path` only names it in messages).
ImuTextFile parse_imu_text(const std::string& text, const std::string& path, const ImuTextFormat& format);

/// An RTKLIB time-tag file (".tag", written next to a stream capture by str2str/rtknavi):
/// a 64-byte header — "TIMETAG RTKLIB <version>" padded to 60 bytes and uint32 tick_f (the
/// capture computer's millisecond tick at the start) —, uint32 time (Unix-style seconds of the
/// start, GPS time scale), double fraction of a second, then records (uint32 ms since the start,
/// uint32 byte offset into the capture), little-endian.
struct RtklibTimeTag {
  std::string path;
  std::string version;     ///< the text after "TIMETAG RTKLIB "
  GpsTime start;           ///< GPST of the start of the capture
  double duration = 0.0;   ///< s, tick of the last record
  int records = 0;
};

/// Throws DataError naming the file on a missing file, a wrong header or a short record.
RtklibTimeTag read_rtklib_time_tag(const std::string& path);

/// GPST (seconds of week `week`) of every row of `series` from a time tag, as the upstream
/// tools of the drive/walk data sets map their IMU logs (rtklibexplorer/GNSS_IMU): the first row
/// is the start of the capture and the last row its end, the IMU clock stretched linearly in
/// between (t_gps = start + (t − t_first) · duration / (t_last − t_first)). Throws DataError when
/// the series has fewer than 2 rows or a non-positive span.
void map_time_tag(ImuSeries& series, const RtklibTimeTag& tag, int week);

/// C_s_b (sensor → body axes) from a mounting given as roll/pitch/yaw of the sensor-to-body
/// rotation, degrees, in the convention of Groves' Euler_to_CTM (the upstream configurations of
/// the data sets): f_b = C_s_b f_s with C_s_b = (R_z(ψ) R_y(θ) R_x(φ))ᵀ. The misalignment angles
/// are added to the mounting angles, as those configurations do.
Eigen::Matrix3d sensor_to_body(const Eigen::Vector3d& mounting_rpy_deg, const Eigen::Vector3d& misalignment_rpy_deg);

/// f_b = C_s_b f_s and ω_b = C_s_b ω_s (or the increments) for every row, in place.
void rotate_to_body(ImuSeries& series, const Eigen::Matrix3d& C_s_b);

/// Median time step of a series, s (0 for fewer than 2 rows).
double median_time_step(const ImuSeries& series);

}  // namespace estgraph::navigation
