// source.csv_measurements reads its file in chunks through one reused buffer: a line split
// across chunks (chunks as small as 1 byte), a last line without '\n', CRLF line ends, and the
// errors of an empty or header-only file are the same as for a file read in one piece. The
// reference is the numbers written into the file (%.17g reads back exactly).
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>

#include "../../plugins/source/csv_measurements/csv_line_reader.hpp"
#include "../../plugins/source/csv_measurements/csv_measurements_source.hpp"
#include "filter_test_support.hpp"
#include "../support/test_files.hpp"
#include "../support/test_folder.hpp"

using namespace filter_test;
using estgraph::plugins::CsvLineReader;
using estgraph::plugins::CsvMeasurementsSource;
using estgraph::Value;

namespace {

std::filesystem::path write(const std::string& name, const std::string& text) {
  return estgraph::testing::write_file(estgraph::testing::test_folder("estgraph_test_csv_streaming") / name, text);
}

estgraph::DataSetPtr read(const std::filesystem::path& path, std::size_t chunk_bytes,
                          std::map<std::string, Value> params = {}) {
  params["path"] = text(path.string());
  const CsvMeasurementsSource source(make_parameters(CsvMeasurementsSource::manifest(), params, "csv"), chunk_bytes);
  return source.read();
}

std::string error_of(const std::filesystem::path& path, std::size_t chunk_bytes, std::map<std::string, Value> params = {}) {
  try {
    read(path, chunk_bytes, std::move(params));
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

const std::size_t kChunkSizes[] = {1, 2, 3, 7, 16, 61, CsvLineReader::kDefaultChunkBytes};

}  // namespace

TEST(CsvStreaming, LinesStraddlingChunkBoundariesReadAsWritten) {
  // 300 epochs of lines of varying length (missing cells, quotes, padding, comments, blank
  // lines, some CRLF): every chunk size cuts lines at different places.
  std::mt19937_64 random(7);
  std::normal_distribution<double> normal(0.0, 1e3);
  std::string csv = "# track\ntime, range ,bearing,px\n0,,,5\n";
  std::vector<double> range, bearing, px;
  for (int t = 1; t <= 300; ++t) {
    range.push_back(normal(random));
    bearing.push_back(t % 5 == 0 ? std::nan("") : normal(random) * 1e-9);
    px.push_back(normal(random));
    const std::string b = std::isnan(bearing.back()) ? "" : number(bearing.back());
    csv += std::to_string(t) + ", \"" + number(range.back()) + "\"," + b + "," + number(px.back()) +
           (t % 3 == 0 ? "\r\n" : "\n");
    if (t % 50 == 0) csv += "\n# a comment, with a delimiter\n";
  }
  const auto path = write("straddling.csv", csv);
  for (const std::size_t chunk : kChunkSizes) {
    SCOPED_TRACE("chunk " + std::to_string(chunk));
    const auto data = read(path, chunk, {{"measurement_columns", names({"range", "bearing"})},
                                          {"truth_columns", names({"px"})}});
    ASSERT_EQ(data->epoch_count(), 300);
    EXPECT_EQ(data->initial_time, 0.0);
    ASSERT_TRUE(data->true_states.has_value());
    ASSERT_EQ(data->true_states->cols(), 301);
    EXPECT_EQ((*data->true_states)(0, 0), 5.0);
    for (int t = 1; t <= 300; ++t) {
      const auto& epoch = data->epoch(t);
      const std::size_t k = static_cast<std::size_t>(t - 1);
      ASSERT_EQ(epoch.time, t);
      EXPECT_EQ((*data->true_states)(0, t), px[k]);
      if (std::isnan(bearing[k])) {
        ASSERT_EQ(epoch.y.size(), 1);
        EXPECT_EQ(epoch.ids, (std::vector<int>{0}));
      } else {
        ASSERT_EQ(epoch.y.size(), 2);
        EXPECT_EQ(epoch.y(1), bearing[k]);
        EXPECT_EQ(epoch.ids, (std::vector<int>{0, 1}));
      }
      EXPECT_EQ(epoch.y(0), range[k]);
    }
  }
}

TEST(CsvStreaming, ErrorsNameTheSameLineAndColumnWhateverTheChunkSize) {
  const auto bad = write("late_error.csv", "time,range\n0,\n1,2\n2,3\n3,  4.5x\n4,5\n");
  const auto long_line = write("long_line.csv", "time,range\n0,\n" + std::string((1u << 20) + 1, '1') + "\n");
  for (const std::size_t chunk : kChunkSizes) {
    SCOPED_TRACE("chunk " + std::to_string(chunk));
    EXPECT_EQ(error_of(bad, chunk), bad.string() + ":5:5: '4.5x' in column 'range' is not a number");
    EXPECT_EQ(error_of(long_line, chunk),
              long_line.string() + ":3:1: the line is longer than 1048576 bytes (docs/limits.md); is this a CSV text file?");
  }
  // A line of exactly the limit is read (its number of 10^6 digits overflows a double).
  const auto at_limit = write("at_limit.csv", "time,range\n0,\n1," + std::string((1u << 20) - 2, '1') + "\n");
  const std::string e = error_of(at_limit, 4096);
  EXPECT_EQ(e.rfind(at_limit.string() + ":3:3: '1111", 0), 0u) << e.substr(0, 200);
  EXPECT_NE(e.find("' in column 'range' is not a finite number"), std::string::npos) << e.substr(0, 200);
}

TEST(CsvStreaming, TheLastLineNeedsNoNewline) {
  const auto plain = write("no_newline.csv", "time,range\n0,\n1,5\n2,6.25");
  const auto crlf = write("no_newline_crlf.csv", "time,range\r\n0,\r\n1,5\r\n2,6.25\r");
  for (const auto& path : {plain, crlf})
    for (const std::size_t chunk : kChunkSizes) {
      SCOPED_TRACE(path.filename().string() + ", chunk " + std::to_string(chunk));
      const auto data = read(path, chunk);
      ASSERT_EQ(data->epoch_count(), 2);
      EXPECT_EQ(data->epoch(2).time, 2.0);
      EXPECT_EQ(data->epoch(2).y, Eigen::VectorXd::Constant(1, 6.25));
    }
}

TEST(CsvStreaming, CrlfLineEndsAreNotPartOfTheLastColumn) {
  // Header and rows end in "\r\n" (a spreadsheet's CSV): the last column's name is 'range'.
  const auto path = write("crlf.csv", "\xEF\xBB\xBFtime,range\r\n0,\r\n1,5\r\n");
  for (const std::size_t chunk : kChunkSizes) {
    SCOPED_TRACE("chunk " + std::to_string(chunk));
    const auto data = read(path, chunk, {{"measurement_columns", names({"range"})}});
    ASSERT_EQ(data->epoch_count(), 1);
    EXPECT_EQ(data->epoch(1).y(0), 5.0);
  }
}

TEST(CsvStreaming, EmptyAndHeaderOnlyFilesAreRefusedAsBefore) {
  const auto empty = write("empty.csv", "");
  const auto comments = write("comments_only.csv", "# nothing\n\n   \n");
  const auto header = write("header_only.csv", "# columns\ntime,range\n");
  const auto header_no_newline = write("header_only_no_newline.csv", "time,range");
  for (const std::size_t chunk : kChunkSizes) {
    SCOPED_TRACE("chunk " + std::to_string(chunk));
    EXPECT_EQ(error_of(empty, chunk), empty.string() + ": the file has no header line (column names)");
    EXPECT_EQ(error_of(comments, chunk), comments.string() + ": the file has no header line (column names)");
    EXPECT_EQ(error_of(header, chunk), header.string() + ":2:1: the file has a header but no data rows");
    // Also when a measurement column is missing: the rows are what is missing first.
    EXPECT_EQ(error_of(header_no_newline, chunk, {{"measurement_columns", names({"bearing"})}}),
              header_no_newline.string() + ":1:1: the file has a header but no data rows");
  }
}

TEST(CsvStreaming, LineReaderCountsLinesThenReadsThemFromTheStart) {
  const auto path = write("lines.csv", "a\n\nbb\r\nccc");
  for (const std::size_t chunk : kChunkSizes) {
    CsvLineReader reader(path.string(), chunk);
    EXPECT_EQ(reader.count_lines(), 4u);
    std::vector<std::string> lines;
    std::string_view line;
    while (reader.next(line)) lines.emplace_back(line);
    EXPECT_EQ(lines, (std::vector<std::string>{"a", "", "bb\r", "ccc"})) << "chunk " << chunk;
    EXPECT_EQ(reader.line_number(), 4);
  }
  CsvLineReader ends_with_newline(write("newline.csv", "a\nb\n").string());
  EXPECT_EQ(ends_with_newline.count_lines(), 2u);
  CsvLineReader empty(write("nothing.csv", "").string());
  EXPECT_EQ(empty.count_lines(), 0u);
  std::string_view line;
  EXPECT_FALSE(empty.next(line));
}

TEST(CsvStreaming, ARepeatedIdOfALongEpochIsReportedAtItsFirstSecondRow) {
  // Ids 7, 2, 2, 7 at time 1: both repeat; the second 2 (line 5) comes first in the file.
  const auto path = write("repeated_id.csv", "time,id,value\n0,,\n1,7,10\n1,2,11\n1, 2.0 ,12\n1,7,13\n2,7,14\n");
  for (const std::size_t chunk : kChunkSizes)
    EXPECT_EQ(error_of(path, chunk, {{"layout", text("long")}}),
              path.string() + ":5:4: id 2.0 appears twice in the epoch at time 1")
        << "chunk " << chunk;
  // The same ids in separate epochs are fine.
  const auto fine = write("ids_per_epoch.csv", "time,id,value\n0,,\n1,7,10\n1,2,11\n2,2,12\n2,7,13\n");
  const auto data = read(fine, 3, {{"layout", text("long")}});
  ASSERT_EQ(data->epoch_count(), 2);
  EXPECT_EQ(data->epoch(2).ids, (std::vector<int>{2, 7}));
  EXPECT_EQ(data->epoch(2).y, Eigen::Vector2d(12.0, 13.0));
}
