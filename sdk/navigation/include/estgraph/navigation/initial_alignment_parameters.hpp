#pragma once
/// \file initial_alignment_parameters.hpp
/// The plugin parameters of an initial alignment from the data (initial_alignment.hpp), shared
/// by the sources that read an IMU log with GNSS (source.ins_gnss_files, source.ins_gnss_rinex):
///   lever_arm [m, body axes forward/right/down, IMU → antenna], static_interval [s after the
///   first IMU row; detected when absent], static_displacement [m], initial_heading_deg [deg],
///   heading_baseline [m], alignment_accelerometer_bias_sigma [m/s²].

#include <optional>
#include <utility>

#include "estgraph/navigation/initial_alignment.hpp"
#include "estgraph/parameter_schema.hpp"
#include "estgraph/parameters.hpp"

namespace estgraph::navigation {

struct AlignmentParameters {
  AlignmentOptions options;  ///< static_interval left empty: it is relative, see below
  /// [start, end] seconds after the first IMU row, when declared.
  std::optional<std::pair<double, double>> static_interval_after_start;
};

/// Declares the parameters above; `static_displacement` defaults to `default_static_displacement`
/// (raise it for single-point fixes, which wander by metres while the receiver stands still).
void add_alignment_parameters(ParameterSchema& schema, double default_static_displacement = 0.1);
/// Reads them; ConfigError (through params.fail) naming the parameter on a bad value.
AlignmentParameters alignment_parameters(const Parameters& params);

}  // namespace estgraph::navigation
