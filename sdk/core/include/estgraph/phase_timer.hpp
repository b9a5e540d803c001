#pragma once
/// \file phase_timer.hpp
/// Named phases inside a plugin's work, for the run profile (`estgraph run --profile`,
/// docs/profiling.md). A plugin marks a phase with a scope:
///
///     void MyModel::bind(DataSetPtr data) {
///       { estgraph::PhaseTimer phase("read"); read(*data); }
///       estgraph::PhaseTimer phase("discretisation");
///       discretise();
///     }
///
/// The host times every node call itself (generate(), bind(), run(), consume()); a PhaseTimer
/// splits that time further. Phases nest: a PhaseTimer opened inside another one is recorded
/// under it (profile.csv "outer/inner"). The time is the monotonic wall clock
/// (std::chrono::steady_clock) of the calling thread.
///
/// Why a thread-bound recorder and not a RunContext member: bind() and the SDK's own library
/// code (e.g. the INS linearisation in estgraph::navigation) receive no RunContext. The host
/// binds its recorder to the thread it calls the plugin on, for the duration of that call; a
/// PhaseTimer on another thread (a plugin's own worker threads) records nothing.
///
/// Cost: without --profile (no recorder bound) a PhaseTimer is one call that reads a
/// thread-local pointer, and a null check — it reads no clock and allocates nothing — so it may
/// stay in release code. With
/// --profile each phase costs two clock reads and a short lookup; mark phases of at least
/// microseconds (per bind, per pass), not per epoch.
///
/// A PhaseTimer must end within the plugin call that opened it (a local, not a member kept
/// across calls).
///
/// Names: 1 to 64 printable ASCII characters without '/', ',' or '"' (the recorder copies a
/// name the first time it sees it in a run; the pointer need not outlive the PhaseTimer). With --profile a name outside these
/// rules fails the run with an error naming the node (the name is not checked otherwise).

#include <chrono>

namespace estgraph {

/// Receives the phases of the node being called. Implemented by the host.
class PhaseRecorder {
 public:
  virtual ~PhaseRecorder();
  /// A phase `name` starts (nested in the phase open on this thread, if any); returns a token
  /// for end_phase().
  virtual int begin_phase(const char* name) noexcept = 0;
  /// The phase of `token` ended after `seconds`.
  virtual void end_phase(int token, double seconds) noexcept = 0;
};

/// The recorder bound to the calling thread, or nullptr (no profiling).
PhaseRecorder* thread_phase_recorder() noexcept;
/// Host side: binds `recorder` (nullptr: none) to the calling thread; returns the previous one.
PhaseRecorder* bind_thread_phase_recorder(PhaseRecorder* recorder) noexcept;

/// Times the scope it lives in as phase `name` (see the file comment).
class PhaseTimer {
 public:
  explicit PhaseTimer(const char* name) noexcept : recorder_(thread_phase_recorder()) {
    if (recorder_ != nullptr) {
      token_ = recorder_->begin_phase(name);
      start_ = std::chrono::steady_clock::now();
    }
  }
  ~PhaseTimer() { stop(); }
  PhaseTimer(const PhaseTimer&) = delete;
  PhaseTimer& operator=(const PhaseTimer&) = delete;

  /// Ends the phase before the scope does (later calls do nothing).
  void stop() noexcept {
    if (recorder_ == nullptr) return;
    recorder_->end_phase(token_, std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count());
    recorder_ = nullptr;
  }

 private:
  PhaseRecorder* recorder_;
  int token_ = -1;
  std::chrono::steady_clock::time_point start_{};
};

}  // namespace estgraph
