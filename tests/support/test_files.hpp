#pragma once
/// \file test_files.hpp
/// Small file and process helpers the framework tests share: a file's whole content, a
/// command's output and exit status, and clearing a results folder the runner would refuse.

#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace estgraph::testing {

/// The whole of `path`, bytes as they are ("" if it cannot be opened).
inline std::string read_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

/// Writes `text` to `path` as it is (bytes, no newline translation); returns `path`.
inline std::filesystem::path write_file(const std::filesystem::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

struct ShellResult {
  int exit_code = -1;  ///< the command's status, 128 + signal if a signal ended it; -1 if it did not start
  std::string output;  ///< what it wrote to stdout (and to stderr if the command redirects it)
};

/// Runs `command` with /bin/sh (popen) and waits for it.
inline ShellResult run_shell(const std::string& command) {
  ShellResult result;
  FILE* pipe = ::popen(command.c_str(), "r");
  if (pipe == nullptr) return result;
  char buffer[4096];
  std::size_t n;
  while ((n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0) result.output.append(buffer, n);
  const int status = ::pclose(pipe);
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return result;
}

/// Removes `folder` and the `.failed` / `.interrupted` folders a failed or interrupted campaign
/// of it leaves beside it, so that a test's campaign starts from nothing (a folder left by an
/// older estgraph has no marker and would be refused).
inline void remove_results_folders(const std::filesystem::path& folder) {
  for (const char* suffix : {"", ".failed", ".interrupted"}) std::filesystem::remove_all(folder.string() + suffix);
}

}  // namespace estgraph::testing
