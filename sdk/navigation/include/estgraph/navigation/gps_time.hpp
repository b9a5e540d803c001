#pragma once
/// \file gps_time.hpp
/// GPS system time (GPST) as GPS week + seconds of week. GPST is a continuous time scale
/// (no leap seconds), so calendar conversion is plain day counting from the GPS epoch
/// 1980-01-06 00:00:00. Keeping week and seconds apart keeps sub-nanosecond resolution,
/// which a single double of seconds since 1980 (ulp ≈ 2.4e-7 s) would not.

#include <string>

namespace estgraph::navigation {

/// A GPST calendar date and time of day (not UTC).
struct CalendarTime {
  int year = 1980;
  int month = 1;
  int day = 6;
  int hour = 0;
  int minute = 0;
  double second = 0.0;
};

class GpsTime {
 public:
  GpsTime() = default;
  /// Any week/seconds pair; seconds outside [0, 604800) are carried into the week. Throws
  /// DataError when the result lies more than 10^7 weeks from the GPS epoch.
  GpsTime(int week, double seconds_of_week);

  /// GPST calendar time -> GPS time. Throws DataError if the date is not a valid
  /// Gregorian date on or after the GPS epoch.
  static GpsTime from_calendar(const CalendarTime& calendar);
  static GpsTime from_calendar(int year, int month, int day, int hour, int minute, double second);

  int week() const { return week_; }
  double seconds_of_week() const { return seconds_; }
  /// Seconds since 1980-01-06 00:00:00 GPST (loses resolution to ~0.24 µs; for display/keys).
  double seconds_since_epoch() const;
  CalendarTime to_calendar() const;

  GpsTime operator+(double seconds) const { return GpsTime(week_, seconds_ + seconds); }
  GpsTime operator-(double seconds) const { return GpsTime(week_, seconds_ - seconds); }
  GpsTime& operator+=(double seconds) { return *this = *this + seconds; }
  /// Difference in seconds (exact to double precision of the seconds-of-week parts).
  double operator-(const GpsTime& other) const {
    return static_cast<double>(week_ - other.week_) * 604800.0 + (seconds_ - other.seconds_);
  }
  bool operator<(const GpsTime& other) const { return (*this - other) < 0.0; }
  bool operator>(const GpsTime& other) const { return (*this - other) > 0.0; }
  bool operator==(const GpsTime& other) const { return (*this - other) == 0.0; }
  bool operator!=(const GpsTime& other) const { return !(*this == other); }

  /// "2019-03-28 00:00:00.000 GPST (week 2046, 345600.000 s)".
  std::string str() const;

 private:
  int week_ = 0;
  double seconds_ = 0.0;
};

}  // namespace estgraph::navigation
