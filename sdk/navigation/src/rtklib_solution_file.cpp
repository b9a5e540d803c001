#include "estgraph/navigation/rtklib_solution_file.hpp"

#include <GeographicLib/Geocentric.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ostream>
#include <sstream>

#include "estgraph/error.hpp"
#include "rinex_text.hpp"

namespace estgraph::navigation {
namespace {

bool parse_double(const std::string& text, double& value) {
  char* end = nullptr;
  value = std::strtod(text.c_str(), &end);
  return end != text.c_str() && *end == '\0' && std::isfinite(value);
}

}  // namespace

RtklibSolution read_rtklib_solution(const std::string& path) {
  detail::RinexTextFile file(path, "the RTKLIB solution file");
  RtklibSolution solution;
  solution.path = path;
  bool layout_known = false;
  while (file.next()) {
    const std::string& line = file.line();
    if (line.empty() || line.find_first_not_of(" \t") == std::string::npos) continue;
    if (line[0] == '%') {
      if (line.find("latitude(") != std::string::npos) {
        solution.geodetic = true;
        layout_known = true;
      } else if (line.find("x-ecef(") != std::string::npos) {
        solution.geodetic = false;
        layout_known = true;
      }
      continue;
    }
    if (!layout_known) file.fail("a '%' column header line naming latitude(deg) or x-ecef(m) before the data");
    std::istringstream tokens(line);
    std::vector<std::string> fields;
    for (std::string token; tokens >> token;) fields.push_back(token);
    if (fields.size() < 7) file.fail("a solution line with time, 3 coordinates, Q and ns (at least 7 fields)");
    PositionFix fix;
    if (fields[0].find('/') != std::string::npos) {
      int year = 0, month = 0, day = 0, hour = 0, minute = 0;
      double second = 0.0;
      if (std::sscanf(fields[0].c_str(), "%d/%d/%d", &year, &month, &day) != 3 ||
          std::sscanf(fields[1].c_str(), "%d:%d:%lf", &hour, &minute, &second) != 3) {
        file.fail("a GPST time 'yyyy/mm/dd hh:mm:ss.sss'", fields[0] + " " + fields[1]);
      }
      try {
        fix.time = GpsTime::from_calendar(year, month, day, hour, minute, second);
      } catch (const DataError& error) {
        file.fail(std::string("a valid time (") + error.what() + ")", fields[0] + " " + fields[1]);
      }
    } else {
      double week = 0.0, tow = 0.0;
      if (!parse_double(fields[0], week) || !parse_double(fields[1], tow) || week != std::floor(week) ||
          !(week >= 0.0 && week < 1e6) || !(tow >= 0.0 && tow <= 604800.0)) {
        file.fail("a GPST time 'week seconds-of-week' (week 0..999999, seconds 0..604800)", fields[0] + " " + fields[1]);
      }
      fix.time = GpsTime(static_cast<int>(week), tow);
    }
    double values[3];
    for (int k = 0; k < 3; ++k) {
      if (!parse_double(fields[static_cast<std::size_t>(2 + k)], values[k])) {
        file.fail(std::string(solution.geodetic ? "latitude/longitude/height" : "x/y/z-ECEF") + " number",
                  fields[static_cast<std::size_t>(2 + k)]);
      }
    }
    if (solution.geodetic) {
      GeographicLib::Geocentric::WGS84().Forward(values[0], values[1], values[2], fix.r_e.x(), fix.r_e.y(),
                                                 fix.r_e.z());
    } else {
      fix.r_e = Eigen::Vector3d(values[0], values[1], values[2]);
    }
    double q = 0.0, ns = 0.0;
    if (!parse_double(fields[5], q) || !parse_double(fields[6], ns) || !(q >= 0.0 && q < 1e6) || !(ns >= 0.0 && ns < 1e6))
      file.fail("the quality flag Q and ns (numbers 0..999999)", fields[5] + " " + fields[6]);
    fix.quality = static_cast<int>(q);
    fix.satellites = static_cast<int>(ns);
    if (fields.size() >= 10) {
      for (int k = 0; k < 3; ++k) parse_double(fields[static_cast<std::size_t>(7 + k)], fix.sigma(k));
    }
    if (fields.size() >= 18) {
      for (int k = 0; k < 3; ++k) parse_double(fields[static_cast<std::size_t>(15 + k)], fix.v_neu(k));
    }
    if (fields.size() >= 21) {
      for (int k = 0; k < 3; ++k) parse_double(fields[static_cast<std::size_t>(18 + k)], fix.sigma_v(k));
    }
    if (!solution.fixes.empty() && !(solution.fixes.back().time < fix.time)) {
      file.fail("solutions in increasing time order", fields[0] + " " + fields[1]);
    }
    solution.fixes.push_back(fix);
  }
  return solution;
}

void write_rtklib_solution(std::ostream& out, const std::vector<PositionFix>& fixes,
                           const std::vector<std::string>& comments) {
  for (const std::string& c : comments) out << "% " << c << '\n';
  out << "%  GPST                  latitude(deg) longitude(deg)  height(m)   Q  ns   sdn(m)   sde(m)   sdu(m)\n";
  char buffer[256];
  for (const PositionFix& fix : fixes) {
    double lat = 0.0, lon = 0.0, h = 0.0;
    GeographicLib::Geocentric::WGS84().Reverse(fix.r_e.x(), fix.r_e.y(), fix.r_e.z(), lat, lon, h);
    // Round to the printed millisecond first so that the calendar fields are consistent.
    const GpsTime shown(fix.time.week(), std::round(fix.time.seconds_of_week() * 1000.0) / 1000.0);
    const CalendarTime d = shown.to_calendar();
    std::snprintf(buffer, sizeof buffer,
                  "%04d/%02d/%02d %02d:%02d:%06.3f %14.9f %14.9f %10.4f %3d %3d %8.4f %8.4f %8.4f\n", d.year,
                  d.month, d.day, d.hour, d.minute, d.second, lat, lon, h, fix.quality, fix.satellites,
                  fix.sigma.x(), fix.sigma.y(), fix.sigma.z());
    out << buffer;
  }
}

int nearest_fix(const std::vector<PositionFix>& fixes, const GpsTime& t, double tolerance) {
  auto it = std::lower_bound(fixes.begin(), fixes.end(), t,
                             [](const PositionFix& f, const GpsTime& time) { return f.time < time; });
  int best = -1;
  double best_distance = tolerance;
  for (auto candidate : {it, it == fixes.begin() ? it : it - 1}) {
    if (candidate == fixes.end()) continue;
    const double distance = std::fabs(candidate->time - t);
    if (distance <= best_distance) {
      best_distance = distance;
      best = static_cast<int>(candidate - fixes.begin());
    }
  }
  return best;
}

}  // namespace estgraph::navigation
