#pragma once
/// \file isolated_run.hpp
/// Crash isolation (--isolate): a batch of runs in a forked worker process. The worker inherits the
/// validated graph and the loaded plugins (fork() copies them), runs the run, writes the run's
/// own files into the results folder as usual, and sends back through a pipe what the parent
/// needs for the campaign: each run's metrics (as their bits), warnings, counters and profile
/// (--profile, run_profile.hpp), as soon as
/// the run ends. Before each run it sends the run's job index and before each node the node's
/// index, so that when the worker dies (a signal, exit(), a memory limit) the parent knows which
/// run and node were running; the runs after it go to a new worker. A batch amortizes fork(),
/// the copy-on-write page faults and the symbol binding a fresh process pays (bench/
/// isolate_overhead.sh).
///
/// Forking from a multi-threaded host is safe here because the worker touches no lock the host
/// threads hold: it gets a reporter without the progress display and leaves merging to the
/// parent. The worker ends with _exit(), so the host's atexit handlers do not run twice.

#include <atomic>
#include <cstddef>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "estgraph/sink.hpp"
#include "estgraph/framework/run_reporter.hpp"

namespace estgraph::framework {

/// The worker's side: announces the node about to run.
class IsolatedRunChannel {
 public:
  explicit IsolatedRunChannel(int fd) : fd_(fd) {}
  void node_started(int node) const;

 private:
  int fd_;
};

struct IsolatedRunOutcome {
  enum class Status { Completed, Threw, Died };
  int job = -1;
  Status status = Status::Died;
  Metrics metrics;                                              ///< Completed
  std::vector<std::pair<std::string, std::string>> warnings;    ///< Completed: (node, message)
  std::map<std::string, double> counters;                       ///< Completed: "node.counter" -> sum
  std::optional<RunProfile> profile;                            ///< Completed, with --profile
  int last_node = -1;        ///< the node announced last (-1: none yet)
  std::string message;       ///< Threw: what(); Died: "killed by signal 11 (SIGSEGV)" / "exited with status 3"
  std::string error_node;    ///< Threw: RunError::node() ("" for other exceptions)
  int error_run = -1;        ///< Threw: RunError::run()
};

using IsolatedRunBody = std::function<void(int job, const IsolatedRunChannel&, RunReporter&, Metrics&)>;

/// Runs `body` for each of `jobs`, in order, in one forked worker and waits for it. Returns an
/// outcome per job that ended, in order: all of them, or fewer if the worker died (the last
/// one is then Died: the job in flight, or the next one if the worker died between runs) or
/// `cancel` was set. Never empty. memory_limit_bytes > 0 caps the worker's address space
/// (setrlimit RLIMIT_AS), which includes the host and the plugins it inherited. Throws Error if
/// the worker cannot be started (pipe or fork failed).
std::vector<IsolatedRunOutcome> run_isolated(const std::vector<int>& jobs, const IsolatedRunBody& body,
                                             std::size_t memory_limit_bytes, const std::atomic<bool>* cancel);

/// "killed by signal 11 (SIGSEGV)", "exited with status 3" for a waitpid() status.
std::string describe_worker_end(int wait_status);

}  // namespace estgraph::framework
