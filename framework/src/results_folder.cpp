#include "estgraph/framework/results_folder.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <set>

#include "estgraph/error.hpp"

namespace estgraph::framework {

namespace fs = std::filesystem;

std::string run_folder_name(int run, int runs) {
  int width = 4;
  for (int r = runs - 1; r >= 10000; r /= 10) ++width;
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "run-%0*d", width, run);
  return buffer;
}

std::string sweep_folder_name(int point, int points) {
  int width = 2;
  for (int p = points - 1; p >= 100; p /= 10) ++width;
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "sweep-%0*d", width, point);
  return buffer;
}

fs::path partial_file_name(const fs::path& path) {
  return path.parent_path() / ("." + path.filename().string() + kPartialFileSuffix);
}

void write_text_file(const fs::path& path, const std::string& text) {
  const fs::path partial = partial_file_name(path);
  std::ofstream out(partial, std::ios::binary | std::ios::trunc);
  out << text;
  out.close();
  if (!out) {
    std::error_code ec;
    fs::remove(partial, ec);
    throw Error("cannot write " + path.string());
  }
  std::error_code ec;
  fs::rename(partial, path, ec);
  if (ec) {
    fs::remove(partial, ec);
    throw Error("cannot write " + path.string() + ": " + ec.message());
  }
}

std::string format_csv_number(double x) {
  if (std::isnan(x)) return "nan";
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.17g", x);
  return buffer;
}

std::string format_json_number(double x) {
  if (!std::isfinite(x)) return "null";
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.17g", x);
  return buffer;
}

std::string json_string(const std::string& text) {
  std::string out = "\"";
  for (unsigned char c : text) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      case '\r': out += "\\r"; break;
      default:
        if (c < 0x20) {
          char buffer[8];
          std::snprintf(buffer, sizeof buffer, "\\u%04x", c);
          out += buffer;
        } else {
          out += static_cast<char>(c);
        }
    }
  }
  return out + "\"";
}

std::string metrics_json(const Metrics& metrics) {
  std::string out = "{";
  bool first = true;
  for (const auto& [name, value] : metrics) {
    out += (first ? "\n  " : ",\n  ") + json_string(name) + ": " + format_json_number(value);
    first = false;
  }
  return out + (first ? "}\n" : "\n}\n");
}

std::string csv_field(const std::string& text) {
  if (text.find_first_of(",\"\n") == std::string::npos) return text;
  std::string out = "\"";
  for (char c : text) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

std::string metrics_csv(const std::vector<MetricsRow>& rows, const std::string& sweep_parameter) {
  std::set<std::string> names;
  for (const MetricsRow& row : rows)
    if (row.metrics != nullptr)
      for (const auto& entry : *row.metrics) names.insert(entry.first);
  const bool sweep = !sweep_parameter.empty();
  std::string out = sweep ? "sweep," + csv_field(sweep_parameter) + ",run" : "run";
  for (const std::string& name : names) out += "," + csv_field(name);
  out += "\n";
  for (const MetricsRow& row : rows) {
    if (sweep) out += std::to_string(row.sweep_point) + "," + csv_field(row.sweep_value) + ",";
    out += std::to_string(row.run);
    for (const std::string& name : names) {
      out += ",";
      if (row.metrics == nullptr) continue;
      auto it = row.metrics->find(name);
      if (it != row.metrics->end()) out += format_csv_number(it->second);
    }
    out += "\n";
  }
  return out;
}

std::map<std::string, MetricStatistics> metric_statistics(const std::vector<const Metrics*>& runs) {
  std::map<std::string, std::vector<double>> values;
  std::map<std::string, int> non_finite;
  for (const Metrics* m : runs) {
    if (m == nullptr) continue;
    for (const auto& [name, x] : *m) {
      if (std::isfinite(x)) values[name].push_back(x);
      else ++non_finite[name];
      values.try_emplace(name);
    }
  }
  std::map<std::string, MetricStatistics> out;
  for (const auto& [name, xs] : values) {
    MetricStatistics s;
    s.count = static_cast<int>(xs.size());
    s.non_finite = non_finite[name];
    if (!xs.empty()) {
      double sum = 0;
      s.minimum = s.maximum = xs[0];
      for (double x : xs) {
        sum += x;
        s.minimum = std::min(s.minimum, x);
        s.maximum = std::max(s.maximum, x);
      }
      s.mean = sum / static_cast<double>(xs.size());
      // Two-pass variance: no cancellation for metrics with a large mean.
      double squares = 0;
      for (double x : xs) squares += (x - s.mean) * (x - s.mean);
      s.standard_deviation = xs.size() > 1 ? std::sqrt(squares / static_cast<double>(xs.size() - 1)) : 0.0;
    }
    out[name] = s;
  }
  return out;
}

}  // namespace estgraph::framework
