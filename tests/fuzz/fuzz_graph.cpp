// Fuzz target: a graph file as the host reads it (read_graph_text) and validates it against
// the test plugins (parameters, edges, experiment, instantiation of every node).
#include "estgraph/error.hpp"
#include "estgraph/framework/graph.hpp"
#include "estgraph/framework/graph_validation.hpp"
#include "estgraph/framework/plugin_registry.hpp"
#include "fuzz_support.hpp"

namespace fw = estgraph::framework;

namespace {
const fw::PluginRegistry& registry() {
  static const fw::PluginRegistry plugins({ESTGRAPH_FUZZ_PLUGIN_DIR});
  return plugins;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = estgraph_fuzz::text_of(data, size);
  fw::Diagnostics diagnostics;
  try {
    fw::Graph graph = fw::read_graph_text(text, "fuzz.yaml", "/nonexistent/estgraph-fuzz", diagnostics);
    if (!diagnostics.has_errors()) fw::validate_graph(std::move(graph), registry(), {}, diagnostics);
  } catch (const estgraph::Error&) {
  }
  (void)diagnostics.str();
  return 0;
}
