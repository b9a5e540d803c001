// The gnss: section of a scenario file and its simulator (see the header).
#include "estgraph/navigation/gnss_scenario.hpp"

#include <cmath>
#include <cstdio>
#include <set>

#include "estgraph/error.hpp"
#include "estgraph/navigation/nominal_constellation.hpp"
#include "estgraph/navigation/rinex_navigation_reader.hpp"

namespace estgraph::navigation {
namespace {

constexpr double kDegree = M_PI / 180.0;

void check_keys(const Value& map, const std::string& path, const std::set<std::string>& known) {
  if (map.kind() != Value::Kind::Map) map.fail(path + ": expected a map");
  for (const auto& [key, value] : map.as_map()) {
    if (known.count(key) == 0) {
      std::string list;
      for (const std::string& k : known) list += (list.empty() ? "" : ", ") + k;
      value.fail(path + ": unknown key '" + key + "'; known keys: " + list);
    }
  }
}

double real_at(const Value& map, const std::string& key, const std::string& path, double fallback,
               bool non_negative) {
  const Value* value = map.find(key);
  if (value == nullptr) return fallback;
  const double x = value->as_real();
  if (!std::isfinite(x) || (non_negative && x < 0.0))
    value->fail(path + "." + key + ": must be finite" + (non_negative ? " and >= 0" : ""));
  return x;
}

bool bool_at(const Value& map, const std::string& key, bool fallback) {
  const Value* value = map.find(key);
  return value == nullptr ? fallback : value->as_bool();
}

Eigen::Vector3d sigma3(const Value& value, const std::string& path, double scale) {
  const Eigen::VectorXd v = value.as_vector();
  Eigen::Vector3d out;
  if (v.size() == 1) {
    out.setConstant(v(0));
  } else if (v.size() == 3) {
    out = v;
  } else {
    value.fail(path + ": expected one number (all axes) or a list of 3 (north, east, down)");
  }
  if (!out.allFinite() || (out.array() < 0.0).any()) value.fail(path + ": sigmas must be finite and >= 0");
  return out * scale;
}

GpsTime parse_start_time(const Value& value) {
  if (value.kind() == Value::Kind::Map) {
    check_keys(value, "gnss.start_time", {"week", "seconds_of_week"});
    const std::int64_t week = value.at("week").as_integer();
    const double seconds = value.at("seconds_of_week").as_real();
    if (week < 0 || !(seconds >= 0.0 && seconds < 604800.0))
      value.fail("gnss.start_time: expected week >= 0 and 0 <= seconds_of_week < 604800");
    return GpsTime(static_cast<int>(week), seconds);
  }
  const std::string& text = value.as_string();
  int year = 0, month = 0, day = 0, hour = 0, minute = 0;
  double second = 0.0;
  char tail = 0;
  if (std::sscanf(text.c_str(), "%d-%d-%d %d:%d:%lf%c", &year, &month, &day, &hour, &minute, &second, &tail) != 6)
    value.fail("gnss.start_time: expected \"YYYY-MM-DD HH:MM:SS\" (GPST) or {week, seconds_of_week}, got '" +
               text + "'");
  try {
    return GpsTime::from_calendar(year, month, day, hour, minute, second);
  } catch (const DataError& e) {
    value.fail(std::string("gnss.start_time: ") + e.what());
  }
}

}  // namespace

GnssScenario parse_gnss_scenario(const Value& section, const std::filesystem::path& scenario_directory) {
  check_keys(section, "gnss",
             {"start_time", "constellation", "navigation_file", "elevation_mask_deg", "pseudorange_sigma",
              "receiver_clock", "ionosphere", "troposphere", "initial_ins_error"});
  GnssScenario s;
  s.simulation.start_time = parse_start_time(section.at("start_time"));
  s.start_time_location = section.at("start_time").location();
  const Value& constellation = section.at("constellation");
  s.constellation = constellation.as_string();
  if (s.constellation != "broadcast" && s.constellation != "nominal")
    constellation.fail("gnss.constellation: expected 'broadcast' or 'nominal', got '" + s.constellation + "'");
  if (const Value* file = section.find("navigation_file")) {
    std::filesystem::path path = file->as_string();
    if (path.is_relative()) path = scenario_directory / path;
    s.navigation_file = path.lexically_normal();
    if (s.constellation != "broadcast")
      file->fail("gnss.navigation_file: only used with constellation: broadcast");
  } else if (s.constellation == "broadcast") {
    constellation.fail("gnss: constellation 'broadcast' needs navigation_file (a RINEX GPS navigation file)");
  }
  PseudorangeSimulatorOptions& p = s.simulation.pseudorange;
  p.elevation_mask = real_at(section, "elevation_mask_deg", "gnss", 10.0, false) * kDegree;
  if (const Value* sigma = section.find("pseudorange_sigma")) {
    p.noise_sigma = sigma->as_real();
    if (!(p.noise_sigma > 0.0) || !std::isfinite(p.noise_sigma)) sigma->fail("gnss.pseudorange_sigma: must be > 0");
  }
  if (const Value* clock = section.find("receiver_clock")) {
    check_keys(*clock, "gnss.receiver_clock",
               {"initial_bias", "initial_bias_sigma", "initial_drift", "initial_drift_sigma", "bias_psd", "drift_psd"});
    const std::string path = "gnss.receiver_clock";
    p.clock.initial_bias = real_at(*clock, "initial_bias", path, p.clock.initial_bias, false);
    p.clock.initial_drift = real_at(*clock, "initial_drift", path, p.clock.initial_drift, false);
    p.clock.bias_psd = real_at(*clock, "bias_psd", path, p.clock.bias_psd, true);
    p.clock.drift_psd = real_at(*clock, "drift_psd", path, p.clock.drift_psd, true);
    s.simulation.initial_clock_bias_sigma = real_at(*clock, "initial_bias_sigma", path, 0.0, true);
    s.simulation.initial_clock_drift_sigma = real_at(*clock, "initial_drift_sigma", path, 0.0, true);
  }
  p.ionosphere = bool_at(section, "ionosphere", false);
  p.troposphere = bool_at(section, "troposphere", false);
  if (const Value* error = section.find("initial_ins_error")) {
    check_keys(*error, "gnss.initial_ins_error", {"position", "velocity", "attitude_deg"});
    InitialInsErrorSigma sigma;
    if (const Value* v = error->find("position")) sigma.position_ned = sigma3(*v, "gnss.initial_ins_error.position", 1.0);
    if (const Value* v = error->find("velocity")) sigma.velocity_ned = sigma3(*v, "gnss.initial_ins_error.velocity", 1.0);
    if (const Value* v = error->find("attitude_deg"))
      sigma.attitude = sigma3(*v, "gnss.initial_ins_error.attitude_deg", kDegree);
    s.initial_ins_error = sigma;
  }
  return s;
}

GnssScenarioSimulator::GnssScenarioSimulator(GnssScenario scenario) : scenario_(std::move(scenario)) {
  if (scenario_.constellation == "broadcast") {
    const RinexNavigationData navigation = read_rinex_navigation(scenario_.navigation_file.string());
    ephemerides_ = std::make_unique<GpsEphemerisSet>();
    ephemerides_->add(navigation.ephemerides);
    if (scenario_.simulation.pseudorange.ionosphere) {
      if (!navigation.klobuchar)
        throw ConfigError("gnss.ionosphere: " + scenario_.navigation_file.string() +
                          " has no Klobuchar (ION ALPHA/BETA) header lines");
      scenario_.simulation.pseudorange.klobuchar = navigation.klobuchar;
    }
    satellites_ = std::make_unique<BroadcastEphemerisSource>(*ephemerides_);
  } else {
    if (scenario_.simulation.pseudorange.ionosphere)
      throw ConfigError("gnss.ionosphere: the nominal constellation has no Klobuchar parameters");
    NominalConstellationParameters parameters;
    parameters.reference_epoch = scenario_.simulation.start_time;
    satellites_ = std::make_unique<NominalConstellation>(parameters);
  }
}

GnssScenarioSimulator::~GnssScenarioSimulator() = default;

std::vector<std::size_t> GnssScenarioSimulator::epochs_without_ephemeris(const std::vector<GpsTime>& times) const {
  std::vector<std::size_t> out;
  if (!ephemerides_) return out;
  const std::vector<int> prns = ephemerides_->prns();
  for (std::size_t k = 0; k < times.size(); ++k) {
    bool covered = false;
    for (int prn : prns)
      if ((covered = ephemerides_->select(prn, times[k]) != nullptr)) break;
    if (!covered) out.push_back(k);
  }
  return out;
}

std::string GnssScenarioSimulator::ephemeris_span() const {
  if (!ephemerides_) return "";
  std::optional<GpsTime> first, last;
  std::size_t records = 0;
  for (int prn : ephemerides_->prns())
    for (const GpsEphemeris& e : ephemerides_->records(prn)) {
      ++records;
      if (!first || e.toe < *first) first = e.toe;
      if (!last || *last < e.toe) last = e.toe;
    }
  if (!first) return "it has no GPS record";
  return "its " + std::to_string(records) + " GPS records have toe from " + first->str() + " to " + last->str();
}

void GnssScenarioSimulator::apply(DataSet& data, Random& random) const {
  if (scenario_.initial_ins_error) draw_initial_ins_error(data, *scenario_.initial_ins_error, random);
  simulate_gnss_epochs(data, *satellites_, scenario_.simulation, random);
  if (!scenario_.navigation_file.empty())
    data.attributes["gnss.navigation_file"] = Value::string(scenario_.navigation_file.string());
}

GnssEpochGeometry GnssScenarioSimulator::geometry(const DataSet& data) const {
  return gnss_epoch_geometry(data, *satellites_, scenario_.simulation);
}

void GnssScenarioSimulator::apply(DataSet& data, Random& random, const GnssEpochGeometry& geometry) const {
  // The initial INS error does not change the truth trajectory the geometry was made from.
  if (scenario_.initial_ins_error) draw_initial_ins_error(data, *scenario_.initial_ins_error, random);
  simulate_gnss_epochs(data, geometry, *satellites_, scenario_.simulation, random);
  if (!scenario_.navigation_file.empty())
    data.attributes["gnss.navigation_file"] = Value::string(scenario_.navigation_file.string());
}

}  // namespace estgraph::navigation
