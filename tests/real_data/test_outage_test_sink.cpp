// sink.outage_test on the drive-0708 data set: the coasting drift grows with the window length,
// cross-validation variants are evaluated only on the windows their model left out, bad
// parameters and inputs are one-line errors.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "drive_0708_fixture.hpp"
#include "estgraph/error.hpp"
#include "exception_message.hpp"
#include "loose_ins_gps_model.hpp"
#include "outage_test_sink.hpp"

namespace estgraph {
namespace {

using test_support::drive;
using test_support::make_parameters;
using test_support::message_of;
namespace fs = std::filesystem;

Value windows(const Eigen::MatrixXd& m) { return Value::from_matrix(m); }

struct SinkRun {
  NullReporter reporter;
  RunContext context;
  Metrics metrics;
  explicit SinkRun(const std::string& name) {
    context.reporter = &reporter;
    context.node = "outages";
    context.output_directory = fs::temp_directory_path() / ("estgraph_outage_test_" + name);
    fs::remove_all(context.output_directory);
    fs::create_directories(context.output_directory);
  }
  std::string read(const std::string& file) const {
    std::ifstream in(context.output_directory / file);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }
};

std::unique_ptr<plugins::LooseInsGpsModel> bound_model(const std::map<std::string, Value>& given) {
  auto model = std::make_unique<plugins::LooseInsGpsModel>(make_parameters<plugins::LooseInsGpsModel>(given));
  model->bind(drive());
  return model;
}

ChainResult chain_of(const std::string& node, const Model& model, const LearnerResult* learner = nullptr) {
  ChainResult c;
  c.node = node;
  c.kind = learner ? PluginKind::Learner : PluginKind::Filter;
  c.data = &model.data();
  c.model = &model;
  c.learner = learner;
  return c;
}

TEST(OutageTestSink, DriftGrowsWithTheOutageAndTheFilesListEveryWindow) {
  const auto model = bound_model({{"start_from_alignment", Value::boolean(true)}});
  Eigen::MatrixXd w(3, 2);
  w << 60, 61, 60, 90, 300, 330;
  plugins::OutageTestSink sink(make_parameters<plugins::OutageTestSink>({{"windows", windows(w)}}, "outages"));
  SinkRun run("drift");
  sink.consume({chain_of("aligned", *model)}, run.context, run.metrics);
  const std::string csv = run.read("outage_table.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 4) << csv;  // header + 3 windows
  EXPECT_EQ(run.metrics.at("aligned.windows"), 3.0);
  std::istringstream lines(csv);
  std::string line;
  std::getline(lines, line);
  std::vector<double> horizontal;
  while (std::getline(lines, line)) horizontal.push_back(std::stod(line.substr(line.rfind(',') + 1)));
  ASSERT_EQ(horizontal.size(), 3u);
  EXPECT_LT(horizontal[0], 0.5);  // 1 s of coasting
  EXPECT_GT(horizontal[1], 10 * horizontal[0]);
  EXPECT_NEAR(run.metrics.at("aligned.worst_horizontal_error"),
              *std::max_element(horizontal.begin(), horizontal.end()), 1e-6);
  const std::string md = run.read("outage_table.md");
  EXPECT_NE(md.find("| 60–90 |"), std::string::npos) << md;
  EXPECT_NE(md.find("**median**"), std::string::npos) << md;
}

TEST(OutageTestSink, CrossValidationUsesOnlyTheWindowsItsModelLeftOut) {
  const auto whole = bound_model({{"start_from_alignment", Value::boolean(true)}});
  Eigen::MatrixXd half(1, 2);
  half << 274, 10000;
  const auto first = bound_model({{"start_from_alignment", Value::boolean(true)}, {"outages", windows(half)}});
  LearnerResult learned;
  learned.parameters = first->parameters();
  Eigen::MatrixXd w(3, 2);
  w << 60, 90, 250, 280, 300, 330;  // before, across and after the half
  plugins::OutageTestSink sink(make_parameters<plugins::OutageTestSink>(
      {{"windows", windows(w)}, {"evaluate_on", Value::string("whole")}}, "outages"));
  SinkRun run("cross");
  sink.consume({chain_of("whole", *whole), chain_of("first_half", *first, &learned)}, run.context, run.metrics);
  EXPECT_EQ(run.metrics.at("whole.windows"), 3.0);
  EXPECT_EQ(run.metrics.at("first_half.windows"), 1.0);
  // Same Θ and the same model: the one window it is evaluated on gives the whole chain's number.
  const std::string csv = run.read("outage_table.csv");
  EXPECT_NE(csv.find("first_half,2,300,330,"), std::string::npos) << csv;
  EXPECT_DOUBLE_EQ(run.metrics.at("first_half.median_horizontal_error"),
                   run.metrics.at("first_half.worst_horizontal_error"));

  plugins::OutageTestSink no_reference(make_parameters<plugins::OutageTestSink>({{"windows", windows(w)}}, "outages"));
  SinkRun bad("cross_bad");
  const std::string m = message_of<ConfigError>(
      [&] { no_reference.consume({chain_of("first_half", *first, &learned)}, bad.context, bad.metrics); });
  EXPECT_NE(m.find("input 'first_half': its model leaves fixes out"), std::string::npos) << m;
  EXPECT_NE(m.find("set evaluate_on"), std::string::npos) << m;
  plugins::OutageTestSink wrong(make_parameters<plugins::OutageTestSink>(
      {{"windows", windows(w)}, {"evaluate_on", Value::string("nope")}}, "outages"));
  const std::string n = message_of<ConfigError>(
      [&] { wrong.consume({chain_of("whole", *whole)}, bad.context, bad.metrics); });
  EXPECT_NE(n.find("evaluate_on 'nope' is not one of its inputs (whole)"), std::string::npos) << n;
}

TEST(OutageTestSink, BadWindowsAreOneLineErrors) {
  const auto make = [](const Eigen::MatrixXd& w) {
    return message_of<ConfigError>(
        [&] { plugins::OutageTestSink(make_parameters<plugins::OutageTestSink>({{"windows", windows(w)}}, "outages")); });
  };
  Eigen::MatrixXd reversed(1, 2);
  reversed << 90, 60;
  const std::string r = make(reversed);
  EXPECT_NE(r.find("windows"), std::string::npos) << r;
  EXPECT_NE(r.find("window 0 must have 0 <= start < end (s after t_0), got [90, 60]"), std::string::npos) << r;
  EXPECT_EQ(r.find('\n'), std::string::npos) << r;
  Eigen::MatrixXd three(1, 3);
  three << 1, 2, 3;
  EXPECT_NE(make(three).find("expected a list of [start, end] pairs"), std::string::npos) << make(three);

  const auto model = bound_model({});
  Eigen::MatrixXd late(1, 2);
  late << 500, 900;
  plugins::OutageTestSink sink(make_parameters<plugins::OutageTestSink>({{"windows", windows(late)}}, "outages"));
  SinkRun run("late");
  const std::string m = message_of<ConfigError>([&] { sink.consume({chain_of("m", *model)}, run.context, run.metrics); });
  EXPECT_NE(m.find("window 0 [500, 900] s is not inside the fixes"), std::string::npos) << m;
}

}  // namespace
}  // namespace estgraph
