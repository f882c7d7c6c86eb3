#!/usr/bin/env bash
# The AE-energy servo (control::servo<control::ae_energy>, paper_ucs --control ae) after the peak,
# at the paper's size: docs/accuracy-cost.md, "The AE-energy servo at the paper's size". Each run
# is benchmarks/fall_study.cpp --mode switch --switch_to ae: axial control at 0.05 m/s to the first
# point after the peak below 97.5% of it, the platen held still for --switch_after steps, then the
# servo on the AE energy with the ramp rate, response time and damping ratio of its row, a point
# every 50 steps. Prints one table: how the fall from 95% to 50% of the peak goes, in steps and in
# P-wave transits of the specimen's height, with the AE energy it releases against the ramp's, and
# the share of the stress's fall that the platen's retreat explains elastically. About 25 minutes
# on 2 cores.
#
#   bash scripts/ae_study.sh [OUT]   (OUT: default out/ae_study)
#
# A second run with the same OUT skips the runs whose output is there.
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-out/ae_study}
jobs=${JOBS:-2}
build=${BUILD:-build}

[ -f "$build/CMakeCache.txt" ] || cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release
cmake --build "$build" --target benchmark.fall_study -j"$jobs"
mkdir -p "$out"

# One line per run: seed, disks asked, damping ratio, ramp rate (J/m/s), servo response time (s),
# steps held still before the servo takes over.
runs=$(cat <<'RUNS'
1 2000 1 2000 5e-4 0
1 9457 1 2000 5e-4 0
1 9457 1 20000 5e-4 0
1 9457 1 300000 5e-4 0
1 9457 1 4000 5e-5 0
1 9457 1 4000 1e-5 0
1 9457 1 20000 5e-4 8000
1 9457 1 20000 2e-5 8000
1 9457 1 80000 2e-5 8000
2 9457 1 20000 5e-4 0
2 9457 1 20000 5e-4 8000
1 9457 2 20000 5e-4 8000
1 9457 4 20000 5e-4 8000
1 9457 4 200000 5e-4 0
1 9457 4 400000 5e-4 0
RUNS
)
echo "$runs" | while read -r seed disks damping rate tau after; do
  f="$out/seed-${seed}_disks-${disks}_damping-${damping}_rate-${rate}_tau-${tau}_after-${after}"
  [ -s "$f.txt" ] && continue
  echo "$build/benchmarks/fall_study --mode switch --switch_to ae --seed $seed --particles $disks --damping_ratio $damping --loading_ae_rate $rate --loading_servo_time $tau --switch_after $after --end_fraction 0.45 --max_hold_steps 300000 --curve $f.csv --intervals $f-intervals.csv > $f.tmp && mv $f.tmp $f.txt"
done | xargs -P "$jobs" -I{} sh -c '{}'

python3 - "$out" "$runs" <<'EOF'
import csv, math, os, sys
out, runs = sys.argv[1], sys.argv[2]
density, youngs = 2742.0, 146e9  # Table 2: the P-wave speed sqrt(E_p / density)
c_p = math.sqrt(youngs / density)

def kv_of(path):
    return dict(p.split("=", 1) for p in open(path).read().split() if "=" in p)

print("| seed | disks | damping | ramp (kJ/m/s) | tau (us) | held first (steps) | at the switch (% peak) "
      "| fall 95-50% (steps) | (transits) | cracks in it | its AE rate (kJ/m/s) | / ramp "
      "| fastest back-off (m/s) | stress fall / elastic share (MPa) | points "
      "| intervals, out of tolerance | max drop / rise (% peak) | retreat (%) | verdict |")
print("|" + "---|" * 19)
for line in runs.splitlines():
    seed, disks, damping, rate, tau, after = line.split()
    stem = os.path.join(out, f"seed-{seed}_disks-{disks}_damping-{damping}_rate-{rate}_tau-{tau}_after-{after}")
    if not os.path.exists(stem + ".txt"):
        continue
    kv = kv_of(stem + ".txt")
    c = list(csv.DictReader(open(stem + ".csv")))
    step = [int(r["step"]) for r in c]
    t = [float(r["time_s"]) for r in c]
    s = [float(r["axial_stress_MPa"]) for r in c]
    e = [float(r["axial_strain"]) for r in c]
    v = [float(r["platen_velocity_m_s"]) for r in c]
    n = [int(r["cracks"]) for r in c]
    ae = [float(r["ae_energy_J_m"]) for r in c]
    peak = max(s)
    ip = s.index(peak)
    # the specimen's modulus: the secant from 20% to 50% of the peak before it
    i20 = next(k for k in range(ip) if s[k] > 0.2 * peak)
    i50 = next(k for k in range(ip) if s[k] > 0.5 * peak)
    modulus = (s[i50] - s[i20]) / (e[i50] - e[i20])
    first = next(k for k in range(ip, len(c)) if s[k] < 0.95 * peak)
    b = next((k for k in range(first, len(c)) if s[k] < 0.5 * peak), None)
    if b is None:
        continue
    a = max(k for k in range(ip, b) if s[k] >= 0.95 * peak)
    T = t[b] - t[a]
    H = float(kv.get("height_m", "nan"))
    transits = T / (H / c_p)
    released = ae[b] - ae[a]
    elastic = modulus * (e[a] - min(e[a:b + 1]))
    print(f"| {seed} | {kv['particles']} | {damping} | {float(rate) / 1e3:g} | {float(tau) * 1e6:g} | {after} "
          f"| {kv['switch_stress_pct']} | {step[b] - step[a]} | {transits:.1f} | {n[b] - n[a]} "
          f"| {released / T / 1e3:.0f} | {released / T / float(rate):.1f} | {min(v[a:b + 1]):.2f} "
          f"| {s[a] - s[b]:.0f} / {elastic:.0f} | {kv['fall_points']} "
          f"| {kv['fall_intervals']}, {kv['fall_intervals_out_of_tolerance']} "
          f"| {float(kv['fall_max_drop_pct']):.1f} / {float(kv['fall_max_rise_pct']):.1f} "
          f"| {100 * float(kv['fall_retreat']):.0f} | {kv['behaviour']} |")
EOF
