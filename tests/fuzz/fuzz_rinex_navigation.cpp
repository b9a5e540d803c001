// Fuzz target: a RINEX 2/3 GPS navigation file through the reader the gnss sources use.
#include "estgraph/error.hpp"
#include "estgraph/navigation/rinex_navigation_reader.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = estgraph_fuzz::input_file("input.nav", estgraph_fuzz::text_of(data, size));
  try {
    (void)estgraph::navigation::read_rinex_navigation(path.string());
  } catch (const estgraph::Error&) {
  }
  return 0;
}
