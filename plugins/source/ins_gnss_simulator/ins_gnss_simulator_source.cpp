#include "ins_gnss_simulator_source.hpp"

#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <optional>
#include <sstream>
#include <tuple>

#include "estgraph/error.hpp"
#include "estgraph/input_file.hpp"
#include "estgraph/navigation/imu_error_model.hpp"
#include "estgraph/navigation/imu_simulator.hpp"
#include "estgraph/navigation/ins_data_set.hpp"
#include "estgraph/navigation/trajectory_generator.hpp"
#include "estgraph/phase_timer.hpp"
#include "estgraph/random.hpp"
#include "yaml_node_value.hpp"

namespace estgraph::ins_gnss_simulator {

namespace nav = estgraph::navigation;

namespace {

Eigen::Vector3d vector3_parameter(const Parameters& params, const std::string& name) {
  const Eigen::VectorXd v = params.vector(name);
  if (v.size() == 1) return Eigen::Vector3d::Constant(v(0));
  if (v.size() != 3) params.fail(name, "must be a number (all axes) or a list of 3 numbers");
  return v;
}

// 64-bit FNV-1a over a file's bytes, continuing from `hash` (0 and a marker when unreadable:
// then reading the scenario reports the problem).
std::uint64_t hash_file(const std::filesystem::path& file, std::uint64_t hash) {
  // Never read a device or a FIFO (it would not end): the reader refuses it with a message.
  if (!input_file_problem(file, kMaxDataFileBytes).empty()) return hash ^ 0x9e3779b97f4a7c15ULL;
  std::ifstream in(file, std::ios::binary);
  if (!in) return hash ^ 0x9e3779b97f4a7c15ULL;
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  for (unsigned char c : bytes) {
    hash ^= c;
    hash *= 0x100000001b3ULL;
  }
  return hash;
}
constexpr std::uint64_t kFnvOffset = 0xcbf29ce484222325ULL;

// A process-wide cache of immutable values (`build()` returns a shared_ptr to one) built once per key: the map is guarded by a mutex;
// each entry has its own once_flag, so a value is built by the first caller while later callers
// of that key wait (and of other keys do not). A failed build is retried by the next caller.
// At most `capacity` entries; the least recently used one goes first.
template <typename Key, typename Value>
class ProcessCache {
 public:
  explicit ProcessCache(std::size_t capacity) : capacity_(capacity) {}

  template <typename Build>
  std::shared_ptr<const Value> get(const Key& key, Build&& build) {
    std::shared_ptr<Slot> slot;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      auto it = slots_.find(key);
      if (it == slots_.end()) {
        if (slots_.size() >= capacity_) {
          auto oldest = slots_.begin();
          for (auto i = slots_.begin(); i != slots_.end(); ++i)
            if (i->second->last_use < oldest->second->last_use) oldest = i;
          slots_.erase(oldest);
        }
        it = slots_.emplace(key, std::make_shared<Slot>()).first;
      }
      it->second->last_use = ++clock_;
      slot = it->second;
    }
    std::call_once(slot->once, [&] {
      slot->value = build();
      ++built_;
    });
    return slot->value;
  }
  std::size_t size() {
    std::lock_guard<std::mutex> lock(mutex_);
    return slots_.size();
  }
  std::size_t built() const { return built_.load(); }

 private:
  struct Slot {
    std::once_flag once;
    std::shared_ptr<const Value> value;
    std::uint64_t last_use = 0;
  };
  std::size_t capacity_;
  std::mutex mutex_;
  std::map<Key, std::shared_ptr<Slot>> slots_;
  std::uint64_t clock_ = 0;
  std::atomic<std::size_t> built_{0};
};

// (canonical scenario file, hash of it and its navigation file)
using ScenarioKey = std::tuple<std::string, std::uint64_t>;
// … and the parameters that change the deterministic part: IMU rate, IMU kind.
using TruthKey = std::tuple<std::string, std::uint64_t, double, int>;

ProcessCache<ScenarioKey, nav::GnssScenarioSimulator>& gnss_cache() {
  static ProcessCache<ScenarioKey, nav::GnssScenarioSimulator> cache(InsGnssSimulatorSource::kCachedScenarios);
  return cache;
}

ProcessCache<TruthKey, InsGnssSimulatorSource::Truth>& truth_cache() {
  static ProcessCache<TruthKey, InsGnssSimulatorSource::Truth> cache(InsGnssSimulatorSource::kCachedScenarios);
  return cache;
}

}  // namespace

PluginManifest InsGnssSimulatorSource::manifest() {
  PluginManifest m;
  m.name = "source.ins_gnss_simulator";
  m.kind = PluginKind::Source;
  m.version = "1.0.0";
  m.description = "Trajectory + IMU (+ GNSS) simulator driven by a scenario file (configs/scenarios)";
  ParameterSchema& s = m.parameters;
  s.required("scenario", ParameterType::InputFile, "",
             "Scenario YAML file (trajectory segments, IMU rate and errors), e.g. "
             "configs/scenarios/takeoff-510.yaml");
  s.optional("imu_rate_hz", ParameterType::Real, "Hz",
                           "Overrides imu.rate_hz of the scenario");
  s.choice("imu_kind", "scenario", {"scenario", "rates", "increments"},
           "IMU output kind: as in the scenario, rates (f_b, w_ib_b) or increments (dv, dtheta)");
  s.optional("accelerometer_bias", ParameterType::Vector, "m/s^2",
                           "Overrides the accelerometer biases b_a (one value or 3)");
  s.optional("gyro_bias", ParameterType::Vector, "rad/s",
                           "Overrides the gyro biases b_g (one value or 3)");
  s.optional("accelerometer_noise", ParameterType::Real, "m/s^2",
                           "Overrides the accelerometer white noise sigma per sample");
  s.optional("gyro_noise", ParameterType::Real, "rad/s",
                           "Overrides the gyro white noise sigma per sample");
  return m;
}

InsGnssSimulatorSource::InsGnssSimulatorSource(const Parameters& params) {
  const std::string file = params.string("scenario");
  try {
    scenario_ = read_scenario(file);
  } catch (const ConfigError& e) {
    throw ConfigError(std::string(e.what()) + " (node '" + params.node() + "', parameter 'scenario')");
  }
  if (params.has("imu_rate_hz")) {
    scenario_.imu_rate_hz = params.real("imu_rate_hz");
    if (!(scenario_.imu_rate_hz > 0.0)) params.fail("imu_rate_hz", "must be > 0 Hz");
    if (const auto problem = scenario_size_problem(scenario_))
      params.fail("imu_rate_hz", "with the scenario " + scenario_.file.string() + ": " + problem->message);
  }
  const std::string kind = params.string("imu_kind");
  if (kind == "rates") scenario_.imu_kind = nav::ImuInputKind::Rates;
  if (kind == "increments") scenario_.imu_kind = nav::ImuInputKind::Increments;
  nav::ImuErrorParameters& e = scenario_.imu_errors;
  if (params.has("accelerometer_bias")) e.accelerometer_bias = vector3_parameter(params, "accelerometer_bias");
  if (params.has("gyro_bias")) e.gyro_bias = vector3_parameter(params, "gyro_bias");
  if (params.has("accelerometer_noise")) {
    e.accelerometer_noise = params.real("accelerometer_noise");
    if (!(e.accelerometer_noise >= 0.0)) params.fail("accelerometer_noise", "must be >= 0");
  }
  if (params.has("gyro_noise")) {
    e.gyro_noise = params.real("gyro_noise");
    if (!(e.gyro_noise >= 0.0)) params.fail("gyro_noise", "must be >= 0");
  }
  e.validate();
  // Fail now, not at the first run, if the rates do not divide the duration.
  for (double rate : {scenario_.imu_rate_hz, scenario_.epoch_rate_hz}) {
    const double n = scenario_.duration * rate;
    if (std::abs(n - std::round(n)) > 1e-6) {
      std::ostringstream m;
      m << scenario_.file.string() << ": the duration " << scenario_.duration
        << " s is not a whole number of periods at " << rate << " Hz";
      if (scenario_.recorded_trajectory) m << " (set 'duration' to simulate a shorter part of the recorded path)";
      m << " (node '" << params.node() << "')";
      throw ConfigError(m.str());
    }
  }
  // The cache key: the file's canonical path and the hash of its contents (and, below, of its
  // navigation file).
  std::error_code ignored;
  canonical_file_ = std::filesystem::weakly_canonical(scenario_.file, ignored).string();
  if (canonical_file_.empty()) canonical_file_ = scenario_.file.string();
  content_hash_ = hash_file(scenario_.file, kFnvOffset);
  // A recorded path's file is part of the truth: an edited file must not hit a stale cache entry.
  if (!scenario_.trajectory_file.empty()) content_hash_ = hash_file(scenario_.trajectory_file, content_hash_);
  if (scenario_.gnss && !scenario_.gnss.IsNull()) {  // a default YAML::Node is Null, not absent
    // Parsed and its navigation file read now (or found in the process-wide cache), so a bad
    // section fails before the first run.
    try {
      nav::GnssScenario section = nav::parse_gnss_scenario(yaml_node_value(scenario_.gnss, scenario_.file.string()),
                                                           scenario_.file.parent_path());
      if (!section.navigation_file.empty()) content_hash_ = hash_file(section.navigation_file, content_hash_);
      gnss_ = gnss_cache().get(ScenarioKey(canonical_file_, content_hash_),
                               [&] { return std::make_shared<const nav::GnssScenarioSimulator>(std::move(section)); });
    } catch (const Error& e) {
      throw ConfigError(std::string(e.what()) + " (node '" + params.node() + "', parameter 'scenario')");
    }
    check_ephemeris_coverage(params.node());
  }
}

void InsGnssSimulatorSource::check_ephemeris_coverage(const std::string& node) {
  const nav::GnssScenario& section = gnss_->scenario();
  const long count = std::lround(scenario_.duration * scenario_.epoch_rate_hz);
  std::vector<nav::GpsTime> times;
  for (long k = 1; k <= count; ++k) times.push_back(section.simulation.start_time + static_cast<double>(k) / scenario_.epoch_rate_hz);
  const std::vector<std::size_t> missing = gnss_->epochs_without_ephemeris(times);
  if (missing.empty()) return;
  const std::string file = section.navigation_file.string();
  if (missing.size() == times.size()) {
    const std::string where = section.start_time_location.line > 0 ? section.start_time_location.str() + ": "
                                                                   : scenario_.file.string() + ": ";
    // An error, not a warning: with no pseudorange at all the filter degenerates to the free
    // INS and every number of the run would be meaningless.
    throw ConfigError(where + "gnss.start_time: no ephemeris of " + file + " covers the scenario (" +
                      times.front().str() + " to " + times.back().str() + "); " + gnss_->ephemeris_span() +
                      ", each usable 2 h either side — not one pseudorange would be simulated. Set gnss.start_time "
                      "within that span, use the navigation file of the scenario's date, or constellation: nominal "
                      "(node '" + node + "', parameter 'scenario')");
  }
  // A partial gap is a GNSS outage the user did not ask for: run, but say so (generate()).
  const double first = static_cast<double>(missing.front() + 1) / scenario_.epoch_rate_hz;
  const double last = static_cast<double>(missing.back() + 1) / scenario_.epoch_rate_hz;
  std::ostringstream m;
  m << missing.size() << " of " << times.size() << " GNSS epochs (between t0 + " << first << " s and t0 + " << last
    << " s) have no pseudorange: no ephemeris of " << file << " covers them (" << gnss_->ephemeris_span() << ")";
  coverage_warning_ = m.str();
}

std::size_t InsGnssSimulatorSource::cached_scenarios() { return truth_cache().size(); }

std::size_t InsGnssSimulatorSource::truths_built() { return truth_cache().built(); }

std::shared_ptr<const InsGnssSimulatorSource::Truth> InsGnssSimulatorSource::truth() {
  std::call_once(truth_once_, [this] {
    const TruthKey key(canonical_file_, content_hash_, scenario_.imu_rate_hz, static_cast<int>(scenario_.imu_kind));
    truth_ = truth_cache().get(key, [this] {
      const PhaseTimer phase("truth");  // run profile (phase_timer.hpp): once per process
      Truth t;
      std::optional<nav::TrajectoryGenerator> generator;
      if (!scenario_.recorded_trajectory)
        generator.emplace(scenario_.start, scenario_.segments, nav::EarthModel::wgs84(), scenario_.trajectory_step);
      const nav::Trajectory& trajectory =
          scenario_.recorded_trajectory ? static_cast<const nav::Trajectory&>(*scenario_.recorded_trajectory) : *generator;
      const nav::ImuSimulator simulator(trajectory);
      t.imu = simulator.simulate(scenario_.imu_rate_hz, scenario_.imu_kind);
      t.imu_table = t.imu.to_table();
      std::vector<nav::NavigationState> states;
      states.reserve(t.imu.time.size());
      for (double time : t.imu.time) states.push_back(trajectory.state(time));
      t.trajectory = nav::ins_data::trajectory_table(states);
      t.initial = states.front();
      if (gnss_) {
        // The epochs and the truth table of every run's data set (see generate()).
        DataSet epochs;
        epochs.name = scenario_.name;
        epochs.initial_time = scenario_.start.time;
        epochs.epochs.resize(static_cast<std::size_t>(std::lround(scenario_.duration * scenario_.epoch_rate_hz)));
        for (std::size_t k = 1; k <= epochs.epochs.size(); ++k)
          epochs.epochs[k - 1].time = scenario_.start.time + static_cast<double>(k) / scenario_.epoch_rate_hz;
        epochs.series[nav::ins_data::kTrajectorySeries] = t.trajectory;
        t.gnss = gnss_->geometry(epochs);
      }
      return std::make_shared<const Truth>(std::move(t));
    });
  });
  return truth_;
}

DataSetPtr InsGnssSimulatorSource::generate(const RunContext& context) {
  const std::shared_ptr<const Truth> shared = truth();
  const Truth& t = *shared;
  auto data = std::make_shared<DataSet>();
  data->name = scenario_.name;
  data->time_scale = "s";
  data->initial_time = scenario_.start.time;

  PhaseTimer imu_phase("imu noise");
  Random random(context.seed);
  const nav::ImuErrorModel errors(scenario_.imu_errors);
  nav::ImuBiasHistory biases;
  const nav::ImuSeries measured = errors.apply(t.imu, random, &biases);
  data->series[nav::ins_data::kImuSeries] = measured.to_table();
  imu_phase.stop();
  data->series[nav::ins_data::kTrueImuSeries] = t.imu_table;
  data->series[nav::ins_data::kTrajectorySeries] = t.trajectory;
  if (scenario_.imu_errors.has_random_walk()) {
    Eigen::MatrixXd b(t.imu.size(), 7);
    for (int k = 0; k < t.imu.size(); ++k) {
      const size_t i = static_cast<size_t>(k);
      b.row(k) << t.imu.time[i], biases.accelerometer[i].transpose(), biases.gyro[i].transpose();
    }
    data->series[nav::ins_data::kImuBiasSeries] =
        Table({"t[s]", "b_a_x[m/s^2]", "b_a_y[m/s^2]", "b_a_z[m/s^2]", "b_g_x[rad/s]",
               "b_g_y[rad/s]", "b_g_z[rad/s]"},
              std::move(b));
  }
  data->true_parameters = scenario_.imu_errors.theta();

  const nav::ImuErrorParameters& e = scenario_.imu_errors;
  auto& a = data->attributes;
  a[nav::ins_data::kImuKindAttribute] = Value::string(nav::imu_input_kind_name(scenario_.imu_kind));
  a["imu.rate_hz"] = Value::real(scenario_.imu_rate_hz);
  a["imu.accelerometer_noise"] = Value::real(e.accelerometer_noise);
  a["imu.gyro_noise"] = Value::real(e.gyro_noise);
  a["imu.accelerometer_bias_random_walk"] = Value::real(e.accelerometer_bias_random_walk);
  a["imu.gyro_bias_random_walk"] = Value::real(e.gyro_bias_random_walk);
  a["imu.accelerometer_bias"] = Value::from_vector(e.accelerometer_bias);
  a["imu.gyro_bias"] = Value::from_vector(e.gyro_bias);
  a["imu.accelerometer_scale_factor"] = Value::from_vector(e.accelerometer_scale_factor);
  a["imu.gyro_scale_factor"] = Value::from_vector(e.gyro_scale_factor);
  a["epoch.rate_hz"] = Value::real(scenario_.epoch_rate_hz);
  a["scenario.file"] = Value::string(scenario_.file.string());
  a["scenario.name"] = Value::string(scenario_.name);
  // The trajectory's phases, for per-segment tables (e.g. the learners' observability table);
  // a recorded path has none (those tables then use fixed windows).
  if (!scenario_.segments.empty()) {
    Eigen::VectorXd ends(static_cast<Eigen::Index>(scenario_.segments.size()));
    Value::List types;
    double end = scenario_.start.time;
    for (std::size_t k = 0; k < scenario_.segments.size(); ++k) {
      end += scenario_.segments[k].duration;
      ends(static_cast<Eigen::Index>(k)) = end;
      types.push_back(Value::string(nav::segment_type_name(scenario_.segments[k].type)));
    }
    a["trajectory.segment_end_times"] = Value::from_vector(ends);
    a["trajectory.segment_types"] = Value::list(std::move(types));
  }
  nav::ins_data::write_initial_state(*data, t.initial);

  // Measurement epochs 1..T at the epoch rate; without a gnss: section they stay empty.
  const long epochs = std::lround(scenario_.duration * scenario_.epoch_rate_hz);
  data->epochs.resize(static_cast<size_t>(epochs));
  for (long k = 1; k <= epochs; ++k)
    data->epochs[static_cast<size_t>(k - 1)].time =
        scenario_.start.time + static_cast<double>(k) / scenario_.epoch_rate_hz;
  if (gnss_) {
    // Its own stream, so the IMU errors of a seed do not change when GNSS settings do; the
    // noise-free geometry of these epochs is the shared one.
    PhaseTimer gnss_phase("gnss noise");
    Random gnss_random(Random::derive(context.seed, Random::hash("gnss")));
    gnss_->apply(*data, gnss_random, *t.gnss);
    gnss_phase.stop();
    if (!coverage_warning_.empty()) context.warning(coverage_warning_);
    bool any = false;
    for (std::size_t k = 1; k < t.gnss->epochs.size() && !any; ++k) any = !t.gnss->epochs[k].satellites.empty();
    if (!any)
      throw DataError(scenario_.file.string() + ": gnss: no satellite is visible at any epoch (elevation mask " +
                      std::to_string(gnss_->scenario().simulation.pseudorange.elevation_mask * 180.0 / M_PI) +
                      " deg): the filter would run on no pseudorange; lower gnss.elevation_mask_deg");
  }
  return data;
}

}  // namespace estgraph::ins_gnss_simulator
