#!/usr/bin/env bash
# Interleaved A/B timing of core_step benchmarks from several builds, so that all see the same
# machine load: ROUNDS rounds, in each every build's core_step once with FILTER (0.3 s per
# benchmark), then the median real time of each (build, benchmark).
#   bash scripts/bench_ab.sh ROUNDS FILTER BUILD_DIR...
# e.g. the engine at another commit (BASE) against the working tree's:
#   git worktree add /tmp/base BASE && cmake -S /tmp/base -B /tmp/base/build -DCMAKE_BUILD_TYPE=Release
#   cmake --build /tmp/base/build --target benchmark.core_step -j2
#   bash scripts/bench_ab.sh 5 'PaperSpecimenFullStep/' /tmp/base/build build
set -euo pipefail
[[ $# -ge 3 ]] || { echo "usage: $0 ROUNDS FILTER BUILD_DIR..." >&2; exit 2; }
rounds=$1
filter=$2
shift 2
raw=$(mktemp -t bench_ab.XXXXXX)
trap 'rm -f "$raw"' EXIT
for ((k = 0; k < rounds; ++k)); do
  for b in "$@"; do
    "$b/benchmarks/core_step" --benchmark_min_time=0.3 --benchmark_filter="$filter" \
      --benchmark_format=csv 2>/dev/null |
      awk -F, -v b="$b" 'NR > 1 && $1 ~ /"/ { gsub(/"/, "", $1); print b, $1, $3 }'
  done
done >"$raw"
# Median per (build, benchmark), real time in the benchmark's unit (us for core_step).
sort -k1,1 -k2,2 -k3,3g "$raw" | awk '
  { key = $1 " " $2; v[key, ++n[key]] = $3 }
  END {
    for (k in n) {
      m = n[k]; med = (m % 2) ? v[k, (m + 1) / 2] : (v[k, m / 2] + v[k, m / 2 + 1]) / 2
      printf "%-40s %-50s median %8.1f of %d\n", substr(k, 1, index(k, " ") - 1), substr(k, index(k, " ") + 1), med, m
    }
  }' | sort
