#pragma once
/// \file run_reporter.hpp
/// The host's Reporter: one per run. It forwards progress to the ProgressDisplay and keeps
/// the run's warnings (each distinct message once), counters and (with --profile) its
/// RunProfile, which the runner merges in run-index order so that totals do not depend on the
/// thread schedule.

#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "estgraph/framework/run_profile.hpp"
#include "estgraph/run_context.hpp"

namespace estgraph::framework {

class ProgressDisplay;

class RunReporter final : public Reporter {
 public:
  explicit RunReporter(ProgressDisplay* display = nullptr);
  ~RunReporter() override;

  void progress(const std::string& node, std::int64_t done, std::int64_t total, const std::string& status) override;
  void warning(const std::string& node, const std::string& message) override;
  void count(const std::string& node, const std::string& counter, double increment) override;

  /// Takes over the warnings and counters a run reported in a worker process (--isolate).
  void restore(const std::vector<std::pair<std::string, std::string>>& warnings,
               const std::map<std::string, double>& counters);

  /// The run's profile (--profile; run_profile.hpp), set once the run completed.
  void keep_profile(RunProfile profile) { profile_ = std::move(profile); }
  const std::optional<RunProfile>& profile() const { return profile_; }

  /// (node, message), in the order first reported, without repeats.
  const std::vector<std::pair<std::string, std::string>>& warnings() const { return warnings_; }
  /// "node.counter" -> sum.
  const std::map<std::string, double>& counters() const { return counters_; }

 private:
  ProgressDisplay* display_;
  std::mutex mutex_;  // plugins may report from their own threads
  std::vector<std::pair<std::string, std::string>> warnings_;
  std::map<std::string, double> counters_;
  std::optional<RunProfile> profile_;
};

}  // namespace estgraph::framework
