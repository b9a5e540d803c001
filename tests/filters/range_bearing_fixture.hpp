#pragma once
// The 2-D range–bearing tracking scenario of the filter tests: a constant-velocity target
// about 1.4 km from a sensor at the origin, range σ 5 m, bearing σ 5 mrad, q = 0.1 m²/s³,
// Δt = 1 s, drawn from model.range_bearing's own generative model.
#include <map>
#include <memory>
#include <string>

#include "../../plugins/model/range_bearing/range_bearing_model.hpp"
#include "filter_test_support.hpp"

namespace filter_test {

inline std::shared_ptr<estgraph::plugins::RangeBearingModel> range_bearing_model(
    const std::map<std::string, estgraph::Value>& params = {}, const std::string& node = "model") {
  return std::make_shared<estgraph::plugins::RangeBearingModel>(
      make_parameters(estgraph::plugins::RangeBearingModel::manifest(), params, node));
}

/// The scenario of configs/examples/range_bearing_ukf.yaml and of the Monte Carlo consistency
/// tests: a manoeuvring target (q = 10 m²/s³) seen by a precise sensor (range σ 1 m, bearing
/// σ 1 mrad), so the NEES decorrelates within a few epochs and the independence assumed by
/// the time-averaged NEES band nearly holds (see consistency_statistics.hpp).
inline std::map<std::string, estgraph::Value> manoeuvring_target_scenario() {
  return {{"range_sigma", real(1.0)}, {"bearing_sigma", real(0.001)},
          {"acceleration_psd", real(10.0)}};
}

/// Simulates T epochs (Δt = 1 s) and binds a model with the same parameters to them.
inline std::shared_ptr<estgraph::plugins::RangeBearingModel> simulated_range_bearing(
    int T, std::uint64_t seed, const std::map<std::string, estgraph::Value>& params = {}) {
  auto truth = range_bearing_model(params, "truth");
  estgraph::Random random(seed);
  auto data = truth->simulate(T, 1.0, random);
  auto model = range_bearing_model(params, "model");
  model->bind(data);
  return model;
}

}  // namespace filter_test
