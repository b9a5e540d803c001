#!/usr/bin/env bash
# Overhead of what makes a campaign resumable (docs/campaigns.md): host files written to a
# temporary name and renamed, and per run a runs.journal line with the size and FNV-1a hash of
# each of the run's files (read back to hash them). The same toy campaign is run with this
# build and with a baseline build of the commit before the journal (same plugins, same
# graph), REPEAT times each, interleaved, 1 thread; prints the median wall times and
# (this - baseline) / runs. Both builds need the test plugins (target
# estgraph_framework_test_plugins).
#   bench/atomic_writes_overhead.sh BUILD_DIR BASELINE_BUILD_DIR [RUNS] [REPEAT] [EPOCHS]
# Timings mean little while other builds run: the load is printed with them.
set -euo pipefail
build=$(cd "${1:?usage: $0 BUILD_DIR BASELINE_BUILD_DIR [RUNS] [REPEAT] [EPOCHS]}" && pwd)
baseline=$(cd "${2:?usage: $0 BUILD_DIR BASELINE_BUILD_DIR [RUNS] [REPEAT] [EPOCHS]}" && pwd)
runs=${3:-200}
repeat=${4:-7}
epochs=${5:-30}
here=$(cd "$(dirname "$0")/.." && pwd)
graphs=$here/tests/framework/graphs
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

median() { sort -g | awk '{v[NR] = $1} END {print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2}'; }
campaign() {  # campaign BUILD: prints the wall time and the CPU time (user + sys) of one campaign, s
  local start end cpu
  rm -rf "$work/out"
  start=$(date +%s.%N)
  cpu=$( (cd "$graphs" && /usr/bin/time -f '%U %S' "$1/bin/estgraph" run toy_chain.yaml \
    --plugin-path "$1/test-plugins/good" --runs "$runs" --threads 1 --set "data.epochs=$epochs" \
    --out "$work/out" -q) 2>&1 | tail -1 | awk '{print $1 + $2}')
  end=$(date +%s.%N)
  echo "$(echo "$end - $start" | bc -l) $cpu"
}

campaign "$build" >/dev/null  # warm the page cache and the dynamic loader
campaign "$baseline" >/dev/null
files=$(find "$work/out/runs/run-0000" -type f | wc -l)
bytes=$(find "$work/out/runs/run-0000" -type f -printf '%s\n' | awk '{s += $1} END {print s}')
now=() before=() now_cpu=() before_cpu=()
for ((i = 0; i < repeat; ++i)); do  # interleaved, so that a change of load hits both alike
  read -r wall cpu <<<"$(campaign "$baseline")"
  before+=("$wall") before_cpu+=("$cpu")
  read -r wall cpu <<<"$(campaign "$build")"
  now+=("$wall") now_cpu+=("$cpu")
done
p=$(printf '%s\n' "${before[@]}" | median)
q=$(printf '%s\n' "${now[@]}" | median)
pc=$(printf '%s\n' "${before_cpu[@]}" | median)
qc=$(printf '%s\n' "${now_cpu[@]}" | median)
printf 'runs %d, %d epochs, repeat %d, 1 thread; per run %d files, %d bytes (baseline run folder)\n' \
  "$runs" "$epochs" "$repeat" "$files" "$bytes"
printf 'baseline (%s): wall median %.3f s, CPU median %.2f s\n' "$(git -C "$baseline/.." log --oneline -1 | cut -c1-7)" "$p" "$pc"
printf 'journal:            wall median %.3f s, CPU median %.2f s\n' "$q" "$qc"
printf 'overhead per run: wall %.3f ms, CPU %.3f ms (CPU time has a 10 ms resolution)\n' \
  "$(echo "($q - $p) * 1000 / $runs" | bc -l)" "$(echo "($qc - $pc) * 1000 / $runs" | bc -l)"
printf 'load: %s\n' "$(uptime)"
