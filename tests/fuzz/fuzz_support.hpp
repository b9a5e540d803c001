#pragma once
// Shared by the fuzz harnesses (one .cpp per target, each defining LLVMFuzzerTestOneInput):
// the input as text, and as a file for the readers that take a path (a per-process temporary
// file, rewritten for every input). An estgraph::Error is the expected outcome of bad input;
// anything else that escapes (another exception, a crash, a sanitizer report) is a bug, so the
// harnesses catch estgraph::Error only.

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

namespace estgraph_fuzz {

inline std::string text_of(const std::uint8_t* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

/// <TMPDIR>/estgraph-fuzz-<pid>: this process's input files, removed at exit.
inline std::filesystem::path folder_of_this_process() {
  const char* tmp = std::getenv("TMPDIR");
  return std::filesystem::path(tmp != nullptr && *tmp != '\0' ? tmp : "/tmp") /
         ("estgraph-fuzz-" + std::to_string(::getpid()));
}

/// Writes `text` to folder_of_this_process()/<name> and returns that path.
inline std::filesystem::path input_file(const std::string& name, const std::string& text) {
  static const std::filesystem::path folder = [] {
    std::filesystem::path f = folder_of_this_process();
    std::filesystem::create_directories(f);
    std::atexit([] {  // libFuzzer and the replayer both end through exit()
      std::error_code ignored;
      std::filesystem::remove_all(folder_of_this_process(), ignored);
    });
    return f;
  }();
  const std::filesystem::path path = folder / name;
  std::ofstream(path, std::ios::binary | std::ios::trunc) << text;
  return path;
}

}  // namespace estgraph_fuzz
