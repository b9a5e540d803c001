// source.csv_measurements' side_data (docs/side_data.md): per-measurement side data from a
// second table, matched by (time, id) or by id alone, appended to the measurements' auxiliary
// data; every mismatch is one error naming the epoch, time and id or the two rows.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>

#include "../../plugins/source/csv_measurements/csv_measurements_source.hpp"
#include "range_bearing_fixture.hpp"
#include "../support/test_files.hpp"
#include "../support/test_folder.hpp"

using namespace filter_test;
using estgraph::plugins::CsvMeasurementsSource;
using estgraph::Value;

namespace {

std::filesystem::path write(const std::string& name, const std::string& text) {
  return estgraph::testing::write_file(estgraph::testing::test_folder("estgraph_test_csv_side_data") / name, text);
}

estgraph::DataSetPtr read(const std::filesystem::path& path, std::map<std::string, Value> params) {
  params["path"] = text(path.string());
  auto source = make<CsvMeasurementsSource>(params, "csv");
  estgraph::NullReporter reporter;
  return source->generate(context(reporter, "csv"));
}

std::string error_of(const std::filesystem::path& path, std::map<std::string, Value> params) {
  try {
    read(path, std::move(params));
  } catch (const estgraph::Error& e) {
    return e.what();
  }
  return "no error";
}

// Pseudoranges of 3 epochs (long layout, one row per satellite) with their own elevation.
const char* kRanges =
    "time,prn,range,elevation\n"
    "0,,,\n"
    "1,5,2.1e7,0.5\n"
    "1,12,2.2e7,0.7\n"
    "2,7,2.3e7,0.2\n"
    "3,12,2.25e7,0.6\n"
    "3,5,2.15e7,0.4\n";

std::map<std::string, Value> long_layout() {
  return {{"layout", text("long")},
          {"id_column", text("prn")},
          {"value_column", text("range")},
          {"auxiliary_columns", names({"elevation"})}};
}

/// Satellite positions per (time, prn), in shuffled order and with rows nobody asks for:
/// x = 1000 t + prn, y = −x, z = 0.5 x, so every expected value is known.
Eigen::MatrixXd satellite_table() {
  std::vector<Eigen::RowVectorXd> rows;
  for (int t = 0; t <= 4; ++t)
    for (int prn : {5, 7, 12, 30}) {
      const double x = 1000.0 * t + prn;
      Eigen::RowVectorXd row(5);
      row << t + 1e-9 * prn, prn, x, -x, 0.5 * x;  // times off by < 1e-7 s: within the tolerance
      rows.push_back(row);
    }
  std::mt19937 shuffle(7);
  std::shuffle(rows.begin(), rows.end(), shuffle);
  Eigen::MatrixXd table(static_cast<Eigen::Index>(rows.size()), 5);
  for (std::size_t r = 0; r < rows.size(); ++r) table.row(static_cast<Eigen::Index>(r)) = rows[r];
  return table;
}

}  // namespace

TEST(CsvSideData, ByTimeAndIdAppendedAfterTheFilesOwnAuxiliaryColumns) {
  const auto path = write("ranges.csv", kRanges);
  auto params = long_layout();
  params["side_data"] = Value::from_matrix(satellite_table());
  params["side_data_columns"] = names({"time", "id", "x", "y", "z"});
  const auto data = read(path, params);
  ASSERT_EQ(data->epoch_count(), 3);
  for (int t = 1; t <= 3; ++t) {
    const estgraph::MeasurementEpoch& epoch = data->epoch(t);
    ASSERT_EQ(epoch.auxiliary.cols(), 4) << "elevation, x, y, z";
    for (Eigen::Index i = 0; i < epoch.y.size(); ++i) {
      const double x = 1000.0 * t + epoch.ids[static_cast<std::size_t>(i)];
      EXPECT_EQ(epoch.auxiliary(i, 1), x) << "epoch " << t << " row " << i;
      EXPECT_EQ(epoch.auxiliary(i, 2), -x);
      EXPECT_EQ(epoch.auxiliary(i, 3), 0.5 * x);
    }
  }
  EXPECT_EQ(data->epoch(3).ids, (std::vector<int>{12, 5}));  // the file's order is kept
  EXPECT_EQ(data->epoch(3).auxiliary(1, 0), 0.4);             // its own column first
  const auto& columns = data->attributes.at("auxiliary_columns").as_list();
  ASSERT_EQ(columns.size(), 4u);
  EXPECT_EQ(columns[1].as_string(), "x");
}

TEST(CsvSideData, ByIdAloneInTheWideLayout) {
  // Ranges to 3 anchors, one column each; the anchors' positions and biases per id.
  const auto path = write("wide.csv", "time,r0,r1,r2\n0,,,\n1,10,,12\n2,,21,22\n");
  Eigen::MatrixXd anchors(3, 4);
  anchors << 2, 0.2, 20, 200,  // id, bias, x, y: in another order than the ids
      0, 0.0, 0, 0,            //
      1, 0.1, 10, 100;
  const auto data = read(path, {{"side_data", Value::from_matrix(anchors)},
                                {"side_data_columns", names({"id", "bias", "x", "y"})}});
  ASSERT_EQ(data->epoch_count(), 2);
  EXPECT_EQ(data->epoch(1).ids, (std::vector<int>{0, 2}));
  ASSERT_EQ(data->epoch(1).auxiliary.rows(), 2);
  ASSERT_EQ(data->epoch(1).auxiliary.cols(), 3);
  EXPECT_EQ(data->epoch(1).auxiliary.row(1), Eigen::RowVector3d(0.2, 20, 200));
  EXPECT_EQ(data->epoch(2).auxiliary.row(0), Eigen::RowVector3d(0.1, 10, 100));
}

TEST(CsvSideData, MismatchesAreOneErrorEach) {
  const auto path = write("ranges_errors.csv", kRanges);
  Eigen::MatrixXd table = satellite_table();
  auto params = long_layout();
  params["side_data_columns"] = names({"time", "id", "x", "y", "z"});

  // A measurement without a row: prn 7 at t = 2 removed.
  Eigen::MatrixXd missing(table.rows() - 1, table.cols());
  for (Eigen::Index r = 0, k = 0; r < table.rows(); ++r)
    if (!(table(r, 1) == 7 && std::round(table(r, 0)) == 2)) missing.row(k++) = table.row(r);
  params["side_data"] = Value::from_matrix(missing);
  EXPECT_EQ(error_of(path, params),
            "side_data: no row for measurement id 7 of epoch 2 (time 2 s, tolerance 1e-06 s)");

  // A time outside the tolerance is no match either.
  auto strict = params;
  strict["side_data"] = Value::from_matrix(table);
  strict["side_data_time_tolerance"] = Value::real(1e-10);
  EXPECT_EQ(error_of(path, strict), "side_data: no row for measurement id 5 of epoch 1 (time 1 s, tolerance 1e-10 s)");

  // Two rows for one key.
  Eigen::MatrixXd twice(table.rows() + 1, table.cols());
  twice.topRows(table.rows()) = table;
  twice.row(table.rows()) << 3.0, 12, 0, 0, 0;
  params["side_data"] = Value::from_matrix(twice);
  const std::string duplicate = error_of(path, params);
  EXPECT_NE(duplicate.find("have the same id 12 and times within 1e-06 s: each measurement must match one row"),
            std::string::npos)
      << duplicate;
  EXPECT_NE(duplicate.find("and 21 have"), std::string::npos) << duplicate;  // the added row, 1-based

  // A non-integer id.
  Eigen::MatrixXd fractional = table;
  fractional(4, 1) = 2.5;
  params["side_data"] = Value::from_matrix(fractional);
  EXPECT_EQ(error_of(path, params), "side_data, row 5: id 2.5 is not a non-negative integer");
}

TEST(CsvSideData, ParameterMistakesAreRefusedBeforeReading) {
  const auto path = write("ranges_params.csv", kRanges);
  const Value table = Value::from_matrix(satellite_table());
  auto params = long_layout();
  params["side_data"] = table;
  auto message = [&](std::map<std::string, Value> p) {
    const std::string what = error_of(path, std::move(p));
    return what.substr(what.find("side_data"));
  };
  EXPECT_EQ(message(params), "side_data_columns': must name side_data's 5 columns (with 'id', and 'time' to match epoch times)");
  params["side_data_columns"] = names({"time", "id", "x"});
  EXPECT_EQ(message(params), "side_data_columns': names 3 columns, but side_data has 5");
  params["side_data_columns"] = names({"time", "prn", "x", "y", "z"});
  EXPECT_EQ(message(params), "side_data_columns': has no 'id' column (the measurement id each row belongs to)");
  params["side_data_columns"] = names({"time", "id", "x", "x", "z"});
  EXPECT_EQ(message(params), "side_data_columns': names a column twice");
  auto no_table = long_layout();
  no_table["side_data_columns"] = names({"id"});
  EXPECT_EQ(message(no_table), "side_data_columns': is given, but side_data is not");
}
