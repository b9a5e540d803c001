#pragma once
/// \file cpu_features.hpp
/// What the processor running the process supports, for kernels compiled twice (baseline and
/// an ISA extension) that choose at run time. Both versions must give identical bits: the
/// choice is a speed matter only (no FMA contraction in either).

namespace estgraph {

/// True when the processor supports AVX2 (GCC/Clang on x86; false elsewhere). Detected once.
bool cpu_supports_avx2();

}  // namespace estgraph
