#include "chain_quantities.hpp"

#include <algorithm>
#include <limits>

#include "estgraph/error.hpp"

namespace estgraph::plugins::full_results {

const std::vector<std::string>& selection_names() {
  static const std::vector<std::string> names = {"filtered",         "predicted",  "smoothed",
                                                 "cross_covariance", "innovations", "log_likelihood",
                                                 "truth"};
  return names;
}

Selection parse_selection(const std::vector<std::string>& items) {
  Selection s{false, false, false, false, false, false, false, false};
  bool* flags[] = {&s.filtered, &s.predicted, &s.smoothed, &s.cross_covariance, &s.innovations, &s.log_likelihood,
                   &s.truth};
  const std::vector<std::string>& names = selection_names();
  for (const std::string& item : items) {
    if (item == "all") {
      s = Selection{};
      s.everything = true;
      for (bool* flag : flags) *flag = true;
      continue;
    }
    const auto it = std::find(names.begin(), names.end(), item);
    if (it == names.end()) {
      std::string accepted;
      for (const std::string& name : names) accepted += ", " + name;
      throw ConfigError("unknown item '" + item + "'; expected all" + accepted);
    }
    *flags[it - names.begin()] = true;
  }
  return s;
}

std::string unit_of(const std::string& state_name) {
  const std::size_t open = state_name.rfind('[');
  if (open == std::string::npos || state_name.empty() || state_name.back() != ']') return {};
  return state_name.substr(open + 1, state_name.size() - open - 2);
}

bool Quantity::present(int t, int r, int c) const {
  const Extent extent = present_extent(t);
  return r < extent.rows && c < extent.cols;
}

Quantity::Extent Quantity::present_extent(int t) const {
  if (t < first_epoch) return {0, 0};
  if (!padded) return {rows, cols};
  const int m = size_at(t);  // an innovation's m_t: its first m_t entries, S_t's m_t x m_t block
  return {m, shape == Shape::Vector ? cols : m};
}

int Quantity::size_at(int t) const {
  if (!padded) return rows;
  if (vectors != nullptr) return static_cast<int>((*vectors)[static_cast<std::size_t>(t)].size());
  if (matrices != nullptr) return static_cast<int>((*matrices)[static_cast<std::size_t>(t)].rows());
  return sizes[static_cast<std::size_t>(t)];
}

double Quantity::value(int t, int r, int c) const {
  const std::size_t k = static_cast<std::size_t>(t);
  if (scalars != nullptr) return (*scalars)[k];
  if (vectors != nullptr) return (*vectors)[k][r];
  if (matrices != nullptr) return (*matrices)[k](r, c);
  if (columns != nullptr) return columns[k * static_cast<std::size_t>(rows) + static_cast<std::size_t>(r)];
  return integers[k * static_cast<std::size_t>(rows) + static_cast<std::size_t>(r)];
}

void Quantity::gather(int t, double absent, double* out) const {
  const std::size_t k = static_cast<std::size_t>(t);
  const int w = width();
  if (t < first_epoch) {
    std::fill(out, out + w, absent);
    return;
  }
  if (scalars != nullptr) {
    *out = (*scalars)[k];
  } else if (vectors != nullptr) {
    const auto v = (*vectors)[k];
    const int m = static_cast<int>(v.size());  // == rows unless padded
    std::copy(v.data(), v.data() + m, out);
    std::fill(out + m, out + rows, absent);
  } else if (matrices != nullptr) {
    const auto M = (*matrices)[k];
    const int m = static_cast<int>(M.rows());  // == rows unless padded
    if (m == rows && M.cols() == cols) {
      // Column-major entry to the row-major table in one Eigen assignment (no per-entry test).
      Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(out, rows, cols) = M;
      return;
    }
    for (int r = 0; r < rows; ++r)
      for (int c = 0; c < cols; ++c) out[r * cols + c] = r < m && c < m ? M(r, c) : absent;
  } else if (columns != nullptr) {
    std::copy(columns + k * static_cast<std::size_t>(rows), columns + (k + 1) * static_cast<std::size_t>(rows), out);
  } else {
    const int m = size_at(t);
    for (int r = 0; r < rows; ++r) out[r] = r < m ? integers[k * static_cast<std::size_t>(rows) + static_cast<std::size_t>(r)] : absent;
  }
}

const double* Quantity::contiguous_values(int epochs) const {
  if (padded || integer || first_epoch > 0) return nullptr;
  if (scalars != nullptr) return scalars->data();
  if (columns != nullptr) return columns;
  // Entries are stored one after the other (epoch_array.hpp); with every entry of size rows
  // (checked when collected) the block is the table.
  if (vectors != nullptr && vectors->value_count() == static_cast<std::size_t>(epochs) * static_cast<std::size_t>(rows))
    return vectors->data();
  return nullptr;
}

namespace {

/// Sizes per epoch must be what filter.hpp / smoother.hpp promise: a sink must not write a
/// misaligned table silently.
void check_vectors(const EpochVectors& series, int epochs, int n, const std::string& what) {
  if (static_cast<int>(series.size()) != epochs)
    throw DataError(what + " has " + std::to_string(series.size()) + " entries, expected T+1 = " + std::to_string(epochs));
  for (int t = 0; t < epochs; ++t)
    if (series[static_cast<std::size_t>(t)].size() != n)
      throw DataError(what + "[" + std::to_string(t) + "] has size " +
                      std::to_string(series[static_cast<std::size_t>(t)].size()) + ", expected n = " + std::to_string(n));
}

void check_matrices(const EpochMatrices& series, int epochs, int n, int first_epoch,
                    const std::string& what) {
  if (static_cast<int>(series.size()) != epochs)
    throw DataError(what + " has " + std::to_string(series.size()) + " entries, expected T+1 = " + std::to_string(epochs));
  for (int t = first_epoch; t < epochs; ++t) {
    const auto m = series[static_cast<std::size_t>(t)];
    if (m.rows() != n || m.cols() != n)
      throw DataError(what + "[" + std::to_string(t) + "] is " + std::to_string(m.rows()) + " x " +
                      std::to_string(m.cols()) + ", expected n x n = " + std::to_string(n) + " x " + std::to_string(n));
  }
}

Quantity state_vector(std::string dataset, std::string column, std::string description,
                      const EpochVectors& series, const ChainQuantities& q) {
  Quantity v;
  v.dataset = std::move(dataset);
  v.column = std::move(column);
  v.description = std::move(description);
  v.shape = Shape::Vector;
  v.rows = static_cast<int>(q.state_names.size());
  v.labels = q.state_names;
  v.units = q.state_units;
  v.vectors = &series;
  return v;
}

Quantity state_matrix(std::string dataset, std::string column, std::string description, Shape shape,
                      const EpochMatrices& series, const ChainQuantities& q, int first_epoch = 0) {
  Quantity m;
  m.dataset = std::move(dataset);
  m.column = std::move(column);
  m.description = std::move(description);
  m.shape = shape;
  m.rows = m.cols = static_cast<int>(q.state_names.size());
  m.units = q.state_units;
  m.matrices = &series;
  m.first_epoch = first_epoch;
  return m;
}

/// A mean (T+1 vectors) and its covariance (T+1 symmetric matrices), checked, as
/// "<kind>_mean" / "<kind>_covariance".
void add_estimates(ChainQuantities& q, const std::string& kind, const std::string& mean_column,
                   const std::string& covariance_column, const std::string& mean_description,
                   const std::string& covariance_description, const EpochVectors& mean,
                   const EpochMatrices& covariance) {
  const int n = static_cast<int>(q.state_names.size());
  check_vectors(mean, q.epochs, n, kind + "_mean");
  check_matrices(covariance, q.epochs, n, 0, kind + "_covariance");
  q.quantities.push_back(state_vector(kind + "_mean", mean_column, mean_description, mean, q));
  q.quantities.push_back(
      state_matrix(kind + "_covariance", covariance_column, covariance_description, Shape::SymmetricMatrix, covariance, q));
}

}  // namespace

ChainQuantities collect_quantities(const ChainResult& chain, const Selection& selection,
                                   std::vector<std::string>& missing) {
  ChainQuantities q;
  q.chain = chain.node;
  // With `all`, what a chain lacks is simply not written; what was asked for by name is reported.
  auto lack = [&](const std::string& what) {
    if (!selection.everything) missing.push_back(what);
  };
  const FilterResult* f = chain.filter;
  if (f == nullptr) {
    missing.push_back("filter results (the node is a " + std::string(plugin_kind_name(chain.kind)) +
                      "; connect a filter, smoother or learner)");
    return q;
  }
  const int epochs = static_cast<int>(f->filtered_mean.size());
  const int n = epochs > 0 ? static_cast<int>(f->filtered_mean[0].size()) : 0;
  q.epochs = epochs;
  q.filter_node = chain.filter_node;
  q.smoother_node = chain.smoother != nullptr ? chain.smoother_node : std::string();
  q.learner_node = chain.learner != nullptr ? chain.learner_node : std::string();
  if (chain.data != nullptr) {
    q.data_set = chain.data->name;
    q.time_scale = chain.data->time_scale;
  }
  if (chain.model != nullptr && chain.model->state_dimension() == n) q.state_names = chain.model->state_names();
  for (int i = static_cast<int>(q.state_names.size()); i < n; ++i) q.state_names.push_back("x" + std::to_string(i));
  for (const std::string& name : q.state_names) q.state_units.push_back(unit_of(name));
  if (static_cast<int>(f->time.size()) != epochs)
    throw DataError("filter time has " + std::to_string(f->time.size()) + " entries, expected T+1 = " +
                    std::to_string(epochs));
  q.time = &f->time;
  q.log_likelihood = f->log_likelihood;
  if (chain.model != nullptr) {
    q.parameter_names = chain.model->parameter_names();
    q.parameters = chain.model->parameters();
  }

  if (selection.filtered)
    add_estimates(q, "filtered", "x_filtered", "P_filtered", "x_{t|t}, filtered mean (units: state_units)",
                  "P_{t|t}, filtered covariance; entry (i, j) in state_units[i]*state_units[j]", f->filtered_mean,
                  f->filtered_covariance);
  if (selection.predicted)
    add_estimates(q, "predicted", "x_predicted", "P_predicted", "x_{t|t-1}, predicted mean (entry 0: the prior m_0)",
                  "P_{t|t-1}, predicted covariance (entry 0: the prior P_0)", f->predicted_mean,
                  f->predicted_covariance);
  if (selection.cross_covariance) {
    if (f->cross_covariance.size() == static_cast<std::size_t>(epochs)) {
      check_matrices(f->cross_covariance, epochs, n, 1, "cross_covariance");
      q.quantities.push_back(state_matrix("prediction_cross_covariance", "C_predicted",
                                          "Cov(x_{t-1}, x_t | y_{1:t-1}), entry (i, j): x_{t-1}[i] with x_t[j]; "
                                          "entry 0 undefined (NaN)",
                                          Shape::Matrix, f->cross_covariance, q, 1));
    } else {
      lack("the prediction cross-covariance (the filter recorded none)");
    }
  }
  const SmootherResult* s = chain.smoother;
  if (selection.smoothed) {
    if (s != nullptr) {
      add_estimates(q, "smoothed", "x_smoothed", "P_smoothed", "x_{t|T}, smoothed mean", "P_{t|T}, smoothed covariance",
                    s->smoothed_mean, s->smoothed_covariance);
    } else {
      lack("smoothed estimates (the chain has no smoother)");
    }
  }
  if (selection.cross_covariance && s != nullptr) {
    if (s->lag_one_covariance.size() == static_cast<std::size_t>(epochs)) {
      check_matrices(s->lag_one_covariance, epochs, n, 1, "lag_one_covariance");
      q.quantities.push_back(state_matrix("smoothed_lag_one_covariance", "P_lag_one",
                                          "P_{t,t-1|T} = Cov(x_t, x_{t-1} | y_{1:T}), entry (i, j): x_t[i] with "
                                          "x_{t-1}[j]; entry 0 undefined (NaN)",
                                          Shape::Matrix, s->lag_one_covariance, q, 1));
    } else {
      lack("the smoothed lag-one covariance (the smoother recorded none)");
    }
  }

  if (selection.innovations) {
    if (f->innovation.size() == static_cast<std::size_t>(epochs) &&
        f->innovation_covariance.size() == static_cast<std::size_t>(epochs)) {
      int m_max = 0;
      q.measurement_count.resize(static_cast<std::size_t>(epochs));
      for (int t = 0; t < epochs; ++t) {
        const int m = static_cast<int>(f->innovation[static_cast<std::size_t>(t)].size());
        const auto S = f->innovation_covariance[static_cast<std::size_t>(t)];
        if (m > 0 && (S.rows() != m || S.cols() != m))
          throw DataError("innovation_covariance[" + std::to_string(t) + "] is " + std::to_string(S.rows()) + " x " +
                          std::to_string(S.cols()) + ", expected m_t x m_t = " + std::to_string(m) + " x " +
                          std::to_string(m) + " (innovation[" + std::to_string(t) + "] has " + std::to_string(m) +
                          " entries)");
        q.measurement_count[static_cast<std::size_t>(t)] = m;
        m_max = std::max(m_max, m);
      }
      Quantity count;
      count.dataset = "measurement_count";
      count.column = "m";
      count.description = "m_t, number of measurements at epoch t (0 at t = 0)";
      count.integer = true;
      count.integers = q.measurement_count.data();
      q.quantities.push_back(count);

      // Ids (e.g. PRNs) from the data set, when every epoch with measurements has one per
      // measurement.
      const DataSet* data = chain.data;
      bool has_ids = data != nullptr && data->epoch_count() == epochs - 1 && m_max > 0;
      for (int t = 1; has_ids && t < epochs; ++t) {
        const std::vector<int>& ids = data->epochs[static_cast<std::size_t>(t - 1)].ids;
        has_ids = static_cast<int>(ids.size()) == q.measurement_count[static_cast<std::size_t>(t)];
      }
      if (has_ids) {
        q.measurement_ids.assign(static_cast<std::size_t>(epochs) * static_cast<std::size_t>(m_max), -1);
        for (int t = 1; t < epochs; ++t) {
          const std::vector<int>& ids = data->epochs[static_cast<std::size_t>(t - 1)].ids;
          std::copy(ids.begin(), ids.end(),
                    q.measurement_ids.begin() + static_cast<std::ptrdiff_t>(t) * m_max);
        }
        Quantity id;
        id.dataset = "measurement_id";
        id.column = "id";
        id.description = "measurement ids of epoch t (e.g. PRN), entries k < m_t; padding -1";
        id.shape = Shape::Vector;
        id.rows = m_max;
        id.padded = true;
        id.integer = true;
        id.integers = q.measurement_ids.data();
        id.sizes = q.measurement_count.data();
        q.quantities.push_back(id);
      }
      if (m_max > 0) {
        Quantity r;
        r.dataset = "innovation";
        r.column = "innovation";
        r.description = "y_t - E[y_t | y_{1:t-1}], entries k < m_t (units of the measurements); padding NaN";
        r.shape = Shape::Vector;
        r.rows = m_max;
        r.padded = true;
        r.vectors = &f->innovation;
        q.quantities.push_back(r);
        Quantity S;
        S.dataset = "innovation_covariance";
        S.column = "S";
        S.description = "S_t = Cov(y_t | y_{1:t-1}), m_t x m_t in the upper-left corner; padding NaN";
        S.shape = Shape::SymmetricMatrix;
        S.rows = S.cols = m_max;
        S.padded = true;
        S.matrices = &f->innovation_covariance;
        q.quantities.push_back(S);
      }
    } else {
      lack("innovations (the filter recorded none)");
    }
  }
  if (selection.log_likelihood) {
    if (f->epoch_log_likelihood.size() == static_cast<std::size_t>(epochs)) {
      Quantity l;
      l.dataset = "epoch_log_likelihood";
      l.column = "log_likelihood";
      l.description = "log N(innovation_t; 0, S_t), the terms of log p(y_{1:T}); 0 where m_t = 0";
      l.scalars = &f->epoch_log_likelihood;
      q.quantities.push_back(l);
    } else {
      lack("the per-epoch log-likelihood (the filter recorded none)");
    }
  }
  if (selection.truth) {
    const Eigen::MatrixXd* truth = chain.model != nullptr ? chain.model->true_states() : nullptr;
    if (truth != nullptr && truth->rows() == n && truth->cols() == epochs) {
      Quantity x;
      x.dataset = "true_state";
      x.column = "x_true";
      x.description = "x_t, the true state (simulated data)";
      x.shape = Shape::Vector;
      x.rows = n;
      x.labels = q.state_names;
      x.units = q.state_units;
      x.columns = truth->data();
      q.quantities.push_back(x);
    } else {
      lack("true states (the model knows none)");
    }
  }
  return q;
}

}  // namespace estgraph::plugins::full_results
