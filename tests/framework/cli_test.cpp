// Drives the real `estgraph` executable: every bad input must give a non-zero exit code and
// one clear message (file:line:column, or the plugin and both versions); good inputs exit 0;
// campaigns are byte-identical with 1 and 2 threads.
#include <gtest/gtest.h>

#include "estgraph/version.hpp"
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <regex>
#include <sstream>
#include "../support/test_files.hpp"

namespace fs = std::filesystem;

namespace {

const fs::path kGraphs = ESTGRAPH_FRAMEWORK_GRAPHS;
const fs::path kPlugins = ESTGRAPH_TEST_PLUGIN_DIR;
const fs::path kWork = fs::path(ESTGRAPH_TEST_WORK_DIR) / "cli";

using CliResult = estgraph::testing::ShellResult;

std::string quote(const std::string& s) { return "'" + s + "'"; }

/// Runs estgraph from the graphs folder (so messages carry short file names), with
/// ESTGRAPH_PLUGIN_PATH cleared unless `environment` sets it.
CliResult estgraph(const std::string& arguments, const std::string& environment = "") {
  const std::string command = "cd " + quote(kGraphs.string()) + " && env -u ESTGRAPH_PLUGIN_PATH " + environment + " " +
                              quote(ESTGRAPH_EXECUTABLE) + " " + arguments + " 2>&1";
  return estgraph::testing::run_shell(command);
}

std::string good() { return "--plugin-path " + quote((kPlugins / "good").string()); }
std::string out(const std::string& name) { return "--out " + quote((kWork / name).string()); }
/// --out for a folder that starts from nothing (with its .failed/.interrupted siblings): a
/// folder left by an older estgraph has no marker and would be refused.
std::string fresh_out(const std::string& name) {
  estgraph::testing::remove_results_folders(kWork / name);
  // A campaign that crashed here (a test of one) left a resumable staging folder, which a new
  // campaign of the folder would refuse to start over.
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(kWork, ec))
    if (e.path().filename().string().rfind("." + name + ".estgraph-tmp-", 0) == 0) fs::remove_all(e.path());
  return out(name);
}

using estgraph::testing::read_file;

// The host's SDK ABI version, as the messages print it.
const std::string kAbi = std::to_string(ESTGRAPH_SDK_ABI_VERSION);

#define EXPECT_OUTPUT(result, pattern) \
  EXPECT_TRUE(std::regex_search((result).output, std::regex(pattern))) << "pattern: " << (pattern) << "\noutput:\n" << (result).output

/// A bad graph: `validate` and `run` both exit 2 with `pattern` in the output.
void expect_invalid(const std::string& graph, const std::string& pattern, const std::string& extra = good()) {
  for (const std::string& command : {"validate " + graph + " " + extra, "run " + graph + " " + extra + " " + out("invalid")}) {
    const CliResult r = estgraph(command);
    EXPECT_EQ(r.exit_code, 2) << command << "\n" << r.output;
    EXPECT_OUTPUT(r, pattern);
    EXPECT_EQ(r.output.find("Segmentation"), std::string::npos);
  }
}

TEST(Cli, HelpEverywhere) {
  for (const char* command : {"--help", "plugins --help", "describe --help", "validate --help", "run --help"}) {
    const CliResult r = estgraph(command);
    EXPECT_EQ(r.exit_code, 0) << command;
    EXPECT_OUTPUT(r, "Usage: ");
  }
  EXPECT_OUTPUT(estgraph("run --help"), "--threads");
  EXPECT_OUTPUT(estgraph("run --help"), "--set NODE.PARAM=VALUE");
}

TEST(Cli, UsageErrorsExitTwo) {
  CliResult r = estgraph("");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_OUTPUT(r, "^error: A subcommand is required");
  r = estgraph("run");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_OUTPUT(r, "^error: run: a graph file is required \\(or --resume DIR\\)");
  r = estgraph("run toy_chain.yaml --threads -1");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_OUTPUT(r, "--threads: Value -1 not in range 0 to 4096");
  r = estgraph("frobnicate");
  EXPECT_EQ(r.exit_code, 2);
}

TEST(Cli, PluginsListsNameKindVersionDescriptionLibrary) {
  const CliResult r = estgraph("plugins " + good());
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_OUTPUT(r, "NAME +KIND +VERSION +DESCRIPTION +LIBRARY");
  EXPECT_OUTPUT(r, "filter\\.toy_kalman +filter +0\\.3\\.1 +Kalman filter on LinearDynamics/LinearMeasurement.* +/\\S+/filter_toy_kalman\\.so");
  EXPECT_OUTPUT(r, "model\\.toy_random_walk +model +1\\.0\\.0");
  EXPECT_EQ(r.output.find("not_a_plugin"), std::string::npos);
  const CliResult schemas = estgraph("plugins --schemas " + good());
  EXPECT_OUTPUT(schemas, "q: real, unit m\\^2, required\n +Process noise variance per axis");
  // A refused library is shown with its reason.
  const CliResult refused = estgraph("plugins " + good() + " --plugin-path " + quote((kPlugins / "bad-abi").string()));
  EXPECT_EQ(refused.exit_code, 0);
  EXPECT_OUTPUT(refused, "refused: plugin /\\S+/filter_bad_abi\\.so \\(filter\\.bad_abi\\): SDK ABI version 999, host " + kAbi);
}

TEST(Cli, DescribePrintsTheSchema) {
  CliResult r = estgraph("describe filter.toy_kalman " + good());
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_OUTPUT(r, "^filter\\.toy_kalman 0\\.3\\.1 \\(filter\\)\n");
  EXPECT_OUTPUT(r, "covariance_update: choice \\(one of joseph, standard\\), default \"joseph\"\n +Form of the covariance update");
  EXPECT_OUTPUT(r, "built with: SDK ABI " + kAbi);
  r = estgraph("describe source.toy_random " + good());
  EXPECT_OUTPUT(r, "epochs: integer in \\[1, 1e\\+06\\], default 50");
  r = estgraph("describe filter.toy_kalmen " + good());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_OUTPUT(r, "^error: unknown plugin 'filter\\.toy_kalmen'; close names: filter\\.toy_kalman");
}

TEST(Cli, ValidateAcceptsAGoodGraph) {
  const CliResult r = estgraph("validate toy_chain.yaml " + good());
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_OUTPUT(r, "toy_chain\\.yaml: valid — 4 nodes, 4 edges; monte_carlo, 20 runs, seed 12345");
}

TEST(Cli, MalformedYaml) { expect_invalid("malformed.yaml", "^malformed\\.yaml:4:62: error: YAML syntax error: illegal flow end\n1 error in malformed\\.yaml"); }

TEST(Cli, MissingFile) { expect_invalid("nonexistent.yaml", "^nonexistent\\.yaml: error: cannot open the graph file for reading"); }

TEST(Cli, UnknownPluginListsCloseNames) {
  expect_invalid("unknown_plugin.yaml",
                 "^unknown_plugin\\.yaml:6:20: error: node 'kf': unknown plugin 'filter\\.toy_kalmen'; close names: "
                 "filter\\.toy_kalman(, [^;]+)?; searched: /");
}

TEST(Cli, EdgeBetweenWrongKinds) {
  expect_invalid("wrong_edge_kind.yaml",
                 "^wrong_edge_kind\\.yaml:10:13: error: edge 'data -> kf': a source cannot feed a filter \\(a source "
                 "feeds: model, sink; a filter takes input from: model\\)");
}

TEST(Cli, DanglingEdge) {
  expect_invalid("dangling_edge.yaml", "^dangling_edge\\.yaml:10:11: error: edge 'kf -> rts': unknown node 'rts'; nodes are: data, model, kf, csv");
}

TEST(Cli, Cycle) {
  expect_invalid("cycle.yaml", "^cycle\\.yaml:9:5: error: the graph has a cycle: data -> model -> data");
}

TEST(Cli, NodeWithoutItsRequiredInput) {
  expect_invalid("no_input.yaml", "^no_input\\.yaml:6:10: error: filter 'kf' has no input: expected one model \\(add an edge 'model -> kf'\\)");
}

TEST(Cli, MissingRequiredParameter) {
  expect_invalid("missing_parameter.yaml",
                 "^missing_parameter\\.yaml:5:51: error: node 'model' \\(model\\.toy_random_walk\\): missing required "
                 "parameter 'q' \\(real, m\\^2: Process noise variance per axis\\)");
}

TEST(Cli, MisspelledParameter) {
  expect_invalid("unknown_parameter.yaml",
                 "^unknown_parameter\\.yaml:5:65: error: node 'model' \\(model\\.toy_random_walk\\): unknown parameter "
                 "'rr' \\(did you mean 'r'\\?\\)");
}

TEST(Cli, WrongParameterTypesAreAllReported) {
  const std::string p =
      "^wrong_type\\.yaml:4:57: error: node 'data' \\(source\\.toy_random\\), parameter 'epochs': expected an integer in "
      "\\[1, 1e\\+06\\], got 2\\.5\n"
      "wrong_type\\.yaml:5:56: error: node 'model' \\(model\\.toy_random_walk\\), parameter 'q': expected a real "
      "number, got the string 'large'\n"
      "wrong_type\\.yaml:6:55: error: node 'kf' \\(filter\\.toy_kalman\\), parameter 'warn': expected a boolean \\(true "
      "or false\\), got the string 'yes'\n3 errors in wrong_type\\.yaml";
  expect_invalid("wrong_type.yaml", p);
}

TEST(Cli, NanWhereAFiniteNumberIsRequired) {
  expect_invalid("nan_parameter.yaml",
                 "^nan_parameter\\.yaml:5:56: error: node 'model' \\(model\\.toy_random_walk\\), parameter 'q': expected "
                 "a real number \\(NaN is not a valid parameter\\), got \\.nan");
}

TEST(Cli, RangeMatrixShapeAndChoice) {
  expect_invalid("bad_values.yaml",
                 "bad_values\\.yaml:5:57: error: .*'epochs': expected an integer in \\[1, 1e\\+06\\], got 0\n"
                 "bad_values\\.yaml:10:24: error: .*'mixing': matrix row 1 has 1 entries, row 0 has 2 \\(expected "
                 "equal-length rows\\)\n"
                 "bad_values\\.yaml:11:68: error: .*'covariance_update': 'josef' is not one of joseph, standard \\(did you "
                 "mean 'joseph'\\?\\)\n3 errors");
}

TEST(Cli, PluginsOwnParameterCheckRunsAtValidation) {
  expect_invalid("plugin_check.yaml",
                 "^plugin_check\\.yaml:6:69: error: node 'model' \\(model\\.toy_random_walk 1\\.0\\.0\\): parameter "
                 "'mixing': must be square, got 2x3");
}

TEST(Cli, UnknownTopLevelAndExperimentKeys) {
  expect_invalid("unknown_keys.yaml", "unknown_keys\\.yaml:7:12: error: unknown key 'expriment' in the graph \\(did you mean 'experiment'\\?\\)");
  expect_invalid("bad_experiment.yaml",
                 "bad_experiment\\.yaml:7:62: error: unknown key 'thread' in 'experiment' \\(did you mean 'threads'\\?\\)"
                 "[\\s\\S]*experiment\\.mode: expected one of single, monte_carlo, got 'montecarlo' \\(did you mean "
                 "'monte_carlo'\\?\\)[\\s\\S]*4 errors");
  expect_invalid("bad_sweep.yaml", "bad_sweep\\.yaml:11:23: error: experiment\\.sweep\\.parameter: node 'model' .* has no parameter 'qq' \\(did you mean 'q'\\?\\)");
}

TEST(Cli, WrongAbiNamesThePluginAndBothVersions) {
  const std::string pattern =
      "^bad_abi\\.yaml:6:20: error: node 'kf': plugin 'filter\\.bad_abi' was found but refused: plugin "
      "/\\S+/bad-abi/filter_bad_abi\\.so \\(filter\\.bad_abi\\): SDK ABI version 999, host " + kAbi +
      " — rebuild the plugin";
  expect_invalid("bad_abi.yaml", pattern, good() + " --plugin-path " + quote((kPlugins / "bad-abi").string()));
  // Found through the environment variable instead.
  const CliResult r = estgraph("run bad_abi.yaml " + out("abi_env"),
                               "ESTGRAPH_PLUGIN_PATH=" + (kPlugins / "good").string() + ":" + (kPlugins / "bad-abi").string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_OUTPUT(r, pattern);
}

TEST(Cli, WrongEigenAlignmentNamesBothValues) {
  expect_invalid("bad_align.yaml",
                 "^bad_align\\.yaml:6:20: error: node 'kf': plugin 'filter\\.bad_align' was found but refused: plugin "
                 "/\\S+/filter_bad_align\\.so \\(filter\\.bad_align\\): EIGEN_MAX_ALIGN_BYTES 64, host 16 — rebuild",
                 good() + " --plugin-path " + quote((kPlugins / "bad-align").string()));
}

TEST(Cli, WrongEigenVectorisationNamesBothValues) {
  expect_invalid("bad_simd.yaml",
                 "^bad_simd\\.yaml:6:20: error: .*\\(filter\\.bad_simd\\): .*Eigen SIMD flags none, host SSE2\\S* — rebuild",
                 good() + " --plugin-path " + quote((kPlugins / "bad-simd").string()));
}

TEST(Cli, KindMismatchIsRefused) {
  expect_invalid("wrong_kind.yaml",
                 "^wrong_kind\\.yaml:6:10: error: node 'kf' \\(filter\\.wrong_kind 1\\.0\\.0\\) could not be created: plugin "
                 "/\\S+/filter_wrong_kind\\.so \\(filter\\.wrong_kind\\): manifest declares kind 'filter', but the object it "
                 "created is a 'sink'");
}

TEST(Cli, ValidateRefusesAMissingOrDeviceInputFile) {
  // `validate` used to say "valid" here; the data file is checked before anything runs.
  expect_invalid("missing_input.yaml",
                 "missing_input\\.yaml:5:\\d+: error: node 'data' \\(source\\.csv_measurements\\), parameter 'path': "
                 "input file 'no_such_data\\.csv' \\(/\\S+/graphs/no_such_data\\.csv\\) does not exist \\(relative "
                 "paths start at the graph file's folder, /\\S+/graphs\\)");
  expect_invalid("device_input.yaml",
                 "device_input\\.yaml:5:\\d+: error: node 'data' \\(source\\.csv_measurements\\), parameter 'path': "
                 "input file '/dev/zero' is a character device, not a regular file");
}

TEST(Cli, LoosePluginFolderIsRefusedAndTheOverrideWarnsOnce) {
  const fs::path loose = kWork / "loose-plugins";
  fs::remove_all(loose);
  fs::create_directories(loose);
  fs::copy_file(kPlugins / "good" / "filter_toy_kalman.so", loose / "filter_toy_kalman.so");
  fs::permissions(loose, fs::perms(0777));
  const std::string folder = fs::canonical(loose).string();
  const std::string path = "--plugin-path " + quote(folder);
  const CliResult listed = estgraph("plugins " + path);
  EXPECT_EQ(listed.exit_code, 0);
  EXPECT_OUTPUT(listed, "refused: plugin folder " + folder + " is writable by (group and )?others \\(mode 0777\\) — .* fix: "
                        "chmod go-w '" + folder + "' \\(or set ESTGRAPH_ALLOW_INSECURE_PLUGINS=1");
  // The graph runs on the good copy, and says that another one was refused.
  const CliResult valid = estgraph("validate toy_chain.yaml " + path + " " + good());
  EXPECT_EQ(valid.exit_code, 0) << valid.output;
  EXPECT_OUTPUT(valid, "warning: node 'kf': plugin 'filter\\.toy_kalman' is taken from /\\S+/good/filter_toy_kalman\\.so; "
                       "another library that may provide it was refused: plugin folder " + folder);
  // With the override the loose copy loads, and then shadows the good one: an error naming both.
  const CliResult allowed = estgraph("validate toy_chain.yaml " + path + " " + good(), "ESTGRAPH_ALLOW_INSECURE_PLUGINS=1");
  EXPECT_EQ(allowed.exit_code, 2) << allowed.output;
  EXPECT_OUTPUT(allowed, "toy_chain\\.yaml:8:\\d+: error: node 'kf': plugin 'filter\\.toy_kalman' is provided by 2 "
                         "libraries: " + folder + "/filter_toy_kalman\\.so and /\\S+/good/filter_toy_kalman\\.so");
  const std::string warning = "ESTGRAPH_ALLOW_INSECURE_PLUGINS=1: loading plugins";
  const std::size_t first = allowed.output.find(warning);
  ASSERT_NE(first, std::string::npos) << allowed.output;
  EXPECT_EQ(allowed.output.find(warning, first + 1), std::string::npos) << "printed more than once:\n" << allowed.output;
  fs::remove_all(loose);
}

TEST(Cli, SetArgumentsAreValidatedLikeTheFile) {
  const CliResult r = estgraph("validate toy_chain.yaml " + good() +
                               " --set model.q=abc --set modle.q=1 --set kf.alpah=1 --set bad");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_OUTPUT(r, "--set bad: error: expected --set node\\.param=value");
  EXPECT_OUTPUT(r, "--set modle\\.q=1: error: unknown node 'modle' \\(did you mean 'model'\\?\\)");
  EXPECT_OUTPUT(r, "--set model\\.q=abc: error: node 'model' \\(model\\.toy_random_walk\\), parameter 'q': expected a real number, got the string 'abc'");
  EXPECT_OUTPUT(r, "--set kf\\.alpah=1: error: node 'kf' \\(filter\\.toy_kalman\\): unknown parameter 'alpah'");
  EXPECT_OUTPUT(r, "4 errors in toy_chain\\.yaml");
  const CliResult ok = estgraph("run toy_chain.yaml " + good() + " " + fresh_out("set") + " --runs 2 --set data.epochs=5 -q");
  EXPECT_EQ(ok.exit_code, 0) << ok.output;
  EXPECT_NE(read_file(kWork / "set" / "metrics.csv").find(",5,"), std::string::npos);
}

TEST(Cli, ThrowingPluginIsReportedByNameAndTheHostSurvives) {
  fresh_out("throwing");
  for (const char* threads : {"1", "2"}) {
    const CliResult r = estgraph("run throwing.yaml " + good() + " " + out("throwing") + " --fail-fast --threads " + threads);
    EXPECT_EQ(r.exit_code, 1) << r.output;
    EXPECT_OUTPUT(r, "\nerror: run 3, node 'kf' \\(filter\\.throwing 6\\.6\\.6\\): deliberate failure in run 3: covariance "
                     "not positive definite at epoch 7\n$|^error: run 3, node 'kf' \\(filter\\.throwing 6\\.6\\.6\\)");
    EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << "one message only:\n" << r.output;
  }
  const CliResult unknown = estgraph("run throwing_unknown.yaml " + good() + " " + out("throwing") + " --fail-fast");
  EXPECT_EQ(unknown.exit_code, 1);
  EXPECT_OUTPUT(unknown, "^error: run 2, node 'kf' \\(filter\\.throwing 6\\.6\\.6\\): unknown exception \\(not derived from std::exception\\) "
                         "\\(/\\S+/throwing left as it was; partial results and error\\.txt in /\\S+/throwing\\.failed\\)\n$");
  expect_invalid("throwing_constructor.yaml",
                 "^throwing_constructor\\.yaml:6:10: error: node 'kf' \\(filter\\.throwing 6\\.6\\.6\\) could not be "
                 "created: deliberate failure");
}

TEST(Cli, ProfilePrintsItsTableUnlessQuietAndWritesProfileCsv) {
  for (const std::string extra : {"", " --isolate"}) {
    const CliResult r = estgraph("run profiled.yaml " + good() + " " + fresh_out("profiled") + " --profile" + extra);
    EXPECT_EQ(r.exit_code, 0) << r.output;
    EXPECT_OUTPUT(r, "^wrote /\\S+/profiled: 4 runs in [0-9.]+ s\n"
                     "run profile over 4 runs \\(per run: median, p90; share of the runs' time; all in profile\\.csv\\):\n"
                     " +node / phase +median ms +p90 ms +share\n"
                     "  data \\(source\\.toy_random\\) +[0-9.]+ +[0-9.]+ +[0-9.]+%\n");
    EXPECT_OUTPUT(r, "\n  kf \\(filter\\.phased_work\\) .*\n    outer .*\n      inner .*\n  csv ");
    EXPECT_OUTPUT(r, "\n  \\(run\\) +[0-9.]+ +[0-9.]+ +100\\.0%\n$");
    EXPECT_TRUE(fs::exists(kWork / "profiled" / "profile.csv"));
  }
  const CliResult quiet = estgraph("run profiled.yaml " + good() + " " + fresh_out("profiled") + " --profile -q");
  EXPECT_EQ(quiet.exit_code, 0);
  EXPECT_EQ(quiet.output, "");
  EXPECT_EQ(std::count(std::istreambuf_iterator<char>(std::ifstream(kWork / "profiled" / "profile.csv").rdbuf()), {}, '\n'), 9);
}

TEST(Cli, ProfileRefusesABadPhaseNameInOneLine) {
  const CliResult r = estgraph("run profiled.yaml " + good() + " " + fresh_out("bad_phase") +
                               " --profile --fail-fast --runs 1 --set kf.phase_name=a/b");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_OUTPUT(r, "^error: run 0, node 'kf' \\(filter\\.phased_work 1\\.0\\.0\\): PhaseTimer: phase name 'a/b' is not "
                   "valid \\(1 to 64 printable ASCII characters without '/', ',' or '\"'; estgraph/phase_timer\\.hpp\\) "
                   "\\(/\\S+/bad_phase left as it was; partial results and error\\.txt in /\\S+/bad_phase\\.failed\\)\n$");
  EXPECT_EQ(estgraph("run profiled.yaml " + good() + " " + fresh_out("bad_phase") + " -q --set kf.phase_name=a/b").exit_code, 0)
      << "the name is only checked with --profile";
}

TEST(Cli, RefusesToOverwriteAForeignFolder) {
  fs::create_directories(kWork / "foreign");
  std::ofstream(kWork / "foreign" / "notes.txt") << "mine";
  const CliResult r = estgraph("run toy_chain.yaml " + good() + " " + out("foreign"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_OUTPUT(r, "^error: output folder /\\S+/foreign is not empty and holds no previous estgraph results");
  EXPECT_EQ(read_file(kWork / "foreign" / "notes.txt"), "mine");
}

void expect_identical_campaigns(const std::string& graph, const std::string& name, const std::string& extra) {
  const CliResult one = estgraph("run " + graph + " " + extra + " " + fresh_out(name + "_1") + " --threads 1");
  const CliResult two = estgraph("run " + graph + " " + extra + " " + fresh_out(name + "_2") + " --threads 2");
  ASSERT_EQ(one.exit_code, 0) << one.output;
  ASSERT_EQ(two.exit_code, 0) << two.output;
  EXPECT_OUTPUT(one, "wrote /\\S+: 20 runs in ");
  std::map<std::string, std::string> a, b;
  for (const auto& [root, files] : {std::pair{kWork / (name + "_1"), &a}, std::pair{kWork / (name + "_2"), &b}})
    for (const auto& e : fs::recursive_directory_iterator(root))
      if (e.is_regular_file() && e.path().filename() != "timing.json")
        (*files)[fs::relative(e.path(), root).string()] = read_file(e.path());
  EXPECT_GE(a.size(), 20u * 2u + 3u);
  ASSERT_EQ(a.size(), b.size());
  for (const auto& [file, content] : a) {
    EXPECT_FALSE(content.empty() && file != "graph.yaml") << file;
    EXPECT_TRUE(content == b[file]) << file << " differs between 1 and 2 threads";
  }
  EXPECT_EQ(std::count(a["metrics.csv"].begin(), a["metrics.csv"].end(), '\n'), 21);
}

TEST(Cli, TwentyRunCampaignIsByteIdenticalWithOneAndTwoThreads) {
  expect_identical_campaigns("toy_chain.yaml", "toy_det", good());
}

TEST(Cli, LinearGaussianExampleIsByteIdenticalWithOneAndTwoThreads) {
  const fs::path config = fs::path(ESTGRAPH_CONFIG_DIR) / "examples" / "linear_gaussian.yaml";
  if (!fs::exists(config)) GTEST_SKIP() << config << " not in this tree";
  expect_identical_campaigns(quote(config.string()), "linear_gaussian", "--runs 20");
  EXPECT_TRUE(fs::exists(kWork / "linear_gaussian_1" / "runs" / "run-0019"));
}

// ---- issue 10: bad command lines and results folders ---------------------------------------

/// Every file under `root`: relative path -> content (folders as "<folder>").
std::map<std::string, std::string> tree(const fs::path& root) {
  std::map<std::string, std::string> files;
  if (!fs::exists(root)) return files;
  for (const auto& e : fs::recursive_directory_iterator(root))
    files[fs::relative(e.path(), root).string()] = e.is_directory() ? "<folder>" : read_file(e.path());
  return files;
}

TEST(Cli, SeedMustBeANonNegativeIntegerLikeInTheGraph) {
  for (const std::string& seed : {"--seed -5", "--seed=-5", "--seed 1e3", "--seed -0x1"}) {
    const CliResult r = estgraph("run toy_chain.yaml " + good() + " " + fresh_out("seed") + " " + seed);
    EXPECT_EQ(r.exit_code, 2) << seed << "\n" << r.output;
    EXPECT_OUTPUT(r, "^error: --seed: expected an integer >= 0, got " + seed.substr(7) + " \\(see 'estgraph --help'\\)\n$");
    EXPECT_FALSE(fs::exists(kWork / "seed")) << seed;
  }
  const CliResult large = estgraph("run toy_chain.yaml " + good() + " " + fresh_out("seed") + " --seed 18446744073709551616");
  EXPECT_EQ(large.exit_code, 2);
  EXPECT_OUTPUT(large, "^error: --seed: 18446744073709551616 is too large \\(at most 18446744073709551615\\)");
  const CliResult ok = estgraph("run toy_chain.yaml " + good() + " " + fresh_out("seed") + " --runs 1 -q --seed 18446744073709551615");
  EXPECT_EQ(ok.exit_code, 0) << ok.output;
  EXPECT_NE(read_file(kWork / "seed" / "resolved.yaml").find("seed: 18446744073709551615"), std::string::npos);
}

TEST(Cli, RunsOnAModeSingleGraphIsAnError) {
  const CliResult r = estgraph("run single.yaml " + good() + " " + fresh_out("single") + " --runs 3");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_OUTPUT(r, "^error: --runs 3: the graph sets experiment\\.mode: single \\(single\\.yaml:11:9\\), which runs "
                   "exactly once; set mode: monte_carlo in the graph to run a campaign of 3 runs\n$");
  EXPECT_FALSE(fs::exists(kWork / "single"));
}

TEST(Cli, AHugeRunCountIsRefusedBeforeAnythingIsAllocatedOrWritten) {
  const CliResult r = estgraph("run toy_chain.yaml " + good() + " " + fresh_out("huge") + " --runs 100000000");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_OUTPUT(r, "^error: --runs 100000000: a campaign has at most 10000000 runs \\(runs x sweep values; each run's "
                   "metrics are kept for the summary\\); ask for fewer runs\n$");
  EXPECT_FALSE(fs::exists(kWork / "huge"));
}

TEST(Cli, AFolderHoldingAResolvedYamlIsNotEmptied) {
  fresh_out("has_resolved");
  const fs::path folder = kWork / "has_resolved";
  fs::create_directories(folder / "chapters");
  std::ofstream(folder / "resolved.yaml") << "";
  std::ofstream(folder / "thesis.tex") << "precious";
  std::ofstream(folder / "chapters" / "one.tex") << "chapter";
  const auto before = tree(folder);
  const CliResult r = estgraph("run toy_chain.yaml " + good() + " " + out("has_resolved"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_OUTPUT(r, "^error: output folder /\\S+/has_resolved is not empty and holds no previous estgraph results \\(no "
                   "\\.estgraph-results marker; its resolved\\.yaml may come from an estgraph older than the marker, or "
                   "not from estgraph\\): estgraph never deletes files it did not write; choose another folder with "
                   "--out, or move its contents away\n$");
  EXPECT_EQ(tree(folder), before);
}

TEST(Cli, AFailedRerunKeepsThePreviousResultsAndSaysWhereTheFailedOneIs) {
  const CliResult first = estgraph("run toy_chain.yaml " + good() + " " + fresh_out("rerun") + " --runs 3 -q");
  ASSERT_EQ(first.exit_code, 0) << first.output;
  const auto before = tree(kWork / "rerun");
  const CliResult failed = estgraph("run throwing.yaml " + good() + " " + out("rerun") + " --fail-fast");
  EXPECT_EQ(failed.exit_code, 1);
  EXPECT_OUTPUT(failed, "^error: run 3, node 'kf' \\(filter\\.throwing 6\\.6\\.6\\): deliberate failure in run 3: "
                        "covariance not positive definite at epoch 7 \\(/\\S+/rerun left as it was; partial results "
                        "and error\\.txt in /\\S+/rerun\\.failed\\)\n$");
  EXPECT_EQ(tree(kWork / "rerun"), before);
  EXPECT_NE(read_file(kWork / "rerun.failed" / "error.txt").find("\nrun: 3\nnode: kf\n"), std::string::npos);
  // And a good rerun still replaces estgraph's own results.
  const CliResult again = estgraph("run toy_chain.yaml " + good() + " " + out("rerun") + " --runs 2 -q");
  EXPECT_EQ(again.exit_code, 0) << again.output;
  EXPECT_FALSE(fs::exists(kWork / "rerun" / "runs" / "run-0002"));
  EXPECT_TRUE(fs::exists(kWork / "rerun" / "runs" / "run-0001" / "kf.csv"));
}

TEST(Cli, FailedRunsAreListedLastAndExitThree) {
  const CliResult r = estgraph("run throwing.yaml " + good() + " " + fresh_out("keep_going") + " --threads 2");
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_OUTPUT(r, "^wrote /\\S+/keep_going: 5 runs in [0-9.]+ s\n1 of 6 runs failed: run 3, node 'kf' "
                   "\\(filter\\.throwing 6\\.6\\.6\\): deliberate failure in run 3: covariance not positive definite "
                   "at epoch 7\n$");
  EXPECT_TRUE(fs::exists(kWork / "keep_going" / "failed_runs.csv"));
  // --quiet still names the failures.
  const CliResult quiet = estgraph("run throwing.yaml " + good() + " " + out("keep_going") + " -q");
  EXPECT_EQ(quiet.exit_code, 3);
  EXPECT_OUTPUT(quiet, "^1 of 6 runs failed: run 3, node 'kf' \\(filter\\.throwing 6\\.6\\.6\\): deliberate failure in run 3");
  // When every run failed there is nothing to summarize: the campaign failed (exit 1) and the
  // previous results stay.
  const auto before = read_file(kWork / "keep_going" / "metrics.csv");
  const CliResult all = estgraph("run throwing.yaml " + good() + " " + out("keep_going") + " --set kf.run=-1 -q");
  EXPECT_EQ(all.exit_code, 1) << all.output;
  EXPECT_OUTPUT(all, "^error: run 0, node 'kf' \\(filter\\.throwing 6\\.6\\.6\\): deliberate failure in run 0: covariance not "
                     "positive definite at epoch 7 \\(all 6 runs failed\\) \\(/\\S+/keep_going left as it was; partial "
                     "results and error\\.txt in /\\S+/keep_going\\.failed\\)\n$");
  EXPECT_EQ(read_file(kWork / "keep_going" / "metrics.csv"), before);
}

TEST(Cli, IsolatedCrashesFailTheirRunOnly) {
  // Runs 17 and 123 throw, run 60 raises SIGSEGV (faulty_campaign.yaml).
  const CliResult r = estgraph("run faulty_campaign.yaml " + good() + " " + fresh_out("faulty") + " --isolate --threads 2 -q");
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_OUTPUT(r, "^3 of 200 runs failed: run 17, node 'kf' \\(filter\\.throwing 6\\.6\\.6\\): deliberate failure in run "
                   "17: covariance not positive definite at epoch 7; run 60, node 'kf' \\(filter\\.throwing 6\\.6\\.6\\): "
                   "worker process killed by signal 11 \\(SIGSEGV\\); run 123, node 'kf' \\(filter\\.throwing 6\\.6\\.6\\): "
                   "deliberate failure in run 123: covariance not positive definite at epoch 7\n$");
  const std::string csv = read_file(kWork / "faulty" / "failed_runs.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 4) << csv;
  EXPECT_NE(csv.find("\n60,"), std::string::npos) << csv;
  // abort() and exit() in a plugin: the same, with their own cause.
  const std::string six_runs = " --runs 6 --set kf.runs=[99] --set kf.crash_run=2 --isolate -q";
  const CliResult aborted = estgraph("run faulty_campaign.yaml " + good() + " " + fresh_out("aborted") + six_runs + " --set kf.crash=abort");
  EXPECT_EQ(aborted.exit_code, 3) << aborted.output;
  EXPECT_OUTPUT(aborted, "^1 of 6 runs failed: run 2, node 'kf' \\(filter\\.throwing 6\\.6\\.6\\): worker process killed "
                         "by signal 6 \\(SIGABRT\\)\n$");
  const CliResult exited = estgraph("run faulty_campaign.yaml " + good() + " " + fresh_out("exited") + six_runs + " --set kf.crash=exit");
  EXPECT_EQ(exited.exit_code, 3) << exited.output;
  EXPECT_OUTPUT(exited, "^1 of 6 runs failed: run 2, node 'kf' \\(filter\\.throwing 6\\.6\\.6\\): worker process exited "
                        "with status 7 before the run completed \\(exit\\(\\) called in it\\?\\)\n$");
  // Without --isolate a crash takes the host down: that is what --isolate is for.
  const CliResult unisolated = estgraph("run faulty_campaign.yaml " + good() + " " + fresh_out("unisolated") +
                                        " --runs 6 --set kf.runs=[99] --set kf.crash_run=2 --set kf.crash=exit -q");
  EXPECT_EQ(unisolated.exit_code, 7) << unisolated.output;
  // It left its completed runs for --resume (docs/campaigns.md).
  const CliResult resumable = estgraph("run faulty_campaign.yaml " + good() + " " + out("unisolated") +
                                       " --runs 6 --set kf.runs=[99] --set kf.crash_run=2 --set kf.crash=exit -q");
  EXPECT_EQ(resumable.exit_code, 2) << resumable.output;
  EXPECT_OUTPUT(resumable, "that did not finish \\(pid \\d+ is gone\\) after \\d+ runs? completed; continue it with 'estgraph "
                           "run --resume /\\S+/unisolated'");
  // With --fail-fast an isolated crash stops the campaign like an exception does.
  const CliResult fast = estgraph("run faulty_campaign.yaml " + good() + " " + fresh_out("isolated_fast") + six_runs +
                                  " --fail-fast");
  EXPECT_EQ(fast.exit_code, 1) << fast.output;
  EXPECT_OUTPUT(fast, "^error: run 2, node 'kf' \\(filter\\.throwing 6\\.6\\.6\\): worker process killed by signal 11 "
                      "\\(SIGSEGV\\) \\(/\\S+/isolated_fast left as it was; partial results and error\\.txt in "
                      "/\\S+/isolated_fast\\.failed\\)\n$");
}

TEST(Cli, MaxMemoryNeedsIsolateAndAPositiveSize) {
  const CliResult alone = estgraph("run toy_chain.yaml " + good() + " " + fresh_out("max_memory") + " --max-memory 100");
  EXPECT_EQ(alone.exit_code, 2) << alone.output;
  EXPECT_OUTPUT(alone, "^error: --max-memory limits the worker processes of --isolate; add --isolate or drop --max-memory\n$");
  const CliResult zero = estgraph("run toy_chain.yaml " + good() + " " + out("max_memory") + " --isolate --max-memory 0");
  EXPECT_EQ(zero.exit_code, 2) << zero.output;
  EXPECT_OUTPUT(zero, "^error: --max-memory: Value 0 not in range 1 to 1099511627776");
  EXPECT_FALSE(fs::exists(kWork / "max_memory"));
#ifndef ESTGRAPH_SANITIZED_BUILD
  // A limit too small for the run fails the run, named, not the host; a large one changes nothing.
  // Not under AddressSanitizer: its shadow memory alone is terabytes of address space, so any
  // RLIMIT_AS fails every allocation, and its allocator aborts instead of throwing bad_alloc.
  // The run must need more than the worker can still get under RLIMIT_AS: the free room of the
  // heap it inherited grows without new address space (T = 300 000: the filter's result
  // storage, contiguous per quantity, is what no longer fits).
  const std::string big = " --runs 2 --isolate --set data.epochs=300000 -q";
  const CliResult tight = estgraph("run toy_chain.yaml " + good() + " " + out("max_memory") + big + " --max-memory 1");
  EXPECT_EQ(tight.exit_code, 1) << tight.output;  // every run failed
  // Which node's allocation meets the limit first depends on the heap the worker inherited.
  EXPECT_OUTPUT(tight, "^error: run 0, node '(data|kf)' \\((source\\.toy_random 1\\.2\\.0|filter\\.toy_kalman 0\\.3\\.1)\\): "
                       "std::bad_alloc \\(the worker's "
                       "address space is limited to 1 MiB by --max-memory\\) \\(all 2 runs failed\\) \\(");
  const CliResult roomy = estgraph("run toy_chain.yaml " + good() + " " + out("max_memory") + big + " --max-memory 65536");
  EXPECT_EQ(roomy.exit_code, 0) << roomy.output;
#endif
}

}  // namespace
