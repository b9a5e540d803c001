#!/usr/bin/env bash
# usage: scripts/configure-sanitize.sh BUILD_FOLDER [sanitizers]
#
# Configures (once: nothing happens when BUILD_FOLDER has a CMakeCache.txt) the instrumented
# build folder of the sanitizer suite (scripts/test-sanitizers.sh) and the fuzzers
# (scripts/fuzz.sh): clang, the whole tree (host, libraries, plugins, tests) with the
# sanitizers, without the benchmarks. With the default sanitizers, address,undefined, it is
# also -DESTGRAPH_FUZZ=ON, so that one build serves both scripts (they default to the same
# folder, build-sanitize/).
#
# -O2 -DNDEBUG: clang compiles this tree with the sanitizers in about the same time at -O1, -O2
# and -O3 (within 5 %), while the Eigen-heavy tests run far slower at -O1; NDEBUG as in the
# Release build the suite is written for. -g1 (line tables, from the sanitizer options) is
# enough for the reports' stack traces. Without MPI: OpenMPI is not instrumented and leaves its
# own allocations at exit for LeakSanitizer to report; this build tests instead that an estgraph
# without MPI refuses to run as several MPI processes (docs/campaigns.md, "MPI and clusters").
#
# ESTGRAPH_CCACHE=1 compiles through ccache (with the caller's CCACHE_* settings).
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
build=$1
sanitizers=${2:-address,undefined}
[ -f "$build/CMakeCache.txt" ] && exit 0
bash "$here/scripts/install-dependencies.sh" fuzz
options=(-DCMAKE_BUILD_TYPE=Release "-DCMAKE_CXX_FLAGS_RELEASE=-O2 -DNDEBUG"
  -DESTGRAPH_SANITIZE="$sanitizers" -DESTGRAPH_BUILD_BENCHMARKS=OFF -DESTGRAPH_MPI=OFF)
[ "$sanitizers" = address,undefined ] && options+=(-DESTGRAPH_FUZZ=ON)
if [ "${ESTGRAPH_CCACHE:-0}" = 1 ] && command -v ccache >/dev/null; then
  options+=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
fi
CC=clang CXX=clang++ cmake -S "$here" -B "$build" "${options[@]}" >/dev/null
