#!/usr/bin/env bash
# The paper's rollback on Okubo's variable, axial strain - alpha stress / E (control::okubo, E =
# 100 GPa), in place of the radial strain: docs/accuracy-cost.md, "Okubo's variable on the
# rollback". Runs benchmarks/fall_study.cpp --mode control --feedback okubo on 2,001 / 1,988 disks
# (seeds 1 and 2) and at the paper's size (9,457 disks asked), with the alpha, tolerance, rate,
# interval, damping and strength scatter of each row, a point every 50 steps; prints the runs'
# table and, for the paper-size runs, how much the variable changes over the fall against its
# tolerance band, and the same specimen with the platen held or backing off after the peak and
# under the rollback from there on. About 30 minutes on 2 cores.
#
#   bash scripts/okubo_study.sh [OUT]   (OUT: default out/okubo_study)
#
# A second run with the same OUT skips the runs whose output is there.
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-out/okubo_study}
jobs=${JOBS:-2}
build=${BUILD:-build}

[ -f "$build/CMakeCache.txt" ] || cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release
cmake --build "$build" --target benchmark.fall_study -j"$jobs"
mkdir -p "$out"

# One line per run: seed, disks asked, alpha, the setting's label, then fall_study's flags.
runs=$(cat <<'RUNS'
1 2000 0.3 defaults
1 2000 0.5 defaults
1 2000 0.8 defaults
2 2000 0.5 defaults
1 2000 0.5 tolerance-0.02 --loading_tolerance 0.02
1 2000 0.5 tolerance-0.1 --loading_tolerance 0.1
1 2000 0.5 dead-beat --loading_response_memory 0 --loading_correction 1
1 2000 0.5 rate-0.025 --loading_radial_strain_rate 0.025
1 2000 0.5 max_velocity-0.3 --loading_max_velocity 0.3
1 2000 0.5 damping-2 --damping_ratio 2
1 2000 0.5 interval-500 --loading_interval 500
1 2000 0.5 fall_rate-0.25 --loading_fall_rate_factor 0.25
2 2000 0.5 fall_rate-0.25 --loading_fall_rate_factor 0.25
1 2000 0.5 fall_interval-250 --loading_fall_interval 250
2 2000 0.5 fall_interval-250 --loading_fall_interval 250
1 2000 0.5 weibull-3 --bond_strength_weibull 3
2 2000 0.5 weibull-3 --bond_strength_weibull 3
1 2000 0.5 weibull-5 --bond_strength_weibull 5
2 2000 0.5 weibull-5 --bond_strength_weibull 5
1 9457 0.5 defaults
2 9457 0.5 defaults
1 9457 0.5 tolerance-0.01 --loading_tolerance 0.01
2 9457 0.5 tolerance-0.01 --loading_tolerance 0.01
1 9457 0.5 fall_rate-0.25 --loading_fall_rate_factor 0.25
2 9457 0.5 fall_rate-0.25 --loading_fall_rate_factor 0.25
1 9457 0.5 fall_interval-500 --loading_fall_interval 500
2 9457 0.5 fall_interval-500 --loading_fall_interval 500
1 9457 0.5 dead-beat --loading_response_memory 0 --loading_correction 1
1 9457 0.5 max_velocity-0.3 --loading_max_velocity 0.3
1 9457 0.5 max_velocity-0.1 --loading_max_velocity 0.1
2 9457 0.5 dead-beat --loading_response_memory 0 --loading_correction 1
1 9457 0.65 defaults
2 9457 0.65 defaults
1 9457 0.8 defaults
2 9457 0.8 defaults
1 9457 0.9 defaults
2 9457 0.9 defaults
RUNS
)
echo "$runs" | while read -r seed disks alpha label flags; do
  f="$out/seed-${seed}_disks-${disks}_alpha-${alpha}_$label"
  [ -s "$f.out" ] && continue
  echo "$build/benchmarks/fall_study --mode control --feedback okubo --seed $seed --particles $disks --loading_okubo_alpha $alpha --loading_record_every 50 $flags --curve $f.csv --trials $f-trials.csv > $f.tmp && mv $f.tmp $f.out"
done | xargs -P "$jobs" -I{} sh -c '{}'

# For comparison, the same paper-size specimen (seed 1) under axial control at 0.05 m/s to the
# first point after the peak below 97.5% of it, then the platen held still or backing off.
# From the same hold on, the rollback on Okubo's variable (--mode switch), its target counted
# from there.
{
  for v in 0 -1 -10; do
    f="$out/hold_seed-1_disks-9457_v-$v"
    [ -s "$f.txt" ] && continue
    steps=8000
    [ "$v" = 0 ] && steps=200000
    echo "$build/benchmarks/fall_study --particles 9457 --seed 1 --hold_velocity $v --end_fraction 0.001 --max_hold_steps $steps --curve $f.csv > $f.tmp && mv $f.tmp $f.txt"
  done
  for j in "2000 0.5" "9457 0.5" "9457 0.8"; do
    set -- $j
    f="$out/switch_seed-1_disks-$1_alpha-$2"
    [ -s "$f.txt" ] && continue
    echo "$build/benchmarks/fall_study --mode switch --switch_to okubo --particles $1 --seed 1 --loading_okubo_alpha $2 --end_fraction 0.45 --max_hold_steps 400000 --curve $f.csv > $f.tmp && mv $f.tmp $f.txt"
  done
} | xargs -P "$jobs" -I{} sh -c '{}'

python3 - "$out" "$runs" <<'EOF'
import csv, os, sys
out, runs = sys.argv[1], sys.argv[2]

def kv_of(path):
    if not os.path.exists(path):
        return None
    return dict(p.split("=", 1) for p in open(path).read().split() if "=" in p)

def fall_of(curve):
    """Indices of the last point above 95% of the peak and the first below 50% after it."""
    s = [float(r["axial_stress_MPa"]) for r in curve]
    ip = max(range(len(s)), key=lambda i: s[i])
    first = next((i for i in range(ip + 1, len(s)) if s[i] < 0.95 * s[ip]), None)
    if first is None:
        return ip, None, None
    end = next((i for i in range(first, len(s)) if s[i] < 0.5 * s[ip]), None)
    return ip, first - 1, end

print("\n## The rollback on Okubo's variable (a point every 50 steps)\n")
print("| seed | disks | alpha | setting | UCS (MPa) | fall (steps) | points | intervals "
      "| out of tolerance | max drop (% peak) | max rise (% peak) | retreat | verdict |")
print("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
big = []
for line in runs.splitlines():
    seed, disks, alpha, label = line.split()[:4]
    stem = os.path.join(out, f"seed-{seed}_disks-{disks}_alpha-{alpha}_{label}")
    c = kv_of(stem + ".out")
    if c is None:
        continue
    fall = "-"
    if os.path.exists(stem + ".csv"):
        curve = list(csv.DictReader(open(stem + ".csv")))
        ip, a, b = fall_of(curve)
        if b is not None:
            fall = str(int(curve[b]["step"]) - int(curve[a]["step"]))
            if disks == "9457":
                big.append((seed, alpha, label, curve, ip, a, b, c))
    verdict = "control failure" if c["control_failure"] == "1" else c["behaviour"]
    print(f"| {seed} | {c['particles']} | {alpha} | {label.replace('-', ' ')} "
          f"| {float(c['ucs_MPa']):.1f} | {fall} | {c['fall_points']} | {c['fall_intervals']} "
          f"| {c['fall_intervals_out_of_tolerance']} | {c['fall_max_drop_pct']} "
          f"| {c['fall_max_rise_pct']} | {c['fall_retreat']} | {verdict} |")

# Over the fall from 95% to 50% of the peak: the change of y = axial strain - alpha stress / E
# along the recorded path, for the run's alpha and for others, against 5% of y at the peak.
print("\n## At the paper's size: the change of Okubo's variable over the fall, along each run's "
      "path (E = 100 GPa; band: the run's tolerance x y at the peak; runs with 20 points or more "
      "in the fall)\n")
print("| seed | run's alpha | setting | axial strain change (1e-4) | stress change / E (1e-4) "
      "| y change at alpha 0.5 (1e-4) | 0.8 | 0.9 | band at the run's alpha (1e-4) |")
print("|---|---|---|---|---|---|---|---|---|")
for seed, alpha, label, curve, ip, a, b, c in big:
    if c["control_failure"] == "1" or int(c["fall_points"]) < 20:
        continue
    tolerance = float(label.split("-")[1]) if label.startswith("tolerance-") else 0.05
    e = [float(r["axial_strain"]) for r in curve]
    s = [float(r["axial_stress_MPa"]) * 1e6 / 100e9 for r in curve]
    dy = {x: (e[b] - x * s[b]) - (e[a] - x * s[a]) for x in (0.5, 0.8, 0.9)}
    band = tolerance * abs(e[ip] - float(alpha) * s[ip])
    print(f"| {seed} | {alpha} | {label.replace('-', ' ')} | {(e[b] - e[a]) * 1e4:+.2f} "
          f"| {(s[b] - s[a]) * 1e4:+.2f} | {dy[0.5] * 1e4:+.2f} | {dy[0.8] * 1e4:+.2f} "
          f"| {dy[0.9] * 1e4:+.2f} | {band * 1e4:.2f} |")

print("\n## At the paper's size, seed 1: the platen held still (200,000 steps) or backing off "
      "(8,000 steps at most) from 97.5% of the peak after it\n")
print("| platen from the hold (m/s) | peak (MPa) | held at (% peak) | steps from the last point "
      "above 95% to below 75% | 50% | end (% peak, steps) | cracks at the hold | at the end "
      "| steps from the hold to the last crack |")
print("|---|---|---|---|---|---|---|---|---|")
for v in ("0", "-1", "-10"):
    h = kv_of(os.path.join(out, f"hold_seed-1_disks-9457_v-{v}.txt"))
    if h is None:
        continue
    reach = lambda k: "not reached" if h[k] == "-1" else h[k]
    print(f"| {v} | {float(h['peak_MPa']):.1f} | {h['hold_stress_pct']} | {reach('to_75_steps')} "
          f"| {reach('to_50_steps')} | {h['end_stress_pct']}, {h['hold_steps_run']} "
          f"| {h['cracks_at_hold']} | {h['cracks_at_end']} | {h['last_crack_after_hold_steps']} |")

print("\n## Seed 1: the rollback on Okubo's variable from the hold (97.5% of the peak after it) "
      "on\n")
print("| disks | alpha | peak (MPa) | held at (% peak) | steps run | end (% peak) | points "
      "| intervals | out of tolerance | max drop (% peak) | max rise (% peak) | retreat | verdict |")
print("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
for disks, alpha in (("2000", "0.5"), ("9457", "0.5"), ("9457", "0.8")):
    h = kv_of(os.path.join(out, f"switch_seed-1_disks-{disks}_alpha-{alpha}.txt"))
    if h is None:
        continue
    verdict = "control failure" if h["control_failure"] == "1" else h["behaviour"]
    print(f"| {h['particles']} | {alpha} | {float(h['peak_MPa']):.1f} | {h['hold_stress_pct']} "
          f"| {h['steps_run']} | {h['end_stress_pct']} | {h['fall_points']} "
          f"| {h['fall_intervals']} | {h['fall_intervals_out_of_tolerance']} "
          f"| {h['fall_max_drop_pct']} | {h['fall_max_rise_pct']} | {h['fall_retreat']} "
          f"| {verdict} |")

# Every trial of each interval from the one that holds the peak to the end, for the paper-size runs
# at alpha 0.5 with the default and the 1% tolerance: how the stress at an interval's end answers
# the platen's rate.
print("\n## At the paper's size, alpha 0.5: each interval from the one that holds the peak on, its "
      "trials' platen rates, the stress and cracks at their ends, and the accepted trial\n")
print("| seed | tolerance | interval start (us) | trials | rates (m/s) | stress at the end "
      "(% peak) | cracks at the end | accepted: rate (m/s), error (x scale), stress (% peak) |")
print("|---|---|---|---|---|---|---|---|")
for seed, alpha, label, curve, ip, a, b, c in big:
    if alpha != "0.5" or label not in ("defaults", "tolerance-0.01"):
        continue
    path = os.path.join(out, f"seed-{seed}_disks-9457_alpha-{alpha}_{label}-trials.csv")
    if not os.path.exists(path):
        continue
    trials = list(csv.DictReader(open(path)))
    peak = max(float(r["axial_stress_MPa"]) for r in curve)
    tp = float(curve[ip]["time_s"])
    starts = sorted({float(r["start_time_s"]) for r in trials})
    before = [t for t in starts if t < tp]
    for t in starts[len(before) - 1 if before else 0:]:
        rows = [r for r in trials if float(r["start_time_s"]) == t]
        v = [float(r["platen_velocity_m_s"]) for r in rows]
        sp = [100 * float(r["axial_stress_MPa"]) / peak for r in rows]
        k = [int(r["cracks"]) for r in rows]
        last = rows[-1]
        print(f"| {seed} | {label.split('-')[1] if '-' in label else '0.05'} | {t * 1e6:.1f} "
              f"| {len(rows)} | {min(v):+.3f} to {max(v):+.3f} | {min(sp):.1f}-{max(sp):.1f} "
              f"| {min(k)}-{max(k)} | {float(last['platen_velocity_m_s']):+.3f}, "
              f"{float(last['error_over_scale']):+.3f}, {sp[-1]:.1f} |")
EOF
