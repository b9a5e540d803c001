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

namespace estgraph::framework {

namespace {

// Frames on the pipe: one tag byte, then the tag's fields. Strings are a uint32 length and
// the bytes; numbers their native bytes (same machine, same binary).
constexpr char kJobStarted = 'J';   // int32 job
constexpr char kNodeStarted = 'N';  // int32 node
constexpr char kCompleted = 'R';    // metrics, warnings, counters, profile (flag byte, then RunProfile)
constexpr char kThrew = 'F';        // int32 run, string node, string message

void put_u32(std::string& out, std::uint32_t v) { out.append(reinterpret_cast<const char*>(&v), sizeof v); }
void put_string(std::string& out, const std::string& s) {
  put_u32(out, static_cast<std::uint32_t>(s.size()));
  out += s;
}
void put_double(std::string& out, double v) { out.append(reinterpret_cast<const char*>(&v), sizeof v); }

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

class Reader {
 public:
  explicit Reader(const std::string& data) : data_(data) {}
  bool done() const { return at_ >= data_.size(); }
  bool get(void* out, std::size_t size) {
    if (data_.size() - at_ < size) return false;
    std::memcpy(out, data_.data() + at_, size);
    at_ += size;
    return true;
  }
  bool get_string(std::string& out) {
    std::uint32_t size = 0;
    if (!get(&size, sizeof size) || data_.size() - at_ < size) return false;
    out.assign(data_, at_, size);
    at_ += size;
    return true;
  }

 private:
  const std::string& data_;
  std::size_t at_ = 0;
};

void put_numbers(std::string& out, const std::map<std::string, double>& numbers) {
  put_u32(out, static_cast<std::uint32_t>(numbers.size()));
  for (const auto& [name, value] : numbers) {
    put_string(out, name);
    put_double(out, value);
  }
}

bool get_numbers(Reader& in, std::map<std::string, double>& numbers) {
  std::uint32_t count = 0;
  if (!in.get(&count, sizeof count)) return false;
  for (std::uint32_t i = 0; i < count; ++i) {
    std::string name;
    double value = 0;
    if (!in.get_string(name) || !in.get(&value, sizeof value)) return false;
    numbers.emplace(std::move(name), value);
  }
  return true;
}

std::string encode_completed(const Metrics& metrics, const RunReporter& reporter) {
  std::string out(1, kCompleted);
  put_numbers(out, metrics);
  put_u32(out, static_cast<std::uint32_t>(reporter.warnings().size()));
  for (const auto& [node, message] : reporter.warnings()) {
    put_string(out, node);
    put_string(out, message);
  }
  put_numbers(out, reporter.counters());
  const std::optional<RunProfile>& profile = reporter.profile();
  out += profile ? '\1' : '\0';
  if (profile) {
    put_double(out, profile->run_seconds);
    put_u32(out, static_cast<std::uint32_t>(profile->samples.size()));
    for (const ProfileSample& sample : profile->samples) {
      const std::int32_t node = sample.node;
      const std::int64_t calls = sample.calls;
      out.append(reinterpret_cast<const char*>(&node), sizeof node);
      put_string(out, sample.phase);
      out.append(reinterpret_cast<const char*>(&calls), sizeof calls);
      put_double(out, sample.seconds);
    }
  }
  return out;
}

bool get_profile(Reader& in, std::optional<RunProfile>& profile) {
  char present = 0;
  if (!in.get(&present, 1)) return false;
  if (present == 0) return true;
  RunProfile p;
  std::uint32_t count = 0;
  if (!in.get(&p.run_seconds, sizeof p.run_seconds) || !in.get(&count, sizeof count)) return false;
  for (std::uint32_t i = 0; i < count; ++i) {
    ProfileSample sample;
    std::int32_t node = -1;
    std::int64_t calls = 0;
    if (!in.get(&node, sizeof node) || !in.get_string(sample.phase) || !in.get(&calls, sizeof calls) ||
        !in.get(&sample.seconds, sizeof sample.seconds))
      return false;
    sample.node = node;
    sample.calls = calls;
    p.samples.push_back(std::move(sample));
  }
  profile = std::move(p);
  return true;
}

std::string encode_threw(int run, const std::string& node, const std::string& message) {
  std::string out(1, kThrew);
  const std::int32_t r = run;
  out.append(reinterpret_cast<const char*>(&r), sizeof r);
  put_string(out, node);
  put_string(out, message);
  return out;
}

/// Parses what the worker sent into `outcomes` (one per 'J' frame; the last one stays Died
/// if its run did not end); false if the stream is cut short (the worker died mid-frame).
bool decode(const std::string& data, std::vector<IsolatedRunOutcome>& outcomes) {
  Reader in(data);
  while (!in.done()) {
    char tag = 0;
    in.get(&tag, 1);
    if (tag == kJobStarted) {
      std::int32_t job = -1;
      if (!in.get(&job, sizeof job)) return false;
      outcomes.emplace_back().job = job;
      continue;
    }
    if (outcomes.empty()) return false;
    IsolatedRunOutcome& outcome = outcomes.back();
    if (tag == kNodeStarted) {
      std::int32_t node = -1;
      if (!in.get(&node, sizeof node)) return false;
      outcome.last_node = node;
    } else if (tag == kCompleted) {
      std::uint32_t count = 0;
      if (!get_numbers(in, outcome.metrics) || !in.get(&count, sizeof count)) return false;
      for (std::uint32_t i = 0; i < count; ++i) {
        std::pair<std::string, std::string> w;
        if (!in.get_string(w.first) || !in.get_string(w.second)) return false;
        outcome.warnings.push_back(std::move(w));
      }
      if (!get_numbers(in, outcome.counters) || !get_profile(in, outcome.profile)) return false;
      outcome.status = IsolatedRunOutcome::Status::Completed;
    } else if (tag == kThrew) {
      std::int32_t run = -1;
      if (!in.get(&run, sizeof run) || !in.get_string(outcome.error_node) || !in.get_string(outcome.message))
        return false;
      outcome.error_run = run;
      outcome.status = IsolatedRunOutcome::Status::Threw;
    } else {
      return false;
    }
  }
  return true;
}

void send_int(int fd, char tag, int value) {
  std::string frame(1, tag);
  const std::int32_t v = value;
  frame.append(reinterpret_cast<const char*>(&v), sizeof v);
  write_all(fd, frame);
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
      send_int(fd, kJobStarted, jobs.front());
      write_all(fd, encode_threw(-1, "", std::string("cannot set the worker's memory limit: ") + std::strerror(errno)));
      _exit(0);
    }
  }
  const IsolatedRunChannel channel(fd);
  for (int job : jobs) {
    if (cancel != nullptr && cancel->load()) break;
    send_int(fd, kJobStarted, job);
    std::string report;
    try {
      RunReporter reporter;
      Metrics metrics;
      body(job, channel, reporter, metrics);
      report = encode_completed(metrics, reporter);
    } catch (const RunError& e) {
      report = encode_threw(e.run(), e.node(), e.what());
    } catch (const std::exception& e) {
      report = encode_threw(-1, "", e.what());
    } catch (...) {
      report = encode_threw(-1, "", "unknown exception (not derived from std::exception)");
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

void IsolatedRunChannel::node_started(int node) const { send_int(fd_, kNodeStarted, node); }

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
  decode(data_, outcomes);  // a frame cut short leaves its run Died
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

std::vector<IsolatedRunOutcome> run_isolated(const std::vector<int>& jobs, const IsolatedRunBody& body,
                                             std::size_t memory_limit_bytes, const std::atomic<bool>* cancel) {
  IsolatedWorker worker(jobs, body, memory_limit_bytes, cancel);
  while (worker.read_some()) {
  }
  return worker.finish();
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
