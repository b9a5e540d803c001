// Resuming killed campaigns (issue 13, docs/campaigns.md): the real `estgraph` executable is
// killed with SIGKILL at random moments, several times, each `--resume` killed in turn, then
// resumed to the end. The completed folder must be byte-identical to an uninterrupted
// campaign's (every file but timing.json), and each resume may recompute at most the runs that
// were in flight when the process died. Bad inputs to --resume each give one clear error.
#include <gtest/gtest.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <regex>
#include <set>
#include <sstream>
#include <thread>

#include "estgraph/error.hpp"
#include "estgraph/framework/experiment_runner.hpp"
#include "estgraph/framework/run_journal.hpp"
#include "estgraph/framework/yaml_difference.hpp"
#include "../support/test_files.hpp"

namespace fw = estgraph::framework;
namespace fs = std::filesystem;

namespace {

const fs::path kGraphs = ESTGRAPH_FRAMEWORK_GRAPHS;
const fs::path kGood = fs::path(ESTGRAPH_TEST_PLUGIN_DIR) / "good";
const fs::path kWork = fs::path(ESTGRAPH_TEST_WORK_DIR) / "resume";

using estgraph::testing::read_file;

void write(const fs::path& p, const std::string& text) { std::ofstream(p, std::ios::binary) << text; }

/// A fresh folder for one test's results folders.
fs::path scratch(const std::string& name) {
  const fs::path folder = kWork / name;
  fs::remove_all(folder);
  fs::create_directories(folder);
  return folder;
}

/// Every file and folder under `root`, relative path -> contents ("<folder>" for a folder).
std::map<std::string, std::string> tree(const fs::path& root) {
  std::map<std::string, std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(root)) {
    const std::string name = e.path().lexically_relative(root).generic_string();
    out[name] = e.is_directory() ? std::string("<folder>") : read_file(e.path());
  }
  return out;
}

/// The recursive byte comparison: equal trees but for timing.json (docs/campaigns.md) and the
/// files in `also_differ`.
void expect_identical_results(const fs::path& resumed, const fs::path& reference,
                              const std::set<std::string>& also_differ = {}) {
  auto a = tree(resumed), b = tree(reference);
  for (const std::string& name : also_differ) {
    ASSERT_EQ(a.erase(name), 1u) << name;
    ASSERT_EQ(b.erase(name), 1u) << name;
  }
  ASSERT_EQ(a.erase("timing.json"), 1u);
  ASSERT_EQ(b.erase("timing.json"), 1u);
  ASSERT_EQ(a.size(), b.size());
  for (const auto& [name, content] : b) {
    const auto it = a.find(name);
    ASSERT_NE(it, a.end()) << name << " is missing in " << resumed;
    EXPECT_TRUE(it->second == content) << name << " differs from the uninterrupted campaign's";
  }
}

struct Exit {
  int code = -1;  // exit status, or 128 + signal
  std::string output;
};

/// Starts estgraph (in the graphs folder, ESTGRAPH_PLUGIN_PATH unset) with stdout and stderr
/// going to `log`.
pid_t spawn(const std::vector<std::string>& arguments, const fs::path& log) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ::dup2(fd, 1);
    ::dup2(fd, 2);
    if (::chdir(kGraphs.c_str()) != 0) ::_exit(126);
    ::unsetenv("ESTGRAPH_PLUGIN_PATH");
    std::vector<char*> argv{const_cast<char*>(ESTGRAPH_EXECUTABLE)};
    for (const std::string& a : arguments) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    ::execv(ESTGRAPH_EXECUTABLE, argv.data());
    ::_exit(127);
  }
  return pid;
}

int wait_for(pid_t pid) {
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

Exit estgraph(const std::vector<std::string>& arguments, const fs::path& log) {
  Exit e;
  e.code = wait_for(spawn(arguments, log));
  e.output = read_file(log);
  return e;
}

#define EXPECT_OUTPUT(result, pattern) \
  EXPECT_TRUE(std::regex_search((result).output, std::regex(pattern))) << "pattern: " << (pattern) << "\noutput:\n" << (result).output

/// Journal lines that are whole (a torn last line has no end of line), without the header.
int journaled(const fs::path& staging) {
  const std::string text = read_file(staging / fw::kRunJournalName);
  return std::max(0, static_cast<int>(std::count(text.begin(), text.end(), '\n')) - 1);
}

/// Runs whose files were all written: metrics.json is the last a run writes (by rename), and
/// error.txt the last of a failed run.
int finished_run_folders(const fs::path& staging) {
  int count = 0;
  for (const auto& e : fs::recursive_directory_iterator(staging))
    if ((e.path().filename() == "metrics.json" || e.path().filename() == "error.txt") &&
        e.path().parent_path().filename().string().rfind("run-", 0) == 0)
      ++count;
  return count;
}

fs::path staging_of(const fs::path& out, pid_t pid) {
  return out.parent_path() / ("." + out.filename().string() + ".estgraph-tmp-" + std::to_string(pid));
}

struct Killed {
  fs::path staging;
  int journaled = 0;  ///< runs recorded when it died
  int finished = 0;   ///< runs whose files were complete when it died
  std::string output;
};

/// Starts `arguments`, waits until the journal of its staging folder records `at_least` runs,
/// then after a random 0-2 ms kills it with SIGKILL.
Killed kill_at(const std::vector<std::string>& arguments, const fs::path& out, int at_least, std::mt19937& random,
               const fs::path& log) {
  const pid_t pid = spawn(arguments, log);
  const fs::path staging = staging_of(out, pid);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (journaled(staging) < at_least) {
    int status = 0;
    if (::waitpid(pid, &status, WNOHANG) == pid) {
      ADD_FAILURE() << "the campaign ended before it could be killed:\n" << read_file(log);
      return {};
    }
    if (std::chrono::steady_clock::now() > deadline) {
      ::kill(pid, SIGKILL);
      ADD_FAILURE() << "the campaign did not reach " << at_least << " runs within 60 s";
    }
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
  std::this_thread::sleep_for(std::chrono::microseconds(std::uniform_int_distribution<int>(0, 2000)(random)));
  ::kill(pid, SIGKILL);
  EXPECT_EQ(wait_for(pid), 128 + SIGKILL);
  // --isolate: the workers die with the host (PR_SET_PDEATHSIG); give them the moment it takes.
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  Killed k;
  k.staging = staging;
  k.journaled = journaled(staging);
  k.finished = finished_run_folders(staging);
  k.output = read_file(log);
  return k;
}

/// "resumed DIR: N of T runs done..., M to run" -> (N, M).
std::pair<int, int> resumed_counts(const std::string& output) {
  std::smatch m;
  if (!std::regex_search(output, m, std::regex("resumed \\S+: (\\d+) of (\\d+) runs done[^,]*, (\\d+) to run")))
    return {-1, -1};
  return {std::stoi(m[1]), std::stoi(m[3])};
}

/// The kill -9 scenario: an uninterrupted reference; then the campaign killed, each of
/// `kills - 1` resumes killed too, a final resume to the end; identical results; each resume
/// recomputes at most the runs in flight.
void kill_and_resume(const std::string& name, const std::vector<std::string>& campaign, int total, int threads,
                     int kills, int expected_exit, unsigned seed) {
  const fs::path folder = scratch(name);
  const fs::path reference = folder / "reference", out = folder / "out";
  std::vector<std::string> plugins{"--plugin-path", kGood.string()};
  auto with = [&](std::vector<std::string> a, const std::vector<std::string>& more) {
    a.insert(a.end(), more.begin(), more.end());
    return a;
  };
  const Exit ref = estgraph(with(with(campaign, plugins), {"--out", reference.string(), "-q"}), folder / "reference.log");
  ASSERT_EQ(ref.code, expected_exit) << ref.output;

  std::mt19937 random(seed);
  const bool isolate = std::find(campaign.begin(), campaign.end(), "--isolate") != campaign.end();
  std::vector<std::string> command = with(with(campaign, plugins), {"--out", out.string()});
  Killed before;  // what the previous process left when it was killed
  for (int k = 0; k <= kills; ++k) {
    Exit exit;
    if (k < kills) {
      // Somewhere in the first 60 % of what is left, so that the kill lands before the end.
      const int at_least = before.journaled + 1 + std::uniform_int_distribution<int>(0, (total - before.journaled) * 6 / 10)(random);
      Killed killed = kill_at(command, out, at_least, random, folder / ("kill" + std::to_string(k) + ".log"));
      ASSERT_FALSE(killed.staging.empty());
      EXPECT_GE(killed.journaled, at_least);
      EXPECT_GE(killed.finished, killed.journaled - threads);  // the files come before the record
      exit.output = killed.output;
      if (k > 0) {
        const auto [resumed, to_run] = resumed_counts(exit.output);
        // Only what was in flight is computed again: at most one run per thread whose files
        // were written but which was not yet recorded.
        EXPECT_GE(resumed, before.journaled) << exit.output;
        EXPECT_LE(to_run, total - before.finished + threads) << exit.output;
        EXPECT_EQ(resumed + to_run, total) << exit.output;
      }
      before = killed;
    } else {
      exit = estgraph(command, folder / "final.log");
      ASSERT_EQ(exit.code, expected_exit) << exit.output;
      const auto [resumed, to_run] = resumed_counts(exit.output);
      EXPECT_GE(resumed, before.journaled) << exit.output;
      EXPECT_LE(to_run, total - before.finished + threads) << exit.output;
      EXPECT_EQ(resumed + to_run, total) << exit.output;
      const std::string timing = read_file(out / "timing.json");
      EXPECT_TRUE(std::regex_search(timing, std::regex("\"runs_resumed\": +" + std::to_string(resumed) + ",")))
          << timing;
    }
    command = with({"run", "--resume", out.string(), "--threads", std::to_string(k % 2 ? threads : 1)}, plugins);
    if (isolate) command.push_back("--isolate");
  }
  expect_identical_results(out, reference);
  for (const auto& e : fs::directory_iterator(folder))  // no staging folder is left behind
    EXPECT_EQ(e.path().filename().string().find(".estgraph-tmp-"), std::string::npos) << e.path();
}

TEST(Resume, KilledThreeTimesAtRandomThenResumedIsByteIdentical) {
  // toy_chain: linear-Gaussian random walk, Kalman filter, CSV sink; 200 runs on 2 threads
  // (the resumes alternate 2 and 1 threads).
  kill_and_resume("chain", {"run", "toy_chain.yaml", "--runs", "200", "--threads", "2", "--set", "data.epochs=1500"},
                  200, 2, 3, 0, 20261224u);
}

TEST(Resume, IsolatedCampaignWithFailedRunsKilledAndResumedIsByteIdentical) {
  // faulty_campaign: runs 17 and 123 throw, run 60 segfaults; with --isolate 197 complete. The
  // failed runs are outcomes: recorded, not run again on resume, listed as in the original.
  kill_and_resume("faulty", {"run", "faulty_campaign.yaml", "--isolate", "--threads", "2", "--set", "data.epochs=1500"},
                  200, 2, 3, 3, 77u);
}

TEST(Resume, SweepKilledAndResumedIsByteIdentical) {
  kill_and_resume("sweep", {"run", "toy_sweep.yaml", "--runs", "40", "--threads", "2", "--set", "data.epochs=2000"},
                  120, 2, 2, 0, 5u);
}

TEST(Resume, LearnerCampaignKilledAndResumedIsByteIdentical) {
  kill_and_resume("learner", {"run", "toy_learner.yaml", "--runs", "60", "--threads", "2"}, 60, 2, 2, 0, 11u);
}

// ---- bad inputs and edge cases (deterministic: the campaign kills itself at a given run) -----

/// A campaign of `graph` killed with SIGKILL right after run `kill_run` wrote its files (from
/// RunOptions::on_run, i.e. before the run is recorded: it is in flight). One thread, so runs
/// 0 .. kill_run - 1 are recorded. Returns the staging folder.
fs::path killed_campaign(const fs::path& graph, const fs::path& out, int runs, int kill_run,
                         const std::vector<std::string>& sets = {}) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    fw::RunOptions o;
    o.output_directory = out;
    o.runs = runs;
    o.threads = 1;
    o.quiet = true;
    o.on_run = [kill_run](int run, const std::vector<estgraph::ChainResult>&) {
      if (run == kill_run) ::raise(SIGKILL);
    };
    try {
      fw::run_validated_graph(fw::load_graph(graph, sets, {kGood}), o);
    } catch (...) {
    }
    ::_exit(0);
  }
  EXPECT_EQ(wait_for(pid), 128 + SIGKILL);
  return staging_of(out, pid);
}

std::vector<std::string> resume(const fs::path& out, std::vector<std::string> more = {}) {
  std::vector<std::string> a{"run", "--resume", out.string(), "--plugin-path", kGood.string()};
  a.insert(a.end(), more.begin(), more.end());
  return a;
}

Exit reference_campaign(const fs::path& folder, const std::string& graph, int runs) {
  return estgraph({"run", graph, "--runs", std::to_string(runs), "--plugin-path", kGood.string(), "--out",
                   (folder / "reference").string(), "-q"},
                  folder / "reference.log");
}

TEST(Resume, InFlightRunIsRecomputedAndTheOthersAreNot) {
  const fs::path folder = scratch("in_flight");
  ASSERT_EQ(reference_campaign(folder, "toy_chain.yaml", 12).code, 0);
  const fs::path staging = killed_campaign(kGraphs / "toy_chain.yaml", folder / "out", 12, 5);
  EXPECT_EQ(journaled(staging), 5);
  EXPECT_TRUE(fs::exists(staging / "runs" / "run-0005" / "metrics.json"));  // written, not recorded
  const Exit r = estgraph(resume(folder / "out"), folder / "resume.log");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_OUTPUT(r, "resumed /\\S+/in_flight/out: 5 of 12 runs done, 7 to run\n");
  EXPECT_FALSE(fs::exists(staging));
  expect_identical_results(folder / "out", folder / "reference");
}

TEST(Resume, ATruncatedRunFileIsDetectedAndThatRunRecomputed) {
  const fs::path folder = scratch("truncated");
  ASSERT_EQ(reference_campaign(folder, "toy_chain.yaml", 12).code, 0);
  const fs::path staging = killed_campaign(kGraphs / "toy_chain.yaml", folder / "out", 12, 8);
  const fs::path file = staging / "runs" / "run-0003" / "kf.csv";
  const std::string text = read_file(file);
  ASSERT_GT(text.size(), 100u);
  fs::resize_file(file, 40);  // half-written, as after a power loss
  const Exit r = estgraph(resume(folder / "out"), folder / "resume.log");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_OUTPUT(r, "note: run 3, /\\S+/runs/run-0003: kf\\.csv has 40 bytes, the journal recorded " +
                       std::to_string(text.size()) + "; the run runs again\n");
  EXPECT_OUTPUT(r, "resumed /\\S+: 7 of 12 runs done, 5 to run\n");
  expect_identical_results(folder / "out", folder / "reference");
}

TEST(Resume, ATornJournalLineCountsAsNotDone) {
  const fs::path folder = scratch("torn");
  ASSERT_EQ(reference_campaign(folder, "toy_chain.yaml", 12).code, 0);
  const fs::path staging = killed_campaign(kGraphs / "toy_chain.yaml", folder / "out", 12, 6);
  // What a write cut short by SIGKILL leaves: the start of run 6's line, no end of line.
  std::ofstream(staging / fw::kRunJournalName, std::ios::app) << "R\t6\t2\tkf.csv\t25";
  const Exit r = estgraph(resume(folder / "out"), folder / "resume.log");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_OUTPUT(r, "note: /\\S+/runs\\.journal line 8 is torn \\(no end of line\\)");
  EXPECT_OUTPUT(r, "resumed /\\S+: 6 of 12 runs done, 6 to run\n");
  expect_identical_results(folder / "out", folder / "reference");
  // A line whose bytes changed fails its checksum: the runs from it on run again.
  const fs::path staging2 = killed_campaign(kGraphs / "toy_chain.yaml", folder / "out2", 12, 6);
  std::string text = read_file(staging2 / fw::kRunJournalName);
  const std::size_t third = text.find("\nR\t2\t");
  ASSERT_NE(third, std::string::npos);
  text[third + 20] ^= 1;
  write(staging2 / fw::kRunJournalName, text);
  const Exit r2 = estgraph(resume(folder / "out2"), folder / "resume2.log");
  ASSERT_EQ(r2.code, 0) << r2.output;
  EXPECT_OUTPUT(r2, "line 4 fails its checksum");
  EXPECT_OUTPUT(r2, "resumed /\\S+: 2 of 12 runs done, 10 to run\n");
  expect_identical_results(folder / "out2", folder / "reference");
}

// ---- journals of other hashes (run_journal.hpp: the line's hash tag) ------------------------

/// `payload` as a journal line: TAB, '#', its FNV-1a 64 checksum in 16 hex digits, end of line.
std::string journal_line_of(const std::string& payload) {
  char checksum[17];
  std::snprintf(checksum, sizeof checksum, "%016" PRIx64, fw::fnv1a_64(payload.data(), payload.size()));
  return payload + "\t#" + checksum + "\n";
}

std::vector<std::string> split(const std::string& text, char separator) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  for (std::size_t end; (end = text.find(separator, start)) != std::string::npos; start = end + 1)
    parts.push_back(text.substr(start, end - start));
  parts.push_back(text.substr(start));
  return parts;
}

/// The journal's lines after the header, each with its end of line.
std::vector<std::string> journal_lines(const fs::path& journal) {
  std::vector<std::string> lines = split(read_file(journal), '\n');
  EXPECT_EQ(lines.front(), "estgraph-journal 1");
  EXPECT_EQ(lines.back(), "");  // the text ends with an end of line
  lines.erase(lines.begin());
  lines.pop_back();
  for (std::string& line : lines) line += '\n';
  return lines;
}

/// A line's payload: up to the TAB before '#'.
std::string payload_of(const std::string& line) { return line.substr(0, line.rfind("\t#")); }

/// `line` of `staging`'s journal as the estgraph before XXH3 wrote it: no hash tag after the job,
/// and each file's hash FNV-1a 64 (computed here from the definition) of the file as it is now.
std::string as_fnv1a_line(const std::string& line, const fs::path& staging) {
  std::vector<std::string> fields = split(payload_of(line), '\t');
  EXPECT_EQ(fields.at(2), "xxh3") << line;
  fields.erase(fields.begin() + 2);
  char run[16];
  std::snprintf(run, sizeof run, "run-%04d", std::stoi(fields.at(1)));
  const int files = std::stoi(fields.at(2));
  for (int i = 0; i < files; ++i) {
    std::uint64_t h = 14695981039346656037ull;
    for (unsigned char c : read_file(staging / "runs" / run / fields.at(3 + 3 * i))) h = (h ^ c) * 1099511628211ull;
    char hex[17];
    std::snprintf(hex, sizeof hex, "%016" PRIx64, h);
    fields.at(5 + 3 * i) = hex;
  }
  std::string payload = fields.front();
  for (std::size_t i = 1; i < fields.size(); ++i) payload += "\t" + fields[i];
  return journal_line_of(payload);
}

void write_journal(const fs::path& staging, const std::vector<std::string>& lines) {
  std::string text = "estgraph-journal 1\n";
  for (const std::string& line : lines) text += line;
  write(staging / fw::kRunJournalName, text);
}

/// In scratch folder `name`: the uninterrupted 12-run toy_chain campaign (`reference`) and the
/// same campaign killed in run 6, so that runs 0-5 are journaled: its staging folder and lines.
struct KilledInRunSix {
  fs::path folder, staging;
  std::vector<std::string> lines;
};
KilledInRunSix reference_and_killed_in_run_six(const std::string& name) {
  KilledInRunSix k;
  k.folder = scratch(name);
  EXPECT_EQ(reference_campaign(k.folder, "toy_chain.yaml", 12).code, 0);
  k.staging = killed_campaign(kGraphs / "toy_chain.yaml", k.folder / "out", 12, 6);
  k.lines = journal_lines(k.staging / fw::kRunJournalName);
  return k;
}

TEST(Resume, AJournalOfTheFnv1aEstgraphResumesItsCompleteRunsAndRecomputesAChangedOne) {
  const auto [folder, staging, lines] = reference_and_killed_in_run_six("fnv1a_journal");
  ASSERT_EQ(lines.size(), 6u);
  std::vector<std::string> old_lines;
  for (const std::string& line : lines) old_lines.push_back(as_fnv1a_line(line, staging));
  ASSERT_EQ(old_lines[2].rfind("R\t2\t3\tdata.csv\t", 0), 0u) << old_lines[2];  // the untagged form
  write_journal(staging, old_lines);
  // Run 2's estimates change after its line was written, keeping their size.
  const fs::path changed = staging / "runs" / "run-0002" / "kf.csv";
  std::string text = read_file(changed);
  ASSERT_GT(text.size(), 100u);
  text[text.size() / 2] = text[text.size() / 2] == '1' ? '2' : '1';
  write(changed, text);

  const Exit r = estgraph(resume(folder / "out"), folder / "resume.log");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_OUTPUT(r, "note: run 2, /\\S+/runs/run-0002: kf\\.csv changed since it was written \\(its hash differs from "
                   "the journal's\\); the run runs again\n");
  EXPECT_OUTPUT(r, "resumed /\\S+: 5 of 12 runs done, 7 to run\n");
  // The runs kept keep their lines as written; the others have this estgraph's (XXH3) lines,
  // those of the uninterrupted campaign. Every other file is the uninterrupted campaign's.
  const std::vector<std::string> reference = journal_lines(folder / "reference" / fw::kRunJournalName);
  const std::vector<std::string> resumed = journal_lines(folder / "out" / fw::kRunJournalName);
  ASSERT_EQ(resumed.size(), 12u);
  for (std::size_t job = 0; job < 12; ++job)
    EXPECT_EQ(resumed[job], job < 6 && job != 2 ? old_lines[job] : reference[job]) << "run " << job;
  expect_identical_results(folder / "out", folder / "reference", {fw::kRunJournalName, ".estgraph-results"});
}

TEST(Resume, AJournalLineWithAnUnknownHashCountsAsNotDoneWithTheRunsAfterIt) {
  auto [folder, staging, lines] = reference_and_killed_in_run_six("unknown_hash");
  ASSERT_EQ(lines.size(), 6u);
  // Run 3's line as an estgraph that hashes with another function would write it (its checksum
  // is right: the line is whole, but its files cannot be checked).
  const std::string payload = payload_of(lines[3]);
  ASSERT_EQ(payload.rfind("R\t3\txxh3\t", 0), 0u) << payload;
  lines[3] = journal_line_of("R\t3\tblake3\t" + payload.substr(std::strlen("R\t3\txxh3\t")));
  write_journal(staging, lines);
  const Exit r = estgraph(resume(folder / "out"), folder / "resume.log");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_OUTPUT(r, "note: /\\S+/runs\\.journal line 5 hashes its files with 'blake3', which this estgraph does not "
                   "know: the runs it does not record run again\n");
  EXPECT_OUTPUT(r, "resumed /\\S+: 3 of 12 runs done, 9 to run\n");
  expect_identical_results(folder / "out", folder / "reference");
}

TEST(Resume, FailedRunsStayFailedUnlessRetried) {
  // throwing.yaml: 6 runs, run 3 throws. Killed in run 4 (after run 3 was recorded as failed).
  const fs::path folder = scratch("retry");
  const Exit ref = estgraph({"run", "throwing.yaml", "--plugin-path", kGood.string(), "--out",
                             (folder / "reference").string(), "-q"},
                            folder / "reference.log");
  ASSERT_EQ(ref.code, 3) << ref.output;
  killed_campaign(kGraphs / "throwing.yaml", folder / "out", 6, 4);
  const Exit kept = estgraph(resume(folder / "out"), folder / "resume.log");
  EXPECT_EQ(kept.code, 3) << kept.output;
  EXPECT_OUTPUT(kept, "resumed /\\S+: 4 of 6 runs done \\(1 of them failed\\), 2 to run\n");
  EXPECT_OUTPUT(kept, "1 of 6 runs failed: run 3, node 'kf' \\(filter.throwing 6.6.6\\): deliberate failure in run 3");
  expect_identical_results(folder / "out", folder / "reference");

  killed_campaign(kGraphs / "throwing.yaml", folder / "retried", 6, 4);
  const Exit retried = estgraph(resume(folder / "retried", {"--retry-failed"}), folder / "retried.log");
  EXPECT_EQ(retried.code, 3) << retried.output;  // it fails again: the same seed, the same data
  EXPECT_OUTPUT(retried, "resumed /\\S+: 3 of 6 runs done, 3 to run\n");
  expect_identical_results(folder / "retried", folder / "reference");
  const Exit usage = estgraph({"run", "throwing.yaml", "--retry-failed"}, folder / "usage.log");
  EXPECT_EQ(usage.code, 2);
  EXPECT_OUTPUT(usage, "--retry-failed requires --resume");
}

TEST(Resume, ACompletedFolderHasNothingToResume) {
  const fs::path folder = scratch("complete");
  ASSERT_EQ(reference_campaign(folder, "toy_chain.yaml", 4).code, 0);
  const auto before = tree(folder / "reference");
  const Exit r = estgraph(resume(folder / "reference"), folder / "resume.log");
  EXPECT_EQ(r.code, 0);
  EXPECT_OUTPUT(r, "^\\S+/reference holds a completed campaign: nothing to resume \\(run the graph again to start anew\\)\n$");
  EXPECT_EQ(tree(folder / "reference"), before);
}

TEST(Resume, MissingOrForeignFoldersAreRefused) {
  const fs::path folder = scratch("refused");
  Exit r = estgraph(resume(folder / "nothing"), folder / "missing.log");
  EXPECT_EQ(r.code, 2);
  EXPECT_OUTPUT(r, "^error: --resume /\\S+/nothing: no such folder, and no killed or interrupted campaign of it beside "
                   "it \\(\\.nothing\\.estgraph-tmp-<pid> or nothing\\.interrupted\\)\n$");
  fs::create_directories(folder / "mine");
  write(folder / "mine" / "notes.txt", "mine");
  r = estgraph(resume(folder / "mine"), folder / "foreign.log");
  EXPECT_EQ(r.code, 2);
  EXPECT_OUTPUT(r, "^error: --resume /\\S+/mine is not an estgraph results folder \\(no readable \\.estgraph-results "
                   "marker\\), and no killed or interrupted campaign of it was found beside it\n$");
  EXPECT_EQ(read_file(folder / "mine" / "notes.txt"), "mine");
  // A staging folder without what a campaign writes first.
  const fs::path staging = killed_campaign(kGraphs / "toy_chain.yaml", folder / "broken", 4, 1);
  fs::remove(staging / "resolved.yaml");
  r = estgraph(resume(folder / "broken"), folder / "broken.log");
  EXPECT_EQ(r.code, 2);
  EXPECT_OUTPUT(r, "^error: " + staging.string() +
                       " is not an estgraph results folder that can be resumed: it has no readable resolved\\.yaml\n$");
  EXPECT_TRUE(fs::exists(staging / "runs.journal"));  // left as it was
  // A graph and --out that are not the campaign's.
  const fs::path other = killed_campaign(kGraphs / "toy_chain.yaml", folder / "other", 4, 1);
  r = estgraph(resume(folder / "other", {"--out", (folder / "elsewhere").string()}), folder / "out.log");
  EXPECT_EQ(r.code, 2);
  EXPECT_OUTPUT(r, "^error: --resume DIR continues the campaign of results folder DIR; --out cannot move it");
  r = estgraph({"run", "throwing.yaml", "--resume", (folder / "other").string(), "--plugin-path", kGood.string()},
               folder / "graph.log");
  EXPECT_EQ(r.code, 2);
  EXPECT_OUTPUT(r, "^error: --resume \\S+: the campaign there was started from /\\S+/toy_chain\\.yaml, not "
                   "throwing\\.yaml; leave the graph out");
  EXPECT_TRUE(fs::exists(other / "runs.journal"));
}

TEST(Resume, AChangedGraphIsRefusedWithTheDifference) {
  const fs::path folder = scratch("changed_graph");
  const fs::path graph = folder / "chain.yaml";
  fs::copy_file(kGraphs / "toy_chain.yaml", graph);
  const fs::path staging = killed_campaign(graph, folder / "out", 10, 4);
  std::string text = read_file(graph);
  text.replace(text.find("q: 1.0"), 6, "q: 2.0");
  write(graph, text);
  const auto before = tree(staging);
  const Exit r = estgraph(resume(folder / "out"), folder / "resume.log");
  EXPECT_EQ(r.code, 2);
  EXPECT_OUTPUT(r, "^error: cannot resume " + staging.string() + ": its graph " + graph.string() +
                       " changed since the campaign started \\(--- as started, stored in " + staging.string() +
                       "/graph\\.yaml; \\+\\+\\+ now\\):\n  -nodes\\.model\\.params\\.q: 1\\.0\n  "
                       "\\+nodes\\.model\\.params\\.q: 2\\.0\nrestore the graph to resume, or run the changed graph as a "
                       "new campaign\n$");
  EXPECT_EQ(tree(staging), before);  // nothing touched
  // Comments do not change the campaign.
  text.replace(text.find("q: 2.0"), 6, "q: 1.0");
  write(graph, "# a comment added later\n" + text);
  const Exit resumed = estgraph(resume(folder / "out"), folder / "resumed.log");
  EXPECT_EQ(resumed.code, 0) << resumed.output;
}

TEST(Resume, AChangedPluginVersionIsRefusedWithTheDifference) {
  // The campaign ran with filter.toy_kalman 0.3.0 (as its resolved.yaml records); 0.3.1 is
  // installed now.
  const fs::path folder = scratch("changed_plugin");
  const fs::path staging = killed_campaign(kGraphs / "toy_chain.yaml", folder / "out", 10, 4);
  std::string resolved = read_file(staging / "resolved.yaml");
  const std::string installed = "plugin: filter.toy_kalman\n    kind: filter\n    version: \"0.3.1\"";
  ASSERT_NE(resolved.find(installed), std::string::npos) << resolved;
  resolved.replace(resolved.find(installed), installed.size(),
                   "plugin: filter.toy_kalman\n    kind: filter\n    version: \"0.3.0\"");
  write(staging / "resolved.yaml", resolved);
  const Exit r = estgraph(resume(folder / "out"), folder / "resume.log");
  EXPECT_EQ(r.code, 2);
  EXPECT_OUTPUT(r, "^error: cannot resume " + staging.string() +
                       ": the campaign it would run now differs from the one started there \\(--- started, as in " +
                       staging.string() + "/resolved\\.yaml; \\+\\+\\+ now\\):\n  -nodes\\.kf\\.version: 0\\.3\\.0\n  "
                       "\\+nodes\\.kf\\.version: 0\\.3\\.1\n--runs, --seed and --set must be those of the campaign");
  EXPECT_TRUE(fs::exists(staging / "runs.journal"));
}

TEST(Resume, DifferentRunsSeedOrSetAreRefusedWithTheDifference) {
  const fs::path folder = scratch("changed_options");
  const fs::path staging = killed_campaign(kGraphs / "toy_chain.yaml", folder / "out", 10, 4, {"kf.warn=false"});
  Exit r = estgraph(resume(folder / "out", {"--runs", "20"}), folder / "runs.log");
  EXPECT_EQ(r.code, 2);
  EXPECT_OUTPUT(r, "\n  -experiment\\.runs: 10\n  \\+experiment\\.runs: 20\n");
  r = estgraph(resume(folder / "out", {"--seed", "7"}), folder / "seed.log");
  EXPECT_EQ(r.code, 2);
  EXPECT_OUTPUT(r, "\n  -experiment\\.seed: 12345\n  \\+experiment\\.seed: 7\n");
  r = estgraph(resume(folder / "out", {"--set", "kf.warn=true"}), folder / "set.log");
  EXPECT_EQ(r.code, 2);
  EXPECT_OUTPUT(r, "\n  -nodes\\.kf\\.params\\.warn: false\n  \\+nodes\\.kf\\.params\\.warn: true\n  -overrides: "
                   "\\[kf\\.warn=false\\]\n  \\+overrides: \\[kf\\.warn=true\\]\n");
  EXPECT_TRUE(fs::exists(staging / "runs.journal"));
  // The same values as the campaign's are no change.
  r = estgraph(resume(folder / "out", {"--runs", "10", "--seed", "12345", "--set", "kf.warn=false"}), folder / "same.log");
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_OUTPUT(r, "resumed /\\S+: 4 of 10 runs done, 6 to run\n");
}

TEST(Resume, APlainRunDoesNotThrowAwayAKilledCampaignsRuns) {
  const fs::path folder = scratch("plain_run");
  const fs::path staging = killed_campaign(kGraphs / "toy_chain.yaml", folder / "out", 10, 4);
  const auto before = tree(staging);
  const std::vector<std::string> run{"run", "toy_chain.yaml", "--runs", "10", "--plugin-path", kGood.string(),
                                     "--out", (folder / "out").string()};
  Exit r = estgraph(run, folder / "plain.log");
  EXPECT_EQ(r.code, 2);
  EXPECT_OUTPUT(r, "^error: " + staging.string() + " holds a campaign of /\\S+/plain_run/out that did not finish \\(pid \\d+ "
                       "is gone\\) after 4 runs completed; continue it with 'estgraph run --resume /\\S+/plain_run/out', "
                       "or start over with --fresh \\(which deletes those runs\\)\n$");
  EXPECT_EQ(tree(staging), before);
  std::vector<std::string> fresh = run;
  fresh.push_back("--fresh");
  r = estgraph(fresh, folder / "fresh.log");
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_OUTPUT(r, "removed stale staging folder " + staging.string() + " of a run \\(pid \\d+\\) that did not finish\n");
  EXPECT_FALSE(fs::exists(staging));
  const Exit both = estgraph({"run", "--resume", (folder / "out").string(), "--fresh"}, folder / "both.log");
  EXPECT_EQ(both.code, 2);
  EXPECT_OUTPUT(both, "^error: --resume excludes --fresh");
}

TEST(Resume, AnInterruptedCampaignIsResumedToo) {
  // Ctrl-C keeps the runs done in DIR.interrupted; --resume DIR continues from there.
  const fs::path folder = scratch("interrupted");
  ASSERT_EQ(reference_campaign(folder, "toy_chain.yaml", 10).code, 0);
  std::atomic<bool> cancel{false};
  fw::RunOptions o;
  o.output_directory = folder / "out";
  o.runs = 10;
  o.threads = 1;
  o.quiet = true;
  o.cancel = &cancel;
  o.on_run = [&](int run, const std::vector<estgraph::ChainResult>&) {
    if (run == 6) cancel = true;
  };
  const fw::ExperimentResult cut = fw::run_validated_graph(fw::load_graph(kGraphs / "toy_chain.yaml", {}, {kGood}), o);
  ASSERT_TRUE(cut.cancelled);
  ASSERT_TRUE(fs::exists(folder / "out.interrupted" / "error.txt"));
  const Exit r = estgraph(resume(folder / "out"), folder / "resume.log");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_OUTPUT(r, "resumed /\\S+: 6 of 10 runs done, 4 to run\n");
  EXPECT_FALSE(fs::exists(folder / "out.interrupted"));
  expect_identical_results(folder / "out", folder / "reference");
}

// ---- the journal and the difference listing, directly -------------------------------------

TEST(RunJournal, RecordsRoundTripExactly) {
  const fs::path folder = scratch("journal");
  fw::JournalRecord done;
  done.job = 41;
  done.files = {{"a b/%x\tc.csv", 12, 0xfedcba9876543210ull}, {"metrics.json", 0, 0}};
  done.metrics = {{"csv.rmse", 0.1}, {"csv.neg_zero", -0.0}, {"csv.nan", std::nan("")},
                  {"csv.inf", -HUGE_VAL}, {"csv.tiny", 4.9406564584124654e-324}};
  done.warnings = {{"kf", "line one\nline\ttwo 100%\r"}, {"csv", ""}};
  done.counters = {{"data.epochs", 30.0}};
  fw::JournalRecord failed;
  failed.job = 7;
  failed.failed = true;
  failed.node = "kf";
  failed.plugin = "filter.x 1.0.0";
  failed.message = "run 7, node 'kf': \"quoted\"\tand\nnewline";
  fw::JournalRecord before_xxh3;  // a line of the estgraph before XXH3: its file hashes are FNV-1a
  before_xxh3.job = 3;
  before_xxh3.files = {{"kf.csv", 25, 0x0123456789abcdefull}};
  before_xxh3.files_hashed_with = fw::FileHash::fnv1a_64;
  {
    fw::RunJournal journal(folder / fw::kRunJournalName, {done});
    journal.append(failed);
    journal.append(before_xxh3);
  }
  const fw::JournalContents read_back = fw::read_journal(folder / fw::kRunJournalName);
  EXPECT_EQ(read_back.stopped, "");
  ASSERT_EQ(read_back.records.size(), 3u);
  EXPECT_EQ(read_back.records[0].files_hashed_with, fw::FileHash::xxh3_64);
  EXPECT_EQ(read_back.records[1].files_hashed_with, fw::FileHash::xxh3_64);
  EXPECT_EQ(read_back.records[2].files_hashed_with, fw::FileHash::fnv1a_64);
  EXPECT_EQ(read_back.records[2].files, before_xxh3.files);
  // The FNV-1a line is written as that estgraph wrote it: no tag after the job.
  EXPECT_EQ(fw::journal_line(before_xxh3).rfind("R\t3\t1\tkf.csv\t25\t0123456789abcdef\t0\t0\t0\t#", 0), 0u);
  EXPECT_EQ(fw::journal_line(done).rfind("R\t41\txxh3\t2\t", 0), 0u);
  const fw::JournalRecord& a = read_back.records[0];
  EXPECT_EQ(a.job, 41);
  EXPECT_FALSE(a.failed);
  EXPECT_EQ(a.files, done.files);
  ASSERT_EQ(a.metrics.size(), done.metrics.size());
  for (const auto& [name, value] : done.metrics) {  // the bits, NaN and -0 included
    const double got = a.metrics.at(name);
    EXPECT_EQ(std::memcmp(&got, &value, sizeof value), 0) << name;
  }
  EXPECT_EQ(a.warnings, done.warnings);
  EXPECT_EQ(a.counters, done.counters);
  const fw::JournalRecord& b = read_back.records[1];
  EXPECT_TRUE(b.failed);
  EXPECT_EQ(b.job, 7);
  EXPECT_EQ(b.node, failed.node);
  EXPECT_EQ(b.plugin, failed.plugin);
  EXPECT_EQ(b.message, failed.message);
  // One line per record: no field's TAB or newline leaks into the file unescaped.
  const std::string text = read_file(folder / fw::kRunJournalName);
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 4);
  fw::sort_journal(folder / fw::kRunJournalName);
  const fw::JournalContents sorted = fw::read_journal(folder / fw::kRunJournalName);
  ASSERT_EQ(sorted.records.size(), 3u);
  EXPECT_EQ(sorted.records[0].job, 3);
  EXPECT_EQ(sorted.records[0].files_hashed_with, fw::FileHash::fnv1a_64);  // rewritten as it was
  EXPECT_EQ(sorted.records[1].job, 7);

  // A whole line whose files are hashed by a function this estgraph does not know: reading
  // stops there, as at a corrupted line. A tag that is not a lower-case word is no record.
  const std::string header = "estgraph-journal 1\n";
  const std::string xxh3_line = fw::journal_line(done);
  auto with_tag = [&](const std::string& tag) {
    std::string payload = xxh3_line.substr(0, xxh3_line.rfind("\t#"));
    payload.replace(payload.find("\txxh3\t"), 6, "\t" + tag + "\t");
    return journal_line_of(payload);
  };
  for (const auto& [tag, stopped] :
       {std::pair<std::string, std::string>("xxh4", "line 3 hashes its files with 'xxh4', which this estgraph does not know"),
        std::pair<std::string, std::string>("XXH3", "line 3 is not a journal record")}) {
    write(folder / "tagged", header + fw::journal_line(failed) + with_tag(tag) + fw::journal_line(before_xxh3));
    const fw::JournalContents tagged = fw::read_journal(folder / "tagged");
    EXPECT_EQ(tagged.stopped, stopped) << tag;
    ASSERT_EQ(tagged.records.size(), 1u) << tag;
    EXPECT_EQ(tagged.records[0].job, 7);
  }
  write(folder / "tagged", header + with_tag("xxh3"));  // the helper itself: the real tag reads back
  EXPECT_EQ(fw::read_journal(folder / "tagged").records.at(0).files, done.files);

  write(folder / "other", "estgraph-results 1\n");
  EXPECT_THROW(
      {
        try {
          fw::read_journal(folder / "other");
        } catch (const std::exception& e) {
          EXPECT_EQ(std::string(e.what()), (folder / "other").string() +
                                               " is not an estgraph run journal (its first line is not "
                                               "'estgraph-journal 1')");
          throw;
        }
      },
      estgraph::Error);
}

TEST(RunJournal, RunFilesProblemNamesTheFirstDifference) {
  const fs::path folder = scratch("run_files");
  write(folder / "a.csv", "1,2,3\n");
  write(folder / "b.csv", "x\n");
  const std::vector<fw::JournalFile> files = fw::list_run_files(folder);
  ASSERT_EQ(files.size(), 2u);
  EXPECT_EQ(files[0].name, "a.csv");
  EXPECT_EQ(files[0].size, 6u);
  EXPECT_EQ(files[1].hash, 0x1bf67208bddf1edbull);  // printf 'x\n' | xxhsum -H3 (xxhsum 0.8.1)
  EXPECT_EQ(fw::run_files_problem(folder, files, fw::FileHash::xxh3_64), "");
  // The files of a journal line written before XXH3 verify with FNV-1a, and only with it.
  const std::vector<fw::JournalFile> fnv1a_files = fw::list_run_files(folder, fw::FileHash::fnv1a_64);
  // FNV-1a 64 of "x\n", computed by hand: offset basis, then xor and multiply per byte.
  std::uint64_t h = 14695981039346656037ull;
  for (unsigned char c : std::string("x\n")) h = (h ^ c) * 1099511628211ull;
  EXPECT_EQ(fnv1a_files[1].hash, h);
  EXPECT_EQ(fw::run_files_problem(folder, fnv1a_files, fw::FileHash::fnv1a_64), "");
  EXPECT_EQ(fw::run_files_problem(folder, fnv1a_files, fw::FileHash::xxh3_64),
            "a.csv changed since it was written (its hash differs from the journal's)");
  write(folder / "b.csv", "y\n");
  for (const auto& [listed, hash] : {std::pair(files, fw::FileHash::xxh3_64), std::pair(fnv1a_files, fw::FileHash::fnv1a_64)})
    EXPECT_EQ(fw::run_files_problem(folder, listed, hash),
              "b.csv changed since it was written (its hash differs from the journal's)");
  write(folder / "b.csv", "x\n");
  write(folder / "c.csv", "");
  EXPECT_EQ(fw::run_files_problem(folder, files, fw::FileHash::xxh3_64), "c.csv is not in the journal");
  fs::remove(folder / "c.csv");
  fs::remove(folder / "a.csv");
  EXPECT_EQ(fw::run_files_problem(folder, files, fw::FileHash::xxh3_64), "a.csv is missing");
}

TEST(YamlDifference, ListsChangedAddedAndRemovedKeysOnly) {
  const std::string before = "a: 1\nb: {c: x, d: [1, 2]}\nlist: [{n: 1}, {n: 2}]\ngone: 3\n";
  const std::string after = "# a comment\na: 1\nb: {c: y, d: [1, 2, 3]}\nlist: [{n: 1}, {n: 5}]\nnew: 4\n";
  EXPECT_EQ(fw::yaml_differences(before, "before.yaml", after, "after.yaml"),
            (std::vector<std::string>{"-b.c: x", "+b.c: y", "-b.d: [1, 2]", "+b.d: [1, 2, 3]", "-gone: 3",
                                      "-list[1].n: 2", "+list[1].n: 5", "+new: 4"}));
  EXPECT_TRUE(fw::yaml_differences(before, "b", "# only a comment\n" + before, "a").empty());
  // 18446744073709551615 does not fit a signed 64-bit integer: compared as written.
  EXPECT_EQ(fw::yaml_differences("s: 18446744073709551615\n", "b", "s: 18446744073709551614\n", "a"),
            (std::vector<std::string>{"-s: 18446744073709551615", "+s: 18446744073709551614"}));
  EXPECT_EQ(fw::yaml_differences("a: 1\nb: 2\nc: 3\n", "b", "a: 2\nb: 3\nc: 4\n", "a", 2).back(),
            "... and 1 more changed keys");
  EXPECT_THROW(fw::yaml_differences("a: [", "broken.yaml", "a: 1", "a"), estgraph::ConfigError);
}

}  // namespace
