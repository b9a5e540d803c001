#!/usr/bin/env bash
# The fixed cost of every estgraph process (docs/performance.md, "Symbol binding and shared
# objects"):
# 1. estgraph's own shared libraries call their own functions directly (estgraph_bind_locally()
#    in the top-level CMakeLists.txt: -Bsymbolic-functions): none has a PLT slot (JUMP_SLOT
#    relocation) for a function it defines itself, which the dynamic loader would look up at
#    the first call;
# 2. no estgraph process maps libfmt (the SDK compiles fmt in, header-only).
#   local_binding_check.sh BUILD_DIR
set -euo pipefail
build=$1
failed=0
for library in "$build"/lib/libestgraph_sdk.so "$build"/lib/libestgraph_estimation.so \
               "$build"/lib/libestgraph_navigation.so "$build"/lib/libestgraph_framework.so; do
  defined=$(readelf --dyn-syms -W "$library" | awk '$4 == "FUNC" && $7 != "UND" {print $8}' | sed 's/@.*//' | sort -u)
  slots=$(readelf -r -W "$library" | awk '/JUMP_SLOT/ {print $5}' | sed 's/@.*//' | sort -u)
  self=$(comm -12 <(printf '%s\n' "$defined") <(printf '%s\n' "$slots"))
  if [ -n "$self" ]; then
    echo "FAIL: $(basename "$library") has $(printf '%s\n' "$self" | wc -l) PLT slots for its own functions, e.g. $(printf '%s\n' "$self" | head -3 | tr '\n' ' ')"
    failed=1
  fi
done
if ldd "$build/bin/estgraph" | grep -q 'libfmt'; then
  echo "FAIL: estgraph maps libfmt: $(ldd "$build/bin/estgraph" | grep libfmt)"
  failed=1
fi
[ "$failed" -eq 0 ] || exit 1
echo "ok: estgraph's libraries bind their own functions at link time; no libfmt in the process"
