// Fuzz target: a vector/matrix parameter's text file ({ file: PATH, header_lines: N } in a
// graph) through the host's reader. The first byte chooses header_lines (0-3).
#include "estgraph/error.hpp"
#include "estgraph/framework/matrix_text_file.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const int header_lines = data[0] % 4;
  const auto path = estgraph_fuzz::input_file("matrix.csv", estgraph_fuzz::text_of(data + 1, size - 1));
  try {
    (void)estgraph::framework::read_matrix_text_file(path, header_lines);
  } catch (const estgraph::Error&) {
  }
  return 0;
}
