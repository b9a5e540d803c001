#!/usr/bin/env bash
# The sanitizer suite: the whole tree (host, libraries, plugins, tests) built with
# AddressSanitizer + UndefinedBehaviorSanitizer into build-sanitize/, then the whole test suite
# (without the long experiments). Any sanitizer report fails the test that caused it.
# Usage: scripts/test-sanitizers.sh [sanitizers] (default: address,undefined)
set -euo pipefail
cd "$(dirname "$0")/.."
SANITIZERS="${1:-address,undefined}"
bash scripts/install-dependencies.sh
cmake -S . -B build-sanitize -DCMAKE_BUILD_TYPE=Release -DESTGRAPH_SANITIZE="$SANITIZERS" \
  -DESTGRAPH_BUILD_BENCHMARKS=OFF
cmake --build build-sanitize -j"$(nproc)"
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:strict_string_checks=1:detect_stack_use_after_return=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
export LSAN_OPTIONS="suppressions=$(pwd)/tests/support/lsan.supp"
start=$(date +%s)
ctest --test-dir build-sanitize --output-on-failure -j"$(nproc)" -LE long
echo "sanitizer suite ($SANITIZERS): $(( $(date +%s) - start )) s"
