#pragma once
/// \file smoother.hpp
/// A backward pass over a filter's result.

#include <Eigen/Core>
#include <vector>

#include "estgraph/filter.hpp"

namespace estgraph {

/// Smoothed Gaussian summaries; T+1 entries indexed by epoch t = 0..T, each array one
/// contiguous block (epoch_array.hpp) sized by resize_for().
struct SmootherResult {
  EpochVectors smoothed_mean;                ///< x_{t|T}, n
  EpochMatrices smoothed_covariance;   ///< P_{t|T}, n x n
  /// P_{t,t-1|T} = Cov(x_t, x_{t-1} | y_{1:T}), n x n, for t = 1..T (entry 0 unused).
  EpochMatrices lag_one_covariance;
  /// Smoother gain J_t = Cov(x_t, x_{t+1}|y_{1:t}) P_{t+1|t}^{-1}, t = 0..T-1 (eq. (17)).
  EpochMatrices gain;

  int epoch_count() const { return static_cast<int>(smoothed_mean.size()) - 1; }
  void resize_for(const Model& model);
};

class Smoother : public Plugin {
 public:
  ~Smoother() override;
  PluginKind kind() const final { return PluginKind::Smoother; }
  /// `filtered` must come from a forward pass over the same model and Θ.
  virtual void run(const Model& model, const FilterResult& filtered, const RunContext& context,
                   SmootherResult& result) = 0;
};

}  // namespace estgraph
