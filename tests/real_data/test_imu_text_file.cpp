// The IMU text reader (navigation/imu_text_file.hpp): real logs of tests/data and every
// malformed-file class with its one-line error.
#include <gtest/gtest.h>

#include <cmath>

#include "estgraph/error.hpp"
#include "estgraph/navigation/imu_text_file.hpp"

namespace estgraph::navigation {
namespace {

const std::string kData = ESTGRAPH_TEST_DATA_DIR;

ImuTextFormat upstream_format() {
  ImuTextFormat f;
  for (const char* name : {"acc_x", "acc_y", "acc_z", "gyro_x", "gyro_y", "gyro_z", "t"})
    f.fields.push_back(parse_imu_field(name));
  f.kind = ImuInputKind::Rates;
  f.accelerometer_factor = accelerometer_unit_factor("g", f.kind);
  f.gyro_factor = gyro_unit_factor("deg/s", f.kind);
  f.time_scale = 1e-3;
  f.max_gap = 0.1;
  return f;
}

std::string error_of(const std::string& text, ImuTextFormat f = upstream_format()) {
  try {
    parse_imu_text(text, "log.csv", f);
  } catch (const DataError& e) {
    return e.what();
  }
  return "no error";
}

const std::string kRows =
    "0.1,0.0,1.0,0.5,0.0,0.0,1000\n"
    "0.1,0.0,1.0,0.5,0.0,0.0,1010\n"
    "0.1,0.0,1.0,0.5,0.0,0.0,1020\n"
    "0.1,0.0,1.0,0.5,0.0,0.0,1030\n";

TEST(ImuTextFile, DriveLogIsReadWhole) {
  const ImuTextFile file = read_imu_text_file(kData + "/drive-0708/imu_1934.csv", upstream_format());
  EXPECT_EQ(file.series.size(), 54860);
  EXPECT_EQ(file.truncated_rows, 0);
  EXPECT_DOUBLE_EQ(file.series.time.front(), 261.906);
  EXPECT_DOUBLE_EQ(file.series.time.back(), 810.496);
  // First row: 0.119, 0.027, 1.013 g; -0.671, 3.082, 0.198 deg/s.
  EXPECT_NEAR(file.series.accelerometer[0].z(), 1.013 * 9.80665, 1e-12);
  EXPECT_NEAR(file.series.gyro[0].y(), 3.082 * M_PI / 180.0, 1e-15);
  EXPECT_EQ(file.lines.front(), 1);
}

TEST(ImuTextFile, WalkLogSkipsItsTruncatedFirstAndLastRows) {
  const ImuTextFile file = read_imu_text_file(kData + "/walk-0827/imu_1730.csv", upstream_format());
  EXPECT_EQ(file.truncated_rows, 2);
  ASSERT_EQ(file.truncated_lines.size(), 2u);
  EXPECT_EQ(file.truncated_lines[0], 1);
  EXPECT_EQ(file.truncated_lines[1], 20457);
  EXPECT_EQ(file.series.size(), 20455);
  EXPECT_DOUBLE_EQ(file.series.time.front(), 3326.345);
}

TEST(ImuTextFile, LastRowWithoutLineEndIsTruncatedEvenIfItParses) {
  const ImuTextFile file = parse_imu_text(kRows + "0.1,0.0,1.0,0.5,0.0,0.0,10", "log.csv", upstream_format());
  EXPECT_EQ(file.truncated_rows, 1);
  EXPECT_EQ(file.series.size(), 4);
}

TEST(ImuTextFile, MalformedRowInTheMiddleNamesFileAndLine) {
  EXPECT_EQ(error_of("0.1,0.0,1.0,0.5,0.0,0.0,990\n0.1,0.0,1.0,0.5,0.0,1000\n" + kRows),
            "log.csv:2: malformed IMU row: expected 7 fields, got 6 ('0.1,0.0,1.0,0.5,0.0,1000')");
  EXPECT_EQ(error_of(kRows.substr(0, 58) + "0.1,0.0,x.0,0.5,0.0,0.0,1015\n" + kRows.substr(58)),
            "log.csv:3: malformed IMU row: field 3 is not a number ('0.1,0.0,x.0,0.5,0.0,0.0,1015')");
}

TEST(ImuTextFile, TimeErrorsNameFileAndLine) {
  EXPECT_EQ(error_of(kRows + "0.1,0.0,1.0,0.5,0.0,0.0,1025\n0.1,0.0,1.0,0.5,0.0,0.0,1040\n"),
            "log.csv:5: IMU time goes backwards: t = 1.025 s after 1.03 s on line 4");
  EXPECT_EQ(error_of(kRows + "0.1,0.0,1.0,0.5,0.0,0.0,1030\n0.1,0.0,1.0,0.5,0.0,0.0,1040\n"),
            "log.csv:5: duplicate IMU time stamp t = 1.03 s (also on line 4)");
  EXPECT_EQ(error_of(kRows + "0.1,0.0,1.0,0.5,0.0,0.0,1300\n0.1,0.0,1.0,0.5,0.0,0.0,1310\n"),
            "log.csv:5: gap of 0.27 s in the IMU data after line 4 (longer than max_gap = 0.1 s)");
}

TEST(ImuTextFile, HeaderCommentsAndSkippedRows) {
  ImuTextFormat f = upstream_format();
  f.header_lines = 1;
  f.skip_first_rows = 1;
  f.skip_last_rows = 1;
  const ImuTextFile file = parse_imu_text("ax,ay,az,gx,gy,gz,t\n# comment\n" + kRows + "\n", "log.csv", f);
  EXPECT_EQ(file.series.size(), 2);
  EXPECT_DOUBLE_EQ(file.series.time.front(), 1.01);
  EXPECT_EQ(file.lines.front(), 4);
}

TEST(ImuTextFile, IncrementsStartWithZeroIncrements) {
  ImuTextFormat f = upstream_format();
  f.kind = ImuInputKind::Increments;
  f.accelerometer_factor = accelerometer_unit_factor("m/s", f.kind);
  f.gyro_factor = gyro_unit_factor("rad", f.kind);
  const ImuTextFile file = parse_imu_text(kRows, "log.csv", f);
  EXPECT_TRUE(file.series.accelerometer[0].isZero(0.0));
  EXPECT_TRUE(file.series.gyro[0].isZero(0.0));
  EXPECT_DOUBLE_EQ(file.series.accelerometer[1].x(), 0.1);
  EXPECT_NO_THROW(file.series.validate("increments"));
}

TEST(ImuTextFile, UnitsMustFitTheKind) {
  EXPECT_DOUBLE_EQ(accelerometer_unit_factor("g", ImuInputKind::Rates), 9.80665);
  EXPECT_DOUBLE_EQ(gyro_unit_factor("deg", ImuInputKind::Increments), M_PI / 180.0);
  try {
    accelerometer_unit_factor("g", ImuInputKind::Increments);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(), "accelerometer unit 'g' does not fit IMU kind 'increments': use m/s (velocity increments)");
  }
  EXPECT_THROW(gyro_unit_factor("rad", ImuInputKind::Rates), ConfigError);
  EXPECT_THROW(parse_imu_field("time"), ConfigError);
  ImuTextFormat f = upstream_format();
  f.fields.pop_back();
  try {
    f.validate();
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(), "the IMU row layout must name 't' exactly once, it does 0 times");
  }
}

TEST(RtklibTimeTag, DriveTagGivesStartAndDuration) {
  const RtklibTimeTag tag = read_rtklib_time_tag(kData + "/drive-0708/imu_1934.csv.tag");
  EXPECT_EQ(tag.version, "demo5");
  EXPECT_EQ(tag.records, 37632);
  EXPECT_DOUBLE_EQ(tag.duration, 548.731);
  const CalendarTime c = tag.start.to_calendar();
  EXPECT_EQ(c.year, 2025);
  EXPECT_EQ(c.month, 7);
  EXPECT_EQ(c.day, 8);
  EXPECT_EQ(c.hour, 19);
  EXPECT_EQ(c.minute, 34);
  EXPECT_NEAR(c.second, 21.854, 1e-9);

  ImuTextFile file = read_imu_text_file(kData + "/drive-0708/imu_1934.csv", upstream_format());
  map_time_tag(file.series, tag, tag.start.week());
  EXPECT_NEAR(file.series.time.front(), tag.start.seconds_of_week(), 1e-9);
  EXPECT_NEAR(file.series.time.back(), tag.start.seconds_of_week() + 548.731, 1e-9);
}

TEST(RtklibTimeTag, BadFilesAreRefused) {
  try {
    read_rtklib_time_tag(kData + "/drive-0708/imu_1934.csv");
    FAIL();
  } catch (const DataError& e) {
    EXPECT_NE(std::string(e.what()).find("imu_1934.csv: not an RTKLIB time-tag file"), std::string::npos) << e.what();
  }
  EXPECT_THROW(read_rtklib_time_tag(kData + "/no-such.tag"), DataError);
}

TEST(Mounting, UpstreamOrientationFlipsXAndZ) {
  const Eigen::Matrix3d C = sensor_to_body(Eigen::Vector3d(180, 0, 180), Eigen::Vector3d::Zero());
  EXPECT_TRUE(C.isApprox(Eigen::Vector3d(-1, 1, -1).asDiagonal().toDenseMatrix(), 1e-12)) << C;
  // A pure yaw of the mounting: Groves' Euler_to_CTM(0, 0, 90 deg) maps sensor x to body -y.
  const Eigen::Matrix3d Y = sensor_to_body(Eigen::Vector3d(0, 0, 90), Eigen::Vector3d::Zero());
  EXPECT_TRUE((Y * Eigen::Vector3d::UnitX()).isApprox(-Eigen::Vector3d::UnitY(), 1e-12));
  EXPECT_TRUE(sensor_to_body(Eigen::Vector3d(170, 0, 180), Eigen::Vector3d(10, 0, 0)).isApprox(C, 1e-12));
}

}  // namespace
}  // namespace estgraph::navigation
