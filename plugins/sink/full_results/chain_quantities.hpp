#pragma once
/// \file chain_quantities.hpp
/// The per-epoch quantities `sink.full_results` writes for one chain, described once so that
/// the CSV and the HDF5 writer agree on names, shapes and meaning (docs/full_results.md).
/// Every quantity has T+1 entries, epoch t = 0..T. A quantity refers to the chain's results
/// (FilterResult, SmootherResult, the model's truth): nothing is copied except the small
/// integer tables (measurement counts and ids).

#include <Eigen/Core>
#include <string>
#include <vector>

#include "estgraph/sink.hpp"

namespace estgraph::plugins::full_results {

/// What a user may ask for (parameter `include`).
struct Selection {
  /// `include: [all]` (the default): everything the chain has, silently without what it
  /// lacks; items named one by one are reported when the chain lacks them.
  bool everything = false;
  bool filtered = true;          ///< x_{t|t}, P_{t|t}
  bool predicted = true;         ///< x_{t|t-1}, P_{t|t-1}
  bool smoothed = true;          ///< x_{t|T}, P_{t|T}
  bool cross_covariance = true;  ///< Cov(x_{t-1}, x_t | y_{1:t-1}); smoothed lag-one P_{t,t-1|T}
  bool innovations = true;       ///< m_t, ids, y_t − ŷ_{t|t-1}, S_t
  bool log_likelihood = true;    ///< log N(innovation_t; 0, S_t)
  bool truth = true;             ///< true states, when the model knows them
};

/// The names `include` accepts besides "all", in the order of Selection.
const std::vector<std::string>& selection_names();
/// Reads `include`; throws ConfigError naming an unknown item and listing the accepted ones.
Selection parse_selection(const std::vector<std::string>& items);

enum class Shape {
  Scalar,           ///< one number per epoch
  Vector,           ///< `rows` numbers per epoch
  SymmetricMatrix,  ///< rows x rows, symmetric: the CSV holds the upper triangle i <= j
  Matrix,           ///< rows x cols, every entry in the CSV
};

struct Quantity {
  std::string dataset;      ///< HDF5 dataset name, e.g. "filtered_mean"
  std::string column;       ///< CSV column prefix, e.g. "x_filtered"
  std::string description;  ///< one line: symbol, meaning, units
  Shape shape = Shape::Scalar;
  int rows = 1, cols = 1;   ///< per-epoch extent (the maximum m_t for innovations)
  /// Vector entries are labelled by state names in CSV headers; empty: by index.
  std::vector<std::string> labels;
  /// Per-row units (HDF5 attribute `units`); for matrices entry (i, j) has units[i]·units[j].
  std::vector<std::string> units;
  /// Epochs before this one hold no value (entry 0 of cross-covariances): CSV cells empty,
  /// HDF5 NaN.
  int first_epoch = 0;
  /// Innovations: entry t has size m_t ≤ rows; the rest is padding (CSV empty, HDF5 NaN/-1).
  bool padded = false;
  bool integer = false;     ///< counts and ids (int32 in HDF5)

  // Exactly one of these is set: the series the values come from.
  const std::vector<double>* scalars = nullptr;
  const EpochVectors* vectors = nullptr;
  const EpochMatrices* matrices = nullptr;
  /// rows x (T+1), column-major, column t = epoch t (truth, the model's own storage).
  const double* columns = nullptr;
  /// (T+1) x rows, row-major, -1 = padding; points into ChainQuantities' own tables (stable
  /// when it is moved).
  const int* integers = nullptr;
  const int* sizes = nullptr;     ///< m_t per epoch, for a padded integer quantity

  /// Number of values per epoch in HDF5 (rows·cols, or rows for scalars and vectors).
  int width() const { return shape == Shape::Matrix || shape == Shape::SymmetricMatrix ? rows * cols : rows; }
  /// Entry (r, c) of epoch t exists (not padding, not before first_epoch).
  bool present(int t, int r, int c) const;
  /// The entries of epoch t that exist: (r, c) with r < rows and c < cols (present() of a
  /// whole epoch, for a writer's loop over its entries).
  struct Extent {
    int rows, cols;
  };
  Extent present_extent(int t) const;
  /// Entry (r, c) of epoch t (c = 0 for scalars and vectors); only where present().
  double value(int t, int r, int c) const;
  /// The width() values of epoch t, row-major, absent entries set to `absent` (NaN, or -1 for
  /// integers): one pass per epoch without per-entry dispatch (what both writers read).
  void gather(int t, double absent, double* out) const;
  /// All epochs' values as one row-major (T+1) x width() table in the results' own storage,
  /// when they are stored that way (scalars, unpadded vectors, truth): the HDF5 writer writes
  /// it without copying. nullptr otherwise (matrices are column-major per epoch, padded and
  /// integer quantities are gathered).
  const double* contiguous_values(int epochs) const;
  /// m_t of a padded quantity; rows otherwise.
  int size_at(int t) const;
};

/// Everything written for one chain.
struct ChainQuantities {
  std::string chain;                     ///< the upstream node
  std::string filter_node, smoother_node, learner_node;  ///< "" where the chain has none
  std::string data_set, time_scale;      ///< DataSet::name, DataSet::time_scale
  int epochs = 0;                        ///< T + 1
  std::vector<std::string> state_names;  ///< as the model gives them, e.g. "p_x[m]"
  std::vector<std::string> state_units;  ///< the bracketed part of each name ("" if none)
  const std::vector<double>* time = nullptr;  ///< s
  std::vector<Quantity> quantities;      ///< in CSV column order
  double log_likelihood = 0.0;           ///< log p(y_{1:T} | Θ) of the filter
  std::vector<std::string> parameter_names;
  Eigen::VectorXd parameters;            ///< Θ the results were computed with
  // Owned tables the integer quantities point at.
  std::vector<int> measurement_count;
  std::vector<int> measurement_ids;
};

/// Collects the selected quantities of `chain`. Parts the chain does not have (no smoother, a
/// filter without cross-covariances, a model without truth) are left out and reported in
/// `missing` (one phrase each). Throws DataError naming the quantity and epoch when a result
/// breaks its size contract (filter.hpp, smoother.hpp).
ChainQuantities collect_quantities(const ChainResult& chain, const Selection& selection,
                                   std::vector<std::string>& missing);

/// "p_x[m]" -> "m"; "" when the name carries no unit.
std::string unit_of(const std::string& state_name);

}  // namespace estgraph::plugins::full_results
