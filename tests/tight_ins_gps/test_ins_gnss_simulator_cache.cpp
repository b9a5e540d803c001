// source.ins_gnss_simulator's process-wide cache of the deterministic part of a scenario
// (trajectory, error-free IMU, truth table, GNSS geometry; ins_gnss_simulator_source.hpp):
//  - two instances on the same scenario share one built part, and their data are bit for bit
//    those of the uncached computation (the previous generate(), written out here: trajectory,
//    IMU, errors, tables, GnssScenarioSimulator::apply without precomputed geometry);
//  - a parameter that changes that part (imu_rate_hz, imu_kind) or a changed scenario file does
//    not hit the cache; a sensor-error parameter does (the errors are drawn per run);
//  - instances created concurrently build a new part once.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <thread>

#include <unistd.h>

#include "estgraph/navigation/imu_error_model.hpp"
#include "estgraph/navigation/imu_simulator.hpp"
#include "estgraph/navigation/ins_data_set.hpp"
#include "estgraph/navigation/trajectory_generator.hpp"
#include "estgraph/random.hpp"
#include "estgraph/run_context.hpp"
#include "ins_gnss_simulator_source.hpp"
#include "takeoff_scenario.hpp"
#include "yaml_node_value.hpp"

namespace nav = estgraph::navigation;
using estgraph::DataSet;
using estgraph::DataSetPtr;
using estgraph::Value;
using estgraph::ins_gnss_simulator::InsGnssSimulatorSource;
using estgraph::ins_gnss_simulator::Scenario;

namespace {

const std::string kScenario = std::string(ESTGRAPH_CONFIG_DIR) + "/scenarios/takeoff-510.yaml";

std::unique_ptr<InsGnssSimulatorSource> make_source(const std::string& file, std::map<std::string, Value> given = {}) {
  given["scenario"] = Value::string(file);
  return std::make_unique<InsGnssSimulatorSource>(
      estgraph::testing::make_parameters(InsGnssSimulatorSource::manifest(), "data", given));
}

DataSetPtr generate(InsGnssSimulatorSource& source, std::uint64_t seed) {
  estgraph::NullReporter reporter;
  estgraph::RunContext context;
  context.seed = seed;
  context.node = "data";
  context.reporter = &reporter;
  return source.generate(context);
}

// The data set as the source made it before its deterministic part was cached (the previous
// InsGnssSimulatorSource::generate, step by step), for the scenario as the source read it.
DataSetPtr uncached(const Scenario& s, std::uint64_t seed) {
  const nav::TrajectoryGenerator trajectory(s.start, s.segments, nav::EarthModel::wgs84(), s.trajectory_step);
  const nav::ImuSeries imu = nav::ImuSimulator(trajectory).simulate(s.imu_rate_hz, s.imu_kind);
  std::vector<nav::NavigationState> states;
  for (double time : imu.time) states.push_back(trajectory.state(time));
  auto data = std::make_shared<DataSet>();
  data->name = s.name;
  data->time_scale = "s";
  data->initial_time = s.start.time;
  estgraph::Random random(seed);
  const nav::ImuErrorModel errors(s.imu_errors);
  nav::ImuBiasHistory biases;
  data->series[nav::ins_data::kImuSeries] = errors.apply(imu, random, &biases).to_table();
  data->series[nav::ins_data::kTrueImuSeries] = imu.to_table();
  data->series[nav::ins_data::kTrajectorySeries] = nav::ins_data::trajectory_table(states);
  if (s.imu_errors.has_random_walk()) {
    Eigen::MatrixXd b(imu.size(), 7);
    for (int k = 0; k < imu.size(); ++k) {
      const std::size_t i = static_cast<std::size_t>(k);
      b.row(k) << imu.time[i], biases.accelerometer[i].transpose(), biases.gyro[i].transpose();
    }
    data->series[nav::ins_data::kImuBiasSeries] =
        estgraph::Table({"t[s]", "b_a_x[m/s^2]", "b_a_y[m/s^2]", "b_a_z[m/s^2]", "b_g_x[rad/s]", "b_g_y[rad/s]",
                         "b_g_z[rad/s]"},
                        std::move(b));
  }
  data->true_parameters = s.imu_errors.theta();
  const nav::ImuErrorParameters& e = s.imu_errors;
  auto& a = data->attributes;
  a[nav::ins_data::kImuKindAttribute] = Value::string(nav::imu_input_kind_name(s.imu_kind));
  a["imu.rate_hz"] = Value::real(s.imu_rate_hz);
  a["imu.accelerometer_noise"] = Value::real(e.accelerometer_noise);
  a["imu.gyro_noise"] = Value::real(e.gyro_noise);
  a["imu.accelerometer_bias_random_walk"] = Value::real(e.accelerometer_bias_random_walk);
  a["imu.gyro_bias_random_walk"] = Value::real(e.gyro_bias_random_walk);
  a["imu.accelerometer_bias"] = Value::from_vector(e.accelerometer_bias);
  a["imu.gyro_bias"] = Value::from_vector(e.gyro_bias);
  a["imu.accelerometer_scale_factor"] = Value::from_vector(e.accelerometer_scale_factor);
  a["imu.gyro_scale_factor"] = Value::from_vector(e.gyro_scale_factor);
  a["epoch.rate_hz"] = Value::real(s.epoch_rate_hz);
  a["scenario.file"] = Value::string(s.file.string());
  a["scenario.name"] = Value::string(s.name);
  nav::ins_data::write_initial_state(*data, states.front());
  const long epochs = std::lround(s.duration * s.epoch_rate_hz);
  data->epochs.resize(static_cast<std::size_t>(epochs));
  for (long k = 1; k <= epochs; ++k)
    data->epochs[static_cast<std::size_t>(k - 1)].time = s.start.time + static_cast<double>(k) / s.epoch_rate_hz;
  const nav::GnssScenarioSimulator gnss(nav::parse_gnss_scenario(
      estgraph::ins_gnss_simulator::yaml_node_value(s.gnss, s.file.string()), s.file.parent_path()));
  estgraph::Random gnss_random(estgraph::Random::derive(seed, estgraph::Random::hash("gnss")));
  gnss.apply(*data, gnss_random);  // geometry computed here, per run
  return data;
}

bool same_bits(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() &&
         std::memcmp(a.data(), b.data(), sizeof(double) * static_cast<std::size_t>(a.size())) == 0;
}

bool same_value(const Value& a, const Value& b) {
  if (a.kind() != b.kind()) return false;
  switch (a.kind()) {
    case Value::Kind::Null: return true;
    case Value::Kind::Boolean: return a.as_bool() == b.as_bool();
    case Value::Kind::Integer: return a.as_integer() == b.as_integer();
    case Value::Kind::Real: {
      const double x = a.as_real(), y = b.as_real();
      return x == y || (std::isnan(x) && std::isnan(y));
    }
    case Value::Kind::String: return a.as_string() == b.as_string();
    case Value::Kind::List: {
      if (a.as_list().size() != b.as_list().size()) return false;
      for (std::size_t i = 0; i < a.as_list().size(); ++i)
        if (!same_value(a.as_list()[i], b.as_list()[i])) return false;
      return true;
    }
    case Value::Kind::Map: {
      if (a.as_map().size() != b.as_map().size()) return false;
      for (std::size_t i = 0; i < a.as_map().size(); ++i)
        if (a.as_map()[i].first != b.as_map()[i].first || !same_value(a.as_map()[i].second, b.as_map()[i].second))
          return false;
      return true;
    }
  }
  return false;
}

// Every field, bit for bit (the auxiliary columns hold NaNs: compared as bits). Against the
// uncached reference (`b_is_reference`), attributes the source writes beyond the reference's are
// not compared (the reference reproduces the data, not every later annotation).
void expect_same_data(const DataSet& a, const DataSet& b, const std::string& label,
                      const std::set<std::string>& skip_attributes = {}, bool b_is_reference = false) {
  EXPECT_EQ(a.name, b.name) << label;
  EXPECT_EQ(a.initial_time, b.initial_time) << label;
  ASSERT_EQ(a.series.size(), b.series.size()) << label;
  for (const auto& [name, table] : a.series) {
    ASSERT_TRUE(b.series.count(name)) << label << ": series " << name;
    EXPECT_EQ(table.columns, b.series.at(name).columns) << label << ": series " << name;
    EXPECT_TRUE(same_bits(table.data, b.series.at(name).data)) << label << ": series " << name;
  }
  ASSERT_EQ(a.epochs.size(), b.epochs.size()) << label;
  for (std::size_t k = 0; k < a.epochs.size(); ++k) {
    const auto& x = a.epochs[k];
    const auto& y = b.epochs[k];
    if (x.time != y.time || x.ids != y.ids || !same_bits(x.y, y.y) || !same_bits(x.auxiliary, y.auxiliary)) {
      ADD_FAILURE() << label << ": epoch " << k + 1 << " differs";
      break;
    }
  }
  ASSERT_TRUE(a.true_parameters && b.true_parameters);
  EXPECT_TRUE(same_bits(*a.true_parameters, *b.true_parameters)) << label;
  if (!b_is_reference) ASSERT_EQ(a.attributes.size(), b.attributes.size()) << label;
  for (const auto& [name, value] : b.attributes) {
    if (skip_attributes.count(name)) continue;
    ASSERT_TRUE(a.attributes.count(name)) << label << ": attribute " << name;
    EXPECT_TRUE(same_value(a.attributes.at(name), value)) << label << ": attribute " << name;
  }
}

}  // namespace

TEST(InsGnssSimulatorCache, InstancesShareOneDeterministicPartAndGiveTheUncachedData) {
  const std::size_t built = InsGnssSimulatorSource::truths_built();
  auto first = make_source(kScenario);
  auto second = make_source(kScenario);
  const DataSetPtr a = generate(*first, 11);
  const DataSetPtr b = generate(*second, 12);
  EXPECT_EQ(first->truth().get(), second->truth().get()) << "one shared deterministic part";
  EXPECT_LE(InsGnssSimulatorSource::truths_built(), built + 1);
  ASSERT_TRUE(first->truth()->gnss.has_value());
  EXPECT_EQ(first->truth()->gnss->epochs.size(), 511u);
  // Each run's data are those of the uncached computation, bit for bit.
  expect_same_data(*a, *uncached(first->scenario(), 11), "seed 11", {}, true);
  expect_same_data(*b, *uncached(second->scenario(), 12), "seed 12", {}, true);
  // A later instance (the host's next Monte Carlo run) builds nothing.
  const std::size_t after = InsGnssSimulatorSource::truths_built();
  auto third = make_source(kScenario);
  expect_same_data(*generate(*third, 11), *a, "third instance, seed 11");
  EXPECT_EQ(InsGnssSimulatorSource::truths_built(), after);
}

TEST(InsGnssSimulatorCache, ParametersThatChangeTheDeterministicPartDoNotHitTheCache) {
  auto base = make_source(kScenario);
  const auto shared = base->truth();
  // Sensor errors are drawn per run: the same deterministic part, other measured IMU.
  auto biased = make_source(kScenario, {{"accelerometer_bias", Value::real(0.2)}});
  EXPECT_EQ(biased->truth().get(), shared.get());
  const DataSetPtr a = generate(*base, 5), b = generate(*biased, 5);
  EXPECT_TRUE(same_bits(a->series.at("imu.true").data, b->series.at("imu.true").data));
  EXPECT_FALSE(same_bits(a->series.at("imu").data, b->series.at("imu").data));
  expect_same_data(*b, *uncached(biased->scenario(), 5), "accelerometer_bias 0.2", {}, true);
  // The IMU rate and kind change the truth: other entries.
  auto slower = make_source(kScenario, {{"imu_rate_hz", Value::real(50.0)}});
  EXPECT_NE(slower->truth().get(), shared.get());
  EXPECT_EQ(slower->truth()->imu.size(), 25501);
  auto increments = make_source(kScenario, {{"imu_kind", Value::string("increments")}});
  EXPECT_NE(increments->truth().get(), shared.get());
  EXPECT_NE(increments->truth().get(), slower->truth().get());
  expect_same_data(*generate(*increments, 5), *uncached(increments->scenario(), 5), "increments", {}, true);
}

TEST(InsGnssSimulatorCache, AChangedScenarioFileIsANewEntry) {
  // The same scenario in another directory, its navigation file named absolutely, plus a
  // comment: other path, other contents.
  const std::filesystem::path directory = std::filesystem::temp_directory_path() /
                                          ("estgraph-cache-test-" + std::to_string(::getpid()));
  std::filesystem::create_directories(directory);
  std::ifstream in(kScenario);
  std::stringstream text;
  text << in.rdbuf();
  std::string contents = text.str();
  const std::string key = "navigation_file: ../../tests/data/";
  const std::size_t at = contents.find(key);
  ASSERT_NE(at, std::string::npos);
  const std::string absolute =
      (std::filesystem::path(ESTGRAPH_CONFIG_DIR) / "scenarios/../../tests/data/").lexically_normal().string();
  contents.replace(at, key.size(), "navigation_file: " + absolute);
  const std::filesystem::path copy = directory / "takeoff-510.yaml";
  std::ofstream(copy) << contents << "\n# a copy\n";
  auto original = make_source(kScenario);
  auto copied = make_source(copy.string());
  EXPECT_NE(copied->truth().get(), original->truth().get());
  // … with the same data but for the file's name.
  expect_same_data(*generate(*copied, 9), *generate(*original, 9), "copied scenario", {"scenario.file"});
  // Edited in place: a new entry again.
  std::ofstream(copy, std::ios::app) << "# edited\n";
  auto edited = make_source(copy.string());
  EXPECT_NE(edited->truth().get(), copied->truth().get());
  std::filesystem::remove_all(directory);
}

TEST(InsGnssSimulatorCache, ConcurrentInstancesBuildOnce) {
  // A key no other test uses (200 Hz increments), from two threads at once.
  const std::map<std::string, Value> given = {{"imu_rate_hz", Value::real(200.0)},
                                              {"imu_kind", Value::string("increments")}};
  const std::size_t built = InsGnssSimulatorSource::truths_built();
  std::shared_ptr<const InsGnssSimulatorSource::Truth> seen[2];
  std::thread threads[2];
  for (int i = 0; i < 2; ++i)
    threads[i] = std::thread([&, i] { seen[i] = make_source(kScenario, given)->truth(); });
  for (auto& t : threads) t.join();
  EXPECT_EQ(seen[0].get(), seen[1].get());
  EXPECT_EQ(InsGnssSimulatorSource::truths_built(), built + 1);
  EXPECT_LE(InsGnssSimulatorSource::cached_scenarios(), InsGnssSimulatorSource::kCachedScenarios);
}
