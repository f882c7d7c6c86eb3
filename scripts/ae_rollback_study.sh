#!/usr/bin/env bash
# The paper's rollback (control::rollback, section 3.2) on the cumulative AE energy after the
# peak, at the paper's size: docs/accuracy-cost.md, "The paper's rollback on the AE energy". Each
# run is benchmarks/fall_study.cpp --mode switch --switch_to ae_rollback: axial control at
# 0.05 m/s to the first point after the peak below 97.5% of it, then the rollback with the eq 15
# energy as its feedback, its target rising from there at the ramp of its row, 2,000-step
# intervals, a point every 50 steps. Prints one table: how the fall from 95% to 50% of the peak
# goes, with the AE energy it releases against the ramp's. About 15 minutes on 2 cores.
#
#   bash scripts/ae_rollback_study.sh [OUT]   (OUT: default out/ae_rollback_study)
#
# A second run with the same OUT skips the runs whose output is there.
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-out/ae_rollback_study}
jobs=${JOBS:-2}
build=${BUILD:-build}

[ -f "$build/CMakeCache.txt" ] || cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release
cmake --build "$build" --target benchmark.fall_study -j"$jobs"
mkdir -p "$out"

# One line per run: seed, bond breakage delay (s), ramp rate (J/m/s), tolerance.
runs=$(cat <<'RUNS'
1 0 30000 0.05
1 0 100000 0.05
1 0 300000 0.05
1 0 1000000 0.05
1 0 100000 0.01
1 0 300000 0.01
2 0 100000 0.05
2 0 300000 0.05
1 1e-4 30000 0.05
1 1e-4 80000 0.05
RUNS
)
echo "$runs" | while read -r seed delay rate tol; do
  f="$out/seed-${seed}_delay-${delay}_rate-${rate}_tol-${tol}"
  [ -s "$f.txt" ] && continue
  echo "$build/benchmarks/fall_study --mode switch --switch_to ae_rollback --seed $seed --particles 9457 --bond_breakage_delay $delay --loading_ae_rate $rate --loading_tolerance $tol --loading_record_every 50 --end_fraction 0.45 --max_hold_steps 60000 --curve $f.csv --intervals $f-intervals.csv > $f.tmp && mv $f.tmp $f.txt"
done | xargs -P "$jobs" -I{} sh -c '{}'

python3 - "$out" "$runs" <<'EOF'
import csv, os, sys
out, runs = sys.argv[1], sys.argv[2]

def kv_of(path):
    return dict(p.split("=", 1) for p in open(path).read().split() if "=" in p)

print("| seed | disks | bond delay (us) | ramp (kJ/m/s) | tolerance | peak (MPa) | fall 95-50% (steps) "
      "| (us) | cracks in it | its AE rate (kJ/m/s) | / ramp | fastest back-off (m/s) | points "
      "| intervals, out of tolerance | max drop / rise (% peak) | retreat (%) | unloading | verdict |")
print("|" + "---|" * 18)
for line in runs.splitlines():
    seed, delay, rate, tol = line.split()
    stem = os.path.join(out, f"seed-{seed}_delay-{delay}_rate-{rate}_tol-{tol}")
    if not os.path.exists(stem + ".txt"):
        continue
    kv = kv_of(stem + ".txt")
    verdict = kv["behaviour"]
    if kv.get("control_failure") == "1":
        verdict = f"control failure at {float(kv['end_stress_pct']):.0f}% of the peak"
    c = list(csv.DictReader(open(stem + ".csv")))
    step = [int(r["step"]) for r in c]
    t = [float(r["time_s"]) for r in c]
    s = [float(r["axial_stress_MPa"]) for r in c]
    v = [float(r["platen_velocity_m_s"]) for r in c]
    n = [int(r["cracks"]) for r in c]
    ae = [float(r["ae_energy_J_m"]) for r in c]
    peak = max(s)
    ip = s.index(peak)
    first = next(k for k in range(ip, len(c)) if s[k] < 0.95 * peak)
    b = next((k for k in range(first, len(c)) if s[k] < 0.5 * peak), None)
    if b is None:
        print(f"| {seed} | {kv['particles']} | {float(delay) * 1e6:g} | {float(rate) / 1e3:g} | {tol} "
              f"| {float(kv['peak_MPa']):.1f} | not below 50% | - | - | - | - | - | {kv['fall_points']} "
              f"| {kv['fall_intervals']}, {kv['fall_intervals_out_of_tolerance']} "
              f"| {float(kv['fall_max_drop_pct']):.1f} / {float(kv['fall_max_rise_pct']):.1f} | - | - | {verdict} |")
        continue
    a = max(k for k in range(ip, b) if s[k] >= 0.95 * peak)
    T = t[b] - t[a]
    released = ae[b] - ae[a]
    print(f"| {seed} | {kv['particles']} | {float(delay) * 1e6:g} | {float(rate) / 1e3:g} | {tol} "
          f"| {float(kv['peak_MPa']):.1f} | {step[b] - step[a]} | {T * 1e6:.0f} | {n[b] - n[a]} "
          f"| {released / T / 1e3:.0f} | {released / T / float(rate):.1f} | {min(v[a:b + 1]):.2f} "
          f"| {kv['fall_points']} | {kv['fall_intervals']}, {kv['fall_intervals_out_of_tolerance']} "
          f"| {float(kv['fall_max_drop_pct']):.1f} / {float(kv['fall_max_rise_pct']):.1f} "
          f"| {100 * float(kv['fall_retreat']):.0f} | {float(kv['fall_unloading']):.2f} | {verdict} |")
EOF
