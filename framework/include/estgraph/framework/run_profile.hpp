#pragma once
/// \file run_profile.hpp
/// The run profile of `estgraph run --profile` (docs/profiling.md): the host times every node
/// call of every run with the monotonic clock, and plugins split their call into named phases
/// (estgraph/phase_timer.hpp). RunProfiler records one run on the thread that runs it; the
/// runner keeps each completed run's RunProfile (with --isolate it comes back through the
/// worker's pipe) and summarize_profiles() merges them in run order into profile.csv and the
/// table printed at the end.

#include <cstdint>
#include <string>
#include <vector>

#include "estgraph/phase_timer.hpp"

namespace estgraph::framework {

/// A node's whole call (phase "") or a phase in it ("outer/inner") in one run.
struct ProfileSample {
  int node = -1;  ///< graph node index
  std::string phase;
  std::int64_t calls = 0;
  double seconds = 0.0;
};

struct RunProfile {
  double run_seconds = 0.0;            ///< the run from its start to its metrics.json
  std::vector<ProfileSample> samples;  ///< in the order first entered (a node before its phases)
};

/// Records one run. Not thread-safe: one per run, used from the run's thread.
class RunProfiler final : public PhaseRecorder {
 public:
  RunProfiler();
  ~RunProfiler() override;

  /// Times one call of node `node` and binds the profiler to this thread meanwhile (phases of
  /// the plugin land under the node). end() is the normal way out; the destructor (a plugin
  /// threw) unbinds without recording.
  class NodeCall {
   public:
    NodeCall(RunProfiler* profiler, int node);  ///< profiler may be null: does nothing
    ~NodeCall();
    NodeCall(const NodeCall&) = delete;
    NodeCall& operator=(const NodeCall&) = delete;
    /// Records the call; throws PluginError if the plugin named a phase against the rules of
    /// phase_timer.hpp.
    void end();

   private:
    RunProfiler* profiler_;
    PhaseRecorder* previous_ = nullptr;
    int entry_ = -1;
    double start_ = 0.0;
  };

  int begin_phase(const char* name) noexcept override;
  void end_phase(int token, double seconds) noexcept override;

  /// What was recorded, with the run's own time.
  RunProfile finish(double run_seconds) const;

  /// Monotonic clock, seconds (steady_clock, as PhaseTimer).
  static double now();

 private:
  struct Entry {
    int node = -1;
    int parent = -1;   ///< -1: the node's call itself
    std::string name;  ///< the phase's own name, copied ("" for the node's call)
    std::int64_t calls = 0;
    double seconds = 0.0;
  };
  int find_or_add(int node, int parent, const char* name);

  std::vector<Entry> entries_;
  int current_ = -1;      ///< entry open on this thread (-1: none)
  std::string invalid_;   ///< the first phase name against the rules (quoted), if any
};

/// One line of profile.csv.
struct ProfileRow {
  std::string node;    ///< graph node name, or "(host)" / "(run)"
  std::string plugin;  ///< e.g. "filter.ukf"; "" for (host) and (run)
  std::string phase;   ///< "" for the node's whole call; "outer/inner" for a nested phase
  int depth = 0;       ///< 0 for a node's call, 1 + nesting for a phase
  std::int64_t calls = 0;     ///< summed over the runs
  double total_seconds = 0.0; ///< summed over the runs
  double median_seconds = 0.0;  ///< per run (runs without the entry count 0)
  double p90_seconds = 0.0;     ///< per run, 90th percentile
  double share = 0.0;           ///< total_seconds / the runs' total time
};

/// Rows: each node's call in the order the runs executed them, each followed by its phases
/// (depth first, in the order first entered), then "(host)" (the run's time outside node
/// calls: its folder, metrics.json) and "(run)" (the whole run; share 1). `names[i]` and
/// `plugins[i]` name node i. Percentiles interpolate linearly between order statistics.
std::vector<ProfileRow> summarize_profiles(const std::vector<RunProfile>& runs, const std::vector<std::string>& names,
                                           const std::vector<std::string>& plugins);

/// profile.csv: header `node,plugin,phase,depth,calls,total_s,median_run_s,p90_run_s,share_of_run`.
std::string profile_csv(const std::vector<ProfileRow>& rows);

/// The table printed at the end of `estgraph run --profile` (per-run median and p90 in ms, share).
std::string profile_table(const std::vector<ProfileRow>& rows, int runs);

}  // namespace estgraph::framework
