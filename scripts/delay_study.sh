#!/usr/bin/env bash
# Bonds that break after a time over their strength (bond::delayed_breakage over the paper's bond,
# fall_study --bond_breakage_delay) at the paper's size, seed 1: docs/accuracy-cost.md, "Bonds
# that break after a delay". For each delay, the specimen under axial control at 0.05 m/s to the
# first point after the peak below 97.5% of it and then held still (hold), the paper's rollback
# from the start (control), and the AE-energy servo at 20 or 80 kJ/m/s from that hold on (ae); a point
# every 50 steps. Prints one table of the falls from 95% to 50% of the peak. About 25 minutes on 2
# cores.
#
#   bash scripts/delay_study.sh [OUT]   (OUT: default out/delay_study)
#
# A second run with the same OUT skips the runs whose output is there.
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-out/delay_study}
jobs=${JOBS:-2}
build=${BUILD:-build}

[ -f "$build/CMakeCache.txt" ] || cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release
cmake --build "$build" --target benchmark.fall_study -j"$jobs"
mkdir -p "$out"

# One line per run: hold, control or ae; the delay (s); the AE ramp's rate (J/m/s) and the servo's
# response time (s), - for the others.
runs="hold 2e-5 - -
hold 1e-4 - -
control 2e-5 - -
control 1e-4 - -
ae 2e-5 20000 5e-4
ae 1e-4 20000 5e-4
ae 1e-4 80000 5e-4
ae 1e-4 80000 5e-5
ae 1e-4 80000 2e-5"
echo "$runs" | while read -r run delay rate tau; do
  f="$out/$run-$delay"
  [ "$run" = ae ] && [ "$rate" != 20000 ] && f="$f-rate-$rate"
  [ "$run" = ae ] && [ "$tau" != 5e-4 ] && f="$f-tau-$tau"
  [ -s "$f.txt" ] && continue
  case $run in
    hold) flags="--end_fraction 0.45 --max_hold_steps 60000" ;;
    control) flags="--mode control --loading_record_every 50 --intervals $f-intervals.csv" ;;
    ae) flags="--mode switch --switch_to ae --loading_ae_rate $rate --loading_servo_time $tau --end_fraction 0.45 --max_hold_steps 100000 --intervals $f-intervals.csv" ;;
  esac
  echo "$build/benchmarks/fall_study --particles 9457 --seed 1 --bond_breakage_delay $delay $flags --curve $f.csv > $f.tmp && mv $f.tmp $f.txt"
done | xargs -P "$jobs" -I{} sh -c '{}'

python3 - "$out" "$runs" <<'EOF'
import csv, math, os, sys
out, runs = sys.argv[1], sys.argv[2]
transit = 0.143 / math.sqrt(146e9 / 2742)  # the paper's height over the P-wave speed

print("| delay (us) | run | AE ramp (kJ/m/s) | tau (us) | peak (MPa) | fall 95-50% (steps) | (transits) | cracks in it | points "
      "| intervals, out of tolerance | max drop / rise (% peak) | retreat (%) | unloading | verdict |")
print("|" + "---|" * 14)
for line in runs.splitlines():
    run, delay, rate, tau = line.split()
    stem = os.path.join(out, f"{run}-{delay}")
    if run == "ae" and rate != "20000":
        stem += f"-rate-{rate}"
    if run == "ae" and tau != "5e-4":
        stem += f"-tau-{tau}"
    if not os.path.exists(stem + ".txt"):
        continue
    kv = dict(p.split("=", 1) for p in open(stem + ".txt").read().split() if "=" in p)
    c = list(csv.DictReader(open(stem + ".csv")))
    step = [int(r["step"]) for r in c]
    t = [float(r["time_s"]) for r in c]
    s = [float(r["axial_stress_MPa"]) for r in c]
    n = [int(r["cracks"]) for r in c]
    e = [float(r["axial_strain"]) for r in c]
    peak = max(s)
    ip = s.index(peak)
    first = next((k for k in range(ip, len(c)) if s[k] < 0.95 * peak), None)
    b = next((k for k in range(first, len(c)) if s[k] < 0.5 * peak), None) if first else None
    # the axial strain's retreat below its value at the peak, as measure::describe_fall reads it
    low = [e[k] for k in range(first or len(c), len(c)) if s[k] < 0.95 * peak]
    retreat = 100 * (e[ip] - min(low + [e[ip]])) / e[ip]
    # measure::describe_fall's unloading: the retreat over the fall times the secant modulus
    # from 20% to 50% of the peak, over the stress's fall
    unloading = "-"
    if b is not None:
        i20 = next(k for k in range(ip) if s[k] >= 0.2 * peak)
        i50 = next(k for k in range(i20, ip) if s[k] >= 0.5 * peak)
        modulus = (s[i50] - s[i20]) / (e[i50] - e[i20])
        u = first - 1
        unloading = f"{modulus * (e[u] - min(e[u:b + 1])) / (s[u] - s[b]):.2f}"
    if b is None:
        fall = transits = cracks = "not reached"
    else:
        a = max(k for k in range(ip, b) if s[k] >= 0.95 * peak)
        fall, transits, cracks = step[b] - step[a], f"{(t[b] - t[a]) / transit:.1f}", n[b] - n[a]
    if run == "hold":
        intervals, verdict = "-", "held still"
    else:
        intervals = f"{kv['fall_intervals']}, {kv['fall_intervals_out_of_tolerance']}"
        verdict = kv["behaviour"]
    ramp = f"{float(rate) / 1e3:g}" if rate != "-" else "-"
    servo = f"{float(tau) * 1e6:g}" if tau != "-" else "-"
    print(f"| {float(delay) * 1e6:g} | {run} | {ramp} | {servo} | {peak:.1f} | {fall} | {transits} | {cracks} "
          f"| {kv['fall_points']} | {intervals} "
          f"| {float(kv['fall_max_drop_pct']):.1f} / {float(kv['fall_max_rise_pct']):.1f} "
          f"| {retreat:.0f} | {unloading} | {verdict} |")
EOF
