#pragma once
/// \file graph_pass.hpp
/// The filter + smoother pass of a range-bearing graph (nodes data, model, filter, smoother,
/// as range_bearing_track.hpp writes them), made from the graph's own plugin libraries and
/// parameters and bound to the data its source reads: the in-process kernel the end-to-end
/// benchmarks compare a whole run with. Storage is sized by the constructor's first pass and
/// reused by pass().

#include <memory>

#include "estgraph/filter.hpp"
#include "estgraph/framework/experiment_runner.hpp"
#include "estgraph/model.hpp"
#include "estgraph/smoother.hpp"
#include "estgraph/source.hpp"

namespace bench {

class GraphPass {
 public:
  explicit GraphPass(const estgraph::framework::ValidatedGraph& graph) {
    auto node = [&](const char* name) -> const estgraph::framework::ResolvedNode& {
      return graph.nodes[static_cast<std::size_t>(graph.index_of(name))];
    };
    context_.reporter = &reporter_;
    context_.node = "bench";
    const auto source = node("data").library->create_as<estgraph::Source>(node("data").parameters);
    model_ = node("model").library->create_as<estgraph::Model>(node("model").parameters);
    model_->bind(source->generate(context_));
    filter_ = node("filter").library->create_as<estgraph::Filter>(node("filter").parameters);
    smoother_ = node("smoother").library->create_as<estgraph::Smoother>(node("smoother").parameters);
    pass();  // sizes the storage
  }

  void pass() {
    filter_->run(*model_, context_, filtered_);
    smoother_->run(*model_, filtered_, context_, smoothed_);
  }
  const estgraph::SmootherResult& smoothed() const { return smoothed_; }

 private:
  estgraph::NullReporter reporter_;
  estgraph::RunContext context_;
  std::shared_ptr<estgraph::Model> model_;
  std::shared_ptr<estgraph::Filter> filter_;
  std::shared_ptr<estgraph::Smoother> smoother_;
  estgraph::FilterResult filtered_;
  estgraph::SmootherResult smoothed_;
};

}  // namespace bench
