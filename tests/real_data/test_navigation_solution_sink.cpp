// sink.navigation_solution on model.loose_ins_gps (drive-0708): the .pos file reads back with the
// project's RTKLIB reader and matches the corrected INS, the KML is well-formed XML with one
// coordinate per epoch, bad inputs are one-line errors.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "drive_0708_fixture.hpp"
#include "estgraph/error.hpp"
#include "estgraph/navigation/earth_model.hpp"
#include "estgraph/navigation/ins_solution_model.hpp"
#include "estgraph/navigation/rtklib_solution_file.hpp"
#include "exception_message.hpp"
#include "loose_ins_gps_model.hpp"
#include "navigation_solution_sink.hpp"

namespace estgraph {
namespace {

using test_support::drive;
using test_support::make_parameters;
using test_support::message_of;
namespace fs = std::filesystem;

struct Fixture {
  plugins::LooseInsGpsModel model{make_parameters<plugins::LooseInsGpsModel>({{"start_from_alignment", Value::boolean(true)}})};
  FilterResult filter;
  LearnerResult learner;
  NullReporter reporter;
  RunContext context;
  Fixture() {
    model.bind(drive());
    const int T = model.epoch_count();
    filter.resize_for(model);
    for (int t = 0; t <= T; ++t) {
      // A made-up error-state estimate: 1 m north, 2 m up, with a known covariance.
      Eigen::VectorXd x = Eigen::VectorXd::Zero(9);
      x(6) = 1.0 / 6.37e6;
      x(8) = 2.0;
      filter.filtered_mean[static_cast<std::size_t>(t)] = x;
      Eigen::MatrixXd P = Eigen::MatrixXd::Identity(9, 9) * 1e-4;
      P(8, 8) = 0.09;
      filter.filtered_covariance[static_cast<std::size_t>(t)] = P;
    }
    learner.parameters = model.parameters();
    learner.parameter_names = model.parameter_names();
    learner.bound.standard_error = Eigen::VectorXd::Constant(6, 1e-3);
    context.reporter = &reporter;
    context.node = "solution";
    context.output_directory = fs::temp_directory_path() / "estgraph_navigation_solution_test";
    fs::remove_all(context.output_directory);
    fs::create_directories(context.output_directory);
  }
  ChainResult chain() const {
    ChainResult c;
    c.node = "loose";
    c.kind = PluginKind::Learner;
    c.data = &model.data();
    c.model = &model;
    c.filter = &filter;
    c.learner = &learner;
    return c;
  }
};

std::string read(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(NavigationSolutionSink, PosFileReadsBackAndKmlIsWellFormed) {
  Fixture f;
  plugins::NavigationSolutionSink sink(make_parameters<plugins::NavigationSolutionSink>({{"figure", Value::boolean(false)}}, "solution"));
  Metrics metrics;
  sink.consume({f.chain()}, f.context, metrics);
  const int T = f.model.epoch_count();
  EXPECT_EQ(metrics.at("loose.solution_epochs"), T + 1);

  const navigation::RtklibSolution back = navigation::read_rtklib_solution((f.context.output_directory / "loose_solution.pos").string());
  ASSERT_EQ(static_cast<int>(back.fixes.size()), T + 1);
  const auto& ins = f.model.ins_solution();
  for (int t : {0, 1, 700, T}) {
    const navigation::PositionFix& fix = back.fixes[static_cast<std::size_t>(t)];
    const Eigen::Vector3d expected = navigation::antenna_position_ecef(
        navigation::corrected_ins_state(ins[static_cast<std::size_t>(t)], f.filter.filtered_mean[static_cast<std::size_t>(t)]),
        f.model.antenna_lever_arm());
    EXPECT_LT((fix.r_e - expected).norm(), 2e-4) << t;  // printed to 1e-9 deg and 0.1 mm
    EXPECT_NEAR(fix.time.seconds_of_week(), f.model.epoch_time(t), 1e-3) << t;
    EXPECT_EQ(fix.quality, t == 0 ? 2 : 1) << t;
    EXPECT_EQ(fix.satellites, t == 0 ? 0 : 3) << t;
    EXPECT_NEAR(fix.sigma(2), 0.3, 1e-4) << t;  // sdu = sqrt(P_hh)
  }
  // 1 m north of the nominal INS: the printed latitude moved by ~9e-6 deg.
  const Eigen::Vector3d nominal = navigation::antenna_position_ecef(ins[700], f.model.antenna_lever_arm());
  EXPECT_NEAR((back.fixes[700].r_e - nominal).norm(), std::sqrt(1.0 + 4.0), 0.02);

  const std::string kml = read(f.context.output_directory / "loose_solution.kml");
  // Minimal XML check: every tag closes in order, one root.
  std::vector<std::string> open;
  int roots = 0;
  const std::regex tag("<(/?)([A-Za-z][A-Za-z0-9_:]*)[^>]*?(/?)>");
  for (auto it = std::sregex_iterator(kml.begin(), kml.end(), tag); it != std::sregex_iterator(); ++it) {
    const std::string name = (*it)[2];
    if ((*it)[3] == "/") continue;
    if ((*it)[1] == "/") {
      ASSERT_FALSE(open.empty()) << name;
      ASSERT_EQ(open.back(), name);
      open.pop_back();
    } else {
      if (open.empty()) ++roots;
      open.push_back(name);
    }
  }
  EXPECT_TRUE(open.empty());
  EXPECT_EQ(roots, 1);
  EXPECT_EQ(kml.rfind("<?xml version=\"1.0\"", 0), 0u);
  // Coordinates: the solution (T + 1) and the reference (every row of gnss.solution).
  const std::size_t first = kml.find("<coordinates>"), first_end = kml.find("</coordinates>");
  const std::string block = kml.substr(first, first_end - first);
  const std::regex tuple("-?\\d+\\.\\d+,-?\\d+\\.\\d+,-?\\d+\\.\\d+");
  const auto tuples = [&](const std::string& text) {
    return std::distance(std::sregex_iterator(text.begin(), text.end(), tuple), std::sregex_iterator());
  };
  EXPECT_EQ(tuples(block), T + 1);
  EXPECT_EQ(std::regex_search(block, std::regex("-105\\.14\\d+,40\\.09\\d+,1\\d{3}\\.\\d{3}")), true);
  const std::size_t second = kml.find("<coordinates>", first_end);
  ASSERT_NE(second, std::string::npos);
  const std::string reference = kml.substr(second, kml.find("</coordinates>", second) - second);
  EXPECT_EQ(tuples(reference), f.model.data().series.at("gnss.solution").rows());

  const std::string theta = read(f.context.output_directory / "loose_theta.csv");
  EXPECT_NE(theta.find("b_g_z[rad/s],"), std::string::npos) << theta;
  EXPECT_NE(theta.find(",0.001\n"), std::string::npos) << theta;
}

TEST(NavigationSolutionSink, BadInputsAreOneLineErrors) {
  Fixture f;
  plugins::NavigationSolutionSink smoothed(make_parameters<plugins::NavigationSolutionSink>(
      {{"estimate", Value::string("smoothed")}, {"figure", Value::boolean(false)}}, "solution"));
  Metrics metrics;
  const std::string s = message_of<ConfigError>([&] { smoothed.consume({f.chain()}, f.context, metrics); });
  EXPECT_NE(s.find("input 'loose': estimate: smoothed, but the chain has no smoother"), std::string::npos) << s;

  plugins::NavigationSolutionSink sink(make_parameters<plugins::NavigationSolutionSink>({{"figure", Value::boolean(false)}}, "solution"));
  ChainResult no_filter = f.chain();
  no_filter.filter = nullptr;
  const std::string n = message_of<DataError>([&] { sink.consume({no_filter}, f.context, metrics); });
  EXPECT_NE(n.find("no filter result on this chain"), std::string::npos) << n;

  DataSet without_week = f.model.data();
  without_week.attributes.erase("gnss.week");
  ChainResult weekless = f.chain();
  weekless.data = &without_week;
  const std::string w = message_of<DataError>([&] { sink.consume({weekless}, f.context, metrics); });
  EXPECT_NE(w.find("the data set has no attribute gnss.week"), std::string::npos) << w;
  EXPECT_EQ(w.find('\n'), std::string::npos) << w;
}

}  // namespace
}  // namespace estgraph
