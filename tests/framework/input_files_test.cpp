// `validate` checks what it can without running: every input file a graph names
// (ParameterType::InputFile) exists, is a regular readable file, and its header parses
// (Plugin::check_inputs) — on the shipped readers source.csv_measurements, source.gnss_rinex and
// source.ins_gnss_simulator, loaded from the build tree.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <filesystem>
#include <fstream>

#include "estgraph/framework/graph.hpp"
#include "estgraph/framework/graph_validation.hpp"
#include "estgraph/framework/input_file_check.hpp"
#include "estgraph/framework/plugin_registry.hpp"

namespace fw = estgraph::framework;
namespace fs = std::filesystem;

namespace {

const fs::path kBuildPlugins = ESTGRAPH_BUILD_PLUGIN_DIR;
const fs::path kWork = fs::path(ESTGRAPH_TEST_WORK_DIR) / "input_files";
const std::string kData = ESTGRAPH_TEST_DATA_DIR;

const fw::PluginRegistry& registry() {
  // The three readers only, each named by its file (as a graph's plugin_paths may).
  static const fw::PluginRegistry r({kBuildPlugins / "source_csv_measurements.so", kBuildPlugins / "source_gnss_rinex.so",
                                     kBuildPlugins / "source_ins_gnss_simulator.so"});
  return r;
}

/// Validates a one-node graph "data: { plugin: <plugin>, params: { <params> } }" written in
/// kWork/graph.yaml (relative input paths start there); returns every diagnostic, one per line.
std::string validate(const std::string& plugin, const std::string& params) {
  fs::create_directories(kWork);
  const std::string text = "estgraph: 1\nname: inputs\nnodes:\n  data: { plugin: " + plugin + ", params: { " + params +
                           " } }\n";
  fw::Diagnostics diagnostics;
  fw::Graph graph = fw::read_graph_text(text, "graph.yaml", kWork, diagnostics);
  fw::validate_graph(std::move(graph), registry(), {}, diagnostics);
  std::string errors;
  for (const fw::Diagnostic& d : diagnostics.all())
    if (d.severity == fw::Diagnostic::Severity::Error) errors += d.str() + "\n";
  return errors;
}

void write(const fs::path& file, const std::string& text) {
  fs::create_directories(file.parent_path());
  std::ofstream(file) << text;
}

TEST(InputFileCheck, TheRule) {
  EXPECT_EQ(fw::input_file_problem(0, S_IFREG | 0644, 0), "");
  EXPECT_EQ(fw::input_file_problem(ENOENT, 0, 0), "does not exist");
  EXPECT_EQ(fw::input_file_problem(ENOTDIR, 0, 0), "does not exist (a component of the path is not a folder)");
  EXPECT_EQ(fw::input_file_problem(EACCES, 0, 0), "cannot be reached (permission denied on one of its folders)");
  EXPECT_EQ(fw::input_file_problem(0, S_IFDIR | 0755, 0), "is a folder, not a file");
  EXPECT_EQ(fw::input_file_problem(0, S_IFCHR | 0666, 0), "is a character device, not a regular file");
  EXPECT_EQ(fw::input_file_problem(0, S_IFBLK | 0660, 0), "is a block device, not a regular file");
  EXPECT_EQ(fw::input_file_problem(0, S_IFIFO | 0644, 0), "is a FIFO (named pipe), not a regular file");
  EXPECT_EQ(fw::input_file_problem(0, S_IFSOCK | 0755, 0), "is a socket, not a regular file");
  // Root reads every file, so CI cannot produce this one for real: the rule is tested here.
  EXPECT_EQ(fw::input_file_problem(0, S_IFREG | 0000, EACCES), "is not readable (Permission denied)");
  // And on real paths.
  EXPECT_EQ(fw::input_file_problem(fs::path(kData) / "walk-0827/gnss_1730.obs"), "");
  EXPECT_EQ(fw::input_file_problem(fs::path("/dev/zero")), "is a character device, not a regular file");
  EXPECT_EQ(fw::input_file_problem(fs::path(kData)), "is a folder, not a file");
}

TEST(ValidateInputFiles, AMissingFileIsAnErrorAtItsParameter) {
  fs::remove(kWork / "nothing.csv");
  EXPECT_EQ(validate("source.csv_measurements", "path: nothing.csv"),
            "graph.yaml:4:60: error: node 'data' (source.csv_measurements), parameter 'path': input file 'nothing.csv' (" +
                (kWork / "nothing.csv").string() + ") does not exist (relative paths start at the graph file's folder, " +
                kWork.string() + ")\n");
  EXPECT_EQ(validate("source.csv_measurements", "path: /no/such/folder/data.csv"),
            "graph.yaml:4:60: error: node 'data' (source.csv_measurements), parameter 'path': input file "
            "'/no/such/folder/data.csv' does not exist\n");
}

TEST(ValidateInputFiles, FoldersDevicesAndFifosAreRefused) {
  EXPECT_NE(validate("source.csv_measurements", "path: /dev/zero")
                .find("parameter 'path': input file '/dev/zero' is a character device, not a regular file"),
            std::string::npos);
  EXPECT_NE(validate("source.csv_measurements", "path: " + kData).find("input file '" + kData + "' is a folder, not a file"),
            std::string::npos);
  const fs::path fifo = kWork / "pipe.csv";
  fs::create_directories(kWork);
  fs::remove(fifo);
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  // Nobody writes to the FIFO: a reader opening it would wait forever; validation does not.
  EXPECT_NE(validate("source.csv_measurements", "path: pipe.csv").find("is a FIFO (named pipe), not a regular file"),
            std::string::npos);
  fs::remove(fifo);
}

TEST(ValidateInputFiles, AnUnreadableFileIsRefused) {
  if (::geteuid() == 0) GTEST_SKIP() << "root reads every file (the rule is tested in InputFileCheck.TheRule)";
  const fs::path file = kWork / "secret.csv";
  write(file, "time,y\n0,1\n");
  fs::permissions(file, fs::perms::none);
  EXPECT_NE(validate("source.csv_measurements", "path: secret.csv").find("is not readable (Permission denied)"),
            std::string::npos);
  fs::permissions(file, fs::perms(0644));
}

TEST(ValidateInputFiles, TheCsvHeaderMustNameTheColumnsAndOnlyTheHeaderIsRead) {
  const fs::path file = kWork / "header.csv";
  // The data row is malformed: only a run reads it; validation reads the header line alone.
  write(file, "# comment\ntime,range\n0,1,2,3\n");
  EXPECT_EQ(validate("source.csv_measurements", "path: header.csv"), "");
  EXPECT_EQ(validate("source.csv_measurements", "path: header.csv, time_column: t"),
            "graph.yaml:4:9: error: node 'data' (source.csv_measurements 1.0.0): " + file.string() +
                ":2:1: no column 't' (time_column) in the header; the columns are: time, range\n");
  EXPECT_NE(validate("source.csv_measurements", "path: header.csv, truth_columns: [x]").find("no column 'x' (truth_columns)"),
            std::string::npos);
  write(kWork / "empty.csv", "# only a comment\n");
  EXPECT_NE(validate("source.csv_measurements", "path: empty.csv").find("empty.csv: the file has no header line"),
            std::string::npos);
}

TEST(ValidateInputFiles, RinexHeadersParseAndNameWhatTheOptionsNeed) {
  const std::string obs = kData + "/walk-0827/gnss_1730.obs", nav = kData + "/walk-0827/gnss_1730.nav";
  EXPECT_EQ(validate("source.gnss_rinex", "observation: " + obs + ", navigation: " + nav), "");
  // A navigation file given as the observation file: its header lacks the observation types.
  EXPECT_NE(validate("source.gnss_rinex", "observation: " + nav + ", navigation: " + nav)
                .find("): " + nav + ":"),
            std::string::npos);
  // Not RINEX at all.
  write(kWork / "not_rinex.obs", "time,range\n0,1\n");
  EXPECT_NE(validate("source.gnss_rinex", "observation: not_rinex.obs, navigation: " + nav)
                .find("not_rinex.obs:1: expected the first line to be the header line 'RINEX VERSION / TYPE'"),
            std::string::npos);
  // The ionosphere asked for is not in this navigation file's header.
  EXPECT_NE(validate("source.gnss_rinex", "observation: " + obs + ", navigation: " + nav + ", ionosphere: klobuchar")
                .find("gnss_1730.nav has no Klobuchar parameters"),
            std::string::npos);
  EXPECT_NE(validate("source.gnss_rinex", "observation: missing.obs, navigation: " + nav)
                .find("parameter 'observation': input file 'missing.obs' (" + (kWork / "missing.obs").string() +
                      ") does not exist"),
            std::string::npos);
}

TEST(ValidateInputFiles, TheScenarioFileIsAnInputFile) {
  EXPECT_NE(validate("source.ins_gnss_simulator", "scenario: missing-scenario.yaml")
                .find("parameter 'scenario': input file 'missing-scenario.yaml' (" +
                      (kWork / "missing-scenario.yaml").string() + ") does not exist"),
            std::string::npos);
  EXPECT_EQ(validate("source.ins_gnss_simulator",
                     "scenario: " + std::string(ESTGRAPH_CONFIG_DIR) + "/scenarios/takeoff-510.yaml"),
            "");
}

}  // namespace
