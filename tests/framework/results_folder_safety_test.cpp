// Results folders that can only be estgraph's (issue 10): a folder is replaced only if it
// carries estgraph's marker and holds nothing else; a campaign is written beside it and moved
// into place when it succeeds; a graph cannot make the host write outside its folder; the
// campaign's size is bounded and its memory grows with the runs completed. Every test
// compares the folder contents before and after: nothing foreign is ever lost.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "../support/allocation_counter.hpp"
#include "../support/exception_message.hpp"
#include "estgraph/error.hpp"
#include "estgraph/framework/experiment_runner.hpp"
#include "estgraph/framework/results_marker.hpp"
#include "estgraph/framework/run_journal.hpp"
#include "estgraph/framework/staged_results_folder.hpp"
#include "estgraph/output_file.hpp"
#include "../support/test_files.hpp"

namespace fw = estgraph::framework;
namespace fs = std::filesystem;
using test_support::message_of;

namespace {

const fs::path kGraphs = ESTGRAPH_FRAMEWORK_GRAPHS;
const fs::path kGood = fs::path(ESTGRAPH_TEST_PLUGIN_DIR) / "good";
const fs::path kWork = fs::path(ESTGRAPH_TEST_WORK_DIR) / "results_folder_safety";

using estgraph::testing::read_file;

void write(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p, std::ios::binary) << text;
}

/// Everything under `root` (not following links): relative path -> content, "<folder>" or
/// "-> target" for a link.
std::map<std::string, std::string> tree(const fs::path& root) {
  std::map<std::string, std::string> out;
  if (!fs::exists(fs::symlink_status(root))) return out;
  for (const auto& e : fs::recursive_directory_iterator(root)) {
    const std::string name = e.path().lexically_relative(root).generic_string();  // links not resolved
    if (e.is_symlink()) out[name] = "-> " + fs::read_symlink(e.path()).string();
    else if (e.is_directory()) out[name] = "<folder>";
    else out[name] = read_file(e.path());
  }
  return out;
}

/// A fresh, empty folder for one test (its siblings too: DIR.failed, the temporary ones).
fs::path scratch(const std::string& name) {
  const fs::path folder = kWork / name;
  fs::remove_all(folder);
  fs::create_directories(folder);
  return folder;
}

/// Names in `folder` (one level).
std::vector<std::string> names_in(const fs::path& folder) {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(folder)) out.push_back(e.path().filename().string());
  std::sort(out.begin(), out.end());
  return out;
}

fw::RunOptions options(const fs::path& out, int runs = 2) {
  fw::RunOptions o;
  o.output_directory = out;
  o.runs = runs;
  o.threads = 1;
  o.plugin_paths = {kGood};
  o.quiet = true;
  return o;
}

fw::ExperimentResult run_toy_with(const fw::RunOptions& o) { return fw::run_experiment(kGraphs / "toy_chain.yaml", o); }

fw::ExperimentResult run_toy(const fs::path& out, int runs = 2) { return run_toy_with(options(out, runs)); }

// ---- folders that are not estgraph's --------------------------------------------------------

TEST(ResultsFolderSafety, AFolderWithOnlyAResolvedYamlIsNotEstgraphsAndNothingIsDeleted) {
  // The reproduction of the issue: an empty resolved.yaml made the host empty the folder.
  const fs::path parent = scratch("resolved_only");
  const fs::path out = parent / "thesis";
  write(out / "resolved.yaml", "");
  write(out / "thesis.tex", "precious");
  write(out / "figures" / "plot.pdf", "figure");
  const auto before = tree(out);
  const std::string message = message_of<estgraph::ConfigError>([&] { run_toy(out); });
  EXPECT_EQ(message, "output folder " + out.string() +
                         " is not empty and holds no previous estgraph results (no .estgraph-results marker; its "
                         "resolved.yaml may come from an estgraph older than the marker, or not from estgraph): "
                         "estgraph never deletes files it did not write; choose another folder with --out, or move "
                         "its contents away");
  EXPECT_EQ(tree(out), before);
  EXPECT_EQ(names_in(parent), std::vector<std::string>{"thesis"});  // no temporary or .failed folder either
}

TEST(ResultsFolderSafety, AFileOrALinkGivenAsTheFolderIsRefused) {
  const fs::path parent = scratch("not_a_folder");
  write(parent / "notes.txt", "mine");
  EXPECT_EQ(message_of<estgraph::ConfigError>([&] { run_toy(parent / "notes.txt"); }),
            "output folder " + (parent / "notes.txt").string() + " exists and is not a folder");
  EXPECT_EQ(read_file(parent / "notes.txt"), "mine");
  // A link to a folder of estgraph's own: replacing "the folder" would replace the link.
  run_toy(parent / "real");
  fs::create_directory_symlink(parent / "real", parent / "link");
  const auto before = tree(parent);
  EXPECT_EQ(message_of<estgraph::ConfigError>([&] { run_toy(parent / "link"); }),
            "output folder " + (parent / "link").string() + " is a symbolic link (to " + (parent / "real").string() +
                "); estgraph replaces a results folder as a whole and does not follow links: give the real folder "
                "instead");
  EXPECT_EQ(tree(parent), before);
}

TEST(ResultsFolderSafety, AMarkerOfAnotherFormatIsNotTrusted) {
  const fs::path out = scratch("other_marker") / "out";
  write(out / ".estgraph-results", "estgraph-results 99\nstate complete\n");
  write(out / "metrics.csv", "mine");
  const auto before = tree(out);
  EXPECT_EQ(message_of<estgraph::ConfigError>([&] { run_toy(out); }),
            "output folder " + out.string() +
                " has a .estgraph-results marker this estgraph cannot read (format version '99', this estgraph reads "
                "version 1), so estgraph leaves the folder alone: choose another folder with --out");
  EXPECT_EQ(tree(out), before);
}

// ---- estgraph's own folders ----------------------------------------------------------------

TEST(ResultsFolderSafety, ARerunReplacesEstgraphsOwnResults) {
  const fs::path parent = scratch("rerun");
  const fs::path out = parent / "out";
  run_toy(out, 3);
  EXPECT_TRUE(fs::exists(out / "runs" / "run-0002" / "kf.csv"));
  EXPECT_EQ(fw::results_marker_state(out), "complete");
  const std::string marker = read_file(out / ".estgraph-results");
  EXPECT_EQ(marker.substr(0, marker.find('\n')), "estgraph-results 1");
  EXPECT_NE(marker.find("\nd runs/run-0002\n"), std::string::npos) << marker;
  EXPECT_NE(marker.find("\nf " + std::to_string(fs::file_size(out / "graph.yaml")) + " graph.yaml\n"), std::string::npos)
      << marker;
  // Rerun with fewer runs: the folder is exactly the new campaign, nothing of the old left.
  const fw::ExperimentResult r = run_toy(out, 2);
  EXPECT_EQ(r.output_directory, fs::absolute(out));
  EXPECT_FALSE(fs::exists(out / "runs" / "run-0002"));
  EXPECT_EQ(names_in(out / "runs"), (std::vector<std::string>{"run-0000", "run-0001"}));
  const std::string csv = read_file(out / "metrics.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 3);
  EXPECT_EQ(names_in(parent), std::vector<std::string>{"out"});  // no temporary folder left behind
  // An empty folder is fine too (and becomes estgraph's).
  fs::create_directories(parent / "empty");
  run_toy(parent / "empty");
  EXPECT_EQ(fw::results_marker_state(parent / "empty"), "complete");
}

TEST(ResultsFolderSafety, ForeignEntriesInAnEstgraphFolderAreListedAndNothingIsDeleted) {
  const fs::path out = scratch("foreign_entries") / "out";
  run_toy(out);
  const std::uintmax_t metrics_size = fs::file_size(out / "metrics.csv");
  write(out / "notes.txt", "my notes");
  write(out / "runs" / "run-0000" / "mine.csv", "1,2,3");
  write(out / "plots" / "a.png", "png");
  std::ofstream(out / "metrics.csv", std::ios::app) << "# my comment\n";
  const auto before = tree(out);
  const std::string message = message_of<estgraph::ConfigError>([&] { run_toy(out); });
  EXPECT_EQ(message, "output folder " + out.string() +
                         " holds 4 entries estgraph did not write, so estgraph will not replace it (it never deletes "
                         "files it did not write): metrics.csv (changed since estgraph wrote it: " +
                         std::to_string(metrics_size + 13) + " bytes, was " + std::to_string(metrics_size) +
                         "), notes.txt, plots/, runs/run-0000/mine.csv; move them out of the folder or choose another "
                         "folder with --out");
  EXPECT_EQ(tree(out), before);
}

TEST(ResultsFolderSafety, MoreThanTenForeignEntriesAreCounted) {
  const fs::path out = scratch("many_foreign") / "out";
  run_toy(out);
  for (int i = 0; i < 13; ++i) write(out / ("extra" + std::to_string(10 + i) + ".txt"), "x");
  const auto before = tree(out);
  const std::string message = message_of<estgraph::ConfigError>([&] { run_toy(out); });
  EXPECT_NE(message.find(" holds 13 entries estgraph did not write"), std::string::npos) << message;
  EXPECT_NE(message.find(": extra10.txt, extra11.txt, "), std::string::npos) << message;
  EXPECT_NE(message.find(", extra19.txt, and 3 more; move them out"), std::string::npos) << message;
  EXPECT_EQ(message.find("extra20.txt"), std::string::npos) << message;
  EXPECT_EQ(tree(out), before);
}

TEST(ResultsFolderSafety, ALinkPlantedInTheFolderIsRefusedAndNotFollowed) {
  const fs::path parent = scratch("planted_link");
  const fs::path out = parent / "out";
  run_toy(out);
  write(parent / "victim.txt", "precious");
  fs::remove(out / "runs" / "run-0000" / "kf.csv");
  fs::create_symlink(parent / "victim.txt", out / "runs" / "run-0000" / "kf.csv");
  fs::create_directories(parent / "victim_folder");
  write(parent / "victim_folder" / "keep.txt", "keep");
  fs::create_directory_symlink(parent / "victim_folder", out / "linked");
  const auto before = tree(parent);
  EXPECT_EQ(message_of<estgraph::ConfigError>([&] { run_toy(out); }),
            "output folder " + out.string() +
                " holds 2 entries estgraph did not write, so estgraph will not replace it (it never deletes files it "
                "did not write): linked (symbolic link), runs/run-0000/kf.csv (symbolic link); move them out of the "
                "folder or choose another folder with --out");
  EXPECT_EQ(tree(parent), before);
  EXPECT_EQ(read_file(parent / "victim.txt"), "precious");
}

TEST(ResultsFolderSafety, FilesAddedDuringTheCampaignStopTheSwapAndTheNewResultsAreKept) {
  const fs::path parent = scratch("added_meanwhile");
  const fs::path out = parent / "out";
  run_toy(out);
  fw::RunOptions o = options(out);
  o.on_run = [&](int run, const std::vector<estgraph::ChainResult>&) {
    if (run == 0) write(out / "late.txt", "written while the campaign ran");
  };
  const std::string staging = (parent / (".out.estgraph-tmp-" + std::to_string(::getpid()))).string();
  const std::string message =
      message_of<estgraph::ConfigError>([&] { fw::run_experiment(kGraphs / "toy_chain.yaml", o); });
  EXPECT_EQ(message, "output folder " + out.string() +
                         " holds 1 entry estgraph did not write, so estgraph will not replace it (it never deletes "
                         "files it did not write): late.txt; move them out of the folder or choose another folder "
                         "with --out; the new results are kept in " + staging);
  EXPECT_EQ(read_file(out / "late.txt"), "written while the campaign ran");
  EXPECT_TRUE(fs::exists(out / "runs" / "run-0001" / "kf.csv"));  // the previous results, untouched
  EXPECT_EQ(fw::results_marker_state(staging), "complete");
  EXPECT_TRUE(fs::exists(fs::path(staging) / "summary.json"));
  fs::remove_all(staging);
}

// ---- failed and interrupted campaigns --------------------------------------------------------

TEST(ResultsFolderSafety, AFailedRunKeepsThePreviousResultsAndSaysWhatFailedInErrorTxt) {
  const fs::path parent = scratch("failed_rerun");
  const fs::path out = parent / "out";
  run_toy(out);
  const auto before = tree(out);
  for (int attempt = 0; attempt < 2; ++attempt) {  // the second failure replaces the first .failed
    fw::RunOptions o = options(out);
    o.runs.reset();  // throwing.yaml: 6 runs, run 3 throws
    o.threads = 2;
    o.fail_fast = true;  // else the campaign records the failed run and takes the folder's place
    try {
      fw::run_experiment(kGraphs / "throwing.yaml", o);
      FAIL() << "no exception";
    } catch (const fw::RunError& e) {
      EXPECT_EQ(std::string(e.what()),
                "run 3, node 'kf' (filter.throwing 6.6.6): deliberate failure in run 3: covariance not positive "
                "definite at epoch 7 (" + out.string() + " left as it was; partial results and error.txt in " +
                    out.string() + ".failed)");
      EXPECT_EQ(e.run(), 3);
      EXPECT_EQ(e.node(), "kf");
    }
    EXPECT_EQ(tree(out), before);
    EXPECT_EQ(names_in(parent), (std::vector<std::string>{"out", "out.failed"}));
    const std::string error = read_file(parent / "out.failed" / "error.txt");
    EXPECT_EQ(error.substr(0, error.find("graph: ")), "status: failed\n");
    EXPECT_NE(error.find("\nrun: 3\nnode: kf\nmessage: run 3, node 'kf' (filter.throwing 6.6.6): deliberate failure in "
                         "run 3: covariance not positive definite at epoch 7\n"),
              std::string::npos)
        << error;
    EXPECT_NE(error.find("\nresults_folder: " + out.string() + " (left as it was)\n"), std::string::npos) << error;
    EXPECT_EQ(fw::results_marker_state(parent / "out.failed"), "failed");
    EXPECT_EQ(read_file(parent / "out.failed" / "graph.yaml"), read_file(kGraphs / "throwing.yaml"));
  }
  // A foreign .failed folder is not replaced either: the failed campaign stays in its
  // temporary folder, which the message names.
  write(parent / "out.failed" / "mine.txt", "mine");
  fw::RunOptions o = options(out);
  o.runs.reset();
  o.fail_fast = true;
  const std::string message = message_of<fw::RunError>([&] { fw::run_experiment(kGraphs / "throwing.yaml", o); });
  const std::string staging = (parent / (".out.estgraph-tmp-" + std::to_string(::getpid()))).string();
  EXPECT_NE(message.find("(" + out.string() + " left as it was; partial results and error.txt in " + staging + ")"),
            std::string::npos)
      << message;
  EXPECT_EQ(read_file(parent / "out.failed" / "mine.txt"), "mine");
  EXPECT_TRUE(fs::exists(fs::path(staging) / "error.txt"));
  EXPECT_EQ(tree(out), before);
  fs::remove_all(staging);
}

TEST(ResultsFolderSafety, AnInterruptedCampaignKeepsThePreviousResults) {
  const fs::path parent = scratch("interrupted");
  const fs::path out = parent / "out";
  run_toy(out);
  const auto before = tree(out);
  std::atomic<bool> cancel{false};
  fw::RunOptions o = options(out, 5);
  o.cancel = &cancel;
  o.on_run = [&](int run, const std::vector<estgraph::ChainResult>&) {
    if (run == 1) cancel = true;
  };
  const fw::ExperimentResult r = fw::run_experiment(kGraphs / "toy_chain.yaml", o);
  EXPECT_TRUE(r.cancelled);
  EXPECT_EQ(r.runs_completed, 1);
  EXPECT_EQ(r.output_directory, fs::path(out.string() + ".interrupted"));
  EXPECT_EQ(r.requested_directory, out);
  EXPECT_EQ(tree(out), before);
  const std::string error = read_file(r.output_directory / "error.txt");
  EXPECT_EQ(error.substr(0, error.find('\n')), "status: interrupted");
  EXPECT_NE(error.find("\nmessage: interrupted after 1 of 5 runs\nruns_completed: 1 of 5\n"), std::string::npos) << error;
  EXPECT_NE(read_file(r.output_directory / "summary.json").find("\"cancelled\": true"), std::string::npos);
  EXPECT_EQ(r.metrics.size(), 1u);  // only the runs that completed hold storage
}

/// The pid of a process that has exited and been reaped (no process has it, for now).
pid_t dead_pid() {
  const pid_t child = ::fork();
  if (child == 0) ::_exit(0);
  ::waitpid(child, nullptr, 0);
  return child;
}

TEST(ResultsFolderSafety, StagingFoldersOfKilledCampaignsAreRemovedAndNothingElse) {
  // A campaign killed with kill -9 leaves .out.estgraph-tmp-<pid> behind. The next campaign of
  // `out` removes the ones that are estgraph's (marker "running"), whose process is gone and
  // that hold no completed run (no runs.journal record: a run's files without one are a run in
  // flight; AKilledCampaignWithCompletedRunsIsNeverRemovedSilently has those).
  const fs::path parent = scratch("stale_staging");
  const fs::path out = parent / "out";
  const std::string dead = std::to_string(dead_pid());
  auto staging = [&](const std::string& name, const std::string& state) {
    const fs::path folder = parent / name;
    fs::create_directories(folder);
    if (!state.empty()) fw::write_results_marker(folder, state);
    write(folder / "runs" / "run-0000" / "metrics.json", "{}");  // written after the marker, as by a run
    return folder;
  };
  const fs::path stale = staging(".out.estgraph-tmp-" + dead, fw::kStagingMarkerState);
  const fs::path stale_second = staging(".out.estgraph-tmp-" + dead + "-1", fw::kStagingMarkerState);
  staging(".out.estgraph-tmp-1", fw::kStagingMarkerState);             // pid 1 is alive: maybe running now
  staging(".out.estgraph-tmp-" + dead + "-2", "");                      // no marker: not known to be estgraph's
  staging(".out.estgraph-tmp-" + dead + "-3", "failed");                // results a failed campaign kept there
  staging(".other.estgraph-tmp-" + dead, fw::kStagingMarkerState);      // another results folder's
  staging(".out.estgraph-tmp-" + dead + "x", fw::kStagingMarkerState);  // not a name estgraph gives
  write(parent / "notes.txt", "mine");
  fs::create_directory_symlink(stale_second, parent / (".out.estgraph-tmp-" + dead + "-4"));  // a link: not followed
  // What must be left: everything but the two stale folders (and, after, the new results).
  auto first_component = [](const std::string& relative) { return relative.substr(0, relative.find('/')); };
  auto without = [&](std::map<std::string, std::string> entries, const std::vector<std::string>& names) {
    for (auto it = entries.begin(); it != entries.end();)
      it = std::count(names.begin(), names.end(), first_component(it->first)) ? entries.erase(it) : std::next(it);
    return entries;
  };
  const auto expected = without(tree(parent), {stale.filename().string(), stale_second.filename().string()});

  fw::RunOptions o = options(out);
  o.quiet = false;
  testing::internal::CaptureStderr();
  run_toy_with(o);
  const std::string printed = testing::internal::GetCapturedStderr();
  for (const fs::path& removed : {stale, stale_second})
    EXPECT_NE(printed.find("removed stale staging folder " + removed.string() + " of a run (pid " + dead +
                           ") that did not finish\n"),
              std::string::npos)
        << printed;
  EXPECT_EQ(without(tree(parent), {"out"}), expected);
  EXPECT_EQ(fw::results_marker_state(out), "complete");
}

TEST(ResultsFolderSafety, AKilledCampaignWithCompletedRunsIsNeverRemovedSilently) {
  // Its completed runs are what --resume continues from: a new campaign of the same folder
  // refuses to start (naming it and both ways on), and removes it only when asked (--fresh).
  const fs::path parent = scratch("resumable_staging");
  const fs::path out = parent / "out";
  const std::string dead = std::to_string(dead_pid());
  const fs::path killed = parent / (".out.estgraph-tmp-" + dead);
  fs::create_directories(killed / "runs" / "run-0000");
  fw::write_results_marker(killed, fw::kStagingMarkerState);
  fw::JournalRecord done;
  done.job = 0;
  done.files = {{"metrics.json", 2, 0}};
  { fw::RunJournal journal(killed / fw::kRunJournalName, {done}); }
  write(killed / "runs" / "run-0000" / "metrics.json", "{}");
  const auto before = tree(parent);
  EXPECT_EQ(message_of<estgraph::ConfigError>([&] { fw::StagedResultsFolder folder(out); }),
            killed.string() + " holds a campaign of " + out.string() + " that did not finish (pid " + dead +
                " is gone) after 1 run completed; continue it with 'estgraph run --resume " + out.string() +
                "', or start over with --fresh (which deletes those runs)");
  EXPECT_EQ(tree(parent), before);
  const std::vector<fw::StaleStagingFolder> stale = fw::stale_staging_folders(out);
  ASSERT_EQ(stale.size(), 1u);
  EXPECT_EQ(stale[0].runs_complete, 1);
  fw::StagedResultsFolder fresh(out, fw::ResumableStaging::Remove);
  EXPECT_EQ(fresh.removed_stale_folders(),
            std::vector<std::string>{"removed stale staging folder " + killed.string() + " of a run (pid " + dead +
                                     ") that did not finish"});
  EXPECT_FALSE(fs::exists(killed));
}

TEST(ResultsFolderSafety, AStagingFolderIsMarkedFromItsCreationOn) {
  const fs::path parent = scratch("staging_marker");
  fw::StagedResultsFolder folder(parent / "out");
  EXPECT_EQ(fw::results_marker_state(folder.staging()), fw::kStagingMarkerState);
  EXPECT_TRUE(folder.removed_stale_folders().empty());
  // A live campaign's folder (this process's) is not taken for a stale one.
  fw::StagedResultsFolder second(parent / "out");
  EXPECT_TRUE(second.removed_stale_folders().empty());
  EXPECT_TRUE(fs::is_directory(folder.staging()));
}

// ---- a graph cannot make the host write outside its folder ----------------------------------

/// toy_chain.yaml with `replace` applied, written beside the test's folder (plugins by path).
fs::path graph_variant(const std::string& name, const std::string& from, const std::string& to) {
  std::string text = read_file(kGraphs / "toy_chain.yaml");
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  text.replace(at, from.size(), to);
  const fs::path file = scratch("graphs_" + name) / (name + ".yaml");
  write(file, text);
  return file;
}

TEST(ResultsFolderSafety, AGraphCannotNameAResultsFolderOutsideTheWorkingDirectory) {
  const fs::path dotdot = graph_variant("dotdot", "directory: results/toy_chain", "directory: ../../escaped");
  EXPECT_NE(message_of<fw::GraphError>([&] { fw::load_graph(dotdot, {}, {kGood}); })
                .find("dotdot.yaml:18:14: error: outputs.directory '../../escaped' has a '..' component: a graph may "
                      "only name a results folder below the working directory; write a relative path without '..' "
                      "(e.g. results/toy_chain)"),
            std::string::npos);
  const fs::path absolute = graph_variant("absolute", "directory: results/toy_chain", "directory: /tmp/escaped");
  EXPECT_NE(message_of<fw::GraphError>([&] { fw::load_graph(absolute, {}, {kGood}); })
                .find("absolute.yaml:18:14: error: outputs.directory '/tmp/escaped' is an absolute path: a graph may "
                      "only name a results folder below the working directory"),
            std::string::npos);
  // The default folder results/<name>: a name of ".." would be the working directory's parent
  // (refused by the graph's name rule before the results folder is formed).
  std::string text = read_file(kGraphs / "toy_chain.yaml");
  text.replace(text.find("name: toy_chain"), 15, "name: \"..\"");
  text = text.substr(0, text.find("outputs:"));
  const fs::path named = scratch("graphs_named") / "named.yaml";
  write(named, text);
  EXPECT_NE(message_of<fw::GraphError>([&] { fw::load_graph(named, {}, {kGood}); })
                .find("error: name '..' cannot name a results folder (results/<name>)"),
            std::string::npos);
  // Nothing was created for any of them.
  EXPECT_FALSE(fs::exists(kWork / "escaped"));
  EXPECT_FALSE(fs::exists("/tmp/escaped"));
}

TEST(ResultsFolderSafety, ASinkFileNameFromTheGraphCannotLeaveTheRunFolder) {
  const fs::path graph = graph_variant("prefix", "csv:   { plugin: sink.toy_csv }",
                                       "csv:   { plugin: sink.toy_csv, params: { prefix: \"../../escaped_\" } }");
  const fs::path parent = graph.parent_path();
  const auto before = tree(parent);
  const std::string message = message_of<fw::GraphError>([&] { fw::load_graph(graph, {}, {kGood}); });
  EXPECT_NE(message.find("prefix.yaml:9:52: error: node 'csv' (sink.toy_csv 2.0.0): parameter 'prefix': "
                         "'../../escaped_' cannot start a file name: it has a '..' component (a sink writes only "
                         "inside its results folder)\n1 error in "),
            std::string::npos)
      << message;
  EXPECT_EQ(tree(parent), before);
}

TEST(ResultsFolderSafety, OutputFileRefusesNamesAndLinksThatLeaveTheFolder) {
  const fs::path parent = scratch("output_file");
  const fs::path folder = parent / "run-0000";
  fs::create_directories(folder / "figures");
  write(parent / "victim.txt", "precious");
  fs::create_symlink(parent / "victim.txt", folder / "planted.csv");
  fs::create_directory_symlink(parent, folder / "up");
  estgraph::RunContext context;
  context.output_directory = folder;
  EXPECT_EQ(estgraph::output_file(context, "kf.csv"), folder / "kf.csv");
  EXPECT_EQ(estgraph::output_file(context, "figures/nees.png"), folder / "figures" / "nees.png");
  auto refusal = [&](const std::string& name) {
    return message_of<estgraph::ConfigError>([&] { estgraph::output_file(context, name); });
  };
  EXPECT_EQ(refusal("../victim.txt"),
            "output file name '../victim.txt' refused: it has a '..' component (a sink writes only inside its results "
            "folder)");
  EXPECT_EQ(refusal("figures/../../victim.txt"),
            "output file name 'figures/../../victim.txt' refused: it has a '..' component (a sink writes only inside "
            "its results folder)");
  EXPECT_EQ(refusal("/etc/passwd"),
            "output file name '/etc/passwd' refused: it is an absolute path (a sink writes only inside its results "
            "folder)");
  EXPECT_EQ(refusal(""), "output file name '' refused: the file name is empty");
  EXPECT_EQ(refusal("a//b.csv"), "output file name 'a//b.csv' refused: it has an empty path component ('//' or a trailing '/')");
  EXPECT_EQ(refusal("a\nb.csv"), "output file name 'a\nb.csv' refused: it contains a control character");
  EXPECT_EQ(refusal("planted.csv"), "output file " + (folder / "planted.csv").string() + " refused: " +
                                        (folder / "planted.csv").string() +
                                        " is a symbolic link; estgraph does not write through links in a results folder");
  EXPECT_EQ(refusal("up/victim.txt"), "output file " + (folder / "up" / "victim.txt").string() + " refused: " +
                                          (folder / "up").string() +
                                          " is a symbolic link; estgraph does not write through links in a results folder");
  EXPECT_EQ(refusal("figures"), "output file " + (folder / "figures").string() +
                                    " refused: it exists and is not a regular file");
  EXPECT_EQ(read_file(parent / "victim.txt"), "precious");
}

// ---- campaign size and memory -------------------------------------------------------------------

TEST(ResultsFolderSafety, TooManyRunsAreRefusedBeforeAnythingIsWritten) {
  const fs::path parent = scratch("too_many");
  EXPECT_EQ(message_of<estgraph::ConfigError>([&] { run_toy(parent / "out", fw::kMaxCampaignRuns + 1); }),
            "--runs 10000001: a campaign has at most 10000000 runs (runs x sweep values; each run's metrics are kept "
            "for the summary); ask for fewer runs");
  fw::RunOptions o = options(parent / "sweep", 4'000'000);
  EXPECT_EQ(message_of<estgraph::ConfigError>([&] { fw::run_experiment(kGraphs / "toy_sweep.yaml", o); }),
            "--runs 4000000 x 3 sweep values = 12000000 runs: a campaign has at most 10000000 runs (runs x sweep "
            "values; each run's metrics are kept for the summary); ask for fewer runs");
  EXPECT_TRUE(names_in(parent).empty());
}

TEST(ResultsFolderSafety, RunsOnAGraphThatSaysModeSingleAreRefused) {
  const fs::path parent = scratch("mode_single");
  EXPECT_EQ(message_of<estgraph::ConfigError>(
                [&] { fw::run_experiment(kGraphs / "single.yaml", options(parent / "out", 5)); }),
            "--runs 5: the graph sets experiment.mode: single (" + (kGraphs / "single.yaml").string() +
                ":11:9), which runs exactly once; set mode: monte_carlo in the graph to run a campaign of 5 runs");
  EXPECT_TRUE(names_in(parent).empty());
  // --runs 1 says what the graph says.
  EXPECT_EQ(fw::run_experiment(kGraphs / "single.yaml", options(parent / "out", 1)).runs_completed, 1);
}

TEST(ResultsFolderSafety, AHugeCampaignAllocatesLittleBeforeItsFirstRun) {
  // Storage grows with completed runs: asking for the maximum must not reserve per-run memory
  // (it was ~1 GB for 10^7 runs, plus every seed in resolved.yaml) before anything ran.
  const fs::path out = scratch("huge") / "out";
  const fw::ValidatedGraph graph = fw::load_graph(kGraphs / "toy_chain.yaml", {}, {kGood});
  std::atomic<bool> cancel{false};
  fw::RunOptions o = options(out, fw::kMaxCampaignRuns);
  o.cancel = &cancel;
  long long before_first_run = -1;
  o.on_run = [&](int, const std::vector<estgraph::ChainResult>&) {
    if (before_first_run < 0) before_first_run = allocation_counter::bytes.load();
    cancel = true;
  };
  allocation_counter::bytes = 0;
  allocation_counter::counting = true;
  const fw::ExperimentResult r = fw::run_validated_graph(graph, o);
  allocation_counter::counting = false;
  EXPECT_GT(before_first_run, 0);
  EXPECT_LT(before_first_run, 64LL << 20) << "bytes allocated before the first run completed";
  RecordProperty("bytes_allocated_before_the_first_run", std::to_string(before_first_run));
  EXPECT_LT(allocation_counter::bytes.load(), 128LL << 20) << "bytes allocated by the whole (cancelled) campaign";
  EXPECT_TRUE(r.cancelled);
  EXPECT_EQ(r.runs_requested, fw::kMaxCampaignRuns);
  EXPECT_LE(r.metrics.size(), 1u);
  const std::string resolved = read_file(r.output_directory / "resolved.yaml");
  EXPECT_NE(resolved.find("run_seeds_listed: \"the first 1000 of 10000000; run r's seed is Random::derive(seed, r)\""),
            std::string::npos);
  fs::remove_all(out.parent_path());
}

}  // namespace
