#include "estgraph/navigation/gps_time.hpp"

#include <cmath>
#include <cstdio>

#include "estgraph/error.hpp"

namespace estgraph::navigation {
namespace {

// Days since 1970-01-01 of a proleptic Gregorian date (H. Hinnant, "chrono-compatible
// low-level date algorithms", days_from_civil).
long days_from_civil(long y, unsigned m, unsigned d) {
  y -= m <= 2;
  const long era = (y >= 0 ? y : y - 399) / 400;
  const unsigned yoe = static_cast<unsigned>(y - era * 400);
  const unsigned doy = (153 * (m + (m > 2 ? -3 : 9)) + 2) / 5 + d - 1;
  const unsigned doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
  return era * 146097 + static_cast<long>(doe) - 719468;
}

void civil_from_days(long z, int& year, int& month, int& day) {
  z += 719468;
  const long era = (z >= 0 ? z : z - 146096) / 146097;
  const unsigned doe = static_cast<unsigned>(z - era * 146097);
  const unsigned yoe = (doe - doe / 1460 + doe / 36524 - doe / 146096) / 365;
  const long y = static_cast<long>(yoe) + era * 400;
  const unsigned doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
  const unsigned mp = (5 * doy + 2) / 153;
  day = static_cast<int>(doy - (153 * mp + 2) / 5 + 1);
  month = static_cast<int>(mp < 10 ? mp + 3 : mp - 9);
  year = static_cast<int>(y + (month <= 2));
}

const long gps_epoch_days = days_from_civil(1980, 1, 6);

bool leap_year(int y) { return (y % 4 == 0 && y % 100 != 0) || y % 400 == 0; }

}  // namespace

GpsTime::GpsTime(int week, double seconds_of_week) : week_(week), seconds_(seconds_of_week) {
  if (!std::isfinite(seconds_)) return;
  const double weeks = std::floor(seconds_ / 604800.0);
  // Beyond this no int holds the week (and no file means it): refuse instead of overflowing.
  const double total = static_cast<double>(week_) + weeks;
  if (!(total >= -1e7 && total <= 1e7)) {
    char text[160];
    std::snprintf(text, sizeof text, "GPS time out of range: week %d + %g s is more than 10^7 weeks from the GPS epoch",
                  week, seconds_of_week);
    throw DataError(text);
  }
  if (weeks != 0.0) {
    week_ += static_cast<int>(weeks);
    seconds_ -= weeks * 604800.0;
  }
  if (seconds_ >= 604800.0) {  // rounding of a value just below a week boundary
    seconds_ -= 604800.0;
    ++week_;
  }
}

GpsTime GpsTime::from_calendar(const CalendarTime& c) {
  static const int month_days[12] = {31, 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
  const bool valid_month = c.month >= 1 && c.month <= 12;
  const int days_in_month =
      valid_month ? month_days[c.month - 1] + (c.month == 2 && leap_year(c.year) ? 1 : 0) : 0;
  if (!valid_month || c.day < 1 || c.day > days_in_month || c.hour < 0 || c.hour > 23 ||
      c.minute < 0 || c.minute > 59 || !(c.second >= 0.0) || !(c.second < 61.0)) {
    char text[160];
    std::snprintf(text, sizeof text, "invalid calendar time %04d-%02d-%02d %02d:%02d:%g", c.year,
                  c.month, c.day, c.hour, c.minute, c.second);
    throw DataError(text);
  }
  const long days = days_from_civil(c.year, static_cast<unsigned>(c.month),
                                    static_cast<unsigned>(c.day)) - gps_epoch_days;
  if (days < 0) {
    throw DataError("calendar time " + std::to_string(c.year) + "-" + std::to_string(c.month) +
                    "-" + std::to_string(c.day) + " is before the GPS epoch 1980-01-06");
  }
  const int week = static_cast<int>(days / 7);
  const double seconds = static_cast<double>(days % 7) * 86400.0 + c.hour * 3600.0 +
                         c.minute * 60.0 + c.second;
  return GpsTime(week, seconds);
}

GpsTime GpsTime::from_calendar(int year, int month, int day, int hour, int minute, double second) {
  return from_calendar(CalendarTime{year, month, day, hour, minute, second});
}

double GpsTime::seconds_since_epoch() const { return week_ * 604800.0 + seconds_; }

CalendarTime GpsTime::to_calendar() const {
  const int day_of_week = static_cast<int>(std::floor(seconds_ / 86400.0));
  double in_day = seconds_ - day_of_week * 86400.0;
  CalendarTime c;
  civil_from_days(gps_epoch_days + static_cast<long>(week_) * 7 + day_of_week, c.year, c.month,
                  c.day);
  c.hour = static_cast<int>(std::floor(in_day / 3600.0));
  in_day -= c.hour * 3600.0;
  c.minute = static_cast<int>(std::floor(in_day / 60.0));
  c.second = in_day - c.minute * 60.0;
  return c;
}

std::string GpsTime::str() const {
  const CalendarTime c = to_calendar();
  char text[128];
  std::snprintf(text, sizeof text, "%04d-%02d-%02d %02d:%02d:%06.3f GPST (week %d, %.3f s)", c.year,
                c.month, c.day, c.hour, c.minute, c.second, week_, seconds_);
  return text;
}

}  // namespace estgraph::navigation
