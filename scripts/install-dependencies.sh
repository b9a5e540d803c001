#!/usr/bin/env bash
# Installs every build, test and figure dependency of estgraph from Debian 12 packages.
# Idempotent: does nothing when all packages are already installed.
# Usage: scripts/install-dependencies.sh [fuzz]   (fuzz: also clang and its libFuzzer runtime,
# for scripts/fuzz.sh)
set -euo pipefail
PACKAGES=(
  cmake g++ make pkg-config ca-certificates
  libeigen3-dev libboost-dev libyaml-cpp-dev libgeographiclib-dev libsuitesparse-dev
  libgtest-dev libgmock-dev libbenchmark-dev libcli11-dev libfmt-dev libfast-float-dev libxxhash-dev gnuplot-nox rtklib
  libhdf5-dev libopenmpi-dev openmpi-bin
)
if [ "${1:-}" = fuzz ]; then PACKAGES+=(clang libclang-rt-14-dev); fi
missing=()
for package in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed" || missing+=("$package")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "estgraph: all dependencies are installed"
  exit 0
fi
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
echo "estgraph: installing ${missing[*]}"
$SUDO apt-get update -q
$SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
