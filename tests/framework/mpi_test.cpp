// MPI campaigns (docs/campaigns.md, "MPI and clusters"): `mpirun -n 2 estgraph run` gives the
// results folder of the single-process run, keeps going past failed runs, refuses --isolate
// (its fork() beside the MPI library's threads), and a rank killed mid-campaign gives one clear
// error and leaves the results folder as it was.
// The launcher detection is tested in every build; the mpirun tests skip without MPI.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <thread>

#include "estgraph/framework/mpi_launch.hpp"
#include "estgraph/framework/run_outcome_codec.hpp"
#include "../support/test_files.hpp"

namespace fs = std::filesystem;
namespace fw = estgraph::framework;

namespace {

const fs::path kGraphs = ESTGRAPH_FRAMEWORK_GRAPHS;
const fs::path kPlugins = ESTGRAPH_TEST_PLUGIN_DIR;
const fs::path kWork = fs::path(ESTGRAPH_TEST_WORK_DIR) / "mpi";
const std::string kMpirun = ESTGRAPH_TEST_MPIEXEC;  // "" without MPI

std::string quote(const std::string& s) { return "'" + s + "'"; }

using CliResult = estgraph::testing::ShellResult;

CliResult shell(const std::string& command) { return estgraph::testing::run_shell(command + " 2>&1"); }

/// `estgraph run <arguments>` from the graphs folder, in `ranks` MPI processes (0: no mpirun).
std::string command(int ranks, const std::string& arguments) {
  std::string line = "cd " + quote(kGraphs.string()) + " && env -u ESTGRAPH_PLUGIN_PATH ";
  if (ranks > 0)
    line += "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 " + quote(kMpirun) + " -n " +
            std::to_string(ranks) + " --oversubscribe ";
  return line + quote(ESTGRAPH_EXECUTABLE) + " run " + arguments + " --plugin-path " + quote((kPlugins / "good").string());
}

fs::path fresh(const std::string& name) {
  estgraph::testing::remove_results_folders(kWork / name);
  fs::create_directories(kWork);
  return kWork / name;
}

using estgraph::testing::read_file;

/// Every file and folder under `root`, relative path -> content, with what depends on the wall
/// time or the thread count masked: the "wall_time_seconds" of each summary.json, the contents
/// of a timing.json, and, in the folder's marker, the sizes of those files.
std::map<std::string, std::string> tree(const fs::path& root) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(root)) {
    const std::string name = fs::relative(e.path(), root).string();
    if (e.is_directory()) {
      files[name] = "<folder>";
      continue;
    }
    std::string text = read_file(e.path());
    if (e.path().filename() == "summary.json")
      text = std::regex_replace(text, std::regex("\"wall_time_seconds\": [0-9.e+-]+"), "\"wall_time_seconds\": T");
    if (e.path().filename() == "timing.json") text = "<timing>";
    if (e.path().filename() == ".estgraph-results")
      text = std::regex_replace(text, std::regex("f [0-9]+ ((\\S+/)?(summary|timing)\\.json)"), "f N $1");
    files[name] = text;
  }
  return files;
}

#define EXPECT_OUTPUT(result, pattern) \
  EXPECT_TRUE(std::regex_search((result).output, std::regex(pattern))) << "pattern: " << (pattern) << "\noutput:\n" << (result).output

int count(const std::string& text, const std::string& what) {
  int n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

#define SKIP_WITHOUT_MPI() \
  if (!fw::built_with_mpi() || kMpirun.empty()) GTEST_SKIP() << "estgraph built without MPI, or no mpirun found"

// ---- the launcher's environment (every build) ---------------------------------------------

fw::MpiLaunch launch_with(const std::map<std::string, std::string>& variables) {
  return fw::detect_mpi_launch([&](const char* name) -> const char* {
    auto it = variables.find(name);
    return it == variables.end() ? nullptr : it->second.c_str();
  });
}

TEST(MpiLaunch, ReadsOpenMpiAndPmiVariables) {
  EXPECT_EQ(launch_with({}).processes, 1);
  const fw::MpiLaunch openmpi = launch_with({{"OMPI_COMM_WORLD_SIZE", "4"}, {"OMPI_COMM_WORLD_RANK", "2"}});
  EXPECT_EQ(openmpi.processes, 4);
  EXPECT_EQ(openmpi.rank, 2);
  EXPECT_EQ(openmpi.variable, "OMPI_COMM_WORLD_SIZE=4");
  const fw::MpiLaunch pmi = launch_with({{"PMI_SIZE", "3"}, {"PMI_RANK", "0"}});
  EXPECT_EQ(pmi.processes, 3);
  EXPECT_EQ(pmi.rank, 0);
  EXPECT_EQ(launch_with({{"PMI_SIZE", "2"}}).rank, -1);
  // A job of one process is not a distributed campaign; a malformed size counts as absent.
  EXPECT_EQ(launch_with({{"OMPI_COMM_WORLD_SIZE", "1"}}).processes, 1);
  for (const char* bad : {"", "4x", "-2", "0", "99999999999"})
    EXPECT_EQ(launch_with({{"OMPI_COMM_WORLD_SIZE", bad}}).processes, 1) << bad;
}

TEST(MpiLaunch, WithoutMpiTheRefusalNamesTheVariableAndTheRemedy) {
  const fw::MpiLaunch launch = launch_with({{"OMPI_COMM_WORLD_SIZE", "2"}, {"OMPI_COMM_WORLD_RANK", "0"}});
  EXPECT_EQ(fw::mpi_launch_without_mpi_message(launch),
            "this estgraph was started as one of 2 MPI processes (OMPI_COMM_WORLD_SIZE=2) but was built without MPI, "
            "so each process would run the whole campaign into the same results folder; rebuild with MPI (install "
            "libopenmpi-dev: scripts/install-dependencies.sh; cmake -DESTGRAPH_MPI=ON) or run one process with "
            "--threads N");
}

TEST(MpiLaunch, AnEstgraphWithoutMpiRefusesToRunAsSeveralProcesses) {
  if (fw::built_with_mpi()) GTEST_SKIP() << "built with MPI: the launcher's variables start an MPI campaign";
  // What mpirun puts in the environment of rank 0 and rank 1 of two processes.
  const fs::path out = fresh("without_mpi");
  for (const char* rank : {"0", "1"}) {
    const CliResult r = shell("export OMPI_COMM_WORLD_SIZE=2 OMPI_COMM_WORLD_RANK=" + std::string(rank) + "; " +
                              command(0, "toy_chain.yaml --out " + quote(out.string())));
    EXPECT_EQ(r.exit_code, 2) << r.output;
    if (std::string(rank) == "0")
      EXPECT_OUTPUT(r, "^error: this estgraph was started as one of 2 MPI processes \\(OMPI_COMM_WORLD_SIZE=2\\) but was "
                       "built without MPI, .*--threads N\n$");
    else
      EXPECT_EQ(r.output, "") << "only rank 0 prints";
    EXPECT_FALSE(fs::exists(out));
  }
}

// ---- what a rank sends rank 0 (run_outcome_codec.hpp) ---------------------------------------

TEST(RunOutcomeCodec, OutcomesArriveWithTheirExactBits) {
  fw::IsolatedRunOutcome completed, threw, died;
  completed.job = 7;
  completed.status = fw::IsolatedRunOutcome::Status::Completed;
  completed.metrics = {{"csv.rmse", 0.1 + 0.2}, {"csv.tiny", 4.9e-324}, {"csv.zero", -0.0}};
  completed.warnings = {{"kf", "covariance clipped"}, {"csv", "tab\there"}};
  completed.counters = {{"kf.iterations", 12.0}};
  threw.job = 8;
  threw.status = fw::IsolatedRunOutcome::Status::Threw;
  threw.error_run = 8;
  threw.error_node = "kf";
  threw.message = "run 8, node 'kf' (filter.x 1.0): not positive definite";
  died.job = 9;
  died.status = fw::IsolatedRunOutcome::Status::Died;
  died.last_node = 2;
  died.message = "killed by signal 11 (SIGSEGV)";
  const std::string stream = fw::encode_run_outcome(completed) + fw::encode_run_outcome(threw) + fw::encode_run_outcome(died);
  std::vector<fw::IsolatedRunOutcome> back;
  bool every_run_ended = false;
  ASSERT_TRUE(fw::decode_run_outcomes(stream, back, &every_run_ended));
  EXPECT_TRUE(every_run_ended);
  ASSERT_EQ(back.size(), 3u);
  EXPECT_EQ(back[0].job, 7);
  EXPECT_EQ(back[0].status, fw::IsolatedRunOutcome::Status::Completed);
  ASSERT_EQ(back[0].metrics.size(), 3u);
  for (const auto& [name, value] : completed.metrics)
    EXPECT_EQ(std::memcmp(&back[0].metrics.at(name), &value, sizeof value), 0) << name;
  EXPECT_EQ(back[0].warnings, completed.warnings);
  EXPECT_EQ(back[0].counters, completed.counters);
  EXPECT_EQ(back[1].status, fw::IsolatedRunOutcome::Status::Threw);
  EXPECT_EQ(back[1].error_run, 8);
  EXPECT_EQ(back[1].error_node, "kf");
  EXPECT_EQ(back[1].message, threw.message);
  EXPECT_EQ(back[2].status, fw::IsolatedRunOutcome::Status::Died);
  EXPECT_EQ(back[2].last_node, 2);
  EXPECT_EQ(back[2].message, died.message);
  // A run whose end never came (its sender died): decoded as Died, and said so.
  std::vector<fw::IsolatedRunOutcome> cut;
  ASSERT_TRUE(fw::decode_run_outcomes(fw::encode_run_outcome(completed) + fw::encode_run_started(10), cut, &every_run_ended));
  EXPECT_FALSE(every_run_ended);
  ASSERT_EQ(cut.size(), 2u);
  EXPECT_EQ(cut[1].status, fw::IsolatedRunOutcome::Status::Died);
  // A frame cut short, or an unknown tag: malformed.
  EXPECT_FALSE(fw::decode_run_outcomes(stream.substr(0, stream.size() - 3), cut));
  EXPECT_FALSE(fw::decode_run_outcomes(fw::encode_run_started(1) + "Z", cut));
}

// ---- mpirun -n 2 ----------------------------------------------------------------------------

void expect_identical_to_one_process(const std::string& name, const std::string& arguments, int expected_exit = 0) {
  const fs::path one = fresh(name + "_1"), two = fresh(name + "_2");
  const CliResult single = shell(command(0, arguments + " --threads 1 -q --out " + quote(one.string())));
  const CliResult mpi = shell(command(2, arguments + " --threads 1 --out " + quote(two.string())));
  ASSERT_EQ(single.exit_code, expected_exit) << single.output;
  ASSERT_EQ(mpi.exit_code, expected_exit) << mpi.output;
  EXPECT_EQ(count(mpi.output, "wrote "), 1) << "only rank 0 prints:\n" << mpi.output;
  EXPECT_OUTPUT(mpi, "wrote /\\S+" + name + "_2: [0-9]+ runs in [0-9.]+ s on 2 MPI ranks\n");
  const auto a = tree(one), b = tree(two);
  EXPECT_GT(a.size(), 50u);
  EXPECT_EQ(a.size(), b.size());
  for (const auto& [file, content] : a) {
    auto it = b.find(file);
    ASSERT_NE(it, b.end()) << file << " missing from the MPI campaign";
    EXPECT_TRUE(content == it->second) << file << " differs between one process and 2 MPI ranks";
  }
}

TEST(Mpi, TwoRanksWriteTheResultsFolderOfOneProcessWithASweep) {
  SKIP_WITHOUT_MPI();
  // 3 sweep values x 17 runs = 51 runs.
  expect_identical_to_one_process("sweep", "toy_sweep.yaml --runs 17");
}

TEST(Mpi, TwoRanksWriteTheResultsFolderOfOneProcessWithALearner) {
  SKIP_WITHOUT_MPI();
  expect_identical_to_one_process("learner", "toy_learner.yaml --runs 24");
}

TEST(Mpi, FailedRunsAreRecordedAndTheOthersGoOn) {
  SKIP_WITHOUT_MPI();
  // Run 3 throws (throwing.yaml); 50 runs, so that other ranks run some of them.
  expect_identical_to_one_process("keep_going", "throwing.yaml --runs 50", 3);
  EXPECT_EQ(read_file(kWork / "keep_going_2" / "failed_runs.csv").find("run,seed,node,plugin,message\n3,"), 0u);
  const CliResult quiet = shell(command(2, "throwing.yaml --runs 50 -q --out " + quote(fresh("keep_going_q").string())));
  EXPECT_EQ(quiet.exit_code, 3);
  EXPECT_EQ(count(quiet.output, "1 of 50 runs failed: run 3, node 'kf' (filter.throwing 6.6.6): deliberate failure in run 3"), 1)
      << quiet.output;
  // --fail-fast: the campaign stops, the results folder stays as it was.
  const fs::path fast = fresh("fail_fast");
  const CliResult stopped = shell(command(2, "throwing.yaml --runs 50 --fail-fast --out " + quote(fast.string())));
  EXPECT_EQ(stopped.exit_code, 1) << stopped.output;
  EXPECT_OUTPUT(stopped, "\nerror: run 3, node 'kf' \\(filter\\.throwing 6\\.6\\.6\\): deliberate failure in run 3: covariance "
                         "not positive definite at epoch 7 \\(/\\S+/fail_fast left as it was; partial results and "
                         "error\\.txt in /\\S+/fail_fast\\.failed\\)\n|^error: run 3, ");
  EXPECT_FALSE(fs::exists(fast));
  EXPECT_TRUE(fs::exists(kWork / "fail_fast.failed" / "error.txt"));
}

TEST(Mpi, IsolateIsRefusedOnceAndNothingIsWritten) {
  SKIP_WITHOUT_MPI();
  // --isolate forks its workers, and every MPI process has threads beside which a fork() is not
  // safe (isolated_run.hpp): refused before MPI starts, by rank 0 alone.
  const fs::path out = fresh("isolate_refused");
  const CliResult r = shell(command(2, "faulty_campaign.yaml --isolate --out " + quote(out.string())));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_EQ(count(r.output, "error: "), 1) << r.output;
  EXPECT_NE(r.output.find("error: " + fw::mpi_isolate_message() + "\n"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out));
}

TEST(Mpi, AResultsFolderThatIsNotEstgraphsIsRefusedOnceAndTheOtherRanksStop) {
  SKIP_WITHOUT_MPI();
  const fs::path out = fresh("foreign");
  fs::create_directories(out);
  std::ofstream(out / "notes.txt") << "mine";
  const CliResult r = shell(command(2, "toy_chain.yaml --out " + quote(out.string())));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_EQ(count(r.output, "error: output folder " + out.string() + " is not empty and holds no previous estgraph results"), 1)
      << r.output;
  EXPECT_EQ(count(r.output, "error: "), 1) << r.output;
  EXPECT_EQ(read_file(out / "notes.txt"), "mine");
  EXPECT_EQ(std::distance(fs::directory_iterator(out), fs::directory_iterator()), 1);
}

TEST(Mpi, AResumeErrorIsPrintedOnceByRankZeroAndTheOtherRanksStop) {
  SKIP_WITHOUT_MPI();
  const fs::path missing = fresh("never_ran");
  const CliResult r = shell(command(2, "--resume " + quote(missing.string())));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_EQ(count(r.output, "error: "), 1) << r.output;
  EXPECT_NE(r.output.find("error: --resume " + missing.string() + ": no such folder"), std::string::npos) << r.output;
}

TEST(Mpi, AGraphErrorIsPrintedOnceByRankZero) {
  SKIP_WITHOUT_MPI();
  const CliResult r = shell(command(2, "unknown_plugin.yaml --out " + quote(fresh("unknown").string())));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_EQ(count(r.output, "unknown_plugin.yaml:"), 1) << r.output;
}

TEST(Mpi, ARankThatResolvesTheGraphDifferentlyIsNamedAndNothingRuns) {
  SKIP_WITHOUT_MPI();
  // Each rank gets its own --set, as if another host had another plugin or graph file.
  const fs::path out = fresh("differing");
  std::string line = command(2, "toy_chain.yaml --out " + quote(out.string()) + " --set model.q=1\\$OMPI_COMM_WORLD_RANK");
  const std::size_t at = line.find(quote(ESTGRAPH_EXECUTABLE));
  line = line.substr(0, at) + "sh -c \"" + line.substr(at) + "\"";
  const CliResult r = shell(line);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_EQ(count(r.output, "error: "), 1) << r.output;
  EXPECT_OUTPUT(r, "error: MPI rank 1 resolved the graph differently from rank 0 \\(resolved\\.yaml line [0-9]+: "
                   "'  - \"model\\.q=11\"' on rank 1, '  - \"model\\.q=10\"' on rank 0\\): every rank must read the same "
                   "graph and load the same plugins \\(the same installation on every host\\) \\(/\\S+/differing left as "
                   "it was; partial results and error\\.txt in /\\S+/differing\\.failed\\)\n");
  EXPECT_FALSE(fs::exists(out));
  EXPECT_FALSE(fs::exists(kWork / "differing.failed" / "runs"));
}

/// The pid of the estgraph process of MPI rank `rank` whose environment holds `tag`.
long rank_pid(int rank, const std::string& tag) {
  for (const auto& e : fs::directory_iterator("/proc")) {
    const std::string name = e.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos || read_file(e.path() / "comm") != "estgraph\n") continue;
    const std::string environment = '\0' + read_file(e.path() / "environ");
    if (environment.find('\0' + tag + '\0') != std::string::npos &&
        environment.find(std::string(1, '\0') + "OMPI_COMM_WORLD_RANK=" + std::to_string(rank) + '\0') != std::string::npos)
      return std::stol(name);
  }
  return 0;
}

TEST(Mpi, AKilledRankEndsTheCampaignWithAClearErrorAndLeavesAResumableFolder) {
  SKIP_WITHOUT_MPI();
  const fs::path out = fresh("killed");
  for (const auto& e : fs::directory_iterator(kWork))  // an earlier run's
    if (e.path().filename().string().rfind(".killed.estgraph-tmp-", 0) == 0) fs::remove_all(e.path());
  // A previous campaign's results, which must survive.
  const CliResult first = shell(command(0, "toy_chain.yaml --runs 2 -q --out " + quote(out.string())));
  ASSERT_EQ(first.exit_code, 0) << first.output;
  const auto before = tree(out);
  // Long enough to be caught mid-way: 400 learner runs of 2000 epochs (about 10 s on one core).
  const std::string log = (kWork / "killed.log").string();
  const std::string tag = "ESTGRAPH_KILLED_RANK_TEST=" + std::to_string(::getpid());
  const std::string line = "export " + tag + "; " +
                           command(2, "toy_learner.yaml --runs 400 --set data.epochs=2000 --threads 1 --out " +
                                          quote(out.string())) +
                           " > " + quote(log) + " 2>&1";
  const pid_t shell_pid = ::fork();
  ASSERT_GE(shell_pid, 0);
  if (shell_pid == 0) {
    ::execl("/bin/sh", "sh", "-c", line.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  long victim = 0;
  fs::path staging;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (victim == 0 && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    for (const auto& e : fs::directory_iterator(kWork))
      if (e.path().filename().string().rfind(".killed.estgraph-tmp-", 0) == 0) staging = e.path();
    int runs_done = 0;
    std::error_code ec;
    if (!staging.empty())
      for (const auto& r : fs::directory_iterator(staging / "runs", ec)) runs_done += fs::exists(r.path() / "metrics.json");
    if (runs_done >= 6) victim = rank_pid(1, tag);
  }
  ASSERT_GT(victim, 0) << "rank 1 not found; log:\n" << read_file(log);
  ASSERT_EQ(::kill(static_cast<pid_t>(victim), SIGKILL), 0);
  int status = 0;
  ASSERT_EQ(::waitpid(shell_pid, &status, 0), shell_pid);
  const CliResult r{WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status), read_file(log)};
  EXPECT_NE(r.exit_code, 0) << r.output;
  EXPECT_EQ(count(r.output, "error: "), 1) << r.output;
  EXPECT_OUTPUT(r, "\nerror: MPI rank 1 \\(pid " + std::to_string(victim) +
                       "\\) died during the campaign, and the MPI launcher is ending the job; runs lost \\(in flight\\): "
                       "rank 1: run [0-9]+(-[0-9]+)?(, run [0-9]+(-[0-9]+)?)*(; rank 0: run [0-9]+)?; [0-9]+ of 400 runs "
                       "completed; partial results in " +
                       staging.string() + " \\(" + out.string() + " left as it was\\)\n");
  EXPECT_EQ(tree(out), before) << "the results folder must stay as it was";
  EXPECT_FALSE(fs::exists(kWork / "killed.failed"));
  ASSERT_TRUE(fs::exists(staging)) << "the partial results stay in the staging folder";
  EXPECT_NE(read_file(staging / ".estgraph-results").find("state running"), std::string::npos);
  EXPECT_TRUE(fs::exists(staging / "runs" / "run-0000" / "metrics.json"));

  // The folder is resumable, here by a new MPI job (rank 0 journaled every rank's completed
  // runs; one process resumes it as well), to the results of an uninterrupted campaign, once
  // rank 0 (the pid in its name) is gone: mpirun may return before its last process has ended.
  const std::string staging_name = staging.filename().string();
  const pid_t rank0 = static_cast<pid_t>(std::stol(staging_name.substr(staging_name.rfind('-') + 1)));
  for (int i = 0; i < 200 && ::kill(rank0, 0) == 0; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  const CliResult resumed = shell(command(2, "--resume " + quote(out.string()) + " --threads 1"));
  ASSERT_EQ(resumed.exit_code, 0) << resumed.output;
  EXPECT_OUTPUT(resumed, "\nwrote \\S+: 400 runs \\([0-9]+ resumed\\) in [0-9.]+ s on 2 MPI ranks");
  const fs::path reference = fresh("killed_reference");
  const CliResult whole = shell(command(0, "toy_learner.yaml --runs 400 --set data.epochs=2000 --threads 2 -q --out " +
                                               quote(reference.string())));
  ASSERT_EQ(whole.exit_code, 0) << whole.output;
  EXPECT_EQ(tree(out), tree(reference));
  EXPECT_FALSE(fs::exists(staging));
}

}  // namespace
