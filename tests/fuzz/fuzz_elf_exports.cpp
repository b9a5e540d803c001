// Fuzz target: the ELF dynamic-symbol reader that tells a plugin library from another shared
// library without loading it (plugin discovery, framework/src/elf_exports.cpp), on any bytes
// in place of a library file. It must answer or throw estgraph::Error, never read out of
// bounds or loop.
#include "estgraph/error.hpp"
#include "estgraph/framework/elf_exports.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = estgraph_fuzz::input_file("library.so", estgraph_fuzz::text_of(data, size));
  try {
    (void)estgraph::framework::elf_exports_symbol(path, "estgraph_plugin_handshake");
  } catch (const estgraph::Error&) {
  }
  return 0;
}
