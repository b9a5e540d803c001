#include "estgraph/navigation/rinex_navigation_reader.hpp"

#include <cmath>
#include <cstdio>

#include "estgraph/error.hpp"
#include "rinex_text.hpp"
#include "rinex_version.hpp"

namespace estgraph::navigation {
namespace {

using detail::RinexTextFile;

void read_header(RinexTextFile& file, RinexNavigationData& data) {
  file.require_next("a RINEX header line 'RINEX VERSION / TYPE'");
  if (file.header_label() != "RINEX VERSION / TYPE") {
    file.fail("the first line to be the header line 'RINEX VERSION / TYPE'");
  }
  data.version = file.real(0, 9, "the RINEX version number");
  detail::check_supported_version(file, data.version);
  const std::string type = file.field(20, 1);
  if (type != "N") {
    file.fail("a navigation file ('N' in column 21; GLONASS 'G' and GEO 'H' files are not GPS)",
              file.field(20, 20));
  }
  if (data.version >= 3.0) {
    const std::string system = file.field(40, 1);
    if (system != "G" && system != "M") {
      file.fail("satellite system 'G' (GPS) or 'M' (mixed) in column 41", file.field(40, 20));
    }
  }
  bool have_alpha = false, have_beta = false;
  KlobucharParameters klobuchar;
  for (;;) {
    file.require_next("the header line 'END OF HEADER'");
    const std::string label = file.header_label();
    if (label == "END OF HEADER") break;
    if (data.version < 3.0 && (label == "ION ALPHA" || label == "ION BETA")) {
      // RINEX 2: 2X,4D12.4
      double* target = label == "ION ALPHA" ? klobuchar.alpha : klobuchar.beta;
      for (int k = 0; k < 4; ++k) target[k] = file.real(2 + 12 * k, 12, label + " value " + std::to_string(k + 1));
      (label == "ION ALPHA" ? have_alpha : have_beta) = true;
    } else if (data.version >= 3.0 && label == "IONOSPHERIC CORR") {
      // RINEX 3: A4,1X,4D12.4
      const std::string which = file.field(0, 4);
      if (which == "GPSA" || which == "GPSB") {
        double* target = which == "GPSA" ? klobuchar.alpha : klobuchar.beta;
        for (int k = 0; k < 4; ++k) target[k] = file.real(5 + 12 * k, 12, which + " value " + std::to_string(k + 1));
        (which == "GPSA" ? have_alpha : have_beta) = true;
      }
    } else if (label == "LEAP SECONDS") {
      data.leap_seconds = file.integer(0, 6, "the number of leap seconds");
    } else if (!detail::is_header_label(label)) {
      file.fail("a header line with its label in columns 61-80, or 'END OF HEADER'");
    }
  }
  if (have_alpha && have_beta) data.klobuchar = klobuchar;
}

// Broadcast orbit fields of a GPS record, in RINEX order after the epoch line.
void read_gps_record(RinexTextFile& file, RinexNavigationData& data, int prn, const GpsTime& toc,
                     const double clock[3], int first_column) {
  GpsEphemeris e;
  e.prn = prn;
  e.toc = toc;
  e.af0 = clock[0];
  e.af1 = clock[1];
  e.af2 = clock[2];
  e.source = file.where();
  char prn_text[8];
  std::snprintf(prn_text, sizeof prn_text, "G%02d", prn);
  double orbit[7][4];
  for (int line = 0; line < 7; ++line) {
    const std::string expected = std::string("broadcast orbit line ") + std::to_string(line + 1) +
                                 " of 7 of the record of " + prn_text;
    file.require_next(expected);
    if (!file.blank(0, first_column)) file.fail(expected + " (starting with " + std::to_string(first_column) + " blanks)");
    // The last line holds the transmission time and (optionally) the fit interval; spare
    // fields may be blank.
    const int fields = line == 6 ? 2 : 4;
    for (int k = 0; k < fields; ++k) {
      // Fields a receiver may leave blank: codes on L2, L2 P flag, IODC, fit interval.
      const bool required = !((line == 4 && (k == 1 || k == 3)) || (line == 5 && k == 3) ||
                              (line == 6 && k == 1));
      orbit[line][k] = file.real(first_column + 19 * k, 19,
                                 std::string(prn_text) + " orbit field " + std::to_string(4 * line + k + 1),
                                 !required);
    }
    if (line == 6) {
      orbit[6][2] = orbit[6][3] = 0.0;
    }
  }
  e.iode = static_cast<int>(std::lround(orbit[0][0]));
  e.crs = orbit[0][1];
  e.delta_n = orbit[0][2];
  e.m0 = orbit[0][3];
  e.cuc = orbit[1][0];
  e.eccentricity = orbit[1][1];
  e.cus = orbit[1][2];
  e.sqrt_a = orbit[1][3];
  const double toe_seconds = orbit[2][0];
  e.cic = orbit[2][1];
  e.omega0 = orbit[2][2];
  e.cis = orbit[2][3];
  e.i0 = orbit[3][0];
  e.crc = orbit[3][1];
  e.omega = orbit[3][2];
  e.omega_dot = orbit[3][3];
  e.idot = orbit[4][0];
  e.codes_on_l2 = static_cast<int>(std::lround(orbit[4][1]));
  e.week = static_cast<int>(std::lround(orbit[4][2]));
  e.l2p_data_flag = static_cast<int>(std::lround(orbit[4][3]));
  e.accuracy = orbit[5][0];
  e.health = static_cast<int>(std::lround(orbit[5][1]));
  e.tgd = orbit[5][2];
  e.iodc = static_cast<int>(std::lround(orbit[5][3]));
  const double transmission_seconds = orbit[6][0];
  e.fit_interval = orbit[6][1];

  const std::string record = std::string("record of ") + prn_text + " at " + e.source;
  if (!(e.sqrt_a > 1000.0)) {
    throw DataError(e.source + ": expected sqrt(A) > 1000 m^0.5 in the " + record + " (got " +
                    std::to_string(e.sqrt_a) + ")");
  }
  if (!(e.eccentricity >= 0.0 && e.eccentricity < 1.0)) {
    throw DataError(e.source + ": expected eccentricity in [0, 1) in the " + record + " (got " +
                    std::to_string(e.eccentricity) + ")");
  }
  if (!(orbit[4][2] >= 0.5 && orbit[4][2] < 1e6) ||
      !(toe_seconds >= 0.0 && toe_seconds < gps_seconds_per_week_limit())) {
    char got[96];
    std::snprintf(got, sizeof got, "week %.10g, toe %.10g", orbit[4][2], toe_seconds);
    throw DataError(e.source + ": expected a GPS week in 1..999999 and toe in [0, 604800) s in the " +
                    record + " (got " + got + ")");
  }
  e.toe = GpsTime(e.week, toe_seconds);
  // The week field is the week of toe; toc and the transmission time may lie in the
  // neighbouring week (records near a week boundary), so bring them within half a week.
  try {
    e.transmission_time = GpsTime(e.week, transmission_seconds);
  } catch (const DataError& error) {
    throw DataError(e.source + ": expected a transmission time in seconds of the GPS week in the " + record +
                    " (" + error.what() + ")");
  }
  const double ttr_offset = e.transmission_time - e.toe;
  if (ttr_offset > 302400.0) e.transmission_time = e.transmission_time - 604800.0;
  if (ttr_offset < -302400.0) e.transmission_time = e.transmission_time + 604800.0;
  data.ephemerides.push_back(e);
}

GpsTime epoch_time(RinexTextFile& file, int year, int month, int day, int hour, int minute,
                   double second) {
  try {
    return GpsTime::from_calendar(year, month, day, hour, minute, second);
  } catch (const DataError& error) {
    file.fail(std::string("a valid epoch time (") + error.what() + ")", file.field(0, 23));
  }
}

}  // namespace

RinexNavigationData read_rinex_navigation_header(const std::string& path) {
  RinexTextFile file(path, "the RINEX navigation file");
  RinexNavigationData data;
  data.path = path;
  read_header(file, data);
  return data;
}

RinexNavigationData read_rinex_navigation(const std::string& path) {
  RinexTextFile file(path, "the RINEX navigation file");
  RinexNavigationData data;
  data.path = path;
  read_header(file, data);
  bool have_line = file.next();
  while (have_line) {
    if (file.line().find_first_not_of(' ') == std::string::npos) {  // blank line
      have_line = file.next();
      continue;
    }
    if (data.version < 3.0) {
      // RINEX 2: I2,1X,I2.2,1X,I2,1X,I2,1X,I2,1X,I2,F5.1,3D19.12
      const int prn = file.integer(0, 2, "a satellite PRN (I2)");
      if (prn < 1 || prn > 32) file.fail("a GPS PRN 1-32 in columns 1-2", file.field(0, 2));
      int year = file.integer(3, 2, "the year (I2)");
      year += year < 80 ? 2000 : 1900;
      const int month = file.integer(6, 2, "the month");
      const int day = file.integer(9, 2, "the day");
      const int hour = file.integer(12, 2, "the hour");
      const int minute = file.integer(15, 2, "the minute");
      const double second = file.real(17, 5, "the second");
      const double clock[3] = {file.real(22, 19, "the clock bias af0"),
                               file.real(41, 19, "the clock drift af1"),
                               file.real(60, 19, "the clock drift rate af2")};
      const GpsTime toc = epoch_time(file, year, month, day, hour, minute, second);
      read_gps_record(file, data, prn, toc, clock, 3);
      have_line = file.next();
    } else {
      // RINEX 3: A1,I2.2,1X,I4,5(1X,I2.2),3D19.12
      const char system = file.line()[0];
      if (system == ' ') file.fail("a record starting with a satellite system letter in column 1");
      if (system != 'G') {
        ++data.skipped_records;
        // Continuation lines of any system start with blanks; the next record does not.
        while ((have_line = file.next())) {
          if (!file.line().empty() && file.line()[0] != ' ') break;
        }
        continue;
      }
      const int prn = file.integer(1, 2, "a satellite number (I2)");
      if (prn < 1 || prn > 32) file.fail("a GPS PRN 1-32 in columns 2-3", file.field(0, 3));
      const int year = file.integer(4, 4, "the year (I4)");
      const int month = file.integer(9, 2, "the month");
      const int day = file.integer(12, 2, "the day");
      const int hour = file.integer(15, 2, "the hour");
      const int minute = file.integer(18, 2, "the minute");
      const int second = file.integer(21, 2, "the second");
      const double clock[3] = {file.real(23, 19, "the clock bias af0"),
                               file.real(42, 19, "the clock drift af1"),
                               file.real(61, 19, "the clock drift rate af2")};
      const GpsTime toc = epoch_time(file, year, month, day, hour, minute, second);
      read_gps_record(file, data, prn, toc, clock, 4);
      have_line = file.next();
    }
  }
  return data;
}

}  // namespace estgraph::navigation
