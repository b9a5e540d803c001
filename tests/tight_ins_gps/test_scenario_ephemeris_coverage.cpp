// A scenario whose date its navigation file does not cover must not run the tight filter on no
// pseudoranges in silence (source.ins_gnss_simulator, navigation::GnssScenarioSimulator):
//  - no epoch covered by any ephemeris: ConfigError when the node is created (estgraph
//    validate reports it), naming the scenario's gnss.start_time line and the file's span;
//  - some epochs uncovered: a warning through the host's reporter, in every run;
//  - no satellite above the mask at any epoch: DataError when the data are generated.
// A 20 s scenario at rest, IMU at 10 Hz: each case takes milliseconds.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>

#include <unistd.h>

#include "estgraph/error.hpp"
#include "estgraph/navigation/gnss_scenario.hpp"
#include "estgraph/run_context.hpp"
#include "ins_gnss_simulator_source.hpp"
#include "takeoff_scenario.hpp"

namespace fs = std::filesystem;
namespace nav = estgraph::navigation;
using estgraph::Value;
using estgraph::ins_gnss_simulator::InsGnssSimulatorSource;

namespace {

const std::string kNavigation = std::string(ESTGRAPH_TEST_DATA_DIR) + "/gps-broadcast-2019-087/brdc0870.19n";

class CapturingReporter final : public estgraph::Reporter {
 public:
  void progress(const std::string&, std::int64_t, std::int64_t, const std::string&) override {}
  void warning(const std::string& node, const std::string& message) override { warnings.push_back(node + ": " + message); }
  void count(const std::string&, const std::string&, double) override {}
  std::vector<std::string> warnings;
};

/// This test's own scratch folder, removed at exit.
struct ScratchFolder {
  fs::path path = fs::temp_directory_path() / ("estgraph_coverage_" + std::to_string(::getpid()));
  ~ScratchFolder() {
    std::error_code ignored;
    fs::remove_all(path, ignored);
  }
};
const ScratchFolder kScratch;

/// Writes a 20 s scenario starting at `start_time` (GPST) and returns its path.
std::string scenario(const std::string& name, const std::string& start_time, double mask_deg = 10.0) {
  const fs::path& folder = kScratch.path;
  fs::create_directories(folder);
  const fs::path file = folder / (name + ".yaml");
  std::ofstream(file) << "scenario: 1\n"
                         "name: "
                      << name
                      << "\n"
                         "duration: 20\n"
                         "epochs: { rate_hz: 1 }\n"
                         "trajectory:\n"
                         "  start: { time: 0, latitude_deg: 43.6, longitude_deg: 1.36, height: 150, heading_deg: 0, "
                         "speed: 0 }\n"
                         "  segments:\n"
                         "    - { type: hold, duration: 20 }\n"
                         "imu:\n"
                         "  rate_hz: 10\n"
                         "  kind: rates\n"
                         "  errors: { accelerometer_bias: 0, gyro_bias: 0, accelerometer_noise: 0, gyro_noise: 0 }\n"
                         "gnss:\n"
                         "  start_time: \""
                      << start_time
                      << "\"\n"
                         "  constellation: broadcast\n"
                         "  navigation_file: "
                      << kNavigation << "\n  elevation_mask_deg: " << mask_deg << "\n";
  return file.string();
}

std::unique_ptr<InsGnssSimulatorSource> make_source(const std::string& file) {
  return std::make_unique<InsGnssSimulatorSource>(estgraph::testing::make_parameters(
      InsGnssSimulatorSource::manifest(), "data", {{"scenario", Value::string(file)}}));
}

std::vector<std::string> warnings_of_a_run(InsGnssSimulatorSource& source) {
  CapturingReporter reporter;
  estgraph::RunContext context;
  context.seed = 7;
  context.node = "data";
  context.reporter = &reporter;
  source.generate(context);
  return reporter.warnings;
}

TEST(ScenarioEphemerisCoverage, ADateNoEphemerisCoversIsRefusedWhenTheNodeIsCreated) {
  const std::string file = scenario("year_2030", "2030-01-01 12:00:00");
  try {
    make_source(file);
    FAIL() << "expected a ConfigError";
  } catch (const estgraph::ConfigError& e) {
    const std::string m = e.what();
    // file:line:column of the start_time value, what is wrong, the span of the file, the fix.
    EXPECT_NE(m.find(file + ":14:15: gnss.start_time: no ephemeris of " + kNavigation + " covers the scenario (2030-01-01 "
                                                                                      "12:00:01.000 GPST"),
              std::string::npos)
        << m;
    EXPECT_TRUE(std::regex_search(m, std::regex("its 4[0-9][0-9] GPS records have toe from 2019-03-2[78] .* to 2019-03-2[89]")))
        << m;
    EXPECT_NE(m.find("not one pseudorange would be simulated"), std::string::npos) << m;
    EXPECT_NE(m.find("(node 'data', parameter 'scenario')"), std::string::npos) << m;
  }
}

TEST(ScenarioEphemerisCoverage, PartlyCoveredEpochsGiveAWarningInEveryRun) {
  // The file's last records have toe 2019-03-28 23:59:44 (usable to 03-29 01:59:44): a start
  // at 01:59:34 leaves the last 10 of the 20 epochs without any ephemeris.
  auto source = make_source(scenario("late", "2019-03-29 01:59:34"));
  for (int run = 0; run < 2; ++run) {
    const std::vector<std::string> warnings = warnings_of_a_run(*source);
    ASSERT_EQ(warnings.size(), 1u);
    EXPECT_NE(warnings[0].find("data: 10 of 20 GNSS epochs (between t0 + 11 s and t0 + 20 s) have no pseudorange: no "
                               "ephemeris of " + kNavigation + " covers them"),
              std::string::npos)
        << warnings[0];
  }
}

TEST(ScenarioEphemerisCoverage, ACoveredDateRunsWithoutWarning) {
  auto source = make_source(scenario("covered", "2019-03-28 12:30:00"));
  EXPECT_TRUE(warnings_of_a_run(*source).empty());
}

TEST(ScenarioEphemerisCoverage, NoVisibleSatelliteAtAnyEpochIsADataError) {
  auto source = make_source(scenario("mask90", "2019-03-28 12:30:00", 90.0));
  try {
    warnings_of_a_run(*source);
    FAIL() << "expected a DataError";
  } catch (const estgraph::DataError& e) {
    EXPECT_NE(std::string(e.what()).find("mask90.yaml: gnss: no satellite is visible at any epoch (elevation mask 90"),
              std::string::npos)
        << e.what();
  }
}

TEST(ScenarioEphemerisCoverage, EpochsWithoutEphemerisOfTheSimulator) {
  nav::GnssScenario s;
  s.constellation = "broadcast";
  s.navigation_file = kNavigation;
  s.simulation.start_time = nav::GpsTime::from_calendar(2019, 3, 28, 12, 0, 0.0);
  const nav::GnssScenarioSimulator simulator(s);
  const std::vector<nav::GpsTime> times = {nav::GpsTime::from_calendar(2019, 3, 28, 12, 0, 0.0),
                                           nav::GpsTime::from_calendar(2019, 3, 29, 1, 59, 44.0),  // toe + 2 h
                                           nav::GpsTime::from_calendar(2019, 3, 29, 1, 59, 45.0),
                                           nav::GpsTime::from_calendar(2019, 3, 26, 12, 0, 0.0)};
  EXPECT_EQ(simulator.epochs_without_ephemeris(times), (std::vector<std::size_t>{2, 3}));
  nav::GnssScenario nominal;
  nominal.constellation = "nominal";
  nominal.simulation.start_time = s.simulation.start_time;
  EXPECT_TRUE(nav::GnssScenarioSimulator(nominal).epochs_without_ephemeris(times).empty());
  EXPECT_EQ(nav::GnssScenarioSimulator(nominal).ephemeris_span(), "");
}

}  // namespace
