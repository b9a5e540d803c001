#pragma once
/// \file position_fixes_sink.hpp
/// `sink.position_fixes`: writes the position solutions of upstream data sets that carry the
/// series "gnss.spp" (source.gnss_spp) as
///   <node>_fixes.csv  every epoch: the series' columns (+ north/east/up error vs the reference)
///   <node>.pos        valid fixes in RTKLIB .pos layout (GPST, lat/lon/height, Q = 5, ns, sdn/sde/sdu)
/// and, when a reference RTKLIB .pos file is given (e.g. an RTK solution), the metrics
/// common_epochs, rms_north, rms_east, rms_up, rms_horizontal, rms_3d, max_horizontal [m] over
/// the epochs matched in time (within time_tolerance) to reference epochs of accepted quality
/// (default Q = 1, fixed), errors in the local north/east/up frame of the reference position.
/// Always: epochs, fixes (epochs with a solution). With several upstream nodes the metric names
/// are prefixed "<node>.".
/// An upstream filter/smoother/learner chain over an INS error-state model (states 6..8 = dlat,
/// dlon, dh: model.tight_ins_gps, model.loose_ins_gps) is written and compared the same way: its
/// antenna positions = nominal INS at the model's linearisation point + δp̂ (smoothed when the
/// chain has a smoother), lever arm from attribute gnss.lever_arm
/// (navigation/ins_error_state_solution.hpp); `satellites` = m_t of the epoch. Such chains also
/// give epochs_below_4_satellites, fixes_below_4_satellites, common_epochs_below_4_satellites and
/// rms_horizontal_below_4_satellites.

#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "estgraph/navigation/rtklib_solution_file.hpp"
#include "estgraph/plugin.hpp"
#include "estgraph/sink.hpp"

namespace estgraph::plugins {

class PositionFixesSink final : public Sink {
 public:
  static PluginManifest manifest();
  explicit PositionFixesSink(const Parameters& params);
  void consume(const std::vector<ChainResult>& inputs, const RunContext& context, Metrics& metrics) override;

 private:
  const navigation::RtklibSolution* reference();

  std::string reference_path_;
  std::vector<int> reference_quality_;
  double time_tolerance_ = 0.05;
  bool write_csv_ = true, write_pos_ = true;
  std::mutex mutex_;
  std::optional<navigation::RtklibSolution> reference_;
};

}  // namespace estgraph::plugins
