#!/usr/bin/env bash
# First README command: installs the dependencies, builds estgraph (Release) into build/ and runs
# the main job. Usage: scripts/setup.sh [graph.yaml] (default: the main job below).
set -euo pipefail
cd "$(dirname "$0")/.."
MAIN_JOB="${1:-configs/paper/table1_quick.yaml}"
bash scripts/install-dependencies.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$(nproc)"
build/bin/estgraph run "$MAIN_JOB" --out results/main
