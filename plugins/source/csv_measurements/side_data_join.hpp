#pragma once
/// \file side_data_join.hpp
/// Per-measurement side data from a second file (docs/side_data.md): a table with an id
/// column and optionally a time column, e.g. satellite positions per (epoch time, PRN) or
/// sensor calibration per sensor id. Each measurement of the data set gets the non-key columns
/// of its row appended to MeasurementEpoch::auxiliary, so a model reads them as if they had
/// been in the measurement file.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "estgraph/data_set.hpp"

namespace estgraph::plugins {

struct SideDataTable {
  std::string label;                 ///< for messages: "node 'data', side_data (sats.csv)"
  Eigen::MatrixXd rows;              ///< one row per record, columns as named below
  std::vector<std::string> columns;  ///< names of the columns of `rows`
  std::string id_column = "id";      ///< the measurement id (integer)
  std::string time_column;           ///< the epoch time, s; empty: the table is per id only
  double time_tolerance = 1e-6;      ///< s, |time − epoch time| that still matches
};

/// Names of the auxiliary columns the join appends (the non-key columns, in table order).
std::vector<std::string> side_data_value_columns(const SideDataTable& table);

/// Appends each measurement's side data to its epoch's auxiliary rows (after the columns it
/// has). Throws DataError naming the epoch, time and id when a measurement has no row, and
/// naming both rows when two rows have the same key (same id, and times within the tolerance).
void join_side_data(DataSet& data, const SideDataTable& table);

}  // namespace estgraph::plugins
