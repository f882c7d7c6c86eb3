#!/usr/bin/env bash
# Runs the accuracy-cost study (benchmarks/accuracy_cost.cpp, docs/accuracy-cost.md) one knob at a
# time, at low priority (nice -n 10), each knob's log in OUT/<knob>.log. Builds the program first
# (Release, in BUILD, default build/). Usage:
#   bash scripts/accuracy_cost.sh [OUT=out/accuracy_cost] [PARTICLES=1000] [KNOB ...]
# With no KNOB, every knob runs, the cheapest first. Extra options go through ACCURACY_COST_ARGS,
# e.g. ACCURACY_COST_ARGS="--seeds 3 --max_particles 19000".
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
out=${1:-out/accuracy_cost}
particles=${2:-1000}
shift $(($# > 2 ? 2 : $#))
knobs=("$@")
((${#knobs[@]})) || knobs=(floor time_step density rate radial integrator radial_rate particles)
build=${BUILD:-build}

cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$build" --target benchmark.accuracy_cost -j1
mkdir -p "$out"
# A private copy, so that a rebuild during the (long) study does not touch the running program.
bin=$(mktemp "${TMPDIR:-/tmp}/accuracy_cost.XXXXXX")
cp "$build/benchmarks/accuracy_cost" "$bin"
chmod u+x "$bin"
trap 'rm -f "$bin"' EXIT
for knob in "${knobs[@]}"; do
  echo "== $knob ($(date -u +%FT%TZ), load $(cut -d' ' -f1-3 /proc/loadavg))"
  # shellcheck disable=SC2086 # ACCURACY_COST_ARGS is a list of options
  nice -n 10 "$bin" --knob "$knob" --particles "$particles" --out "$out" \
    ${ACCURACY_COST_ARGS:-} 2>&1 | tee "$out/$knob.log"
done
