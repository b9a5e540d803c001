#pragma once
/// \file csv_measurements_source.hpp
/// `source.csv_measurements`: a generic reader of measurements from a CSV file with a header
/// line (column names). Two layouts:
///
///   wide  one row per epoch:   time, <measurement columns...>, [<truth columns...>]
///         Measurement k of a row gets id column_ids[k] (default k, the position in
///         `measurement_columns`); an empty or NaN cell means "not measured at this epoch",
///         so m_t varies and may be 0.
///   long  one row per measurement:  time, id, value, [<auxiliary columns...>], [<truth...>]
///         Consecutive rows with the same time form one epoch (e.g. one row per satellite
///         with its PRN and ECEF position as auxiliary data). A row with an empty value is an
///         epoch (or part of one) without that measurement.
///
/// Time: the first epoch (first row, or first group of rows) is epoch 0, the prior time t_0,
/// and must carry no measurement — its truth columns give the true state at t_0. With
/// `initial_time` set, every row is a measurement epoch (1..T) after t_0 = initial_time; truth
/// columns then need a first row at t_0 and are refused. Times must increase from epoch to
/// epoch. Lines starting with '#' and blank lines are ignored.
///
/// Side data from a second file (`side_data`, docs/side_data.md): rows matched to each
/// measurement by id, or by time and id, their other columns appended to the measurement's
/// auxiliary data (after auxiliary_columns), in both layouts.
///
/// Every error names file:line:column and what was expected. Of several errors, the reader
/// reports the first it meets: a column missing from the header (looked up at the first data
/// row), then the rows in file order (each row is read once, in order). The file is read once per
/// campaign: the host keeps this object for every run (same_data_every_run()), which share the
/// parsed data set.
///
/// The file is read in chunks through one reused buffer, each row parsed straight into the
/// data set, which is sized once from the line count: reading takes the data set's memory and
/// the buffer's, not the file's. A file is refused beyond kMaxCsvCells data cells
/// (docs/limits.md), which bounds the data set. With RunContext::threads > 1 a large wide file
/// is read in parts, one per thread (read()); the data set and the errors are those of one thread.

#include <atomic>
#include <cstddef>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "estgraph/plugin.hpp"
#include "estgraph/source.hpp"
#include "side_data_join.hpp"

namespace estgraph::plugins {

/// Data rows × columns of one CSV file, at most (a data set of up to about 80 MB of values):
/// e.g. 1 million rows of 10 columns, a day at 10 Hz with 11 columns.
inline constexpr std::size_t kMaxCsvCells = 10'000'000;

class CsvMeasurementsSource final : public Source {
 public:
  static PluginManifest manifest();
  explicit CsvMeasurementsSource(const Parameters& params);
  /// Reads the file `read_chunk_bytes` at a time (tests: lines straddling chunk boundaries).
  CsvMeasurementsSource(const Parameters& params, std::size_t read_chunk_bytes);

  DataSetPtr generate(const RunContext& context) override;
  bool same_data_every_run() const override;
  /// Reads the header line only: every column the parameters name must be in it.
  void check_inputs() const override;

  /// Parses a file with the configured layout (the work generate() does once). With
  /// `threads` > 1 a wide file of at least 2 MiB is read in parts, one per thread (each part
  /// from a line start near k / threads of its bytes, its rows appended in order); the data set
  /// is the same as on one thread, and so is any error: when a part fails, or times do not
  /// increase across two parts, the file is read again on one thread, which reports the first
  /// error in file order.
  DataSetPtr read(int threads = 1) const;
  /// Parts the last read() took (1 unless it read in parts), for tests and diagnostics.
  int last_read_parts() const { return last_read_parts_.load(); }

 private:
  std::string node_;
  std::size_t chunk_bytes_;
  std::string path_;
  std::string layout_;
  char delimiter_ = ',';
  std::string time_column_;
  std::vector<std::string> measurement_columns_;
  std::vector<int> column_ids_;
  std::string id_column_, value_column_;
  std::vector<std::string> auxiliary_columns_;
  std::vector<std::string> truth_columns_;
  bool has_initial_time_ = false;
  double initial_time_ = 0.0;
  std::string time_scale_;
  std::optional<SideDataTable> side_data_;

  std::mutex mutex_;
  DataSetPtr cached_;
  mutable std::atomic<int> last_read_parts_{0};
};

}  // namespace estgraph::plugins
