// source.csv_measurements reads a large wide file in parts on the threads the host gives it
// (RunContext::threads). The reference is the same file read on one thread: the data set must
// be identical value for value, and every error must be the same message, wherever the parts
// are cut.
#include <gtest/gtest.h>

#include <cmath>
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
  return estgraph::testing::write_file(estgraph::testing::test_folder("estgraph_test_csv_parallel_read") / name, text);
}

struct Read {
  estgraph::DataSetPtr data;
  std::string error;
  int parts = 0;
};

Read read(const std::filesystem::path& path, int threads, std::map<std::string, Value> params = {},
          std::size_t chunk_bytes = CsvLineReader::kDefaultChunkBytes) {
  params["path"] = text(path.string());
  const CsvMeasurementsSource source(make_parameters(CsvMeasurementsSource::manifest(), params, "csv"), chunk_bytes);
  Read result;
  try {
    result.data = source.read(threads);
  } catch (const estgraph::Error& e) {
    result.error = e.what();
  }
  result.parts = source.last_read_parts();
  return result;
}

std::string number(double x) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.17g", x);
  return buffer;
}

/// A wide track of `epochs` rows (~3 MB for 40 000) with what a reader must get right at any
/// cut: missing cells, quotes, padding, comments, blank lines, CRLF.
std::string track(int epochs) {
  std::mt19937_64 random(11);
  std::normal_distribution<double> normal(0.0, 1e3);
  std::string csv = "# a track\ntime,range,bearing,px,py\n0,,," + number(normal(random)) + "," + number(normal(random)) + "\n";
  for (int t = 1; t <= epochs; ++t) {
    const std::string bearing = t % 7 == 0 ? "" : number(normal(random) * 1e-6);
    csv += number(0.5 * t) + ", \"" + number(normal(random)) + "\"," + bearing + "," + number(normal(random)) + "," +
           number(normal(random)) + (t % 3 == 0 ? "\r\n" : "\n");
    if (t % 997 == 0) csv += "\n# a comment, with a delimiter\n";
  }
  return csv;
}

const std::map<std::string, Value> kTrackParams = {
    {"measurement_columns", names({"range", "bearing"})}, {"truth_columns", names({"px", "py"})}};

void expect_same(const estgraph::DataSet& a, const estgraph::DataSet& b) {
  ASSERT_EQ(a.epochs.size(), b.epochs.size());
  EXPECT_EQ(a.initial_time, b.initial_time);
  std::size_t different = 0;
  for (std::size_t t = 0; t < a.epochs.size(); ++t) {
    const auto& x = a.epochs[t];
    const auto& y = b.epochs[t];
    different += x.time != y.time || x.ids != y.ids || x.y.size() != y.y.size() || !(x.y.array() == y.y.array()).all() ||
                 x.auxiliary.rows() != y.auxiliary.rows() || x.auxiliary.cols() != y.auxiliary.cols();
  }
  EXPECT_EQ(different, 0u) << "epochs differ";
  ASSERT_EQ(a.true_states.has_value(), b.true_states.has_value());
  if (a.true_states) {
    ASSERT_EQ(a.true_states->cols(), b.true_states->cols());
    EXPECT_TRUE((a.true_states->array() == b.true_states->array()).all());
  }
  EXPECT_EQ(a.attributes.size(), b.attributes.size());
}

/// The first line starting at or after byte `k` / `parts` of `text`: where read() cuts it.
std::size_t cut(const std::string& text, int k, int parts) {
  const std::size_t at = text.find('\n', static_cast<std::size_t>(k) * text.size() / static_cast<std::size_t>(parts) - 1);
  return at + 1;
}

}  // namespace

TEST(CsvParallelRead, PartsGiveTheDataSetOfOneThread) {
  const std::string csv = track(40000);
  ASSERT_GT(csv.size(), std::size_t{2} << 20);
  const auto path = write("track.csv", csv);
  const Read one = read(path, 1, kTrackParams);
  ASSERT_TRUE(one.error.empty()) << one.error;
  EXPECT_EQ(one.parts, 1);
  EXPECT_EQ(one.data->epoch_count(), 40000);
  for (const int threads : {2, 3, 4}) {
    SCOPED_TRACE("threads " + std::to_string(threads));
    const Read parts = read(path, threads, kTrackParams);
    ASSERT_TRUE(parts.error.empty()) << parts.error;
    // One part per thread, of at least 1 MiB each.
    EXPECT_EQ(parts.parts, std::min<int>(threads, static_cast<int>(csv.size() >> 20)));
    EXPECT_GT(parts.parts, 1);
    expect_same(*one.data, *parts.data);
  }
  // Small read chunks: lines straddle chunk ends at every cut as well.
  const Read small_chunks = read(path, 2, kTrackParams, 61);
  EXPECT_EQ(small_chunks.parts, 2);
  expect_same(*one.data, *small_chunks.data);
  // With initial_time every row is a measurement epoch (no truth then).
  const std::map<std::string, Value> timed = {{"measurement_columns", names({"range", "bearing"})},
                                              {"initial_time", Value::real(-1.0)}};
  const Read one_timed = read(path, 1, timed), parts_timed = read(path, 3, timed);
  ASSERT_TRUE(one_timed.error.empty()) << one_timed.error;
  EXPECT_EQ(parts_timed.parts, 3);
  EXPECT_EQ(parts_timed.data->epoch_count(), one_timed.data->epoch_count());
  expect_same(*one_timed.data, *parts_timed.data);
}

TEST(CsvParallelRead, SmallFilesAndTheLongLayoutAreReadInOnePart) {
  const auto small = write("small.csv", track(1000));
  const Read small_read = read(small, 4, kTrackParams);
  ASSERT_TRUE(small_read.error.empty()) << small_read.error;
  EXPECT_EQ(small_read.parts, 1);
  std::string long_csv = "time,id,value\n";
  for (int t = 0; t < 150000; ++t) long_csv += number(t) + ",1," + (t == 0 ? "" : number(0.25 * t)) + "\n";
  const auto long_path = write("long.csv", long_csv);
  ASSERT_GT(long_csv.size(), std::size_t{2} << 20);
  const Read long_read = read(long_path, 4, {{"layout", text("long")}});
  ASSERT_TRUE(long_read.error.empty()) << long_read.error;
  EXPECT_EQ(long_read.parts, 1);
  EXPECT_EQ(long_read.data->epoch_count(), 149999);
}

TEST(CsvParallelRead, ErrorsAreThoseOfOneThreadWhereverTheyAre) {
  const std::string csv = track(40000);
  const std::size_t middle = cut(csv, 1, 2);  // where 2 parts are cut
  struct Case {
    const char* what;
    std::string text;
  };
  std::vector<Case> cases;
  // The line at byte `at` of `text` replaced by `line`, padded with spaces (which the reader
  // trims) to the same length, so that the file is cut at the same bytes.
  const auto replaced_in = [](std::string text, std::size_t at, const std::string& line) {
    const std::size_t end = text.find('\n', at);
    EXPECT_LE(line.size(), end - at);
    return text.replace(at, end - at, line + std::string(end - at - line.size(), ' '));
  };
  const auto replaced = [&](std::size_t at, const std::string& line) { return replaced_in(csv, at, line); };
  const std::size_t late = cut(csv, 3, 4), early = cut(csv, 1, 4);
  cases.push_back({"a bad number in the second part", replaced(late, "19000.5,abc,1,2,3")});
  cases.push_back({"bad numbers in both parts: the first one counts",
                   replaced_in(replaced(late, "19000.5,abc,1,2,3"), early, "9000.5,1,xyz,2,3")});
  cases.push_back({"a time that does not increase at the first line of the second part", replaced(middle, "1,1,1,1,1")});
  cases.push_back({"a time that does not increase after the cut", replaced(csv.find('\n', middle + 200) + 1, "1,1,1,1,1")});
  cases.push_back({"a row with a missing field in the second part", replaced(late, "19000.5,1,1,1")});
  cases.push_back({"a bad truth cell at the first line of the second part (after its time)", replaced(middle, "1,1,1,bad,1")});
  cases.push_back({"a bad cell early in the first part", replaced(early, "5000.5,1,1,1,?")});
  for (const Case& c : cases) {
    SCOPED_TRACE(c.what);
    const auto path = write("bad.csv", c.text);
    const Read one = read(path, 1, kTrackParams);
    ASSERT_FALSE(one.error.empty()) << "the case has no error on one thread";
    for (const int threads : {2, 4}) {
      const Read parts = read(path, threads, kTrackParams);
      EXPECT_EQ(parts.error, one.error) << threads << " threads";
    }
  }
  // A measurement column missing from the header: reported as on one thread.
  const auto path = write("columns.csv", csv);
  std::map<std::string, Value> missing = kTrackParams;
  missing["measurement_columns"] = names({"range", "elevation"});
  const Read one = read(path, 1, missing), parts = read(path, 2, missing);
  EXPECT_NE(one.error.find("no column 'elevation'"), std::string::npos) << one.error;
  EXPECT_EQ(parts.error, one.error);
}
