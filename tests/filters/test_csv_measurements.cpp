// source.csv_measurements: wide and long layouts, missing cells = absent measurements
// (variable m_t), truth columns, auxiliary columns, and every malformed input named by
// file:line:column. A simulated range-bearing data set written as CSV and read back gives
// the same filter results bit for bit.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "../../plugins/filter/ukf/unscented_kalman_filter.hpp"
#include "../../plugins/source/csv_measurements/csv_measurements_source.hpp"
#include "range_bearing_fixture.hpp"
#include "../support/test_files.hpp"
#include "../support/test_folder.hpp"

using namespace filter_test;
using estgraph::plugins::CsvMeasurementsSource;
using estgraph::Value;

namespace {

std::filesystem::path write(const std::string& name, const std::string& text) {
  return estgraph::testing::write_file(estgraph::testing::test_folder("estgraph_test_csv_measurements") / name, text);
}

estgraph::DataSetPtr read(const std::filesystem::path& path,
                          std::map<std::string, Value> params = {}) {
  params["path"] = text(path.string());
  auto source = make<CsvMeasurementsSource>(params, "csv");
  estgraph::NullReporter reporter;
  return source->generate(context(reporter, "csv"));
}

std::string error_of(const std::filesystem::path& path, std::map<std::string, Value> params = {}) {
  try {
    read(path, std::move(params));
  } catch (const estgraph::Error& e) {
    return e.what();
  }
  return "no error";
}

std::string number(double x) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.17g", x);
  return buffer;
}

}  // namespace

TEST(CsvMeasurements, WideLayoutWithMissingCellsAndTruth) {
  const auto path = write("wide.csv",
                          "# a comment line\n"
                          "time, range, bearing, px, py\n"
                          "0.0, , , 1, 2\n"
                          "1.0, 10.5, 0.25, 3, 4\n"
                          "\n"
                          "2.0, , NaN, 5, 6\n"
                          "3.5, 11.0, , 7, 8\n"
                          "4.0, nan, -0.5, 9, 10\r\n");
  const auto data = read(path, {{"truth_columns", names({"px", "py"})}});
  EXPECT_EQ(data->name, "wide.csv");
  EXPECT_EQ(data->initial_time, 0.0);
  ASSERT_EQ(data->epoch_count(), 4);
  EXPECT_EQ(data->epoch(1).y, Eigen::Vector2d(10.5, 0.25));
  EXPECT_EQ(data->epoch(1).ids, (std::vector<int>{0, 1}));
  EXPECT_EQ(data->epoch(2).y.size(), 0);
  EXPECT_EQ(data->epoch(3).time, 3.5);
  EXPECT_EQ(data->epoch(3).ids, (std::vector<int>{0}));
  EXPECT_EQ(data->epoch(4).ids, (std::vector<int>{1}));
  EXPECT_EQ(data->epoch(4).y(0), -0.5);
  ASSERT_TRUE(data->true_states.has_value());
  EXPECT_EQ(data->true_states->rows(), 2);
  EXPECT_EQ(data->true_states->cols(), 5);
  EXPECT_EQ((*data->true_states)(1, 4), 10.0);
  // Explicit columns and ids; initial_time makes every row an epoch.
  const auto mapped = read(path, {{"measurement_columns", names({"bearing"})},
                                  {"column_ids", vector(Eigen::VectorXd::Constant(1, 7.0))},
                                  {"initial_time", real(-1.0)}});
  ASSERT_EQ(mapped->epoch_count(), 5);
  EXPECT_EQ(mapped->initial_time, -1.0);
  EXPECT_EQ(mapped->epoch(2).ids, (std::vector<int>{7}));
  EXPECT_FALSE(mapped->true_states.has_value());
}

TEST(CsvMeasurements, LongLayoutWithIdsAndAuxiliaryColumns) {
  const auto path = write("long.csv",
                          "t;prn;pseudorange;sx;sy;sz\n"
                          "100;;;;;\n"
                          "101;5;2.1e7;1;2;3\n"
                          "101;12;2.2e7;4;5;6\n"
                          "102;;;;;\n"
                          "103;7;2.3e7;7;8;9\n");
  const auto data = read(path, {{"layout", text("long")},
                                {"delimiter", text(";")},
                                {"time_column", text("t")},
                                {"id_column", text("prn")},
                                {"value_column", text("pseudorange")},
                                {"auxiliary_columns", names({"sx", "sy", "sz"})}});
  EXPECT_EQ(data->initial_time, 100.0);
  ASSERT_EQ(data->epoch_count(), 3);
  EXPECT_EQ(data->epoch(1).ids, (std::vector<int>{5, 12}));
  EXPECT_EQ(data->epoch(1).y, Eigen::Vector2d(2.1e7, 2.2e7));
  ASSERT_EQ(data->epoch(1).auxiliary.rows(), 2);
  ASSERT_EQ(data->epoch(1).auxiliary.cols(), 3);
  EXPECT_EQ(data->epoch(1).auxiliary(1, 2), 6.0);
  EXPECT_EQ(data->epoch(2).y.size(), 0);
  EXPECT_EQ(data->epoch(3).ids, (std::vector<int>{7}));
}

TEST(CsvMeasurements, MalformedInputNamesFileLineAndColumn) {
  const auto contains = [](const std::string& text, const std::string& part) {
    return text.find(part) != std::string::npos;
  };
  auto path = write("bad_number.csv", "time,range\n0,\n1,12.x\n");
  std::string e = error_of(path);
  EXPECT_TRUE(contains(e, "bad_number.csv:3:3: '12.x' in column 'range' is not a number")) << e;

  path = write("bad_time.csv", "time,range\n0,\n2,1\n1,2\n");
  e = error_of(path);
  EXPECT_TRUE(contains(e, "bad_time.csv:4:1: time 1 does not increase (previous epoch at line 3 has 2)")) << e;

  path = write("missing_column.csv", "time,range\n0,\n");
  e = error_of(path, {{"measurement_columns", names({"bearing"})}});
  EXPECT_TRUE(contains(e, "missing_column.csv:1:1: no column 'bearing' (measurement_columns)")) << e;
  EXPECT_TRUE(contains(e, "the columns are: time, range")) << e;

  path = write("fields.csv", "time,range,bearing\n0,,\n1,2\n");
  e = error_of(path);
  EXPECT_TRUE(contains(e, "fields.csv:3:1: expected 3 fields as in the header (line 1), got 2")) << e;

  path = write("prior.csv", "time,range\n0,5\n1,2\n");
  e = error_of(path);
  EXPECT_TRUE(contains(e, "prior.csv:2:3: the first epoch (time 0) is epoch 0")) << e;

  path = write("empty_time.csv", "time,range\n0,\n,2\n");
  e = error_of(path);
  EXPECT_TRUE(contains(e, "empty_time.csv:3:1: column 'time' is empty, expected a number")) << e;

  path = write("duplicate.csv", "time,range,range\n");
  e = error_of(path);
  EXPECT_TRUE(contains(e, "duplicate.csv:1:12: column 'range' appears twice in the header")) << e;

  path = write("long_bad_id.csv", "time,id,value\n0,,\n1,2.5,3\n");
  e = error_of(path, {{"layout", text("long")}});
  EXPECT_TRUE(contains(e, "long_bad_id.csv:3:3: id '2.5' is not a non-negative integer")) << e;

  e = error_of(std::filesystem::temp_directory_path() / "estgraph_no_such_file.csv");
  EXPECT_TRUE(contains(e, "estgraph_no_such_file.csv: cannot open the CSV file: no such file")) << e;

  EXPECT_THROW(make<CsvMeasurementsSource>({{"path", text("x.csv")}, {"truth_columns", names({"a"})},
                                            {"initial_time", real(0.0)}}),
               estgraph::ConfigError);
}

TEST(CsvMeasurements, RoundTripOfASimulatedTrackGivesTheSameFilterResult) {
  // Draw a range-bearing track with varying measurement sets, write it as CSV (%.17g), read it
  // back and filter both: identical numbers.
  auto simulated = simulated_range_bearing(60, 8, {{"observed_ids", id_lists({{0, 1}, {1}, {}, {0}})}});
  const estgraph::DataSet& data = simulated->data();
  std::string csv = "time,range,bearing,px,py,vx,vy\n";
  const Eigen::MatrixXd& truth = *data.true_states;
  const auto truth_cells = [&](int t) {
    return number(truth(0, t)) + "," + number(truth(1, t)) + "," + number(truth(2, t)) + "," +
           number(truth(3, t));
  };
  csv += number(data.initial_time) + ",,," + truth_cells(0) + "\n";
  for (int t = 1; t <= data.epoch_count(); ++t) {
    const auto& epoch = data.epoch(t);
    std::string cells[2] = {"", ""};
    for (size_t i = 0; i < epoch.ids.size(); ++i) cells[epoch.ids[i]] = number(epoch.y(static_cast<Eigen::Index>(i)));
    csv += number(epoch.time) + "," + cells[0] + "," + cells[1] + "," + truth_cells(t) + "\n";
  }
  const auto read_back = read(write("track.csv", csv),
                              {{"truth_columns", names({"px", "py", "vx", "vy"})}});
  auto model = range_bearing_model();
  model->bind(read_back);
  EXPECT_EQ(*model->true_states(), truth);
  estgraph::NullReporter reporter;
  auto ctx = context(reporter, "ukf");
  estgraph::FilterResult direct, via_csv;
  make<estgraph::plugins::UnscentedKalmanFilter>()->run(*simulated, ctx, direct);
  make<estgraph::plugins::UnscentedKalmanFilter>()->run(*model, ctx, via_csv);
  EXPECT_EQ(via_csv.log_likelihood, direct.log_likelihood);
  EXPECT_EQ(via_csv.filtered_mean[60], direct.filtered_mean[60]);
  EXPECT_EQ(model->measurement_dimension(3), 0);
  EXPECT_EQ(model->measurement_dimension(2), 1);
}

TEST(CsvMeasurements, ByteOrderMarkIsSkippedAndInvisibleCharactersAreShownEscaped) {
  // A spreadsheet's UTF-8 CSV starts with a byte-order mark: the first column is still 'time'.
  auto path = write("bom.csv", "\xEF\xBB\xBFtime,range\n0,\n1,5\n2,6\n");
  const auto data = read(path);
  ASSERT_EQ(data->epochs.size(), 2u);
  EXPECT_EQ(data->epochs[1].y(0), 6.0);
  // A column name with an invisible character names it escaped, not as a look-alike.
  path = write("zero_width.csv", "time,\xE2\x80\x8Brange\n0,\n1,5\n");
  const std::string e = error_of(path, {{"measurement_columns", names({"range"})}});
  EXPECT_NE(e.find("zero_width.csv:1:1: no column 'range' (measurement_columns) in the header; the columns "
                   "are: time, \\u200Brange"), std::string::npos)
      << e;
}

TEST(CsvMeasurements, NonRegularFilesAndEndlessLinesAreRefused) {
  std::string e = error_of("/dev/zero");
  EXPECT_EQ(e, "/dev/zero: cannot open the CSV file: it is a character device, not a regular file");
  const auto folder = std::filesystem::temp_directory_path();
  e = error_of(folder);
  EXPECT_EQ(e, folder.string() + ": cannot open the CSV file: it is a folder, not a regular file");
  const auto path = write("endless.csv", "time,range\n" + std::string((1u << 20) + 1, '1'));
  e = error_of(path);
  EXPECT_NE(e.find("endless.csv:2:1: the line is longer than 1048576 bytes (docs/limits.md)"), std::string::npos) << e.substr(0, 300);
}

TEST(CsvMeasurements, NumbersAreDecimalWithAnOptionalSignQuotesAndSpaces) {
  // What std::from_chars reads, plus a leading '+' as strtod read it; quoted and padded cells.
  const auto path = write("numbers.csv", "time,range\n0,\n1,+12.5\n2, \"-3e2\" \n3,4.\n4,.5E-1\n");
  const auto data = read(path);
  ASSERT_EQ(data->epochs.size(), 4u);
  EXPECT_EQ(data->epochs[0].y(0), 12.5);
  EXPECT_EQ(data->epochs[1].y(0), -300.0);
  EXPECT_EQ(data->epochs[2].y(0), 4.0);
  EXPECT_EQ(data->epochs[3].y(0), 0.05);
  const auto error = [&](const std::string& cell) {
    return error_of(write("number_" + std::to_string(cell.size()) + ".csv", "time,range\n0,\n1," + cell + "\n"));
  };
  // Hexadecimal (strtod took it), a sign without a number, two signs, spaces inside: not numbers.
  for (const std::string cell : {"0x1p3", "+", "+-1", "--1", "1 2"})
    EXPECT_NE(error(cell).find(":3:3: '" + cell + "' in column 'range' is not a number"), std::string::npos)
        << cell << ": " << error(cell);
  for (const std::string cell : {"1e400", "-1e400", "inf", "+infinity"})
    EXPECT_NE(error(cell).find(":3:3: '" + cell + "' in column 'range' is not a finite number"), std::string::npos)
        << cell << ": " << error(cell);
}

TEST(CsvMeasurements, CellsAreCappedAtTheStatedMaximum) {
  // 200000 columns (names of at most 3 characters, so the header fits in a line): the cap of
  // 10 million cells allows 50 data rows.
  const std::size_t columns = 200000;
  ASSERT_EQ(estgraph::plugins::kMaxCsvCells % columns, 0u);
  const std::size_t rows_allowed = estgraph::plugins::kMaxCsvCells / columns;
  const char* digits = "0123456789ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz";
  std::string text = "time";
  for (std::size_t c = 1; c < columns; ++c) {
    text += ',';
    for (std::size_t n = c; n > 0; n /= 62) text += digits[n % 62];
  }
  text += '\n';
  const std::string empty_cells(columns - 1, ',');  // nothing measured
  for (std::size_t r = 0; r <= rows_allowed; ++r) text += std::to_string(r) + empty_cells + '\n';
  // Refused at data row 51 (line 52), so 50 rows = 10000000 cells were accepted: the cap is
  // inclusive (refusing at 50 rows would say "50 × 200000" at line 51).
  const auto over = write("over_cap.csv", text);
  EXPECT_EQ(error_of(over), over.string() + ":" + std::to_string(rows_allowed + 2) +
                                ":1: the file has more than 10000000 cells (data rows × columns, here 51 × 200000) "
                                "(docs/limits.md); split it, or drop the columns the graph does not read");
}
