#!/usr/bin/env bash
# Reproduces Shimizu et al. (2010) with rockdem: builds the `reproduce` example (Release) and runs
# it at the paper's size (9,457 disks; every calibration fits the mean of 5 packing seeds, 2
# simulations at a time; about 35 minutes on 2 cores), which calibrates the model to Table 1
# and writes docs/reproduction.md and docs/img/repro-*.svg (the raw data go to
# out/reproduce/). Extra arguments are passed to
# `reproduce` (`--help` lists them all), except
#
#   --quick   a quick run, smaller than the paper's: 2,000 disks, each calibration on one packing
#             (`--particles 2000 --calibration_seeds 1`); the page it writes says so.
#
# The build directory is build/ (through scripts/build.sh, which installs missing Debian
# packages first), or $ROCKDEM_BUILD_DIR when that is set (configured and built here, without
# installing anything). $ROCKDEM_BUILD_JOBS sets the parallel build jobs (default 2).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

jobs=${ROCKDEM_BUILD_JOBS:-2}
if [[ -n ${ROCKDEM_BUILD_DIR:-} ]]; then
  build=$ROCKDEM_BUILD_DIR
  cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release >/dev/null
  cmake --build "$build" --target reproduce -j"$jobs"
else
  build=build
  bash scripts/build.sh --target reproduce
fi

args=()
for a in "$@"; do
  if [[ $a == --quick ]]; then
    args+=(--particles 2000 --calibration_seeds 1)
  else
    args+=("$a")
  fi
done

mkdir -p out
"$build/examples/reproduce" --out out/reproduce --docs docs "${args[@]}"
