#include "csv_measurements_source.hpp"
#include "side_data_join.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string_view>

#include "estgraph/error.hpp"
#include "estgraph/input_file.hpp"
#include "estgraph/printable_text.hpp"

namespace estgraph::plugins {

namespace {

/// One field of a line: a slice of the text it was read from (surrounding spaces and one pair
/// of double quotes removed). Offsets fit 32 bits: a data file has at most kMaxDataFileBytes.
struct Cell {
  std::uint32_t begin = 0;
  std::uint32_t size = 0;
};
static_assert(kMaxDataFileBytes <= UINT32_MAX, "Cell offsets are 32-bit");

struct Row {
  int line = 0;                ///< 1-based
  std::size_t line_begin = 0;  ///< offset of the line in the text (columns count from here)
  std::size_t first_cell = 0;  ///< its cells are cells[first_cell, first_cell + column count)
};

bool is_space(char c) { return std::isspace(static_cast<unsigned char>(c)) != 0; }

/// [begin, end) without surrounding white space.
void trim(std::string_view text, std::size_t& begin, std::size_t& end) {
  while (begin < end && is_space(text[begin])) ++begin;
  while (end > begin && is_space(text[end - 1])) --end;
}

/// Appends the fields of text[begin, end) to `cells`.
void split(std::string_view text, std::size_t begin, std::size_t end, char delimiter, std::vector<Cell>& cells) {
  std::size_t start = begin;
  for (;;) {
    const void* found = start < end ? std::memchr(text.data() + start, delimiter, end - start) : nullptr;
    const std::size_t stop = found ? static_cast<std::size_t>(static_cast<const char*>(found) - text.data()) : end;
    std::size_t first = start, last = stop;
    trim(text, first, last);
    if (last - first >= 2 && text[first] == '"' && text[last - 1] == '"') {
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
  return text.empty() || equals_ignoring_case(text, "nan") || equals_ignoring_case(text, "na") ||
         equals_ignoring_case(text, "null") || equals_ignoring_case(text, "-nan");
}

std::string format(double value) {
  std::ostringstream out;
  out.precision(17);
  out << value;
  return out.str();
}

/// A CSV file read whole into memory and split into cells in place: no string per line or
/// cell, numbers parsed with std::from_chars when asked for.
class CsvFile {
 public:
  /// `header_only`: stop after the header line (Plugin::check_inputs reads no data row).
  CsvFile(std::string path, char delimiter, bool header_only = false)
      : path_(std::move(path)), delimiter_(delimiter) {
    if (header_only) {
      // Line by line: a large file is not read for its first lines.
      std::ifstream in = open_regular_input_file(path_, "the CSV file", kMaxDataFileBytes);
      std::string line;
      for (int number = 1;; ++number) {
        const LineRead read = read_bounded_line(in, line, kMaxLineBytes);
        if (read == LineRead::EndOfFile) break;
        if (read == LineRead::TooLong) throw_line_too_long(number);
        if (number == 1) strip_utf8_bom(line);
        take_line(line, 0, line.size(), number);
        if (have_header_) break;
      }
    } else {
      text_ = read_regular_input_file(path_, "the CSV file", kMaxDataFileBytes);
      // The row and cell tables are sized once from the line count instead of growing by
      // doubling, which copied them and paged them in again at every step.
      line_count_ = 1 + static_cast<std::size_t>(std::count(text_.begin(), text_.end(), '\n'));
      std::size_t begin = 0;
      if (text_.compare(0, 3, "\xEF\xBB\xBF") == 0) begin = 3;  // a spreadsheet's UTF-8 byte-order mark
      for (int number = 1; begin < text_.size(); ++number) {
        const void* newline = std::memchr(text_.data() + begin, '\n', text_.size() - begin);
        const std::size_t end = newline ? static_cast<std::size_t>(static_cast<const char*>(newline) - text_.data())
                                        : text_.size();
        if (end - begin > kMaxLineBytes) throw_line_too_long(number);
        take_line(text_, begin, end, number);
        begin = end + 1;
      }
    }
    if (!have_header_) throw DataError(path_ + ": the file has no header line (column names)");
  }

  std::string where(int line, int column) const {
    return path_ + ":" + std::to_string(line) + ":" + std::to_string(column) + ": ";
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

  std::string_view text(const Row& row, int index) const {
    const Cell& cell = cell_of(row, index);
    return std::string_view(text_).substr(cell.begin, cell.size);
  }
  /// 1-based character position of a cell in its line.
  int column_of(const Row& row, int index) const {
    return static_cast<int>(cell_of(row, index).begin - row.line_begin) + 1;
  }

  /// The number in a cell; `allow_missing` maps empty/NaN cells to NaN, else they are errors.
  double number(const Row& row, int index, bool allow_missing) const {
    const std::string_view cell = text(row, index);
    const std::string& name = names_[static_cast<std::size_t>(index)];
    if (is_missing(cell)) {
      if (allow_missing) return std::nan("");
      throw DataError(where(row.line, column_of(row, index)) + "column '" + name + "' is " +
                      (cell.empty() ? std::string("empty") : "'" + printable_text(std::string(cell)) + "'") +
                      ", expected a number");
    }
    const char* first = cell.data();
    const char* const last = cell.data() + cell.size();
    if (last - first > 1 && first[0] == '+' && first[1] != '-') ++first;  // from_chars takes no '+'
    double value = 0.0;
    const auto [end, error] = std::from_chars(first, last, value);
    if (error == std::errc::invalid_argument || end != last)
      throw DataError(where(row.line, column_of(row, index)) + "'" + printable_text(std::string(cell)) +
                      "' in column '" + printable_text(name) + "' is not a number");
    if (error == std::errc::result_out_of_range || !std::isfinite(value))
      throw DataError(where(row.line, column_of(row, index)) + "'" + printable_text(std::string(cell)) +
                      "' in column '" + printable_text(name) + "' is not a finite number");
    return value;
  }

  const std::vector<Row>& rows() const { return rows_; }
  const std::vector<std::string>& names() const { return names_; }
  int header_line() const { return header_line_; }
  const std::string& path() const { return path_; }

 private:
  const Cell& cell_of(const Row& row, int index) const { return cells_[row.first_cell + static_cast<std::size_t>(index)]; }

  [[noreturn]] void throw_line_too_long(int number) const {
    throw DataError(where(number, 1) + "the line is longer than " + std::to_string(kMaxLineBytes) +
                    " bytes (docs/limits.md); is this a CSV text file?");
  }

  /// One line text[begin, end) (without its '\n'): skipped, the header, or a data row.
  void take_line(std::string_view text, std::size_t begin, std::size_t end, int number) {
    if (end > begin && text[end - 1] == '\r') --end;
    std::size_t first = begin, last = end;
    trim(text, first, last);
    if (first == last || text[first] == '#') return;
    if (have_header_ && (rows_.size() + 1) * names_.size() > kMaxCsvCells)
      throw DataError(where(number, 1) + "the file has more than " + std::to_string(kMaxCsvCells) +
                      " cells (data rows × columns, here " + std::to_string(rows_.size() + 1) + " × " +
                      std::to_string(names_.size()) + ") (docs/limits.md); split it, or drop the columns the graph "
                      "does not read");
    const std::size_t first_cell = cells_.size();
    split(text, begin, end, delimiter_, cells_);
    if (!have_header_) {
      header_line_ = number;
      for (std::size_t k = first_cell; k < cells_.size(); ++k) {
        const std::string name(text.substr(cells_[k].begin, cells_[k].size));
        const int column = static_cast<int>(cells_[k].begin - begin) + 1;
        if (name.empty()) throw DataError(where(number, column) + "empty column name in the header");
        if (index_.count(name))
          throw DataError(where(number, column) + "column '" + printable_text(name) + "' appears twice in the header");
        index_[name] = static_cast<int>(names_.size());
        names_.push_back(name);
      }
      cells_.resize(first_cell);  // the header's cells may point into a line that is not text_
      have_header_ = true;
      const std::size_t rows = std::min(line_count_, kMaxCsvCells / names_.size() + 1);
      rows_.reserve(rows);
      cells_.reserve(rows * names_.size());
      return;
    }
    const std::size_t count = cells_.size() - first_cell;
    if (count != names_.size())
      throw DataError(where(number, 1) + "expected " + std::to_string(names_.size()) +
                      " fields as in the header (line " + std::to_string(header_line_) + "), got " +
                      std::to_string(count));
    rows_.push_back({number, begin, first_cell});
  }

  std::string path_;
  char delimiter_ = ',';
  std::string text_;  // the whole file; cells point into it
  bool have_header_ = false;
  int header_line_ = 0;
  std::vector<std::string> names_;
  std::map<std::string, int> index_;
  std::vector<Cell> cells_;
  std::vector<Row> rows_;
  std::size_t line_count_ = 0;  // of text_ (0: header only): bounds the data rows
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

CsvMeasurementsSource::CsvMeasurementsSource(const Parameters& params) : node_(params.node()) {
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
  const CsvFile file(path_, delimiter_, /*header_only=*/true);
  file.column(time_column_, "time_column");
  for (const auto& name : truth_columns_) file.column(name, "truth_columns");
  for (const auto& name : measurement_columns_) file.column(name, "measurement_columns");
  if (layout_ == "long") {
    file.column(id_column_, "id_column");
    file.column(value_column_, "value_column");
    for (const auto& name : auxiliary_columns_) file.column(name, "auxiliary_columns");
  }
}

DataSetPtr CsvMeasurementsSource::generate(const RunContext&) {
  // The host shares this object between the runs of a campaign (same_data_every_run()),
  // possibly on several threads: the file is read by the first call.
  std::lock_guard<std::mutex> lock(mutex_);
  if (!cached_) cached_ = read();
  return cached_;
}

bool CsvMeasurementsSource::same_data_every_run() const { return true; }

DataSetPtr CsvMeasurementsSource::read() const {
  const CsvFile file(path_, delimiter_);
  const int time_index = file.column(time_column_, "time_column");
  std::vector<int> truth_index;
  for (const auto& name : truth_columns_) truth_index.push_back(file.column(name, "truth_columns"));

  auto data = std::make_shared<DataSet>();
  data->name = std::filesystem::path(path_).filename().string();
  data->time_scale = time_scale_;
  data->attributes["path"] = Value::string(path_);
  data->attributes["layout"] = Value::string(layout_);

  // Group the rows into epochs: one row each (wide) or consecutive equal times (long).
  const auto& rows = file.rows();
  std::vector<double> row_time(rows.size());
  std::vector<std::pair<size_t, size_t>> groups;  // [begin, end) row indices
  groups.reserve(rows.size());
  for (size_t r = 0; r < rows.size(); ++r) {
    row_time[r] = file.number(rows[r], time_index, false);
    if (layout_ == "long" && !groups.empty() && row_time[groups.back().first] == row_time[r])
      groups.back().second = r + 1;
    else
      groups.emplace_back(r, r + 1);
  }
  if (groups.empty())
    throw DataError(file.where(file.header_line(), 1) + "the file has a header but no data rows");

  // Column roles.
  std::vector<int> measurement_index;
  std::vector<int> ids;
  int id_index = -1, value_index = -1;
  std::vector<int> auxiliary_index;
  if (layout_ == "wide") {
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

  const size_t first_epoch = has_initial_time_ ? 0 : 1;
  const size_t T = groups.size() - first_epoch;
  data->epochs.resize(T);
  Eigen::MatrixXd truth;
  if (!truth_index.empty()) truth.resize(static_cast<Eigen::Index>(truth_index.size()),
                                         static_cast<Eigen::Index>(T + 1));
  double previous_time = has_initial_time_ ? initial_time_ : -INFINITY;
  int previous_line = 0;

  // One epoch's measurements, reused from epoch to epoch.
  std::vector<double> y;
  std::vector<int> epoch_ids;
  std::vector<double> auxiliary;                 // row-major, auxiliary_index.size() per measurement
  std::vector<std::pair<int, size_t>> id_rows;   // (id, row) of a long epoch, to find repeated ids
  const size_t aux_count = auxiliary_index.size();

  for (size_t g = 0; g < groups.size(); ++g) {
    const Row& first = rows[groups[g].first];
    const double time = row_time[groups[g].first];
    if (!(time > previous_time)) {
      throw DataError(file.where(first.line, file.column_of(first, time_index)) + "time " + format(time) +
                      " does not increase (" +
                      (previous_line > 0 ? "previous epoch at line " + std::to_string(previous_line) +
                                               " has " + format(previous_time)
                                         : "initial_time is " + format(previous_time)) +
                      "); epochs must be in increasing time order");
    }
    previous_time = time;
    previous_line = first.line;
    const size_t column = has_initial_time_ ? g + 1 : g;  // epoch index in 0..T
    for (size_t i = 0; i < truth_index.size(); ++i)
      truth(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(column)) =
          file.number(first, truth_index[i], false);

    // Measurements of this epoch.
    y.clear();
    epoch_ids.clear();
    auxiliary.clear();
    id_rows.clear();
    int first_measurement_line = 0, first_measurement_column = 0;
    std::string first_measurement_name;
    for (size_t r = groups[g].first; r < groups[g].second; ++r) {
      const Row& row = rows[r];
      if (layout_ == "wide") {
        for (size_t k = 0; k < measurement_index.size(); ++k) {
          const double value = file.number(row, measurement_index[k], true);
          if (std::isnan(value)) continue;
          if (y.empty()) {
            first_measurement_line = row.line;
            first_measurement_column = file.column_of(row, measurement_index[k]);
            first_measurement_name = file.names()[static_cast<size_t>(measurement_index[k])];
          }
          y.push_back(value);
          epoch_ids.push_back(ids[k]);
        }
      } else {
        const double value = file.number(row, value_index, true);
        if (std::isnan(value)) continue;
        const double id = file.number(row, id_index, false);
        if (id != std::floor(id) || id < 0 || id > 1e9)
          throw DataError(file.where(row.line, file.column_of(row, id_index)) + "id '" +
                          printable_text(std::string(file.text(row, id_index))) + "' is not a non-negative integer");
        if (y.empty()) {
          first_measurement_line = row.line;
          first_measurement_column = file.column_of(row, value_index);
          first_measurement_name = value_column_;
        }
        y.push_back(value);
        epoch_ids.push_back(static_cast<int>(id));
        id_rows.emplace_back(static_cast<int>(id), r);
        for (int a : auxiliary_index) auxiliary.push_back(file.number(row, a, false));
      }
    }
    if (id_rows.size() > 1) {
      // A repeated id is reported at its second row; of several, the one first in the file.
      std::sort(id_rows.begin(), id_rows.end());
      size_t repeated = rows.size();
      for (size_t k = 1; k < id_rows.size(); ++k)
        if (id_rows[k].first == id_rows[k - 1].first) repeated = std::min(repeated, id_rows[k].second);
      if (repeated < rows.size())
        throw DataError(file.where(rows[repeated].line, file.column_of(rows[repeated], id_index)) + "id " +
                        printable_text(std::string(file.text(rows[repeated], id_index))) +
                        " appears twice in the epoch at time " + format(time));
    }

    if (column == 0) {  // the prior epoch t_0
      if (!y.empty())
        throw DataError(file.where(first_measurement_line, first_measurement_column) +
                        "the first epoch (time " + format(time) +
                        ") is epoch 0, the prior time t_0, and cannot carry measurements (found "
                        "'" + first_measurement_name + "'); leave its measurement cells empty, or "
                        "set initial_time to make it epoch 1");
      data->initial_time = time;
      continue;
    }
    MeasurementEpoch& epoch = data->epochs[column - 1];
    epoch.time = time;
    epoch.y = Eigen::Map<const Eigen::VectorXd>(y.data(), static_cast<Eigen::Index>(y.size()));
    epoch.ids = epoch_ids;
    epoch.auxiliary = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
        auxiliary.data(), static_cast<Eigen::Index>(y.size()), static_cast<Eigen::Index>(aux_count));
  }
  if (has_initial_time_) data->initial_time = initial_time_;
  if (!truth_index.empty()) data->true_states = std::move(truth);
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
