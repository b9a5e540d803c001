#include "estgraph/framework/isolated_run.hpp"

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <mutex>

#include "estgraph/error.hpp"
#include "estgraph/framework/experiment_runner.hpp"
#include "estgraph/framework/run_outcome_codec.hpp"

namespace estgraph::framework {

namespace {

void write_all(int fd, const std::string& data) {
  const char* p = data.data();
  std::size_t left = data.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, p, left);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) _exit(125);  // the parent is gone or the pipe broke: nobody to report to
    p += n;
    left -= static_cast<std::size_t>(n);
  }
}


/// A plugin that calls exit() in a worker ends the worker with its status, and nothing else:
/// the exit handlers and static destructors the worker inherited are the parent's (they would
/// flush the parent's copied stdio buffers a second time, and a leak checker's at-exit scan
/// of a forked child sees only the forking thread's stack and reports false leaks).
void end_worker_at_exit(int status, void*) { _exit(status); }

[[noreturn]] void worker_main(int fd, const std::vector<int>& jobs, const IsolatedRunBody& body,
                              std::size_t memory_limit_bytes, const std::atomic<bool>* cancel) {
  ::on_exit(end_worker_at_exit, nullptr);  // runs before the handlers registered before fork()
  if (memory_limit_bytes > 0) {
    const rlimit limit{memory_limit_bytes, memory_limit_bytes};
    if (::setrlimit(RLIMIT_AS, &limit) != 0) {
      write_all(fd, encode_run_started(jobs.front()));
      write_all(fd, encode_run_threw(-1, "", std::string("cannot set the worker's memory limit: ") + std::strerror(errno)));
      _exit(0);
    }
  }
  const IsolatedRunChannel channel(fd);
  for (int job : jobs) {
    if (cancel != nullptr && cancel->load()) break;
    write_all(fd, encode_run_started(job));
    std::string report;
    try {
      RunReporter reporter;
      Metrics metrics;
      body(job, channel, reporter, metrics);
      report = encode_run_completed(metrics, reporter);
    } catch (const RunError& e) {
      report = encode_run_threw(e.run(), e.node(), e.what());
    } catch (const std::exception& e) {
      report = encode_run_threw(-1, "", e.what());
    } catch (...) {
      report = encode_run_threw(-1, "", "unknown exception (not derived from std::exception)");
    }
    write_all(fd, report);
  }
  _exit(0);
}

/// Serializes pipe() + fork() + closing the parent's write end, so that no other worker
/// inherits this worker's write end (which would hold the pipe open after this worker died).
std::mutex g_fork_mutex;

}  // namespace

void IsolatedRunChannel::node_started(int node) const { write_all(fd_, encode_node_started(node)); }

std::string describe_worker_end(int status) {
  if (WIFSIGNALED(status)) {
    const int signal = WTERMSIG(status);
    const char* abbreviation = sigabbrev_np(signal);
    return "killed by signal " + std::to_string(signal) +
           (abbreviation != nullptr ? " (SIG" + std::string(abbreviation) + ")" : std::string());
  }
  if (WIFEXITED(status))
    return "exited with status " + std::to_string(WEXITSTATUS(status)) + " before the run completed (exit() called in it?)";
  return "ended with wait status " + std::to_string(status);
}

std::vector<IsolatedRunOutcome> run_isolated(const std::vector<int>& jobs, const IsolatedRunBody& body,
                                             std::size_t memory_limit_bytes, const std::atomic<bool>* cancel) {
  if (jobs.empty()) throw Error("run_isolated: no jobs");
  int fds[2] = {-1, -1};
  pid_t pid = -1;
  {
    std::lock_guard<std::mutex> lock(g_fork_mutex);
    if (::pipe(fds) != 0) throw Error(std::string("--isolate: cannot create a pipe to a worker: ") + std::strerror(errno));
    std::fflush(nullptr);  // else the worker's exit() would write the host's buffered output again
    pid = ::fork();
    if (pid < 0) {
      const int error = errno;
      ::close(fds[0]);
      ::close(fds[1]);
      throw Error(std::string("--isolate: cannot start a worker process (fork): ") + std::strerror(error));
    }
    if (pid == 0) {
      ::close(fds[0]);
      worker_main(fds[1], jobs, body, memory_limit_bytes, cancel);
    }
    ::close(fds[1]);
  }
  std::string data;
  char buffer[65536];
  for (;;) {
    const ssize_t n = ::read(fds[0], buffer, sizeof buffer);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    data.append(buffer, static_cast<std::size_t>(n));
  }
  ::close(fds[0]);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  std::vector<IsolatedRunOutcome> outcomes;
  decode_run_outcomes(data, outcomes);  // a frame cut short leaves its run Died
  const bool clean_exit = WIFEXITED(status) && WEXITSTATUS(status) == 0;
  if (!outcomes.empty() && outcomes.back().status == IsolatedRunOutcome::Status::Died) {
    outcomes.back().message = describe_worker_end(status);  // the run in flight
  } else if (!clean_exit && outcomes.size() < jobs.size()) {
    // Died between runs: blame the next one, so that every call makes progress.
    IsolatedRunOutcome next;
    next.job = jobs[outcomes.size()];
    next.message = describe_worker_end(status);
    outcomes.push_back(std::move(next));
  }
  if (outcomes.empty()) {  // a clean exit before the first run: only when cancelled
    IsolatedRunOutcome first;
    first.job = jobs.front();
    first.message = "worker ended before its first run (cancelled)";
    outcomes.push_back(std::move(first));
  }
  return outcomes;
}

}  // namespace estgraph::framework
