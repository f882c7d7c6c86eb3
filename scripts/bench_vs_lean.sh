#!/usr/bin/env bash
# Runs rockdem's paper-size step benchmarks and the shared lean bond loop
# (../shared/tools/lean-bond-loop.cpp, compiled here with the same -O3 and no -march) in one
# session, alternating them `rounds` times so that both see the same machine load, and prints the
# ratios. Usage: scripts/bench_vs_lean.sh [rounds=3] [min_time=1]. Needs build/ (scripts/build.sh).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
rounds=${1:-3}
min_time=${2:-1}
lean_src=../shared/tools/lean-bond-loop.cpp
[ -f "$lean_src" ] || { echo "error: $lean_src not found" >&2; exit 1; }
[ -x build/benchmarks/core_step ] || { echo "error: build/benchmarks/core_step not built" >&2; exit 1; }
lean=$(mktemp -t lean.XXXXXX)
trap 'rm -f "$lean"' EXIT
g++ -O3 -o "$lean" "$lean_src"

filter='PaperSpecimen(FullStep|BondStep|BondStepSemiImplicit)/[12]/'
for ((k = 1; k <= rounds; ++k)); do
  "$lean" 98 2000 | sed -E 's/.*ns_per_particle_step=([0-9.]+).*/lean_loop \1/'
  build/benchmarks/core_step --benchmark_filter="$filter" --benchmark_min_time="$min_time" \
    --benchmark_format=csv 2>/dev/null |
    awk -F, 'NR > 1 && $1 ~ /Paper/ {
      gsub(/"/, "", $1); n = split($0, f, ","); print $1, $3 * 1e3 / 9572 }'
done | awk '
  { sum[$1] += $2; cnt[$1]++ }
  END {
    lean = sum["lean_loop"] / cnt["lean_loop"]
    printf "%-48s %10s %10s\n", "benchmark", "ns/p-step", "vs lean"
    for (k in sum) printf "%-48s %10.1f %10.2f\n", k, sum[k] / cnt[k], sum[k] / cnt[k] / lean
  }' | sort
