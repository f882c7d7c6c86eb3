#!/usr/bin/env bash
# Runs rockdem's paper-size step benchmarks (one thread) and the plain hand-written bond loop
# (benchmarks/lean_loop.cpp, built with the same flags) in one run: every round runs the lean
# loop, then the benchmarks, then the lean loop again, and each benchmark's time is divided by
# the mean of the two lean runs around it. The ratios' median over the rounds (with their range)
# is printed, so a change of the machine's speed between rounds (these VMs' vCPUs switch between
# a fast and a ~1.5x slower mode for minutes) does not mix into the ratio. Pin it for a stable
# figure: taskset -c 0 bash scripts/bench_vs_lean.sh
# Usage: scripts/bench_vs_lean.sh [rounds=5] [min_time=0.3]. Needs the benchmarks built in
# BUILD_DIR (default build; scripts/build.sh): core_step and lean_loop.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
rounds=${1:-5}
min_time=${2:-0.3}
build=${BUILD_DIR:-build}
for program in core_step lean_loop; do
  [ -x "$build/benchmarks/$program" ] || { echo "error: $build/benchmarks/$program not built" >&2; exit 1; }
done
# 98 x 98 = 9,604 disks, about the paper specimen's 9,572.
lean_ns() { "$build/benchmarks/lean_loop" 98 1500 | sed -E 's/.*ns_per_particle_step=([0-9.]+).*/\1/'; }

filter='PaperSpecimen(FullStep|BondStep|BondStepSemiImplicit)/1/'
printf "%-40s %10s %14s %16s\n" benchmark ns/p-step "median vs lean" "range vs lean"
for ((k = 1; k <= rounds; ++k)); do
  first=$(lean_ns)
  rows=$("$build/benchmarks/core_step" --benchmark_filter="$filter" --benchmark_min_time="$min_time" \
    --benchmark_format=csv 2>/dev/null |
    awk -F, 'NR > 1 && $1 ~ /Paper/ { gsub(/"/, "", $1); sub("/real_time", "", $1); print $1, $3 }')
  last=$(lean_ns)
  echo "lean_loop $first 1"
  echo "lean_loop $last 1"
  # core_step reports us per step on the 9,572-disk specimen.
  echo "$rows" | awk -v l="$first" -v m="$last" '{ ns = $2 * 1e3 / 9572; print $1, ns, ns / ((l + m) / 2) }'
done | awk '
  { ns[$1] += $2; c[$1]++; r[$1, c[$1]] = $3 }
  END {
    for (k in c) {
      m = c[k]
      for (i = 1; i <= m; ++i) s[i] = r[k, i]
      for (i = 2; i <= m; ++i) { x = s[i]; j = i - 1; while (j > 0 && s[j] > x) { s[j + 1] = s[j]; --j } s[j + 1] = x }
      med = (m % 2) ? s[(m + 1) / 2] : (s[m / 2] + s[m / 2 + 1]) / 2
      printf "%-40s %10.1f %14.3f %8.3f-%.3f\n", k, ns[k] / m, med, s[1], s[m]
    }
  }' | sort
