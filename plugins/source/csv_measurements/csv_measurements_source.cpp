#include "csv_measurements_source.hpp"
#include "csv_line_reader.hpp"
#include "csv_number.hpp"
#include "side_data_join.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>
#include <string_view>
#include <thread>
#include <exception>
#include <system_error>

#include "estgraph/error.hpp"
#include "estgraph/input_file.hpp"
#include "estgraph/printable_text.hpp"

namespace estgraph::plugins {

namespace {

/// One field of the current line: a slice of it (surrounding spaces and one pair of double
/// quotes removed), offsets from the start of the line (which is at most kMaxLineBytes long).
struct Cell {
  std::uint32_t begin = 0;
  std::uint32_t size = 0;
};
static_assert(kMaxLineBytes <= UINT32_MAX, "Cell offsets are 32-bit");

/// std::isspace in the "C" locale, without its call and table lookup per character.
bool is_space(char c) { return c == ' ' || (c >= '\t' && c <= '\r'); }

/// [begin, end) without surrounding white space.
void trim(std::string_view text, std::size_t& begin, std::size_t& end) {
  while (begin < end && is_space(text[begin])) ++begin;
  while (end > begin && is_space(text[end - 1])) --end;
}

/// The fields of `line`, replacing those in `cells`.
void split(std::string_view line, char delimiter, std::vector<Cell>& cells) {
  cells.clear();
  const std::size_t end = line.size();
  std::size_t start = 0;
  for (;;) {
    const void* found = start < end ? std::memchr(line.data() + start, delimiter, end - start) : nullptr;
    const std::size_t stop = found ? static_cast<std::size_t>(static_cast<const char*>(found) - line.data()) : end;
    std::size_t first = start, last = stop;
    trim(line, first, last);
    if (last - first >= 2 && line[first] == '"' && line[last - 1] == '"') {
      ++first;
      --last;
    }
    cells.push_back({static_cast<std::uint32_t>(first), static_cast<std::uint32_t>(last - first)});
    if (!found) break;
    start = stop + 1;
  }
}

bool equals_ignoring_case(std::string_view text, std::string_view lower) {
  if (text.size() != lower.size()) return false;
  for (std::size_t i = 0; i < text.size(); ++i)
    if (std::tolower(static_cast<unsigned char>(text[i])) != lower[i]) return false;
  return true;
}

bool is_missing(std::string_view text) {
  if (text.empty()) return true;
  if ((text[0] >= '0' && text[0] <= '9') || text[0] == '.' || text[0] == '+') return false;  // most cells
  return equals_ignoring_case(text, "nan") || equals_ignoring_case(text, "na") ||
         equals_ignoring_case(text, "null") || equals_ignoring_case(text, "-nan");
}

std::string format(double value) {
  std::ostringstream out;
  out.precision(17);
  out << value;
  return out.str();
}

/// A CSV file read row by row: the header line, then one data row at a time, split into
/// cells in place in the line reader's buffer (no string per line or cell, no table of the
/// file), numbers parsed when asked for.
class CsvFile {
 public:
  /// Reads up to the header line (Plugin::check_inputs reads no data row). `count_rows`: count
  /// the lines of the file first, for data_row_bound().
  /// `parts` > 1: also find split points for reading the file in that many parts.
  CsvFile(std::string path, char delimiter, std::size_t chunk_bytes, bool count_rows, int parts = 1)
      : lines_(std::move(path), chunk_bytes), delimiter_(delimiter) {
    if (count_rows) line_count_ = lines_.count_lines(parts);
    std::string_view line;
    while (!have_header_ && lines_.next(line)) take_header(line);
    if (!have_header_) throw DataError(path_() + ": the file has no header line (column names)");
    cells_.reserve(names_.size() + 1);
  }

  /// The rows of `whole` from byte `begin` (a split point, after `lines_before` lines) up to
  /// byte `end`: its header, its own reader.
  CsvFile(const CsvFile& whole, std::uintmax_t begin, std::uintmax_t end, int lines_before)
      : lines_(whole.path_(), whole.lines_.chunk_bytes(), begin, end, lines_before),
        delimiter_(whole.delimiter_),
        have_header_(true),
        header_line_(whole.header_line_),
        names_(whole.names_),
        index_(whole.index_) {
    cells_.reserve(names_.size() + 1);
  }

  const std::vector<CsvLineReader::SplitPoint>& split_points() const { return lines_.split_points(); }
  /// Rows end at byte `end` (a split point): the rest is read by other parts.
  void stop_at(std::uintmax_t end) { lines_.stop_at(end); }
  /// Lines of the file, when counted.
  std::size_t line_count() const { return line_count_; }

  std::string where(int line, int column) const {
    return path_() + ":" + std::to_string(line) + ":" + std::to_string(column) + ": ";
  }

  /// Index of a column; DataError naming the header line and the available columns.
  int column(const std::string& name, const char* role) const {
    auto it = index_.find(name);
    if (it != index_.end()) return it->second;
    std::string available;
    for (const auto& n : names_) available += (available.empty() ? "" : ", ") + printable_text(n, 80);
    throw DataError(where(header_line_, 1) + "no column '" + printable_text(name) + "' (" + role +
                    ") in the header; the columns are: " + printable_text(available, 2000));
  }

  /// Advances to the next data row (skipping comments and blank lines); false at the end.
  bool next_row() {
    std::string_view line;
    while (lines_.next(line)) {
      if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
      std::size_t first = 0, last = line.size();
      trim(line, first, last);
      if (first == last || line[first] == '#') continue;
      const int number = lines_.line_number();
      if ((rows_ + 1) * names_.size() > kMaxCsvCells)
        throw DataError(where(number, 1) + "the file has more than " + std::to_string(kMaxCsvCells) +
                        " cells (data rows × columns, here " + std::to_string(rows_ + 1) + " × " +
                        std::to_string(names_.size()) + ") (docs/limits.md); split it, or drop the columns the graph "
                        "does not read");
      split(line, delimiter_, cells_);
      if (cells_.size() != names_.size())
        throw DataError(where(number, 1) + "expected " + std::to_string(names_.size()) +
                        " fields as in the header (line " + std::to_string(header_line_) + "), got " +
                        std::to_string(cells_.size()));
      line_ = line;
      ++rows_;
      return true;
    }
    return false;
  }

  /// Of the current data row: its line number, a cell's text and 1-based character position.
  int line() const { return lines_.line_number(); }
  std::string_view text(int index) const {
    const Cell& cell = cells_[static_cast<std::size_t>(index)];
    return line_.substr(cell.begin, cell.size);
  }
  int column_of(int index) const { return static_cast<int>(cells_[static_cast<std::size_t>(index)].begin) + 1; }

  /// The number in a cell of the current row; `allow_missing` maps empty/NaN cells to NaN,
  /// else they are errors.
  double number(int index, bool allow_missing) const {
    const std::string_view cell = text(index);
    if (is_missing(cell)) {
      if (allow_missing) return std::nan("");
      throw DataError(where(line(), column_of(index)) + "column '" + names_[static_cast<std::size_t>(index)] +
                      "' is " + (cell.empty() ? std::string("empty") : "'" + printable_text(std::string(cell)) + "'") +
                      ", expected a number");
    }
    double value = 0.0;
    const CsvNumber parsed = parse_csv_number(cell, value);
    if (parsed != CsvNumber::Finite)
      throw DataError(where(line(), column_of(index)) + "'" + printable_text(std::string(cell)) + "' in column '" +
                      printable_text(names_[static_cast<std::size_t>(index)]) + "' is not a " +
                      (parsed == CsvNumber::NotANumber ? "number" : "finite number"));
    return value;
  }

  const std::vector<std::string>& names() const { return names_; }
  int header_line() const { return header_line_; }
  /// At least the data rows of the file (its lines after the header), when counted.
  std::size_t data_row_bound() const { return line_count_ > static_cast<std::size_t>(header_line_) ? line_count_ - static_cast<std::size_t>(header_line_) : 0; }

 private:
  const std::string& path_() const { return lines_.path(); }

  /// One line before the header: skipped (blank or a comment), or the header.
  void take_header(std::string_view line) {
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    std::size_t first = 0, last = line.size();
    trim(line, first, last);
    if (first == last || line[first] == '#') return;
    const int number = lines_.line_number();
    split(line, delimiter_, cells_);
    header_line_ = number;
    for (const Cell& cell : cells_) {
      const std::string name(line.substr(cell.begin, cell.size));
      const int column = static_cast<int>(cell.begin) + 1;
      if (name.empty()) throw DataError(where(number, column) + "empty column name in the header");
      if (index_.count(name))
        throw DataError(where(number, column) + "column '" + printable_text(name) + "' appears twice in the header");
      index_[name] = static_cast<int>(names_.size());
      names_.push_back(name);
    }
    have_header_ = true;
  }

  CsvLineReader lines_;
  char delimiter_ = ',';
  bool have_header_ = false;
  int header_line_ = 0;
  std::vector<std::string> names_;
  std::map<std::string, int> index_;
  std::vector<Cell> cells_;  // of the current line
  std::string_view line_;    // the current data row, in lines_' buffer
  std::size_t rows_ = 0;     // data rows so far
  std::size_t line_count_ = 0;
};

}  // namespace

PluginManifest CsvMeasurementsSource::manifest() {
  PluginManifest m;
  m.name = "source.csv_measurements";
  m.kind = PluginKind::Source;
  m.version = "1.0.0";
  m.description =
      "Measurements from a CSV file (one row per epoch, or one row per measurement), empty/NaN "
      "cells = not measured, optional truth columns";
  m.parameters.required("path", ParameterType::InputFile, "", "The CSV file (with a header line)")
      .choice("layout", "wide", {"wide", "long"},
              "wide: one row per epoch, one column per measurement; long: one row per "
              "measurement (time, id, value, auxiliary columns), rows with equal time form an epoch")
      .string("delimiter", ",", "Field separator (one character)")
      .string("time_column", "time", "Column of the epoch time")
      .string_list("measurement_columns", {},
                   "wide: the measurement columns in id order (default: every column that is not "
                   "the time or a truth column)")
      .vector("column_ids", Eigen::VectorXd(0), "",
              "wide: the measurement id of each measurement column (default 0, 1, 2, ...)")
      .string("id_column", "id", "long: column of the integer measurement id")
      .string("value_column", "value", "long: column of the measured value")
      .string_list("auxiliary_columns", {},
                   "long: per-measurement auxiliary columns (e.g. satellite ECEF position), "
                   "in MeasurementEpoch::auxiliary order")
      .string_list("truth_columns", {},
                   "Columns of the true state in the model's state order (gives NEES); the first "
                   "epoch's row is the truth at t_0")
      .real("initial_time", std::nan(""), "s",
            "t_0 before the first row (every row is then a measurement epoch); default: the "
            "first row is epoch 0 (the prior time) and carries no measurement")
      .string("time_scale", "s", "Name of the time scale, e.g. \"GPST seconds of week\"")
      .matrix("side_data", Eigen::MatrixXd(0, 0), "",
              "Per-measurement side data from another file, e.g. { file: sats.csv, header_lines: 1 }: "
              "one row per id (or per time and id); its other columns are appended to each "
              "measurement's auxiliary data (docs/side_data.md)")
      .string_list("side_data_columns", {},
                   "Names of side_data's columns; 'id' (required) is matched with the measurement id, "
                   "'time' (optional) with the epoch time")
      .real("side_data_time_tolerance", 1e-6, "s", "Largest |side_data time - epoch time| that matches", 0.0);
  return m;
}

CsvMeasurementsSource::CsvMeasurementsSource(const Parameters& params)
    : CsvMeasurementsSource(params, CsvLineReader::kDefaultChunkBytes) {}

CsvMeasurementsSource::CsvMeasurementsSource(const Parameters& params, std::size_t read_chunk_bytes)
    : node_(params.node()), chunk_bytes_(read_chunk_bytes) {
  path_ = params.string("path");
  layout_ = params.string("layout");
  const std::string& delimiter = params.string("delimiter");
  if (delimiter.size() != 1) params.fail("delimiter", "must be exactly one character");
  delimiter_ = delimiter[0];
  time_column_ = params.string("time_column");
  measurement_columns_ = params.string_list("measurement_columns");
  const Eigen::VectorXd ids = params.vector("column_ids");
  for (Eigen::Index i = 0; i < ids.size(); ++i) {
    if (ids(i) != std::floor(ids(i)) || ids(i) < 0)
      params.fail("column_ids", "entry " + std::to_string(i) + " is " + format(ids(i)) +
                                    ", expected a non-negative integer");
    column_ids_.push_back(static_cast<int>(ids(i)));
  }
  if (!column_ids_.empty() && column_ids_.size() != measurement_columns_.size())
    params.fail("column_ids", "has " + std::to_string(column_ids_.size()) +
                                  " ids but measurement_columns names " +
                                  std::to_string(measurement_columns_.size()) + " columns");
  if (std::set<int>(column_ids_.begin(), column_ids_.end()).size() != column_ids_.size())
    params.fail("column_ids", "ids must be distinct");
  id_column_ = params.string("id_column");
  value_column_ = params.string("value_column");
  auxiliary_columns_ = params.string_list("auxiliary_columns");
  truth_columns_ = params.string_list("truth_columns");
  if (layout_ == "wide" && !auxiliary_columns_.empty())
    params.fail("auxiliary_columns",
                "auxiliary columns are per measurement and need layout: long");
  if (layout_ == "long" && !measurement_columns_.empty())
    params.fail("measurement_columns", "is for layout: wide (long uses id_column/value_column)");
  const double initial_time = params.real("initial_time");
  has_initial_time_ = !std::isnan(initial_time);
  initial_time_ = initial_time;
  if (has_initial_time_ && !truth_columns_.empty())
    params.fail("initial_time",
                "cannot be combined with truth_columns: the truth at t_0 comes from the first "
                "row, which is then epoch 0 (remove initial_time)");
  time_scale_ = params.string("time_scale");

  const Eigen::MatrixXd side = params.matrix("side_data");
  const std::vector<std::string> side_columns = params.string_list("side_data_columns");
  if (side.size() == 0) {
    if (!side_columns.empty()) params.fail("side_data_columns", "is given, but side_data is not");
  } else {
    if (side_columns.empty())
      params.fail("side_data_columns", "must name side_data's " + std::to_string(side.cols()) +
                                           " columns (with 'id', and 'time' to match epoch times)");
    if (static_cast<Eigen::Index>(side_columns.size()) != side.cols())
      params.fail("side_data_columns", "names " + std::to_string(side_columns.size()) + " columns, but side_data has " +
                                           std::to_string(side.cols()));
    if (std::set<std::string>(side_columns.begin(), side_columns.end()).size() != side_columns.size())
      params.fail("side_data_columns", "names a column twice");
    if (std::find(side_columns.begin(), side_columns.end(), "id") == side_columns.end())
      params.fail("side_data_columns", "has no 'id' column (the measurement id each row belongs to)");
    SideDataTable table;
    table.label = "side_data";
    table.rows = side;
    table.columns = side_columns;
    if (std::find(side_columns.begin(), side_columns.end(), "time") != side_columns.end()) table.time_column = "time";
    table.time_tolerance = params.real("side_data_time_tolerance");
    side_data_ = std::move(table);
  }
}

void CsvMeasurementsSource::check_inputs() const {
  const CsvFile file(path_, delimiter_, chunk_bytes_, /*count_rows=*/false);
  file.column(time_column_, "time_column");
  for (const auto& name : truth_columns_) file.column(name, "truth_columns");
  for (const auto& name : measurement_columns_) file.column(name, "measurement_columns");
  if (layout_ == "long") {
    file.column(id_column_, "id_column");
    file.column(value_column_, "value_column");
    for (const auto& name : auxiliary_columns_) file.column(name, "auxiliary_columns");
  }
}

DataSetPtr CsvMeasurementsSource::generate(const RunContext& context) {
  // The host shares this object between the runs of a campaign (same_data_every_run()),
  // possibly on several threads: the file is read by the first call.
  std::lock_guard<std::mutex> lock(mutex_);
  if (!cached_) cached_ = read(context.threads);
  return cached_;
}

bool CsvMeasurementsSource::same_data_every_run() const { return true; }

namespace {

/// The measurement id of a row of the long layout, where it is in the file and its text (to
/// report a repeated id at its second row once the epoch is complete).
struct IdCell {
  int id = 0;
  std::size_t order = 0;  // of the measurement in its epoch
  int line = 0, column = 0;
  std::string text;
};

}  // namespace

namespace {

/// The rows of one part of a file: the whole file, or the byte range from one split point to
/// the next (parts after the first continue the epochs: none of their rows is the prior epoch).
struct CsvRows {
  std::vector<MeasurementEpoch> epochs;
  /// A part read on a thread of its own keeps its epochs flat instead (times, measurement
  /// counts, values and ids one after the other; wide rows have no auxiliary data), and the
  /// calling thread makes them MeasurementEpochs: every thread allocating an epoch's blocks
  /// from the one heap (run_heap.hpp) made them wait on its lock, 40 % more CPU in all.
  bool flat = false;
  std::vector<double> times, values;
  std::vector<int> counts, ids;
  Eigen::MatrixXd truth;  // truth columns x capacity; the first `groups` columns are this part's
  std::size_t groups = 0;  // epochs begun: rows (wide) or runs of equal times (long), prior included
  double initial_time = 0.0;  // the prior epoch's time, if the part holds it
  double first_time = 0.0, last_time = 0.0;  // of its first and last epoch
};

/// Parts a file of `bytes` is read in on `threads` threads: one per thread, of at least
/// kMinPartBytes each (a thread costs ~50 µs to start; a smaller file is read faster on one).
constexpr std::uintmax_t kMinPartBytes = std::uintmax_t{1} << 20;

}  // namespace

DataSetPtr CsvMeasurementsSource::read(int threads) const {
  const bool wide = layout_ == "wide";
  std::error_code size_error;
  const std::uintmax_t bytes = std::filesystem::file_size(path_, size_error);
  // Only the wide layout is split: an epoch of the long layout spans rows, which a split
  // point could cut.
  const int parts_wanted =
      wide && threads > 1 && !size_error
          ? static_cast<int>(std::max<std::uintmax_t>(1, std::min<std::uintmax_t>(static_cast<std::uintmax_t>(threads), bytes / kMinPartBytes)))
          : 1;
  CsvFile file(path_, delimiter_, chunk_bytes_, /*count_rows=*/true, parts_wanted);
  const int time_index = file.column(time_column_, "time_column");
  std::vector<int> truth_index;
  for (const auto& name : truth_columns_) truth_index.push_back(file.column(name, "truth_columns"));

  auto data = std::make_shared<DataSet>();
  data->name = std::filesystem::path(path_).filename().string();
  data->time_scale = time_scale_;
  data->attributes["path"] = Value::string(path_);
  data->attributes["layout"] = Value::string(layout_);

  // Column roles (looked up at the first data row: a file without data rows is reported as such).
  bool have_roles = false;
  std::vector<int> measurement_index;
  std::vector<int> ids;
  int id_index = -1, value_index = -1;
  std::vector<int> auxiliary_index;
  const auto look_up_roles = [&] {
    if (wide) {
      std::vector<std::string> columns = measurement_columns_;
      if (columns.empty())
        for (const auto& name : file.names())
          if (name != time_column_ &&
              std::find(truth_columns_.begin(), truth_columns_.end(), name) == truth_columns_.end())
            columns.push_back(name);
      for (size_t k = 0; k < columns.size(); ++k) {
        measurement_index.push_back(file.column(columns[k], "measurement_columns"));
        ids.push_back(column_ids_.empty() ? static_cast<int>(k) : column_ids_[k]);
      }
      Value::List names;
      for (const auto& name : columns) names.push_back(Value::string(name));
      data->attributes["measurement_columns"] = Value::list(names);
    } else {
      id_index = file.column(id_column_, "id_column");
      value_index = file.column(value_column_, "value_column");
      for (const auto& name : auxiliary_columns_)
        auxiliary_index.push_back(file.column(name, "auxiliary_columns"));
    }
    have_roles = true;
  };

  // The rows of one part into `rows`, whose epochs and truth are sized once from a line count
  // (`row_bound`, an upper bound of the epochs they will hold, exact for a wide file without
  // comments; the first part's is the whole file's, as its epochs become the data set's):
  // growing them by doubling would copy them and page them in again. Memory reserved beyond
  // the epochs is never touched, so it takes no pages.
  const auto read_rows = [&](CsvFile& part, bool continuation, std::size_t row_bound, CsvRows& rows) {
    if (rows.flat) {
      rows.times.reserve(row_bound);
      rows.counts.reserve(row_bound);
      rows.values.reserve(row_bound * measurement_index.size());
      rows.ids.reserve(row_bound * measurement_index.size());
    } else {
      rows.epochs.reserve(row_bound);
    }
    if (!truth_index.empty())
      rows.truth.resize(static_cast<Eigen::Index>(truth_index.size()), static_cast<Eigen::Index>(std::max<std::size_t>(row_bound, 1)));
    // Epoch numbers within the part: a continuing part's first row is a measurement epoch.
    const bool prior_in_file = !continuation && !has_initial_time_;
    double previous_time = continuation ? -INFINITY : (has_initial_time_ ? initial_time_ : -INFINITY);
    int previous_line = 0;
    std::size_t& groups = rows.groups;

    // The epoch being read, reused from epoch to epoch.
    double time = 0.0;
    std::vector<double> y;
    std::vector<int> epoch_ids;
    std::vector<double> auxiliary;  // row-major, auxiliary_index.size() per measurement
    std::vector<IdCell> id_cells;   // of a long epoch, to find repeated ids
    std::vector<std::pair<int, std::size_t>> by_id;  // (id, order) of id_cells, sorted
    int first_measurement_line = 0, first_measurement_column = 0;
    int first_measurement_index = -1;  // the column of the epoch's first measurement

    const auto finish_epoch = [&] {
      if (id_cells.size() > 1) {
        // A repeated id is reported at its second row; of several, the one first in the file.
        by_id.clear();
        for (const IdCell& cell : id_cells) by_id.emplace_back(cell.id, cell.order);
        std::sort(by_id.begin(), by_id.end());
        std::size_t repeated = id_cells.size();
        for (size_t k = 1; k < by_id.size(); ++k)
          if (by_id[k].first == by_id[k - 1].first) repeated = std::min(repeated, by_id[k].second);
        if (repeated < id_cells.size()) {
          const IdCell& cell = id_cells[repeated];
          throw DataError(part.where(cell.line, cell.column) + "id " + printable_text(cell.text) +
                          " appears twice in the epoch at time " + format(time));
        }
      }
      if (prior_in_file && groups == 1) {  // the prior epoch t_0
        if (!y.empty())
          throw DataError(part.where(first_measurement_line, first_measurement_column) +
                          "the first epoch (time " + format(time) +
                          ") is epoch 0, the prior time t_0, and cannot carry measurements (found "
                          "'" + (wide ? part.names()[static_cast<size_t>(first_measurement_index)] : value_column_) +
                          "'); leave its measurement cells empty, or set initial_time to make it epoch 1");
        rows.initial_time = time;
        return;
      }
      if (rows.flat) {
        rows.times.push_back(time);
        rows.counts.push_back(static_cast<int>(y.size()));
        rows.values.insert(rows.values.end(), y.begin(), y.end());
        rows.ids.insert(rows.ids.end(), epoch_ids.begin(), epoch_ids.end());
        return;
      }
      MeasurementEpoch& epoch = rows.epochs.emplace_back();
      epoch.time = time;
      epoch.y = Eigen::Map<const Eigen::VectorXd>(y.data(), static_cast<Eigen::Index>(y.size()));
      epoch.ids = epoch_ids;
      epoch.auxiliary = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
          auxiliary.data(), static_cast<Eigen::Index>(y.size()), static_cast<Eigen::Index>(auxiliary_index.size()));
    };

    while (part.next_row()) {
      const double row_time = part.number(time_index, false);
      if (!have_roles) look_up_roles();
      if (wide || groups == 0 || row_time != time) {
        if (groups > 0) finish_epoch();
        if (!(row_time > previous_time)) {
          throw DataError(part.where(part.line(), part.column_of(time_index)) + "time " + format(row_time) +
                          " does not increase (" +
                          (previous_line > 0 ? "previous epoch at line " + std::to_string(previous_line) +
                                                   " has " + format(previous_time)
                                             : "initial_time is " + format(previous_time)) +
                          "); epochs must be in increasing time order");
        }
        if (groups == 0) rows.first_time = row_time;
        previous_time = row_time;
        previous_line = part.line();
        time = row_time;
        const size_t column = groups;  // of the part's truth (truth and initial_time exclude each other)
        ++groups;
        if (!truth_index.empty()) {
          if (static_cast<Eigen::Index>(column) >= rows.truth.cols())  // only if the file grew since it was counted
            rows.truth.conservativeResize(Eigen::NoChange, 2 * rows.truth.cols());
          for (size_t i = 0; i < truth_index.size(); ++i)
            rows.truth(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(column)) = part.number(truth_index[i], false);
        }
        y.clear();
        epoch_ids.clear();
        auxiliary.clear();
        id_cells.clear();
      }

      // Measurements of this row.
      if (wide) {
        for (size_t k = 0; k < measurement_index.size(); ++k) {
          const double value = part.number(measurement_index[k], true);
          if (std::isnan(value)) continue;
          if (y.empty()) {
            first_measurement_line = part.line();
            first_measurement_column = part.column_of(measurement_index[k]);
            first_measurement_index = measurement_index[k];
          }
          y.push_back(value);
          epoch_ids.push_back(ids[k]);
        }
      } else {
        const double value = part.number(value_index, true);
        if (std::isnan(value)) continue;
        const double id = part.number(id_index, false);
        if (id != std::floor(id) || id < 0 || id > 1e9)
          throw DataError(part.where(part.line(), part.column_of(id_index)) + "id '" +
                          printable_text(std::string(part.text(id_index))) + "' is not a non-negative integer");
        if (y.empty()) {
          first_measurement_line = part.line();
          first_measurement_column = part.column_of(value_index);
        }
        id_cells.push_back({static_cast<int>(id), y.size(), part.line(), part.column_of(id_index), std::string(part.text(id_index))});
        y.push_back(value);
        epoch_ids.push_back(static_cast<int>(id));
        for (int a : auxiliary_index) auxiliary.push_back(part.number(a, false));
      }
    }
    if (groups == 0) {
      if (continuation) return;  // a part of comments only
      throw DataError(part.where(part.header_line(), 1) + "the file has a header but no data rows");
    }
    finish_epoch();
    rows.last_time = time;
  };

  std::vector<CsvRows> parts(1);
  bool in_parts = false;
  const std::vector<CsvLineReader::SplitPoint>& splits = file.split_points();
  if (parts_wanted > 1 && !splits.empty() && splits.front().lines_before >= file.header_line() &&
      file.line_count() * file.names().size() <= kMaxCsvCells) {
    // Every part knows the roles before its first row. A missing column is left to the
    // sequential read below, which reports it where it always has (at the first data row).
    try {
      look_up_roles();
      in_parts = true;
    } catch (const Error&) {
      in_parts = false;
    }
  }
  if (in_parts) {
    parts.resize(splits.size() + 1);
    std::vector<std::exception_ptr> failures(parts.size());
    const auto row_bound = [&](std::size_t k) {  // of part k >= 1: its lines
      const std::size_t end = k < splits.size() ? static_cast<std::size_t>(splits[k].lines_before) : file.line_count();
      return end - static_cast<std::size_t>(splits[k - 1].lines_before);
    };
    file.stop_at(splits.front().offset);
    std::vector<std::thread> helpers;
    bool all_started = true;
    for (std::size_t k = 1; k < parts.size() && all_started; ++k) {
      parts[k].flat = true;
      try {
        helpers.emplace_back([&, k] {
          try {
            const std::uintmax_t end = k < splits.size() ? splits[k].offset : UINTMAX_MAX;
            CsvFile part(file, splits[k - 1].offset, end, splits[k - 1].lines_before);
            read_rows(part, /*continuation=*/true, row_bound(k), parts[k]);
          } catch (...) {
            failures[k] = std::current_exception();
          }
        });
      } catch (const std::system_error&) {
        all_started = false;  // no thread to be had (a process or memory limit): one thread reads it all
      }
    }
    if (all_started) {
      try {
        read_rows(file, /*continuation=*/false, file.data_row_bound(), parts[0]);
      } catch (...) {
        failures[0] = std::current_exception();
      }
    }
    for (std::thread& helper : helpers) helper.join();
    if (!all_started) return read(1);
    // The parts agree with one read in order only if none failed and the times increase
    // across their boundaries; otherwise the sequential read finds the first error in file
    // order and words it as always.
    bool agree = std::all_of(failures.begin(), failures.end(), [](const std::exception_ptr& e) { return !e; });
    double last_time = parts[0].last_time;
    for (std::size_t k = 1; agree && k < parts.size(); ++k) {
      if (parts[k].groups == 0) continue;
      agree = parts[k].first_time > last_time;
      last_time = parts[k].last_time;
    }
    if (!agree) return read(1);
    last_read_parts_.store(static_cast<int>(parts.size()));
  } else {
    last_read_parts_.store(1);
    read_rows(file, /*continuation=*/false, file.data_row_bound(), parts[0]);
  }

  // The parts in order: the first part's epochs, then those of the others made from their
  // flat rows; their truth columns appended.
  data->epochs = std::move(parts[0].epochs);
  data->initial_time = has_initial_time_ ? initial_time_ : parts[0].initial_time;
  for (std::size_t k = 1; k < parts.size(); ++k) {
    const CsvRows& part = parts[k];
    std::size_t first = 0;  // of the epoch's values and ids
    for (std::size_t e = 0; e < part.times.size(); ++e) {
      const auto m = static_cast<std::size_t>(part.counts[e]);
      MeasurementEpoch& epoch = data->epochs.emplace_back();
      epoch.time = part.times[e];
      epoch.y = Eigen::Map<const Eigen::VectorXd>(part.values.data() + first, static_cast<Eigen::Index>(m));
      epoch.ids.assign(part.ids.begin() + static_cast<std::ptrdiff_t>(first), part.ids.begin() + static_cast<std::ptrdiff_t>(first + m));
      epoch.auxiliary.resize(static_cast<Eigen::Index>(m), 0);
      first += m;
    }
  }
  if (!truth_index.empty()) {
    Eigen::MatrixXd truth = std::move(parts[0].truth);
    const Eigen::Index columns = static_cast<Eigen::Index>(data->epochs.size() + 1);
    Eigen::Index filled = static_cast<Eigen::Index>(parts[0].groups);
    if (truth.cols() != columns) truth.conservativeResize(Eigen::NoChange, columns);
    for (std::size_t k = 1; k < parts.size(); ++k) {
      const Eigen::Index n = static_cast<Eigen::Index>(parts[k].groups);
      truth.middleCols(filled, n) = parts[k].truth.leftCols(n);
      filled += n;
    }
    data->true_states = std::move(truth);
  }
  Value::List auxiliary_names;
  for (const auto& name : auxiliary_columns_) auxiliary_names.push_back(Value::string(name));
  if (side_data_) {
    join_side_data(*data, *side_data_);
    for (const auto& name : side_data_value_columns(*side_data_)) auxiliary_names.push_back(Value::string(name));
  }
  if (!auxiliary_names.empty()) data->attributes["auxiliary_columns"] = Value::list(auxiliary_names);
  return data;
}

}  // namespace estgraph::plugins
