#pragma once
/// \file trajectory_text_file.hpp
/// Recorded paths in delimited text (CSV and the like) with declared columns, read into
/// TrajectorySamples (sampled_trajectory.hpp). Column names carry their unit, never guessed:
///
///   t                       time, s (× time_scale + time_offset)
///   lat_deg | lat_rad       geodetic latitude
///   lon_deg | lon_rad       longitude
///   h                       height above the WGS-84 ellipsoid, m
///   roll_deg | roll_rad, pitch_deg | pitch_rad, yaw_deg | yaw_rad
///                           attitude of the body (z-y-x Euler angles of C_b_n), optional:
///                           all three or none
///   -                       a field to ignore
///
/// Lines of `header_lines` at the top, empty lines and lines starting with `comment` are
/// skipped. A row with the wrong number of fields or a field that is not a number is a
/// DataError naming file:line and the field; so are time going backwards and duplicate stamps
/// (checked by SampledTrajectory with the rows' file:line).

#include <string>
#include <vector>

#include "estgraph/navigation/sampled_trajectory.hpp"

namespace estgraph::navigation {

enum class TrajectoryField { Time, Latitude, Longitude, Height, Roll, Pitch, Yaw, Ignored };

struct TrajectoryColumn {
  TrajectoryField field = TrajectoryField::Ignored;
  double factor = 1.0;  ///< to SI (rad, m, s before time_scale)
};

/// Parses a column name (see the file comment); throws ConfigError listing the names.
TrajectoryColumn parse_trajectory_column(const std::string& name);

struct TrajectoryTextFormat {
  std::vector<TrajectoryColumn> columns;  ///< one per field of a row
  char delimiter = ',';                   ///< ' ' or '\t': runs of blanks separate fields
  char comment = '#';
  int header_lines = 0;
  double time_scale = 1.0;   ///< s per unit of the time field
  double time_offset = 0.0;  ///< s, added after scaling

  /// Throws ConfigError when t, latitude, longitude or height is missing or repeated, the
  /// attitude is incomplete, or a number is out of range.
  void validate() const;
  bool has_attitude() const;
};

/// The samples of `path`, each with where = "path:line". Throws DataError on an unreadable
/// file or a malformed row.
std::vector<TrajectorySample> read_trajectory_text_file(const std::string& path, const TrajectoryTextFormat& format);
/// The same from text in memory (`path` only names it in messages).
std::vector<TrajectorySample> parse_trajectory_text(const std::string& text, const std::string& path,
                                                    const TrajectoryTextFormat& format);

}  // namespace estgraph::navigation
