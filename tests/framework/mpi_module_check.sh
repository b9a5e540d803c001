#!/usr/bin/env bash
# The MPI campaign is a module loaded only in an MPI job (framework/src/mpi_campaign_loader.cpp):
# 1. neither estgraph nor libestgraph_framework needs libmpi (readelf NEEDED), so that processes
#    that are not MPI ranks do not map it at start (docs/performance.md, fixed cost);
# 2. an estgraph whose module is missing, started as an MPI rank (the launcher's variables are
#    set by hand: MPI itself never starts), ends with status 1 and one error naming the module.
#   mpi_module_check.sh BUILD_DIR
set -euo pipefail
build=$1
for file in "$build/bin/estgraph" "$build"/lib/libestgraph_framework.so; do
  if readelf -d "$file" | grep -q 'NEEDED.*libmpi'; then
    echo "FAIL: $file needs libmpi"; exit 1
  fi
done
readelf -d "$build/lib/libestgraph_mpi.so" | grep -q 'NEEDED.*libmpi' || { echo "FAIL: the module does not need libmpi"; exit 1; }

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir -p "$work/bin" "$work/lib"
cp "$build/bin/estgraph" "$work/bin/"
cp -P "$build"/lib/libestgraph_*.so* "$work/lib/"
rm "$work/lib/libestgraph_mpi.so"
status=0
OMPI_COMM_WORLD_SIZE=2 OMPI_COMM_WORLD_RANK=0 "$work/bin/estgraph" run "$work/none.yaml" --out "$work/out" \
  >"$work/stdout" 2>"$work/stderr" || status=$?
cat "$work/stderr"
[ "$status" -eq 1 ] || { echo "FAIL: status $status, expected 1"; exit 1; }
[ "$(wc -l <"$work/stderr")" -eq 1 ] || { echo "FAIL: expected one line of error"; exit 1; }
grep -q "^error: estgraph's MPI module $work/lib/libestgraph_mpi.so is missing" "$work/stderr" ||
  { echo "FAIL: the error does not name the missing module"; exit 1; }
[ ! -e "$work/out" ] || { echo "FAIL: a results folder was written"; exit 1; }
echo "ok: estgraph and libestgraph_framework do not need libmpi; a missing module is one error"
