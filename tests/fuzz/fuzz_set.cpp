// Fuzz target: `--set node.param=value` arguments (one per input line) as the host parses
// them, then applied to a fixed valid graph of the test plugins and validated.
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
const char* const kGraph =
    "estgraph: 1\n"
    "name: fuzz_set\n"
    "nodes:\n"
    "  data:  { plugin: source.toy_random, params: { epochs: 5 } }\n"
    "  model: { plugin: model.toy_random_walk, params: { q: 1.0 } }\n"
    "  kf:    { plugin: filter.toy_kalman }\n"
    "  em:    { plugin: learner.toy_drift }\n"
    "  csv:   { plugin: sink.toy_csv }\n"
    "edges: [\"data -> model -> kf -> em -> csv\"]\n"
    "experiment: { mode: monte_carlo, runs: 2, seed: 1 }\n";
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = estgraph_fuzz::text_of(data, size);
  std::vector<std::string> arguments;
  std::size_t start = 0;
  while (start <= text.size() && arguments.size() < 64) {
    const std::size_t end = std::min(text.find('\n', start), text.size());
    arguments.push_back(text.substr(start, end - start));
    start = end + 1;
  }
  fw::Diagnostics diagnostics;
  try {
    const std::vector<fw::ParameterOverride> overrides = fw::parse_overrides(arguments, diagnostics);
    fw::Graph graph = fw::read_graph_text(kGraph, "fuzz_set.yaml", "/nonexistent/estgraph-fuzz", diagnostics);
    fw::validate_graph(std::move(graph), registry(), overrides, diagnostics);
  } catch (const estgraph::Error&) {
  }
  (void)diagnostics.str();
  return 0;
}
