#pragma once
/// \file rtklib_solution_file.hpp
/// RTKLIB position solution files (".pos", as written by rnx2rtkp/rtkpost/rtknavi): reading
/// (reference trajectories, rnx2rtkp output) and writing (estgraph solutions in the same
/// layout). Supported: time as "yyyy/mm/dd hh:mm:ss.sss" or "week tow", GPST; positions as
/// latitude/longitude/height (deg, deg, m, ellipsoidal) or x/y/z-ECEF (m); the standard columns
/// that follow (Q, ns, three standard deviations, three covariance-like terms, age, ratio, ...).

#include <Eigen/Core>
#include <iosfwd>
#include <limits>
#include <string>
#include <vector>

#include "estgraph/navigation/gps_time.hpp"

namespace estgraph::navigation {

struct PositionFix {
  GpsTime time;
  Eigen::Vector3d r_e = Eigen::Vector3d::Zero();  ///< ECEF, m
  int quality = 0;     ///< RTKLIB Q: 1 fix, 2 float, 3 SBAS, 4 DGPS, 5 single, 6 PPP
  int satellites = 0;  ///< ns
  /// The file's sdn/sde/sdu (llh files) or sdx/sdy/sdz (xyz files), m; NaN when absent.
  Eigen::Vector3d sigma = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  /// Velocity vn/ve/vu (m/s) and its sdvn/sdve/sdvu of the columns after `ratio` (demo5 and
  /// later write them); NaN when absent.
  Eigen::Vector3d v_neu = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  Eigen::Vector3d sigma_v = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
};

struct RtklibSolution {
  std::string path;
  bool geodetic = true;  ///< positions were given as lat/lon/height
  std::vector<PositionFix> fixes;
};

/// Throws DataError("<file>:<line>: expected ... (got '...')") on malformed lines.
RtklibSolution read_rtklib_solution(const std::string& path);

/// Writes `fixes` as an RTKLIB-style .pos file with latitude/longitude/height columns
/// ("%  GPST  latitude(deg) longitude(deg)  height(m)  Q  ns  sdn(m) sde(m) sdu(m)"), preceded
/// by `comments` (one "% " line each). sigma is written as given (NEU, m).
void write_rtklib_solution(std::ostream& out, const std::vector<PositionFix>& fixes,
                           const std::vector<std::string>& comments);

/// Index of the fix nearest in time to t within `tolerance` seconds, or -1. `fixes` must be
/// sorted by time.
int nearest_fix(const std::vector<PositionFix>& fixes, const GpsTime& t, double tolerance);

}  // namespace estgraph::navigation
