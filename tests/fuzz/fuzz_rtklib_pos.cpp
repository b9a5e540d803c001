// Fuzz target: an RTKLIB .pos solution file through the reader the position-fix plugins use.
#include "estgraph/error.hpp"
#include "estgraph/navigation/rtklib_solution_file.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = estgraph_fuzz::input_file("input.pos", estgraph_fuzz::text_of(data, size));
  try {
    (void)estgraph::navigation::read_rtklib_solution(path.string());
  } catch (const estgraph::Error&) {
  }
  return 0;
}
