#!/usr/bin/env bash
# Parallel efficiency of an MPI campaign (docs/campaigns.md, "MPI and clusters"): the same
# campaign with 1 thread, with --threads 2 and with `mpirun -n 2` (1 thread per rank), REPEAT
# times each, interleaved; prints the median wall times, the efficiencies T1 / (2 T), the CPU
# time of each (user + sys of every process: what MPI costs beyond the runs, whatever the
# load), and whether the MPI results folder equals the single-process one (the wall-time field
# of summary.json and its size in the marker aside). Needs an estgraph built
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
campaign() {  # campaign OUT [mpirun ...] -- [estgraph options]: prints "wall cpu", s (cpu: user + sys, all processes)
  local out=$1 launcher=() TIMEFORMAT='%R %U %S'
  shift
  while [ "$1" != -- ]; do launcher+=("$1"); shift; done
  shift
  { time (cd "$(dirname "$graph")" && "${launcher[@]}" "$build/bin/estgraph" run "$graph" --runs "$runs" \
      --out "$work/$out" -q "$@") ; } 2>&1 | awk 'END {print $1, $2 + $3}'
}

one=() two=() mpi=() cpu_one=() cpu_two=() cpu_mpi=()
for ((i = 0; i < repeat; ++i)); do  # interleaved, so that a change of load hits all three alike
  read -r t c < <(campaign one -- --threads 1); one+=("$t"); cpu_one+=("$c")
  read -r t c < <(campaign two -- --threads 2); two+=("$t"); cpu_two+=("$c")
  read -r t c < <(campaign mpi mpirun -n 2 -- --threads 1); mpi+=("$t"); cpu_mpi+=("$c")
done
t1=$(printf '%s\n' "${one[@]}" | median)
t2=$(printf '%s\n' "${two[@]}" | median)
tm=$(printf '%s\n' "${mpi[@]}" | median)
c1=$(printf '%s\n' "${cpu_one[@]}" | median)
c2=$(printf '%s\n' "${cpu_two[@]}" | median)
cm=$(printf '%s\n' "${cpu_mpi[@]}" | median)
# timing.json holds the wall time and thread count (docs/campaigns.md); the marker records its size.
mask() { sed -E 's/"wall_time_seconds": [0-9.e+-]+/"wall_time_seconds": T/; s/^f [0-9]+ ((.*\/)?(summary|timing)\.json)$/f N \1/' "$1"; }
same=yes
while IFS= read -r file; do
  [ "$(basename "$file")" = timing.json ] && continue
  cmp -s <(mask "$work/one/$file") <(mask "$work/mpi/$file") || { same="no: $file differs"; break; }
done < <(cd "$work/one" && find . -type f | sort)
[ "$(cd "$work/one" && find . | sort)" = "$(cd "$work/mpi" && find . | sort)" ] || same="no: other files"
printf 'graph %s, runs %d, repeat %d\n' "$graph" "$runs" "$repeat"
printf '1 thread:              median %.2f s (%s)\n' "$t1" "${one[*]}"
printf '%s\n' "--threads 2:           median $(printf %.2f "$t2") s (${two[*]}), efficiency $(printf %.3f "$(echo "$t1 / (2 * $t2)" | bc -l)")"
printf '%s\n' "mpirun -n 2 (1 thread): median $(printf %.2f "$tm") s (${mpi[*]}), efficiency $(printf %.3f "$(echo "$t1 / (2 * $tm)" | bc -l)"), $(printf %.3f "$(echo "$t2 / $tm" | bc -l)") of --threads 2"
printf 'CPU (user + sys, median): 1 thread %.2f s, --threads 2 %.2f s, mpirun -n 2 %.2f s\n' "$c1" "$c2" "$cm"
printf 'MPI results folder identical to the single-process one: %s\n' "$same"
printf 'load: %s\n' "$(uptime)"
