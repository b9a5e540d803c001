#pragma once
/// \file experiment_runner.hpp
/// Runs a validated graph: a single run, a Monte Carlo campaign, optionally over a parameter
/// sweep, on a pool of threads, writing the results folder (results_folder.hpp).
///
/// Determinism: run r gets the seed Random::derive(master, r) and node n of it
/// Random::derive(run_seed, Random::hash(n)); every run creates its own plugin instances and
/// writes its own folder from its own thread; aggregates are formed in run-index order. The
/// results are therefore identical whatever the number of threads. All sweep points use the
/// same run seeds (common random numbers), so differences between points are not noise.
///
/// Failures (docs/campaigns.md): any exception leaving a plugin is caught at the host boundary.
/// By default the run is recorded as failed (ExperimentResult::failures, run_failure.hpp; its
/// folder keeps error.txt), the other runs go on, and the results folder, with failed_runs.csv,
/// takes its place; summaries are over the completed runs only (if no run completed, the
/// campaign fails as a whole, as with fail_fast). With fail_fast the failure is
/// rethrown once as RunError "run 3, node 'kf' (filter.bad 1.0.0): <message> (<folder> left as
/// it was; partial results and error.txt in <folder>.failed)" (the failed run of lowest index)
/// and no new runs start. With isolate each run runs in a forked worker (isolated_run.hpp), so
/// a crash inside a plugin fails that run only. The results folder is replaced only by a
/// campaign that ran to its end (staged_results_folder.hpp).
///
/// Resume (docs/campaigns.md): every run that ends is recorded in the folder's runs.journal
/// (run_journal.hpp) once its files are written; RunOptions::resume_folder continues a killed
/// or interrupted campaign from its journal, computing only the runs not recorded there, and
/// the completed folder is byte-identical to an uninterrupted campaign's except timing.json.
///
/// Memory: what the host keeps per campaign (metrics, the table rows) grows with the runs
/// completed, not with the runs requested; a campaign has at most kMaxCampaignRuns runs.

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "estgraph/error.hpp"
#include "estgraph/framework/graph_validation.hpp"
#include "estgraph/framework/run_failure.hpp"
#include "estgraph/framework/run_profile.hpp"
#include "estgraph/sink.hpp"

namespace estgraph::framework {

/// Most runs (runs x sweep values) in one campaign: each run's metrics stay in memory for the
/// summary and the sinks' campaign figures.
inline constexpr int kMaxCampaignRuns = 10'000'000;

struct RunOptions {
  std::filesystem::path output_directory;  ///< empty: the graph's outputs.directory (relative to the working dir)
  std::optional<int> runs;                 ///< overrides experiment.runs (> 1 implies monte_carlo; refused
                                           ///< if the graph says mode: single)
  std::optional<int> threads;              ///< overrides experiment.threads; 0 = all cores
  std::optional<std::uint64_t> seed;       ///< overrides experiment.seed
  std::vector<std::string> sets;           ///< "node.param=value" (value in YAML)
  std::vector<std::filesystem::path> plugin_paths;  ///< searched after the graph's plugin_paths
  bool quiet = false;                      ///< no progress display, no warnings on stderr
  bool fail_fast = false;                  ///< stop at the first failed run (see the file comment)
  bool isolate = false;                    ///< each run in a forked worker process (isolated_run.hpp)
  /// With isolate: the most address space a worker may use, MiB (setrlimit RLIMIT_AS; the
  /// inherited host and plugins count). Refused without isolate.
  std::optional<long long> max_memory_mib;
  /// Time every node call of every run and the phases plugins mark (estgraph/phase_timer.hpp):
  /// profile.csv in the results folder and ExperimentResult::profile (docs/profiling.md).
  bool profile = false;
  /// Called once per completed run (serialized, from the worker thread) with every node's
  /// results, indexed like the graph's nodes; the pointers are valid during the call only.
  /// Not with isolate (the results live in the worker process).
  std::function<void(int run_index, const std::vector<ChainResult>& nodes)> on_run;
  /// Continue the unfinished campaign in this folder (found by find_resumable_campaign(),
  /// campaign_resume.hpp) instead of starting one; output_directory is then its target. The
  /// runs its journal records as ended, whose files are as recorded, are kept; the others run.
  /// Refused (ConfigError listing the changed keys) unless the campaign to run now has the
  /// resolved.yaml stored in the folder: same graph, plugins and versions, runs, seed, --set.
  std::filesystem::path resume_folder;
  /// With resume_folder: run again the runs the journal records as failed (by default they
  /// stay failed, as in the uninterrupted campaign).
  bool retry_failed = false;
  /// A killed campaign's staging folder that holds completed runs is removed instead of
  /// refused (staged_results_folder.hpp).
  bool fresh = false;
  /// Set (e.g. by a SIGINT handler) to stop: no new runs start and plugins see
  /// RunContext::cancelled(). May be null.
  const std::atomic<bool>* cancel = nullptr;
  /// Set when this process is one of several MPI ranks (mpi_campaign.hpp, docs/campaigns.md):
  /// rank 0 writes the results folder and merges; the others compute the runs they are given
  /// and return an ExperimentResult with only `rank` set. `threads` is then per rank. Not with
  /// on_run. May be null.
  class CampaignDistribution* distribution = nullptr;
};

struct ExperimentResult {
  /// Where the results are: the requested folder, or for a cancelled campaign
  /// <folder>.interrupted (with error.txt), the requested folder left as it was.
  std::filesystem::path output_directory;
  std::filesystem::path requested_directory;  ///< the results folder asked for (absolute)
  int runs_requested = 0;  ///< runs × sweep points
  int runs_completed = 0;
  int runs_resumed = 0;  ///< of runs_completed + failures: taken from the journal of a resumed campaign
  /// Runs that failed (in job order); the campaign went on past them unless fail_fast.
  std::vector<RunFailure> failures;
  bool cancelled = false;
  /// Per job started (sweep point major, then run): all runs_requested of them after a
  /// complete campaign, fewer after a cancelled one; empty if the job failed.
  std::vector<std::optional<Metrics>> metrics;
  std::vector<std::string> labels;              ///< per entry of metrics: sweep label or ""
  /// "node 'kf': message (in 3 of 20 runs)", each distinct warning once.
  std::vector<std::string> warnings;
  std::map<std::string, double> counters;       ///< "node.counter" summed over runs
  double wall_time_seconds = 0.0;
  /// With RunOptions::profile: the rows of profile.csv over the completed runs (run_profile.hpp).
  std::vector<ProfileRow> profile;
  /// With RunOptions::distribution: this process's MPI rank; only rank 0's result holds the
  /// campaign, the others' are empty.
  int rank = 0;
};

/// A plugin failed during a run (or while summarizing the campaign).
class RunError : public Error {
 public:
  RunError(const std::string& message, int run, std::string node);
  ~RunError() override;
  int run() const { return run_; }  ///< -1 when outside a run (campaign summary)
  const std::string& node() const { return node_; }

 private:
  int run_;
  std::string node_;
};

/// Reads, validates (throws GraphError with every diagnostic) and runs a graph file.
ExperimentResult run_experiment(const std::filesystem::path& graph, const RunOptions& options);

/// Runs an already validated graph (options.sets and options.plugin_paths are ignored here:
/// they were applied when validating).
ExperimentResult run_validated_graph(const ValidatedGraph& graph, const RunOptions& options);

/// Reads and validates a graph file with `--set` overrides and extra plugin folders; throws
/// GraphError listing every diagnostic. Warnings are returned in `warnings` if given.
ValidatedGraph load_graph(const std::filesystem::path& graph, const std::vector<std::string>& sets,
                          const std::vector<std::filesystem::path>& plugin_paths,
                          std::vector<std::string>* warnings = nullptr);

/// load_graph() of a graph's text, as if read from `file` (which names it in messages and
/// whose folder anchors its relative paths); --resume reads the copy stored in the results folder.
ValidatedGraph load_graph_text(const std::string& text, const std::filesystem::path& file,
                               const std::vector<std::string>& sets,
                               const std::vector<std::filesystem::path>& plugin_paths,
                               std::vector<std::string>* warnings = nullptr);

/// Seed of run `run` of a campaign and of node `node` in it (see the file comment).
std::uint64_t run_seed(std::uint64_t master_seed, int run);
std::uint64_t node_seed(std::uint64_t run_seed, const std::string& node);

}  // namespace estgraph::framework
