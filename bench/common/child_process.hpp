#pragma once
/// \file child_process.hpp
/// Runs a program as a child process with stdout to /dev/null and returns its resource usage
/// (getrusage of the child: CPU time, peak resident set ru_maxrss in KiB, page faults).
///
/// A spawned child starts in the caller's memory, and exec keeps the high-water mark of the
/// memory it replaces: ru_maxrss is at least the caller's own peak so far. Measure children
/// before the caller grows.

#include <fcntl.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

extern char** environ;

namespace bench {

struct ChildOutcome {
  int status = 0;  ///< as wait4 gives it
  rusage usage{};
  bool succeeded() const { return WIFEXITED(status) && WEXITSTATUS(status) == 0; }
};

/// arguments[0] is the executable's path. Throws std::runtime_error when it cannot start.
inline ChildOutcome run_child(std::vector<std::string> arguments) {
  std::vector<char*> argv;
  for (std::string& a : arguments) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  pid_t pid = 0;
  const int started = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (started != 0) throw std::runtime_error("cannot start " + arguments[0] + ": " + std::strerror(started));
  ChildOutcome outcome;
  if (wait4(pid, &outcome.status, 0, &outcome.usage) != pid)
    throw std::runtime_error("wait4 for " + arguments[0] + ": " + std::strerror(errno));
  return outcome;
}

}  // namespace bench
