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
/// All workers are forked from one thread, and the host has no other thread while they run
/// (run_isolated_pool): a fork() from a multi-threaded process can leave a lock that another
/// thread held (malloc's, stdio's, a sanitizer's, a plugin's cache) locked for ever in the
/// child. The worker ends with _exit(), so the host's atexit handlers do not run twice.

#include <atomic>
#include <exception>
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

/// One forked worker process running `body` for each of its jobs, in order. The caller reads its
/// pipe (read_fd(), read_some()) and then collects the outcomes (finish()).
class IsolatedWorker {
 public:
  /// Forks the worker. memory_limit_bytes > 0 caps its address space (setrlimit RLIMIT_AS),
  /// which includes the host and the plugins it inherited. Throws Error if the worker cannot
  /// be started (pipe or fork failed).
  IsolatedWorker(std::vector<int> jobs, const IsolatedRunBody& body, std::size_t memory_limit_bytes,
                 const std::atomic<bool>* cancel);
  /// A worker not finished yet is killed (SIGKILL) and reaped.
  ~IsolatedWorker();
  IsolatedWorker(const IsolatedWorker&) = delete;
  IsolatedWorker& operator=(const IsolatedWorker&) = delete;

  const std::vector<int>& jobs() const { return jobs_; }
  /// The read end of the worker's pipe, for poll().
  int read_fd() const { return fd_; }
  /// Reads what the pipe holds (blocks until there is something); false once the worker has
  /// closed it (it ended).
  bool read_some();
  /// After read_some() returned false: reaps the worker and returns an outcome per job that
  /// ended, in order: all of them, or fewer if the worker died (the last one is then Died: the
  /// job in flight, or the next one if it died between runs) or was cancelled. Never empty.
  std::vector<IsolatedRunOutcome> finish();

 private:
  std::vector<int> jobs_;
  int pid_ = -1;
  int fd_ = -1;
  std::string data_;
};

/// What run_isolated_pool does around its workers.
struct IsolatedPoolCallbacks {
  /// False: start no more workers (the running ones end their batches).
  std::function<bool()> keep_starting;
  /// One run ended in a worker (outcomes in each worker's order); false: as keep_starting.
  std::function<bool(IsolatedRunOutcome&)> run_ended;
  /// A worker could not be started (the exception); its first job fails with it (false: as
  /// keep_starting), the rest of its batch goes to the next worker.
  std::function<bool(int job, std::exception_ptr)> start_failed;
};

/// Runs `jobs` in batches of `batch` runs per worker, at most `parallel` workers at a time, all
/// from the calling thread (poll() on their pipes), which must be the process's only thread.
/// The jobs after a dead worker's run in flight go to a new worker first.
void run_isolated_pool(const std::vector<int>& jobs, int batch, int parallel, const IsolatedRunBody& body,
                       std::size_t memory_limit_bytes, const std::atomic<bool>* cancel,
                       const IsolatedPoolCallbacks& callbacks);

/// "killed by signal 11 (SIGSEGV)", "exited with status 3" for a waitpid() status.
std::string describe_worker_end(int wait_status);

}  // namespace estgraph::framework
