// Fuzz target: a RINEX 2/3 observation file through the reader the gnss sources use, then the
// GPS L1 extraction.
#include "estgraph/error.hpp"
#include "estgraph/navigation/rinex_observation_reader.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = estgraph_fuzz::input_file("input.obs", estgraph_fuzz::text_of(data, size));
  try {
    const auto observations = estgraph::navigation::read_rinex_observation(path.string());
    (void)estgraph::navigation::gps_l1_observations(observations);
  } catch (const estgraph::Error&) {
  }
  return 0;
}
