#pragma once
/// \file run_context.hpp
/// What the host gives a plugin for one call: its seed, where to report progress and
/// diagnostics, and whether the user asked to stop. Plugins never print: they report here and
/// the host decides what reaches the terminal and the results folder.

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>

namespace estgraph {

/// Receives progress and diagnostics from a plugin. Implemented by the host.
class Reporter {
 public:
  virtual ~Reporter();
  /// Progress of a long task, e.g. EM iteration `done` of at most `total` (0 = unknown).
  virtual void progress(const std::string& node, std::int64_t done, std::int64_t total,
                        const std::string& status) = 0;
  /// A warning the user should see once (e.g. "3 covariance repairs at epochs 10, 11, 57").
  virtual void warning(const std::string& node, const std::string& message) = 0;
  /// A named counter added to the run's diagnostics ("cholesky_repairs", "em_iterations").
  virtual void count(const std::string& node, const std::string& counter, double increment) = 0;
};

/// A Reporter that drops everything (for tests and library use).
class NullReporter final : public Reporter {
 public:
  ~NullReporter() override;
  void progress(const std::string&, std::int64_t, std::int64_t, const std::string&) override;
  void warning(const std::string&, const std::string&) override;
  void count(const std::string&, const std::string&, double) override;
};

struct RunContext {
  std::uint64_t seed = 0;          ///< this node's seed for this run (see Random::derive)
  int run_index = 0;               ///< Monte Carlo run, 0-based
  std::string node;                ///< graph node name of the plugin being called
  Reporter* reporter = nullptr;    ///< never null when called by the host
  const std::atomic<bool>* cancel = nullptr;  ///< set by the host on Ctrl-C; may be null
  std::filesystem::path output_directory;     ///< this run's results folder (sinks write here)
  /// Threads this call may keep busy, itself included: 1 + the cores the host leaves idle
  /// for it (a single run on a 4-core machine: 4; a campaign with a run on every core: 1). A
  /// plugin may split a long task (reading a large file, formatting a long result) over that
  /// many threads of its own; it must never use more, and its results must not depend on it.
  int threads = 1;

  bool cancelled() const { return cancel != nullptr && cancel->load(std::memory_order_relaxed); }
  void progress(std::int64_t done, std::int64_t total, const std::string& status = {}) const;
  void warning(const std::string& message) const;
  void count(const std::string& counter, double increment = 1.0) const;
};

}  // namespace estgraph
