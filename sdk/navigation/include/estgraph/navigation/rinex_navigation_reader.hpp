#pragma once
/// \file rinex_navigation_reader.hpp
/// Reads GPS broadcast ephemerides from RINEX navigation files: RINEX 2.xx GPS navigation
/// ("N") files and RINEX 3.xx GPS or mixed ("N", system G or M) files. Records of other
/// systems in a mixed file are skipped. Klobuchar parameters are taken from the header when
/// present (RINEX 2 "ION ALPHA"/"ION BETA", RINEX 3 "IONOSPHERIC CORR" GPSA/GPSB).
///
/// A malformed or truncated file throws DataError("<file>:<line>: expected ... (got '...')").

#include <optional>
#include <string>
#include <vector>

#include "estgraph/navigation/gps_ephemeris.hpp"

namespace estgraph::navigation {

struct RinexNavigationData {
  std::string path;
  double version = 0.0;                    ///< e.g. 2.10, 3.04
  std::vector<GpsEphemeris> ephemerides;   ///< GPS records in file order
  std::optional<KlobucharParameters> klobuchar;  ///< when both α and β are in the header
  std::optional<int> leap_seconds;
  int skipped_records = 0;                 ///< records of other systems (mixed files)
};

RinexNavigationData read_rinex_navigation(const std::string& path);
/// The header only (`ephemerides` stays empty; no record is read): for checks before a run.
RinexNavigationData read_rinex_navigation_header(const std::string& path);

}  // namespace estgraph::navigation
