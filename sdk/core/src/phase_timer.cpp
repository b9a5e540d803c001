#include "estgraph/phase_timer.hpp"

namespace estgraph {

namespace {
// In the SDK library, so that the host and every plugin library see the same variable.
thread_local PhaseRecorder* t_recorder = nullptr;
}  // namespace

PhaseRecorder::~PhaseRecorder() = default;

PhaseRecorder* thread_phase_recorder() noexcept { return t_recorder; }

PhaseRecorder* bind_thread_phase_recorder(PhaseRecorder* recorder) noexcept {
  PhaseRecorder* previous = t_recorder;
  t_recorder = recorder;
  return previous;
}

}  // namespace estgraph
