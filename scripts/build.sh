#!/usr/bin/env bash
# Installs rockdem's build dependencies where missing (Debian/Ubuntu, as root or with sudo),
# configures a Release build in build/ and builds it. Extra arguments go to `cmake --build`
# (e.g. `--target paper_ucs`). Called by scripts/test.sh and scripts/run_example.sh.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

packages=(cmake g++ make libeigen3-dev nlohmann-json3-dev libboost-dev doctest-dev
  libbenchmark-dev)
# More packages, space-separated: ROCKDEM_EXTRA_PACKAGES="libopenmpi-dev openmpi-bin" (.ci/run's
# MPI, for the ensemble programs' mpirun tests).
read -r -a extra <<<"${ROCKDEM_EXTRA_PACKAGES:-}"
packages+=("${extra[@]}")

installed() { dpkg -s "$1" 2>/dev/null | grep -q '^Status: install ok installed'; }

if command -v dpkg >/dev/null 2>&1; then
  missing=()
  for p in "${packages[@]}"; do installed "$p" || missing+=("$p"); done
  if ((${#missing[@]})); then
    echo "Installing missing packages: ${missing[*]}"
    sudo=()
    if [ "$(id -u)" -ne 0 ]; then
      command -v sudo >/dev/null 2>&1 || {
        echo "error: missing packages (${missing[*]}); run as root or install them" >&2
        exit 1
      }
      sudo=(sudo)
    fi
    "${sudo[@]}" apt-get update
    "${sudo[@]}" env DEBIAN_FRONTEND=noninteractive \
      apt-get install -y --no-install-recommends "${packages[@]}"
  fi
else
  echo "dpkg not found: not installing packages; CMake will report what is missing." >&2
fi

cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j2 "$@"
