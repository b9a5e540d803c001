#include "estgraph/framework/isolated_run.hpp"

#include <dirent.h>
#include <fcntl.h>
#include <poll.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <algorithm>
#include <deque>
#include <memory>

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

/// The threads of this process, from /proc/self/task (1 if it cannot be read: Linux only).
int thread_count() {
  DIR* tasks = ::opendir("/proc/self/task");
  if (tasks == nullptr) return 1;
  int count = 0;
  while (const dirent* entry = ::readdir(tasks))
    if (entry->d_name[0] != '.') ++count;
  ::closedir(tasks);
  return std::max(count, 1);
}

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

IsolatedWorker::IsolatedWorker(std::vector<int> jobs, const IsolatedRunBody& body, std::size_t memory_limit_bytes,
                               const std::atomic<bool>* cancel)
    : jobs_(std::move(jobs)) {
  if (jobs_.empty()) throw Error("IsolatedWorker: no jobs");
  int fds[2] = {-1, -1};
  // Close-on-exec: the worker never execs, but a plugin that spawns a program should not hand
  // it the host's pipes.
  if (::pipe2(fds, O_CLOEXEC) != 0)
    throw Error(std::string("--isolate: cannot create a pipe to a worker: ") + std::strerror(errno));
  std::fflush(nullptr);  // else the worker's exit() would write the host's buffered output again
  const pid_t host = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) {
    const int error = errno;
    ::close(fds[0]);
    ::close(fds[1]);
    throw Error(std::string("--isolate: cannot start a worker process (fork): ") + std::strerror(error));
  }
  if (pid == 0) {
    // A worker must not outlive a killed host: it would go on writing into a results folder
    // that a resumed campaign (--resume) has taken over.
    if (::prctl(PR_SET_PDEATHSIG, SIGKILL) != 0 || ::getppid() != host) _exit(125);
    ::close(fds[0]);
    worker_main(fds[1], jobs_, body, memory_limit_bytes, cancel);
  }
  // Before any other fork, so that no later worker inherits this one's write end (which would
  // hold the pipe open after this worker died).
  ::close(fds[1]);
  pid_ = pid;
  fd_ = fds[0];
}

IsolatedWorker::~IsolatedWorker() {
  if (fd_ >= 0) ::close(fd_);
  if (pid_ > 0) {
    ::kill(pid_, SIGKILL);
    int status = 0;
    while (::waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
    }
  }
}

bool IsolatedWorker::read_some() {
  char buffer[65536];
  for (;;) {
    const ssize_t n = ::read(fd_, buffer, sizeof buffer);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    data_.append(buffer, static_cast<std::size_t>(n));
    return true;
  }
}

std::vector<IsolatedRunOutcome> IsolatedWorker::finish() {
  ::close(fd_);
  fd_ = -1;
  int status = 0;
  while (::waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
  }
  pid_ = -1;
  std::vector<IsolatedRunOutcome> outcomes;
  decode_run_outcomes(data_, outcomes);  // a frame cut short leaves its run Died
  data_.clear();
  const bool clean_exit = WIFEXITED(status) && WEXITSTATUS(status) == 0;
  if (!outcomes.empty() && outcomes.back().status == IsolatedRunOutcome::Status::Died) {
    outcomes.back().message = describe_worker_end(status);  // the run in flight
  } else if (!clean_exit && outcomes.size() < jobs_.size()) {
    // Died between runs: blame the next one, so that every worker makes progress.
    IsolatedRunOutcome next;
    next.job = jobs_[outcomes.size()];
    next.message = describe_worker_end(status);
    outcomes.push_back(std::move(next));
  }
  if (outcomes.empty()) {  // a clean exit before the first run: only when cancelled
    IsolatedRunOutcome first;
    first.job = jobs_.front();
    first.message = "worker ended before its first run (cancelled)";
    outcomes.push_back(std::move(first));
  }
  return outcomes;
}

void run_isolated_pool(const std::vector<int>& jobs, int batch, int parallel, const IsolatedRunBody& body,
                       std::size_t memory_limit_bytes, const std::atomic<bool>* cancel,
                       const IsolatedPoolCallbacks& callbacks) {
  batch = std::max(batch, 1);
  parallel = std::max(parallel, 1);
  if (const int threads = thread_count(); threads > 1)
    throw Error("--isolate: the host has " + std::to_string(threads) +
                " threads where it forks its worker processes, and a fork() beside other threads can leave a "
                "worker blocked on a lock for ever (an estgraph bug: please report it)");
  std::deque<std::vector<int>> waiting;  // batches not started; a dead worker's rest goes first
  for (std::size_t first = 0; first < jobs.size(); first += static_cast<std::size_t>(batch))
    waiting.emplace_back(jobs.begin() + static_cast<std::ptrdiff_t>(first),
                         jobs.begin() + static_cast<std::ptrdiff_t>(std::min(jobs.size(), first + batch)));
  std::vector<std::unique_ptr<IsolatedWorker>> running;
  std::vector<pollfd> polled;
  bool starting = true;
  for (;;) {
    while (starting && !waiting.empty() && running.size() < static_cast<std::size_t>(parallel)) {
      if (!callbacks.keep_starting()) {
        starting = false;
        break;
      }
      std::vector<int>& next = waiting.front();
      try {
        running.push_back(std::make_unique<IsolatedWorker>(next, body, memory_limit_bytes, cancel));
        waiting.pop_front();
      } catch (...) {
        const int job = next.front();
        next.erase(next.begin());
        if (next.empty()) waiting.pop_front();
        if (!callbacks.start_failed(job, std::current_exception())) starting = false;
      }
    }
    if (running.empty()) return;
    polled.clear();
    for (const auto& worker : running) polled.push_back(pollfd{worker->read_fd(), POLLIN, 0});
    if (::poll(polled.data(), polled.size(), -1) < 0) {
      if (errno == EINTR) continue;
      throw Error(std::string("--isolate: cannot wait for the worker processes (poll): ") + std::strerror(errno));
    }
    for (std::size_t i = polled.size(); i-- > 0;) {
      if (polled[i].revents == 0) continue;
      IsolatedWorker& worker = *running[i];
      if (worker.read_some()) continue;
      std::vector<IsolatedRunOutcome> outcomes = worker.finish();
      if (outcomes.size() < worker.jobs().size() && starting)
        waiting.emplace_front(worker.jobs().begin() + static_cast<std::ptrdiff_t>(outcomes.size()),
                              worker.jobs().end());
      running.erase(running.begin() + static_cast<std::ptrdiff_t>(i));
      for (IsolatedRunOutcome& outcome : outcomes)
        if (!callbacks.run_ended(outcome)) {
          starting = false;
          break;
        }
    }
  }
}

}  // namespace estgraph::framework
