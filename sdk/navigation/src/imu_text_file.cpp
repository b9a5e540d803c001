#include "estgraph/navigation/imu_text_file.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <sstream>

#include "estgraph/error.hpp"
#include "estgraph/navigation/rotation.hpp"

namespace estgraph::navigation {

namespace {

constexpr double kStandardGravity = 9.80665;  // m/s², the "g" of accelerometer datasheets
constexpr double kDegree = M_PI / 180.0;
constexpr double kGpsEpochUnix = 315964800.0;  // 1980-01-06 00:00:00 in Unix seconds
constexpr double kSecondsPerWeek = 604800.0;

std::string read_whole_file(const std::string& path, const char* what) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw DataError(path + ": cannot open the " + what + " (does the file exist?)");
  std::string text;
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  in.seekg(0, std::ios::beg);
  text.resize(static_cast<std::size_t>(std::max<std::streamoff>(size, 0)));
  if (size > 0) in.read(text.data(), size);
  if (!in) throw DataError(path + ": cannot read the " + what);
  return text;
}

std::string format_seconds(double t) {
  std::ostringstream s;
  s.precision(12);
  s << t;
  return s.str();
}

// One data line: where it is and how it parsed.
struct Line {
  const char* begin = nullptr;
  const char* end = nullptr;  // without the terminator and a trailing '\r'
  int number = 0;
  bool terminated = true;
};

enum class RowStatus { Ok, WrongFieldCount, BadNumber };

struct ParsedRow {
  RowStatus status = RowStatus::Ok;
  double values[7] = {};  // t, acc x y z, gyro x y z (raw units)
  int fields = 0;
  int bad_field = -1;
};

int quantity_index(ImuField field) {
  switch (field) {
    case ImuField::Time: return 0;
    case ImuField::AccelerometerX: return 1;
    case ImuField::AccelerometerY: return 2;
    case ImuField::AccelerometerZ: return 3;
    case ImuField::GyroX: return 4;
    case ImuField::GyroY: return 5;
    case ImuField::GyroZ: return 6;
    case ImuField::Ignored: return -1;
  }
  return -1;
}

inline bool is_blank(char c) { return c == ' ' || c == '\t'; }

ParsedRow parse_row(const Line& line, const ImuTextFormat& format, const std::vector<int>& targets) {
  ParsedRow row;
  const char* p = line.begin;
  const int expected = static_cast<int>(targets.size());
  int field = 0;
  while (true) {
    const char* field_end = p;
    while (field_end < line.end && *field_end != format.delimiter) ++field_end;
    if (field < expected) {
      const int target = targets[static_cast<std::size_t>(field)];
      if (target >= 0) {
        const char* b = p;
        const char* e = field_end;
        while (b < e && is_blank(*b)) ++b;
        while (e > b && is_blank(e[-1])) --e;
        if (b < e && *b == '+') ++b;
        double value = 0.0;
        const auto result = std::from_chars(b, e, value);
        if (b == e || result.ec != std::errc() || result.ptr != e || !std::isfinite(value)) {
          if (row.status == RowStatus::Ok) {
            row.status = RowStatus::BadNumber;
            row.bad_field = field;
          }
        } else {
          row.values[target] = value;
        }
      }
    }
    ++field;
    if (field_end >= line.end) break;
    p = field_end + 1;
  }
  row.fields = field;
  if (field != expected) row.status = RowStatus::WrongFieldCount;
  return row;
}

std::string row_problem(const ParsedRow& row, const Line& line, int expected) {
  const std::string text(line.begin, line.end);
  if (row.status == RowStatus::WrongFieldCount)
    return "expected " + std::to_string(expected) + " fields, got " + std::to_string(row.fields) + " ('" + text + "')";
  return "field " + std::to_string(row.bad_field + 1) + " is not a number ('" + text + "')";
}

}  // namespace

ImuField parse_imu_field(const std::string& name) {
  static const std::pair<const char*, ImuField> names[] = {
      {"t", ImuField::Time},          {"acc_x", ImuField::AccelerometerX}, {"acc_y", ImuField::AccelerometerY},
      {"acc_z", ImuField::AccelerometerZ}, {"gyro_x", ImuField::GyroX},    {"gyro_y", ImuField::GyroY},
      {"gyro_z", ImuField::GyroZ},    {"-", ImuField::Ignored}};
  for (const auto& [text, field] : names)
    if (name == text) return field;
  throw ConfigError("IMU field '" + name + "' is not one of: t, acc_x, acc_y, acc_z, gyro_x, gyro_y, gyro_z, - (ignored)");
}

double accelerometer_unit_factor(const std::string& unit, ImuInputKind kind) {
  if (kind == ImuInputKind::Rates) {
    if (unit == "m/s^2") return 1.0;
    if (unit == "g") return kStandardGravity;
    throw ConfigError("accelerometer unit '" + unit + "' does not fit IMU kind 'rates': use m/s^2 or g");
  }
  if (unit == "m/s") return 1.0;
  throw ConfigError("accelerometer unit '" + unit + "' does not fit IMU kind 'increments': use m/s (velocity increments)");
}

double gyro_unit_factor(const std::string& unit, ImuInputKind kind) {
  if (kind == ImuInputKind::Rates) {
    if (unit == "rad/s") return 1.0;
    if (unit == "deg/s") return kDegree;
    throw ConfigError("gyro unit '" + unit + "' does not fit IMU kind 'rates': use rad/s or deg/s");
  }
  if (unit == "rad") return 1.0;
  if (unit == "deg") return kDegree;
  throw ConfigError("gyro unit '" + unit + "' does not fit IMU kind 'increments': use rad or deg (angle increments)");
}

void ImuTextFormat::validate() const {
  std::array<int, 7> count{};
  for (ImuField f : fields) {
    const int q = quantity_index(f);
    if (q >= 0) ++count[static_cast<std::size_t>(q)];
  }
  static const char* names[] = {"t", "acc_x", "acc_y", "acc_z", "gyro_x", "gyro_y", "gyro_z"};
  for (int q = 0; q < 7; ++q) {
    if (count[static_cast<std::size_t>(q)] != 1)
      throw ConfigError(std::string("the IMU row layout must name '") + names[q] + "' exactly once, it does " +
                        std::to_string(count[static_cast<std::size_t>(q)]) + " times");
  }
  if (header_lines < 0 || skip_first_rows < 0 || skip_last_rows < 0)
    throw ConfigError("IMU header_lines, skip_first_rows and skip_last_rows must be >= 0");
  if (!(time_scale > 0.0) || !std::isfinite(time_scale)) throw ConfigError("IMU time scale must be finite and > 0");
  if (!std::isfinite(time_offset)) throw ConfigError("IMU time offset must be finite");
  if (!(max_gap > 0.0)) throw ConfigError("IMU max_gap must be > 0 s");
  if (!(accelerometer_factor > 0.0) || !(gyro_factor > 0.0)) throw ConfigError("IMU unit factors must be > 0");
}

ImuTextFile read_imu_text_file(const std::string& path, const ImuTextFormat& format) {
  return parse_imu_text(read_whole_file(path, "IMU file"), path, format);
}

ImuTextFile parse_imu_text(const std::string& text, const std::string& path, const ImuTextFormat& format) {
  format.validate();
  std::vector<int> targets;
  targets.reserve(format.fields.size());
  for (ImuField f : format.fields) targets.push_back(quantity_index(f));
  const int expected = static_cast<int>(targets.size());

  // Split into data lines once (no copies: pointers into `text`).
  std::vector<Line> lines;
  lines.reserve(text.size() / 32 + 1);
  const char* p = text.data();
  const char* const end = p + text.size();
  int number = 0;
  while (p < end) {
    const char* eol = static_cast<const char*>(std::memchr(p, '\n', static_cast<std::size_t>(end - p)));
    Line line;
    line.begin = p;
    line.terminated = eol != nullptr;
    line.end = eol != nullptr ? eol : end;
    line.number = ++number;
    p = eol != nullptr ? eol + 1 : end;
    if (line.end > line.begin && line.end[-1] == '\r') --line.end;
    if (number <= format.header_lines) continue;
    const char* first = line.begin;
    while (first < line.end && is_blank(*first)) ++first;
    if (first == line.end || *first == format.comment) continue;
    lines.push_back(line);
  }

  ImuTextFile out;
  out.path = path;
  const std::size_t skip_first = static_cast<std::size_t>(format.skip_first_rows);
  const std::size_t skip_last = static_cast<std::size_t>(format.skip_last_rows);
  std::size_t first = std::min(lines.size(), skip_first);
  std::size_t last = lines.size() > skip_last ? lines.size() - skip_last : 0;  // one past
  if (first >= last) {
    throw DataError(path + ": no IMU rows (" + std::to_string(lines.size()) + " data lines, " +
                    std::to_string(format.skip_first_rows) + " + " + std::to_string(format.skip_last_rows) +
                    " skipped)");
  }

  ImuSeries& series = out.series;
  series.kind = format.kind;
  const std::size_t capacity = last - first;
  series.time.reserve(capacity);
  series.accelerometer.reserve(capacity);
  series.gyro.reserve(capacity);
  out.lines.reserve(capacity);
  auto location = [&](const Line& line) { return path + ":" + std::to_string(line.number) + ": "; };

  for (std::size_t i = first; i < last; ++i) {
    const Line& line = lines[i];
    ParsedRow row = parse_row(line, format, targets);
    const bool edge_first = i == first;
    const bool edge_last = i + 1 == last;
    // A last line without terminator was cut off while being written, even if it parses.
    if (edge_last && !line.terminated && row.status == RowStatus::Ok && skip_last == 0)
      row.status = RowStatus::WrongFieldCount;
    if (row.status != RowStatus::Ok) {
      if (edge_first || edge_last) {
        ++out.truncated_rows;
        out.truncated_lines.push_back(line.number);
        continue;
      }
      throw DataError(location(line) + "malformed IMU row: " + row_problem(row, line, expected));
    }
    const double t = row.values[0] * format.time_scale + format.time_offset;
    if (!series.time.empty()) {
      const double previous = series.time.back();
      const int previous_line = out.lines.back();
      if (t == previous) {
        throw DataError(location(line) + "duplicate IMU time stamp t = " + format_seconds(t) +
                        " s (also on line " + std::to_string(previous_line) + ")");
      }
      if (t < previous) {
        throw DataError(location(line) + "IMU time goes backwards: t = " + format_seconds(t) + " s after " +
                        format_seconds(previous) + " s on line " + std::to_string(previous_line));
      }
      if (t - previous > format.max_gap) {
        throw DataError(location(line) + "gap of " + format_seconds(t - previous) + " s in the IMU data after line " +
                        std::to_string(previous_line) + " (longer than max_gap = " + format_seconds(format.max_gap) +
                        " s)");
      }
    }
    series.time.push_back(t);
    const Eigen::Vector3d acc(row.values[1], row.values[2], row.values[3]);
    const Eigen::Vector3d gyro(row.values[4], row.values[5], row.values[6]);
    const bool increments_start = format.kind == ImuInputKind::Increments && series.accelerometer.empty();
    series.accelerometer.push_back(increments_start ? Eigen::Vector3d::Zero() : Eigen::Vector3d(acc * format.accelerometer_factor));
    series.gyro.push_back(increments_start ? Eigen::Vector3d::Zero() : Eigen::Vector3d(gyro * format.gyro_factor));
    out.lines.push_back(line.number);
  }
  if (series.size() < 2) {
    throw DataError(path + ": only " + std::to_string(series.size()) +
                    " usable IMU rows (at least 2 are needed)");
  }
  return out;
}

// --- RTKLIB time tags -------------------------------------------------------------------------

RtklibTimeTag read_rtklib_time_tag(const std::string& path) {
  const std::string bytes = read_whole_file(path, "RTKLIB time-tag file");
  constexpr std::size_t kHeader = 64, kStart = 12, kRecord = 8;
  const std::string magic = "TIMETAG RTKLIB";
  if (bytes.size() < kHeader + kStart || bytes.compare(0, magic.size(), magic) != 0) {
    throw DataError(path + ": not an RTKLIB time-tag file (expected a 64-byte header starting '" + magic +
                    "' and the start time, got " + std::to_string(bytes.size()) + " bytes)");
  }
  auto u32 = [&](std::size_t at) {
    std::uint32_t v = 0;
    for (int k = 3; k >= 0; --k) v = (v << 8) | static_cast<unsigned char>(bytes[at + static_cast<std::size_t>(k)]);
    return v;
  };
  RtklibTimeTag tag;
  tag.path = path;
  const std::string header(bytes.data(), 60);
  tag.version = header.substr(magic.size(), header.find('\0') == std::string::npos ? std::string::npos
                                                                                   : header.find('\0') - magic.size());
  while (!tag.version.empty() && tag.version.front() == ' ') tag.version.erase(tag.version.begin());
  const std::uint32_t seconds = u32(kHeader);
  double fraction = 0.0;
  std::memcpy(&fraction, bytes.data() + kHeader + 4, sizeof fraction);
  if (!std::isfinite(fraction) || fraction < 0.0 || fraction >= 1.0)
    throw DataError(path + ": the start time's fraction of a second is " + format_seconds(fraction) + " (expected [0, 1))");
  const std::size_t body = bytes.size() - kHeader - kStart;
  if (body % kRecord != 0) {
    throw DataError(path + ": truncated record at byte " + std::to_string(bytes.size() - body % kRecord) +
                    " (records are 8 bytes: uint32 tick, uint32 file offset)");
  }
  tag.records = static_cast<int>(body / kRecord);
  if (tag.records < 1) throw DataError(path + ": the time-tag file has no records");
  tag.duration = u32(bytes.size() - kRecord) / 1000.0;
  const double since_epoch = static_cast<double>(seconds) - kGpsEpochUnix;
  if (since_epoch < 0.0) throw DataError(path + ": start time before the GPS epoch (" + std::to_string(seconds) + ")");
  const double week = std::floor(since_epoch / kSecondsPerWeek);
  tag.start = GpsTime(static_cast<int>(week), since_epoch - week * kSecondsPerWeek + fraction);
  return tag;
}

void map_time_tag(ImuSeries& series, const RtklibTimeTag& tag, int week) {
  if (series.size() < 2) throw DataError(tag.path + ": an IMU series of fewer than 2 rows cannot be mapped to GPST");
  const double first = series.time.front();
  const double span = series.time.back() - first;
  if (!(span > 0.0) || !(tag.duration > 0.0)) {
    throw DataError(tag.path + ": cannot map the IMU clock to GPST (IMU span " + format_seconds(span) +
                    " s, time-tag duration " + format_seconds(tag.duration) + " s; both must be > 0)");
  }
  const double start = tag.start - GpsTime(week, 0.0);
  const double stretch = tag.duration / span;
  for (double& t : series.time) t = start + (t - first) * stretch;
}

Eigen::Matrix3d sensor_to_body(const Eigen::Vector3d& mounting_rpy_deg, const Eigen::Vector3d& misalignment_rpy_deg) {
  const Eigen::Vector3d a = (mounting_rpy_deg + misalignment_rpy_deg) * kDegree;
  return dcm_from_euler(a.x(), a.y(), a.z()).transpose();
}

void rotate_to_body(ImuSeries& series, const Eigen::Matrix3d& C_s_b) {
  for (std::size_t i = 0; i < series.time.size(); ++i) {
    series.accelerometer[i] = C_s_b * series.accelerometer[i];
    series.gyro[i] = C_s_b * series.gyro[i];
  }
}

double median_time_step(const ImuSeries& series) {
  if (series.size() < 2) return 0.0;
  std::vector<double> steps(series.time.size() - 1);
  for (std::size_t i = 1; i < series.time.size(); ++i) steps[i - 1] = series.time[i] - series.time[i - 1];
  std::nth_element(steps.begin(), steps.begin() + static_cast<std::ptrdiff_t>(steps.size() / 2), steps.end());
  return steps[steps.size() / 2];
}

}  // namespace estgraph::navigation
