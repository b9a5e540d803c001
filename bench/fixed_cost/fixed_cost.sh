#!/usr/bin/env bash
# Fixed cost of `estgraph validate` and `estgraph run` on a 5-plugin graph with T = 10
# (range_bearing_t10.yaml: CSV source, range-bearing model, UKF, URTS, summary metrics), where
# process start, plugin loading, graph validation and the results folder dominate.
#   bench/fixed_cost/fixed_cost.sh [ESTGRAPH] [RUNS]
# ESTGRAPH defaults to build/bin/estgraph, RUNS to 50. With hyperfine installed
# (apt-get install hyperfine) it reports mean ± σ and min/max; else the mean of a loop.
# Timings are meaningless while other programs load the machine: the load is printed first.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
estgraph=$(realpath "${1:-$here/../../build/bin/estgraph}")
runs=${2:-50}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cp -r "$here/range_bearing_t10.yaml" "$here/data" "$work/"
cd "$work"
echo "load:$(uptime | sed 's/.*load average://')"
validate="$estgraph validate range_bearing_t10.yaml"
run="$estgraph run range_bearing_t10.yaml --out $work/out -q"
if command -v hyperfine >/dev/null; then
  # Each run into a fresh folder: replacing the previous results adds the removal of the old
  # folder, which on a loaded VM costs more than the run (docs/performance.md).
  hyperfine -N --warmup 5 --runs "$runs" --prepare "rm -rf $work/out" "$validate" "$run"
else
  for command in "$validate" "$run"; do
    rm -rf "$work/out"
    $command >/dev/null
    total=0  # microseconds; $EPOCHREALTIME (bash 5) forks no process inside the timed span
    for _ in $(seq "$runs"); do
      rm -rf "$work/out"
      start=${EPOCHREALTIME/./}
      $command >/dev/null
      end=${EPOCHREALTIME/./}
      total=$((total + end - start))
    done
    echo "$command: $((total / runs)) us (mean of $runs)"
  done
fi
