#include "rts_smoother.hpp"

#include <string>

#include "estgraph/error.hpp"

namespace estgraph::plugins {

PluginManifest RtsSmoother::manifest() {
  PluginManifest m;
  m.name = "smoother.rts";
  m.kind = PluginKind::Smoother;
  m.version = "1.0.0";
  m.description = "Rauch-Tung-Striebel smoother (eqs. 17-18) on a filter's predicted moments";
  return m;
}

RtsSmoother::RtsSmoother(const Parameters&) {}

void RtsSmoother::run(const Model& model, const FilterResult& filtered, const RunContext& context,
                      SmootherResult& result) {
  if (filtered.epoch_count() != model.epoch_count() ||
      (filtered.epoch_count() >= 0 &&
       filtered.filtered_mean.back().size() != model.state_dimension()))
    throw DataError(node_label("smoother.rts", context.node) + ": the filter result has " +
                    std::to_string(filtered.epoch_count()) + " epochs, the model " +
                    std::to_string(model.epoch_count()) + " epochs of dimension " +
                    std::to_string(model.state_dimension()) +
                    " (was the filter run on this model?)");
  try {
    backward_pass_.run(filtered, result);
  } catch (const NumericalError& error) {
    throw NumericalError(node_label("smoother.rts", context.node) + ": " + error.what());
  }
}

}  // namespace estgraph::plugins
