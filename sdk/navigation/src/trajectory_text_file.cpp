#include "estgraph/navigation/trajectory_text_file.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <fstream>
#include <iterator>
#include <optional>
#include <sstream>
#include <string_view>

#include "estgraph/error.hpp"

namespace estgraph::navigation {

namespace {

constexpr double kDegree = M_PI / 180.0;
constexpr const char* kColumnNames =
    "t, lat_deg, lat_rad, lon_deg, lon_rad, h, roll_deg, roll_rad, pitch_deg, pitch_rad, yaw_deg, yaw_rad, - (ignored)";
constexpr int kQuantities = 7;
constexpr const char* kQuantityNames[kQuantities] = {"t", "lat", "lon", "h", "roll", "pitch", "yaw"};

bool is_blank(char c) { return c == ' ' || c == '\t'; }

std::string_view trim(std::string_view s) {
  while (!s.empty() && is_blank(s.front())) s.remove_prefix(1);
  while (!s.empty() && (is_blank(s.back()) || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

std::vector<std::string_view> split(std::string_view line, char delimiter) {
  std::vector<std::string_view> fields;
  if (is_blank(delimiter)) {
    std::size_t i = 0;
    while (i < line.size()) {
      while (i < line.size() && is_blank(line[i])) ++i;
      if (i == line.size()) break;
      std::size_t j = i;
      while (j < line.size() && !is_blank(line[j])) ++j;
      fields.push_back(line.substr(i, j - i));
      i = j;
    }
    return fields;
  }
  std::size_t start = 0;
  while (true) {
    const std::size_t next = line.find(delimiter, start);
    fields.push_back(trim(line.substr(start, next == std::string_view::npos ? std::string_view::npos : next - start)));
    if (next == std::string_view::npos) break;
    start = next + 1;
  }
  return fields;
}

}  // namespace

TrajectoryColumn parse_trajectory_column(const std::string& name) {
  auto angle = [&](TrajectoryField field, const std::string& stem) -> std::optional<TrajectoryColumn> {
    if (name == stem + "_deg") return TrajectoryColumn{field, kDegree};
    if (name == stem + "_rad") return TrajectoryColumn{field, 1.0};
    return std::nullopt;
  };
  if (name == "t") return {TrajectoryField::Time, 1.0};
  if (name == "h") return {TrajectoryField::Height, 1.0};
  if (name == "-") return {TrajectoryField::Ignored, 1.0};
  for (const auto& [field, stem] : {std::pair{TrajectoryField::Latitude, "lat"}, {TrajectoryField::Longitude, "lon"},
                                    {TrajectoryField::Roll, "roll"}, {TrajectoryField::Pitch, "pitch"},
                                    {TrajectoryField::Yaw, "yaw"}})
    if (auto c = angle(field, stem)) return *c;
  throw ConfigError("trajectory column '" + name + "' is not one of: " + kColumnNames);
}

void TrajectoryTextFormat::validate() const {
  std::array<int, kQuantities> count{};
  for (const TrajectoryColumn& c : columns)
    if (c.field != TrajectoryField::Ignored) ++count[static_cast<std::size_t>(c.field)];
  for (int q = 0; q < 4; ++q)
    if (count[static_cast<std::size_t>(q)] != 1)
      throw ConfigError(std::string("the trajectory columns must name '") + kQuantityNames[q] +
                        (q == 1 || q == 2 ? "_deg' or '" + std::string(kQuantityNames[q]) + "_rad'" : "'") +
                        " exactly once, they do " + std::to_string(count[static_cast<std::size_t>(q)]) + " times");
  const int attitude = count[4] + count[5] + count[6];
  if (!(attitude == 0 || (count[4] == 1 && count[5] == 1 && count[6] == 1)))
    throw ConfigError("the trajectory columns must name roll, pitch and yaw once each, or none of them");
  if (header_lines < 0) throw ConfigError("trajectory header_lines must be >= 0");
  if (!(time_scale > 0.0) || !std::isfinite(time_scale)) throw ConfigError("trajectory time scale must be finite and > 0");
  if (!std::isfinite(time_offset)) throw ConfigError("trajectory time offset must be finite");
}

bool TrajectoryTextFormat::has_attitude() const {
  for (const TrajectoryColumn& c : columns)
    if (c.field == TrajectoryField::Roll) return true;
  return false;
}

std::vector<TrajectorySample> parse_trajectory_text(const std::string& text, const std::string& path,
                                                    const TrajectoryTextFormat& format) {
  format.validate();
  const bool attitude = format.has_attitude();
  const std::size_t expected = format.columns.size();
  std::vector<TrajectorySample> samples;
  std::string_view rest(text);
  int number = 0;
  while (!rest.empty()) {
    const std::size_t eol = rest.find('\n');
    const std::string_view raw = rest.substr(0, eol);
    rest = eol == std::string_view::npos ? std::string_view() : rest.substr(eol + 1);
    ++number;
    if (number <= format.header_lines) continue;
    const std::string_view line = trim(raw);
    if (line.empty() || line.front() == format.comment) continue;
    const std::string where = path + ":" + std::to_string(number);
    const std::vector<std::string_view> fields = split(line, format.delimiter);
    if (fields.size() != expected)
      throw DataError(where + ": malformed trajectory row: " + std::to_string(fields.size()) + " fields, the columns declare " +
                      std::to_string(expected));
    std::array<double, kQuantities> values{};
    for (std::size_t f = 0; f < expected; ++f) {
      const TrajectoryColumn& column = format.columns[f];
      if (column.field == TrajectoryField::Ignored) continue;
      const std::string_view field = fields[f];
      double x = 0.0;
      const char* first = field.data();
      const char* last = first + field.size();
      if (!field.empty() && *first == '+') ++first;
      const auto [end, error] = std::from_chars(first, last, x);
      if (field.empty() || error != std::errc() || end != last || !std::isfinite(x))
        throw DataError(where + ": malformed trajectory row: field " + std::to_string(f + 1) + " ('" +
                        kQuantityNames[static_cast<int>(column.field)] + "') is not a number: '" + std::string(field) + "'");
      values[static_cast<std::size_t>(column.field)] = x * column.factor;
    }
    TrajectorySample s;
    s.time = values[0] * format.time_scale + format.time_offset;
    s.latitude = values[1];
    s.longitude = values[2];
    s.height = values[3];
    if (attitude) s.euler = Eigen::Vector3d(values[4], values[5], values[6]);
    s.where = where;
    samples.push_back(std::move(s));
  }
  return samples;
}

std::vector<TrajectorySample> read_trajectory_text_file(const std::string& path, const TrajectoryTextFormat& format) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw DataError(path + ": cannot open the trajectory file (does the file exist?)");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return parse_trajectory_text(text, path, format);
}

}  // namespace estgraph::navigation
