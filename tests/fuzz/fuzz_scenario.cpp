// Fuzz target: a navigation scenario file as source.ins_gnss_simulator reads it: the scenario
// reader, then its `gnss:` section through the navigation library's parser.
#include "estgraph/error.hpp"
#include "estgraph/navigation/gnss_scenario.hpp"
#include "fuzz_support.hpp"
#include "scenario_file.hpp"
#include "yaml_node_value.hpp"

namespace sim = estgraph::ins_gnss_simulator;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = estgraph_fuzz::input_file("scenario.yaml", estgraph_fuzz::text_of(data, size));
  try {
    const sim::Scenario scenario = sim::read_scenario(path);
    if (scenario.gnss && !scenario.gnss.IsNull())
      (void)estgraph::navigation::parse_gnss_scenario(sim::yaml_node_value(scenario.gnss, path.string()),
                                                      path.parent_path());
  } catch (const estgraph::Error&) {
  }
  return 0;
}
