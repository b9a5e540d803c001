#pragma once
// A well-formed filter result for test plugins whose estimate does not matter: the prior at
// every epoch.
#include <estgraph/filter.hpp>
#include <estgraph/model.hpp>

inline void fill_with_prior(const estgraph::Model& model, estgraph::FilterResult& r) {
  r.resize_for(model);
  for (std::size_t t = 0; t < r.time.size(); ++t) {
    r.time[t] = model.epoch_time(static_cast<int>(t));
    r.filtered_mean[t] = r.predicted_mean[t] = model.initial_mean();
    r.filtered_covariance[t] = r.predicted_covariance[t] = model.initial_covariance();
  }
}
