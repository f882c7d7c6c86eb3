#!/usr/bin/env bash
# The paper's rollback on Okubo's variable (alpha 0.5) at the paper's size with the platen's speed
# ramped between trials (control::rollback::ramp_steps): docs/accuracy-cost.md, "A platen speed
# that ramps". Each run is benchmarks/fall_study.cpp --mode control --feedback okubo, a point
# every 50 steps, with the settings of its row (every trial in <run>-trials.csv); the rows
# without a ramp are in scripts/okubo_study.sh. Prints one table, its columns as
# okubo_study.sh's. About 3 minutes on 2 cores.
#
#   bash scripts/ramp_study.sh [OUT]   (OUT: default out/ramp_study)
#
# A second run with the same OUT skips the runs whose output is there.
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-out/ramp_study}
jobs=${JOBS:-2}
build=${BUILD:-build}

[ -f "$build/CMakeCache.txt" ] || cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release
cmake --build "$build" --target benchmark.fall_study -j"$jobs"
mkdir -p "$out"

# One line per run: seed, label, fall_study options.
runs=$(cat <<'RUNS'
1 fall_interval-500+ramp-250 --loading_fall_interval 500 --ramp_steps 250
1 tolerance-0.01+fall_interval-500+ramp-250 --loading_tolerance 0.01 --loading_fall_interval 500 --ramp_steps 250 --loading_fall_min_peak_MPa 250
1 tolerance-0.01+ramp-500 --loading_tolerance 0.01 --ramp_steps 500
RUNS
)
echo "$runs" | while read -r seed label flags; do
  f="$out/seed-${seed}_$label"
  [ -s "$f.out" ] && continue
  echo "$build/benchmarks/fall_study --mode control --feedback okubo --seed $seed --particles 9457 --loading_okubo_alpha 0.5 --loading_record_every 50 $flags --curve $f.csv --trials $f-trials.csv > $f.tmp && mv $f.tmp $f.out"
done | xargs -P "$jobs" -I{} sh -c '{}'

python3 - "$out" "$runs" <<'EOF'
import csv, os, sys
out, runs = sys.argv[1], sys.argv[2]

def kv_of(path):
    return dict(p.split("=", 1) for p in open(path).read().split() if "=" in p)

print("| seed | disks | setting | UCS (MPa) | fall (steps) | points | intervals | out of tolerance "
      "| max drop (% peak) | max rise (% peak) | retreat | unloading | verdict |")
print("|" + "---|" * 13)
for line in runs.splitlines():
    seed, label = line.split()[:2]
    stem = os.path.join(out, f"seed-{seed}_{label}")
    if not os.path.exists(stem + ".out"):
        continue
    c = kv_of(stem + ".out")
    curve = list(csv.DictReader(open(stem + ".csv")))
    s = [float(r["axial_stress_MPa"]) for r in curve]
    # as okubo_study.sh: from the point before the first below 95% of the peak to the first
    # below 50% after it
    ip = max(range(len(s)), key=lambda i: s[i])
    first = next((i for i in range(ip + 1, len(s)) if s[i] < 0.95 * s[ip]), None)
    end = None if first is None else next((i for i in range(first, len(s)) if s[i] < 0.5 * s[ip]), None)
    fall = "-" if end is None else str(int(curve[end]["step"]) - int(curve[first - 1]["step"]))
    verdict = "control failure" if c["control_failure"] == "1" else c["behaviour"]
    print(f"| {seed} | {c['particles']} | {label.replace('-', ' ').replace('+', ', ')} "
          f"| {float(c['ucs_MPa']):.1f} | {fall} | {c['fall_points']} | {c['fall_intervals']} "
          f"| {c['fall_intervals_out_of_tolerance']} | {c['fall_max_drop_pct']} "
          f"| {c['fall_max_rise_pct']} | {c['fall_retreat']} | {c['fall_unloading']} | {verdict} |")
EOF
