#!/usr/bin/env bash
# Parallel efficiency of an MPI campaign (docs/campaigns.md, "MPI and clusters"): the same
# campaign with 1 thread, with --threads 2 and with `mpirun -n 2` (1 thread per rank), REPEAT
# times each, interleaved; prints the median wall times and the efficiencies
# T1 / (2 T), and checks that the MPI results folder equals the single-process one (the
# wall-time field of summary.json and its size in the marker aside). Needs an estgraph built
# with MPI and mpirun (OpenMPI: as root it sets OMPI_ALLOW_RUN_AS_ROOT*).
#   bench/mpi_efficiency.sh BUILD_DIR [GRAPH] [RUNS] [REPEAT]
# Default GRAPH: configs/examples/tight_ukf_true_bias.yaml. Timings mean little while other
# builds run: the load is printed with them.
set -euo pipefail
build=$(cd "${1:?usage: $0 BUILD_DIR [GRAPH] [RUNS] [REPEAT]}" && pwd)
here=$(cd "$(dirname "$0")/.." && pwd)
graph=$(realpath "${2:-$here/configs/examples/tight_ukf_true_bias.yaml}")
runs=${3:-20}
repeat=${4:-3}
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

median() { sort -g | awk '{v[NR] = $1} END {print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2}'; }
campaign() {  # campaign OUT [mpirun ...] -- [estgraph options]: prints the wall time, s
  local out=$1 start end launcher=()
  shift
  while [ "$1" != -- ]; do launcher+=("$1"); shift; done
  shift
  start=$(date +%s.%N)
  (cd "$(dirname "$graph")" && "${launcher[@]}" "$build/bin/estgraph" run "$graph" --runs "$runs" --out "$work/$out" -q "$@")
  end=$(date +%s.%N)
  echo "$end - $start" | bc -l
}

one=() two=() mpi=()
for ((i = 0; i < repeat; ++i)); do  # interleaved, so that a change of load hits all three alike
  one+=("$(campaign one -- --threads 1)")
  two+=("$(campaign two -- --threads 2)")
  mpi+=("$(campaign mpi mpirun -n 2 -- --threads 1)")
done
t1=$(printf '%s\n' "${one[@]}" | median)
t2=$(printf '%s\n' "${two[@]}" | median)
tm=$(printf '%s\n' "${mpi[@]}" | median)
mask() { sed -E 's/"wall_time_seconds": [0-9.e+-]+/"wall_time_seconds": T/; s/^f [0-9]+ ((.*\/)?summary\.json)$/f N \1/' "$1"; }
same=yes
while IFS= read -r file; do
  cmp -s <(mask "$work/one/$file") <(mask "$work/mpi/$file") || { same="no: $file differs"; break; }
done < <(cd "$work/one" && find . -type f | sort)
[ "$(cd "$work/one" && find . | sort)" = "$(cd "$work/mpi" && find . | sort)" ] || same="no: other files"
printf 'graph %s, runs %d, repeat %d\n' "$graph" "$runs" "$repeat"
printf '1 thread:              median %.2f s (%s)\n' "$t1" "${one[*]}"
printf '%s\n' "--threads 2:           median $(printf %.2f "$t2") s (${two[*]}), efficiency $(printf %.3f "$(echo "$t1 / (2 * $t2)" | bc -l)")"
printf '%s\n' "mpirun -n 2 (1 thread): median $(printf %.2f "$tm") s (${mpi[*]}), efficiency $(printf %.3f "$(echo "$t1 / (2 * $tm)" | bc -l)"), $(printf %.3f "$(echo "$t2 / $tm" | bc -l)") of --threads 2"
printf 'MPI results folder identical to the single-process one: %s\n' "$same"
printf 'load: %s\n' "$(uptime)"
