#!/bin/bash
# usage: scripts/fuzz.sh TARGET|all SECONDS [extra libFuzzer options...]
#
# Runs a libFuzzer target of tests/fuzz for SECONDS (each target in turn with `all`), starting
# from its committed seed corpus tests/fuzz/corpus/TARGET plus the regression inputs
# tests/data/fuzz-regressions/TARGET. New interesting inputs go to BUILD/corpus/TARGET (not
# committed); a crash, hang or out-of-memory input is written to BUILD/findings/TARGET/.
# BUILD is the sanitizer suite's build folder, build-sanitize/ (or $ESTGRAPH_FUZZ_BUILD):
# clang, address + undefined sanitizers, -DESTGRAPH_FUZZ=ON (scripts/configure-sanitize.sh);
# it is configured when needed and only the fuzz targets are built here, so after
# scripts/test-sanitizers.sh nothing is left to build. Exit status: non-zero when any target
# found a failure.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
build=${ESTGRAPH_FUZZ_BUILD:-$here/build-sanitize}
targets=(graph set rinex_observation rinex_navigation rtklib_pos csv_measurements scenario matrix_text_file elf_exports)
if [ $# -lt 2 ]; then
  echo "usage: $0 TARGET|all SECONDS [libFuzzer options...]; targets: ${targets[*]}" >&2
  exit 2
fi
which=$1 seconds=$2
shift 2
if [ "$which" != all ] && [[ " ${targets[*]} " != *" $which "* ]]; then
  echo "$0: unknown target '$which'; targets: ${targets[*]}" >&2
  exit 2
fi
bash "$here/scripts/configure-sanitize.sh" "$build"
if ! grep -q "^ESTGRAPH_FUZZ:BOOL=ON" "$build/CMakeCache.txt"; then
  echo "$0: $build was configured without -DESTGRAPH_FUZZ=ON; remove it or set ESTGRAPH_FUZZ_BUILD" >&2
  exit 2
fi
nice -n 5 cmake --build "$build" -j2 --target estgraph_fuzz_targets

# Inputs are capped at 64 KiB: the seed corpus holds small excerpts of tests/data.
run_one() {
  local name=$1 corpus=$build/corpus/$1 findings=$build/findings/$1
  shift
  mkdir -p "$corpus" "$findings"
  local seeds=("$here/tests/fuzz/corpus/$name")
  [ -d "$here/tests/data/fuzz-regressions/$name" ] && seeds+=("$here/tests/data/fuzz-regressions/$name")
  echo "== fuzz_$name for ${seconds}s"
  local status=0
  (cd "$findings" && nice -n 5 "$build/bin/fuzz_$name" "$corpus" "${seeds[@]}" \
    -max_total_time="$seconds" -max_len=65536 -rss_limit_mb=2048 -timeout=10 \
    -artifact_prefix="$findings/" -print_final_stats=1 "$@" 2>"$findings/log.txt") || status=$?
  grep -E "^stat::(number_of_executed_units|average_exec_per_sec|peak_rss_mb)" "$findings/log.txt" || true
  if [ $status -ne 0 ]; then
    echo "fuzz_$name FAILED (exit $status); see $findings/log.txt:" >&2
    grep -E "ERROR|SUMMARY|Test unit written" "$findings/log.txt" | head -5 >&2 || true
  fi
  return $status
}

failed=0
if [ "$which" = all ]; then
  for name in "${targets[@]}"; do run_one "$name" "$@" || failed=1; done
else
  run_one "$which" "$@" || failed=1
fi
exit $failed
