#include "side_data_join.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <utility>

#include "estgraph/error.hpp"

namespace estgraph::plugins {

namespace {

std::string number(double value) {
  std::ostringstream out;
  out.precision(12);
  out << value;
  return out.str();
}

int column_of(const SideDataTable& table, const std::string& name, const char* role) {
  const auto it = std::find(table.columns.begin(), table.columns.end(), name);
  if (it == table.columns.end())
    throw ConfigError(table.label + ": the " + role + " column '" + name + "' is not among its columns");
  return static_cast<int>(it - table.columns.begin());
}

/// A record's key: (time, id) or (0, id), and its row (1-based, as a user counts data rows).
struct Key {
  double time;
  long id;
  Eigen::Index row;
};

}  // namespace

std::vector<std::string> side_data_value_columns(const SideDataTable& table) {
  std::vector<std::string> names;
  for (const std::string& name : table.columns)
    if (name != table.id_column && name != table.time_column) names.push_back(name);
  return names;
}

void join_side_data(DataSet& data, const SideDataTable& table) {
  if (static_cast<Eigen::Index>(table.columns.size()) != table.rows.cols())
    throw ConfigError(table.label + ": " + std::to_string(table.columns.size()) + " column names for a table of " +
                      std::to_string(table.rows.cols()) + " columns");
  const int id_at = column_of(table, table.id_column, "id");
  const bool timed = !table.time_column.empty();
  const int time_at = timed ? column_of(table, table.time_column, "time") : -1;
  std::vector<int> value_at;
  for (const std::string& name : side_data_value_columns(table)) value_at.push_back(column_of(table, name, "value"));

  std::vector<Key> keys;
  keys.reserve(static_cast<std::size_t>(table.rows.rows()));
  for (Eigen::Index r = 0; r < table.rows.rows(); ++r) {
    const double id = table.rows(r, id_at);
    if (id != std::floor(id) || id < 0 || id > 1e9)
      throw DataError(table.label + ", row " + std::to_string(r + 1) + ": id " + number(id) +
                      " is not a non-negative integer");
    keys.push_back({timed ? table.rows(r, time_at) : 0.0, static_cast<long>(id), r});
  }
  // By id, then time: the rows of one id are then in time order, and a key is found by binary
  // search on (id, time − tolerance).
  std::sort(keys.begin(), keys.end(), [](const Key& a, const Key& b) {
    return a.id != b.id ? a.id < b.id : a.time != b.time ? a.time < b.time : a.row < b.row;
  });
  for (std::size_t k = 1; k < keys.size(); ++k)
    if (keys[k].id == keys[k - 1].id && (!timed || keys[k].time - keys[k - 1].time <= table.time_tolerance))
      throw DataError(table.label + ": rows " + std::to_string(std::min(keys[k - 1].row, keys[k].row) + 1) + " and " +
                      std::to_string(std::max(keys[k - 1].row, keys[k].row) + 1) + " have the same id " +
                      std::to_string(keys[k].id) +
                      (timed ? " and times within " + number(table.time_tolerance) + " s" : std::string()) +
                      ": each measurement must match one row");

  const Eigen::Index added = static_cast<Eigen::Index>(value_at.size());
  for (int t = 1; t <= data.epoch_count(); ++t) {
    MeasurementEpoch& epoch = data.epochs[static_cast<std::size_t>(t - 1)];
    const Eigen::Index m = epoch.y.size();
    if (static_cast<Eigen::Index>(epoch.ids.size()) != m)
      throw DataError(table.label + ": epoch " + std::to_string(t) + " has measurements without ids to match");
    const Eigen::Index had = epoch.auxiliary.cols();
    Eigen::MatrixXd auxiliary(m, had + added);
    if (had > 0) auxiliary.leftCols(had) = epoch.auxiliary;
    for (Eigen::Index i = 0; i < m; ++i) {
      const long id = epoch.ids[static_cast<std::size_t>(i)];
      const double lowest = timed ? epoch.time - table.time_tolerance : 0.0;
      const auto it = std::lower_bound(keys.begin(), keys.end(), std::make_pair(id, lowest),
                                       [](const Key& key, const std::pair<long, double>& wanted) {
                                         return key.id != wanted.first ? key.id < wanted.first : key.time < wanted.second;
                                       });
      const bool found = it != keys.end() && it->id == id && (!timed || it->time <= epoch.time + table.time_tolerance);
      if (!found)
        throw DataError(table.label + ": no row for measurement id " + std::to_string(id) + " of epoch " +
                        std::to_string(t) + (timed ? " (time " + number(epoch.time) + " s, tolerance " +
                                                         number(table.time_tolerance) + " s)"
                                                   : std::string()));
      for (Eigen::Index c = 0; c < added; ++c) auxiliary(i, had + c) = table.rows(it->row, value_at[static_cast<std::size_t>(c)]);
    }
    epoch.auxiliary = std::move(auxiliary);
  }
}

}  // namespace estgraph::plugins
