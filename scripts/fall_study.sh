#!/usr/bin/env bash
# The post-peak fall study of docs/accuracy-cost.md ("Following the post-peak fall"): what the
# damping ratio, the loading rate, the rollback's interval, speed limits and tolerance do to the
# fall from 95% to 50% of the peak under the radial strain control (paper_ucs runs through the
# sweep program, benchmarks/data/fall_study/radial.json), and how fast the specimen collapses by
# itself with the platen held still after the peak (benchmarks/fall_study.cpp), against the
# damping ratio and with Cundall's local damping in place of the dashpots; the rollback's trials
# in the interval at the peak; the held platen and the rollback with the bonds' strengths
# scattered (Weibull moduli 2-10, at 2,001 disks and at the paper's size); bonds that soften
# instead of snapping (softening ratios 0.3-3); the rollback on the edge gauges' rows instead of
# the mid-height gauge (at 2,001 disks and at the paper's size); the rollback judged at every
# check and going back a fixed span (control::sliding_rollback, at 2,001 disks and at the paper's
# size). Prints the tables. About 80 minutes on 2 cores.
#
#   bash scripts/fall_study.sh [OUT]   (OUT: default out/fall_study)
#
# A second run with the same OUT skips the sweep's finished runs and the held-platen runs whose
# output is there.
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-out/fall_study}
jobs=${JOBS:-2}
build=${BUILD:-build}

[ -f "$build/CMakeCache.txt" ] || cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release
cmake --build "$build" --target paper_ucs sweep benchmark.fall_study -j"$jobs"

mkdir -p "$out/hold" "$out/trials" "$out/scatter" "$out/softening" "$out/rows" "$out/sliding"
# Exit status 3: some runs failed (a rollback that gives up is one of the results); go on.
rc=0
"$build/examples/sweep" --file benchmarks/data/fall_study/radial.json --jobs "$jobs" \
  --out "$out/radial" --retry_failed 0 || rc=$?
[ "$rc" -eq 0 ] || [ "$rc" -eq 3 ] || exit "$rc"

# One line per run of fall_study: its output under OUT (no extension), the extension of its
# stdout there, its flags ({f}: that output's path). A run whose output is there is skipped.
#  - the platen held still after the peak, against the damping ratio and with Cundall's local
#    damping instead of the dashpots;
#  - the rollback with its platen speed limit lowered, with the dashpots and with local damping:
#    the fall's intervals accepted out of tolerance, which paper_ucs does not report;
#  - every trial of the rollback at its defaults;
#  - the bonds' strengths scattered (--bond_strength_weibull): the platen held, and the rollback
#    at its defaults on 2,001 disks and at the paper's size;
#  - softening bonds (--bond_softening): the platen held, and the rollback at its defaults and
#    with a lower speed limit;
#  - the rollback on the mean and on the largest widening of 9 rows of edge gauges (--feedback);
#  - the rollback judged every 50 steps, going back 1,000-4,000 steps (--sliding_lookback), with
#    its trials and curves.
runs=$(
  for s in 1 2; do
    for d in 0.25 0.5 1 2 4; do
      echo "hold/seed-${s}_damping-$d txt --seed $s --damping_ratio $d --curve {f}.csv"
    done
    for a in 0.3 0.7 0.9; do
      echo "hold/seed-${s}_local-$a txt --seed $s --damping local --local_damping_alpha $a --curve {f}.csv"
    done
    for v in 1 0.5 0.3; do
      echo "hold/control_seed-${s}_max_velocity-$v out --mode control --seed $s --loading_max_velocity $v --loading_record_every 50"
    done
    for v in 10 0.3; do
      echo "hold/control_seed-${s}_local-0.7_max_velocity-$v out --mode control --seed $s --damping local --loading_max_velocity $v --loading_record_every 50"
    done
    echo "trials/seed-$s out --mode control --seed $s --loading_record_every 50 --trials {f}.csv"
    for m in 2 3 5 10; do
      echo "scatter/hold_seed-${s}_weibull-$m txt --seed $s --bond_strength_weibull $m"
      echo "scatter/control_seed-${s}_weibull-$m out --mode control --seed $s --bond_strength_weibull $m --loading_record_every 50"
    done
    for m in 3 5; do
      echo "scatter/control-9457_seed-${s}_weibull-$m out --mode control --particles 9457 --seed $s --bond_strength_weibull $m --loading_record_every 50"
    done
    for r in 1 3; do
      echo "softening/hold_seed-${s}_r-$r txt --seed $s --bond_softening $r"
    done
    for r in 0.3 1 2 3; do
      echo "softening/control_seed-${s}_r-${r}_v-10 out --mode control --seed $s --bond_softening $r --loading_record_every 50"
    done
    echo "softening/control_seed-${s}_r-1_v-0.3 out --mode control --seed $s --bond_softening 1 --loading_max_velocity 0.3 --loading_record_every 50"
    for f in rows_mean rows_largest; do
      echo "rows/control_seed-${s}_$f out --mode control --seed $s --feedback $f --loading_record_every 50"
    done
  done
  for f in rows_mean rows_largest; do
    echo "rows/control-9457_seed-1_$f out --mode control --particles 9457 --seed 1 --feedback $f --loading_record_every 50"
  done
  # The rollback judged at every check (seed, disks asked, lookback, first lookback, tolerance).
  for j in "1 2000 1000 1000 0.05" "1 2000 2000 2000 0.05" "1 2000 4000 4000 0.05" \
    "1 2000 2000 200 0.05" "2 2000 1000 1000 0.05" "2 2000 2000 2000 0.05" \
    "2 2000 4000 4000 0.05" "2 2000 2000 200 0.05" "1 9457 4000 4000 0.05" \
    "2 9457 4000 4000 0.05" "1 2000 4000 4000 0.1" "2 2000 4000 4000 0.1" "1 2000 2000 2000 0.2" \
    "2 2000 2000 2000 0.2" "1 2000 4000 4000 0.2" "2 2000 4000 4000 0.2"; do
    set -- $j
    echo "sliding/seed-$1_disks-$2_lookback-$3_first-$4_tol-$5 out --mode control --particles $2 --seed $1 --sliding_lookback $3 --sliding_first_lookback $4 --loading_tolerance $5 --loading_record_every 50 --trials {f}-trials.csv --curve {f}-curve.csv"
  done
  # The scattered specimen under the rollback with a lower speed limit and longer intervals
  # (seed, m, interval (0: the default rule), speed limit).
  for j in "1 5 0 1" "1 5 0 0.3" "1 3 0 0.3" "1 2 0 0.3" "2 3 0 0.3" "1 5 5000 10" "1 5 5000 0.3" \
    "1 5 20000 10" "1 5 20000 0.3"; do
    set -- $j
    echo "scatter/limits_seed-$1_weibull-$2_interval-$3_v-$4 out --mode control --seed $1 --bond_strength_weibull $2 --loading_interval $3 --loading_max_velocity $4 --loading_record_every 50"
  done
)
echo "$runs" | while read -r stem ext flags; do
  f="$out/$stem"
  [ -s "$f.$ext" ] && continue
  echo "$build/benchmarks/fall_study ${flags//\{f\}/$f} > $f.tmp && mv $f.tmp $f.$ext"
done | xargs -P "$jobs" -I{} sh -c '{}'

python3 - "$out" <<'EOF'
import csv, json, os, sys
out = sys.argv[1]

def fall_of(curve):
    """Steps and time from the last point above 95% of the peak to the first below 50%."""
    s = [float(r["axial_stress_MPa"]) for r in curve]
    step = [int(r["step"]) for r in curve]
    t = [float(r["time_s"]) for r in curve]
    ip = max(range(len(s)), key=lambda i: s[i])
    peak = s[ip]
    first = next((i for i in range(ip + 1, len(s)) if s[i] < 0.95 * peak), None)
    if first is None:
        return None
    end = next((i for i in range(first, len(s)) if s[i] < 0.5 * peak), None)
    if end is None:
        return None
    # The last collapse: from the last point above 75% of the peak before the end.
    last75 = max(i for i in range(first - 1, end) if s[i] >= 0.75 * peak)
    return step[end] - step[first - 1], (t[end] - t[first - 1]) * 1e6, step[end] - step[last75]

rows = list(csv.DictReader(open(os.path.join(out, "radial", "summary.csv"))))
defaults = {"damping_ratio": "1", "radial_strain_rate": "0.1", "interval": "0 (1000)",
            "max_velocity": "10", "max_advance_velocity": "0 (0.24)", "tolerance": "0.05"}
keys = list(defaults) + ["record_every"]

def setting(r):
    changed = [f"{k} {r[k]}" for k in keys if r.get(k)]
    return ", ".join(changed) if changed else "defaults"

table = []
for r in rows:
    name = r["name"]
    where = "runs" if r["status"] == "ok" else "failed"
    path = os.path.join(out, "radial", where, name)
    if not os.path.exists(os.path.join(path, "summary.json")):
        table.append((r, name, None))
        continue
    # A run whose control gave up still writes its curve and summary (into failed/).
    r = dict(r, **{k: v for k, v in json.load(open(os.path.join(path, "summary.json"))).items()
                   if not isinstance(v, dict)})
    curve = list(csv.DictReader(open(os.path.join(path, "curve.csv"))))
    table.append((r, name, fall_of(curve)))

def g(r, k, fmt="{}"):
    v = r.get(k, "")
    try:
        return fmt.format(float(v))
    except ValueError:
        return v

print("\n## Radial strain control (rollback), 2,001 disks: the fall from 95% to 50% of the peak\n")
print("| seed | setting | UCS (MPa) | dt (ns) | interval (steps) | fall (steps) | fall (us) "
      "| last 75-50% (steps) | points | intervals | max drop (% peak) | max rise (% peak) | verdict "
      "| steps |")
print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
for r, name, f in table:
    if "ucs_MPa" not in r:
        print(f"| {r.get('seed','')} | {setting(r)} | failed: {r.get('message','')} |")
        continue
    verdict = r["behaviour"]
    if r.get("stop_reason") == "control_failure":
        verdict = f"control failure at step {r['steps']} (peak at {r['peak_step']})"
    fs, ft, f75 = f if f else ("-", "-", "-")
    ft = ft if isinstance(ft, str) else f"{ft:.0f}"
    print(f"| {r.get('seed','')} | {setting(r)} | {g(r,'ucs_MPa','{:.1f}')} "
          f"| {float(r['time_step_s'])*1e9:.1f} "
          f"| {r['interval_steps']} | {fs} | {ft} | {f75} | {r['fall_points']} "
          f"| {r['fall_control_intervals']} "
          f"| {100*float(r['fall_max_drop']):.1f} | {100*float(r['fall_max_rise']):.1f} "
          f"| {verdict} | {r['steps']} |")

print("\n## Platen held still after the peak (axial control at 0.05 m/s to the first point "
      "below 97.5% of the peak after it, then zero platen speed), recorded every 50 steps\n")
print("| seed | damping ratio (or local damping) | disks | dt (ns) | peak (MPa) | held at (% peak) "
      "| steps from the last point above 95% to 90% | 75% | 60% | 50% | 50% (us) "
      "| points 95-50% | max drop (% peak) | max rise (% peak) | end (% peak, steps held) |")
print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
holds = []
for fn in sorted(os.listdir(os.path.join(out, "hold"))):
    if not fn.endswith(".txt"):
        continue
    kv = dict(p.split("=", 1) for p in open(os.path.join(out, "hold", fn)).read().split())
    holds.append(kv)
for kv in holds:
    if kv.get("damping", "viscous") == "local":
        kv["label"] = f"local, alpha {kv['local_damping_alpha']}"
    else:
        kv["label"] = kv["damping_ratio"]
holds.sort(key=lambda kv: (int(kv["seed"]), kv.get("damping", "viscous") == "local",
                           float(kv["local_damping_alpha"] if kv.get("damping") == "local"
                                 else kv["damping_ratio"])))
def reached(v):
    return "not reached" if v == "-1" else v
for kv in holds:
    dt = float(kv["dt_s"])
    t50 = "-" if kv["to_50_steps"] == "-1" else f"{int(kv['to_50_steps']) * dt * 1e6:.0f}"
    print(f"| {kv['seed']} | {kv['label']} | {kv['particles']} | {dt*1e9:.1f} "
          f"| {float(kv['peak_MPa']):.1f} | {kv['hold_stress_pct']} "
          f"| {reached(kv['to_90_steps'])} | {reached(kv['to_75_steps'])} "
          f"| {reached(kv['to_60_steps'])} | {reached(kv['to_50_steps'])} | {t50} "
          f"| {kv['fall_points']} | {kv['fall_max_drop_pct']} | {kv['fall_max_rise_pct']} "
          f"| {kv['end_stress_pct']}, {kv['hold_steps_run']} |")
print(f"\nFour P-wave transits of the specimen height: {float(holds[0]['four_transits_us']):.1f} us")

print("\n## Radial control with the platen speed limit lowered, recorded every 50 steps: the "
      "fall's accepted intervals and those accepted out of tolerance\n")
print("| seed | damping | max_velocity (m/s) | UCS (MPa) | points | intervals | out of tolerance "
      "| max drop (% peak) | max rise (% peak) | verdict |")
print("|---|---|---|---|---|---|---|---|---|---|")
ctl = []
for fn in sorted(os.listdir(os.path.join(out, "hold"))):
    if fn.endswith(".out"):
        kv = dict(p.split("=", 1) for p in open(os.path.join(out, "hold", fn)).read().split())
        kv["v"] = fn.split("max_velocity-")[1][:-4]
        kv["d"] = "local, alpha 0.7" if "_local-" in fn else "ratio 1"
        ctl.append(kv)
ctl.sort(key=lambda kv: (kv["d"], -float(kv["v"]), int(kv["seed"])))
for kv in ctl:
    print(f"| {kv['seed']} | {kv['d']} | {kv['v']} | {float(kv['ucs_MPa']):.1f} | {kv['fall_points']} "
          f"| {kv['fall_intervals']} | {kv['fall_intervals_out_of_tolerance']} "
          f"| {kv['fall_max_drop_pct']} | {kv['fall_max_rise_pct']} | {kv['behaviour']} |")

print("\n## The rollback's trials (defaults, recorded every 50 steps) in the first interval above "
      "half the peak whose trials end more than 30% of the tolerance's scale off the target, and "
      "the next\n")
print("| seed | interval start (us) | trial | platen rate (m/s) | end error (x scale) "
      "| stress at its end (% peak) | cracks at its end |")
print("|---|---|---|---|---|---|---|")
for seed in (1, 2):
    path = os.path.join(out, "trials", f"seed-{seed}.csv")
    if not os.path.exists(path):
        continue
    rows = list(csv.DictReader(open(path)))
    run = dict(p.split("=", 1) for p in open(path[:-4] + ".out").read().split())
    peak = float(run["ucs_MPa"])
    starts = {}
    for r in rows:
        starts.setdefault(r["start_time_s"], []).append(r)
    keys = list(starts)
    # (past the start-up, where the target is still small: above half the peak)
    k = next(i for i, key in enumerate(keys)
             if float(starts[key][0]["axial_stress_MPa"]) > 0.5 * peak
             and any(abs(float(r["error_over_scale"])) > 0.3 for r in starts[key]))
    for key in keys[k:k + 2]:
        for r in starts[key]:
            print(f"| {seed} | {float(key) * 1e6:.1f} | {r['trial']} "
                  f"| {float(r['platen_velocity_m_s']):.3f} | {float(r['error_over_scale']):+.3f} "
                  f"| {100 * float(r['axial_stress_MPa']) / peak:.1f} | {r['cracks']} |")

print("\n## Bond strengths scattered (Weibull modulus m, mean 1): the platen held still after "
      "the peak, and the rollback at its defaults, recorded every 50 steps\n")
print("| seed | m | held: peak (MPa) | held: steps from above 95% to 75% | 50% "
      "| held: end (% peak, steps held) | rollback: disks | UCS (MPa) | points | intervals "
      "| out of tolerance | max drop (% peak) | max rise (% peak) | verdict |")
print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
sc = os.path.join(out, "scatter")
def kv_of(path):
    return dict(p.split("=", 1) for p in open(path).read().split()) if os.path.exists(path) else None
for size in ("", "-9457"):
    for seed in (1, 2):
        for m in (2, 3, 5, 10):
            c = kv_of(os.path.join(sc, f"control{size}_seed-{seed}_weibull-{m}.out"))
            if c is None:
                continue
            h = kv_of(os.path.join(sc, f"hold_seed-{seed}_weibull-{m}.txt")) if not size else None
            held = (f"{float(h['peak_MPa']):.1f} | {reached(h['to_75_steps'])} "
                    f"| {reached(h['to_50_steps'])} | {h['end_stress_pct']}, {h['hold_steps_run']}"
                    if h else "- | - | - | -")
            disks = "9457 asked" if size else "2001" if seed == 1 else "1988"
            print(f"| {seed} | {m} | {held} | {disks} | {float(c['ucs_MPa']):.1f} "
                  f"| {c['fall_points']} | {c['fall_intervals']} "
                  f"| {c['fall_intervals_out_of_tolerance']} | {c['fall_max_drop_pct']} "
                  f"| {c['fall_max_rise_pct']} | {c['behaviour']} |")

print("\n## Bond strengths scattered: the rollback with a lower speed limit and longer intervals "
      "(interval 0: the default rule, 1,000 steps here)\n")
print("| seed | m | interval (steps) | V (m/s) | UCS (MPa) | points | intervals | out of tolerance "
      "| max drop (% peak) | max rise (% peak) | verdict |")
print("|---|---|---|---|---|---|---|---|---|---|---|")
for fn in sorted(f for f in os.listdir(sc) if f.startswith("limits_") and f.endswith(".out")):
    c = kv_of(os.path.join(sc, fn))
    parts = dict(x.split("-", 1) for x in fn[len("limits_"):-len(".out")].split("_"))
    verdict = "control failure" if c["control_failure"] == "1" else c["behaviour"]
    print(f"| {c['seed']} | {parts['weibull']} | {parts['interval']} | {parts['v']} "
          f"| {float(c['ucs_MPa']):.1f} | {c['fall_points']} | {c['fall_intervals']} "
          f"| {c['fall_intervals_out_of_tolerance']} | {c['fall_max_drop_pct']} "
          f"| {c['fall_max_rise_pct']} | {verdict} |")
print("\n## Softening bonds (bond::linear_softening, ratio R: the load falls to zero over R times the "
      "deformation at the strength): the platen held still after the peak (R = 0: the paper's "
      "bonds, hold/seed-S_damping-1), and the rollback, recorded every 50 steps\n")
print("| seed | R | held: peak (MPa) | held: steps from above 95% to 75% | 50% "
      "| held: end (% peak, steps held) |")
print("|---|---|---|---|---|---|")
so = os.path.join(out, "softening")
for seed in (1, 2):
    for r in ("0", "1", "3"):
        path = (os.path.join(out, "hold", f"seed-{seed}_damping-1.txt") if r == "0"
                else os.path.join(so, f"hold_seed-{seed}_r-{r}.txt"))
        h = kv_of(path)
        if h is None:
            continue
        print(f"| {seed} | {r} | {float(h['peak_MPa']):.1f} | {reached(h['to_75_steps'])} "
              f"| {reached(h['to_50_steps'])} | {h['end_stress_pct']}, {h['hold_steps_run']} |")
print("\n| seed | R | V (m/s) | UCS (MPa) | points | intervals | out of tolerance "
      "| max drop (% peak) | max rise (% peak) | verdict |")
print("|---|---|---|---|---|---|---|---|---|---|")
for seed in (1, 2):
    for r, v in (("0.3", "10"), ("1", "10"), ("2", "10"), ("3", "10"), ("1", "0.3")):
        c = kv_of(os.path.join(so, f"control_seed-{seed}_r-{r}_v-{v}.out"))
        if c is None:
            continue
        verdict = "control failure" if c["control_failure"] == "1" else c["behaviour"]
        print(f"| {seed} | {r} | {v} | {float(c['ucs_MPa']):.1f} | {c['fall_points']} "
              f"| {c['fall_intervals']} | {c['fall_intervals_out_of_tolerance']} "
              f"| {c['fall_max_drop_pct']} | {c['fall_max_rise_pct']} | {verdict} |")

print("\n## The rollback on 9 rows of edge gauges (control::lateral_rows): their mean and their "
      "largest widening in place of the mid-height gauge, recorded every 50 steps\n")
print("| seed | disks | feedback | UCS (MPa) | points | intervals | out of tolerance "
      "| max drop (% peak) | max rise (% peak) | verdict |")
print("|---|---|---|---|---|---|---|---|---|---|")
ro = os.path.join(out, "rows")
for size, seeds in (("", (1, 2)), ("-9457", (1,))):
    for seed in seeds:
        for f in ("rows_mean", "rows_largest"):
            c = kv_of(os.path.join(ro, f"control{size}_seed-{seed}_{f}.out"))
            if c is None:
                continue
            disks = "9457 asked" if size else "2001" if seed == 1 else "1988"
            verdict = "control failure" if c["control_failure"] == "1" else c["behaviour"]
            print(f"| {seed} | {disks} | {f} | {float(c['ucs_MPa']):.1f} | {c['fall_points']} "
                  f"| {c['fall_intervals']} | {c['fall_intervals_out_of_tolerance']} "
                  f"| {c['fall_max_drop_pct']} | {c['fall_max_rise_pct']} | {verdict} |")

print("\n## The rollback judged every 50 steps, going back a fixed span (control::sliding_rollback), "
      "recorded every 50 steps\n")
print("| seed | disks | lookback (steps) | first lookback | tolerance | UCS (MPa) | points "
      "| intervals | out of tolerance | max drop (% peak) | max rise (% peak) | retreat "
      "| rejected trials | their steps | verdict |")
print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
sl = os.path.join(out, "sliding")
jobs = [(1, 2000, 1000, 1000, "0.05"), (1, 2000, 2000, 2000, "0.05"), (1, 2000, 4000, 4000, "0.05"),
        (1, 2000, 2000, 200, "0.05"), (2, 2000, 1000, 1000, "0.05"), (2, 2000, 2000, 2000, "0.05"),
        (2, 2000, 4000, 4000, "0.05"), (2, 2000, 2000, 200, "0.05"), (1, 9457, 4000, 4000, "0.05"),
        (2, 9457, 4000, 4000, "0.05"), (1, 2000, 4000, 4000, "0.1"), (2, 2000, 4000, 4000, "0.1"),
        (1, 2000, 2000, 2000, "0.2"), (2, 2000, 2000, 2000, "0.2"), (1, 2000, 4000, 4000, "0.2"),
        (2, 2000, 4000, 4000, "0.2")]
def stem_of(seed, disks, lb, first, tol):
    return os.path.join(sl, f"seed-{seed}_disks-{disks}_lookback-{lb}_first-{first}_tol-{tol}")
def disks_of(seed, disks):
    return ("2001" if seed == 1 else "1988") if disks == 2000 else "9457 asked"
for j in jobs:
    c = kv_of(stem_of(*j) + ".out")
    if c is None:
        continue
    seed, disks, lb, first, tol = j
    verdict = "control failure" if c["control_failure"] == "1" else c["behaviour"]
    print(f"| {seed} | {disks_of(seed, disks)} | {lb} | {first} | {tol} | {float(c['ucs_MPa']):.1f} "
          f"| {c['fall_points']} | {c['fall_intervals']} | {c['fall_intervals_out_of_tolerance']} "
          f"| {c['fall_max_drop_pct']} | {c['fall_max_rise_pct']} | {c['fall_retreat']} "
          f"| {c['reruns']} | {c['rerun_steps']} | {verdict} |")

# The last search that starts before the peak: the fastest rate whose trial ended behind the
# target, the slowest whose trial ended ahead, their errors (over the tolerance's scale) and
# cracks at the trial's end.
print("\n| seed | disks | lookback | tolerance | search from (us before the peak) "
      "| behind: rate (m/s), error, cracks | ahead: rate (m/s), error, cracks | rate gap (m/s) "
      "| cracks at the peak |")
print("|---|---|---|---|---|---|---|---|---|")
for j in jobs:
    seed, disks, lb, first, tol = j
    stem = stem_of(*j)
    if first != lb or not os.path.exists(stem + "-trials.csv") or not os.path.exists(stem + "-curve.csv"):
        continue
    curve = list(csv.DictReader(open(stem + "-curve.csv")))
    ip = max(range(len(curve)), key=lambda i: float(curve[i]["axial_stress_MPa"]))
    tp = float(curve[ip]["time_s"])
    trials = list(csv.DictReader(open(stem + "-trials.csv")))
    starts = sorted({float(r["start_time_s"]) for r in trials if float(r["start_time_s"]) <= tp})
    if not starts:
        continue
    rows = [r for r in trials if float(r["start_time_s"]) == starts[-1]]
    behind = [r for r in rows if float(r["error_over_scale"]) < 0]
    ahead = [r for r in rows if float(r["error_over_scale"]) > 0]
    if not behind or not ahead:
        continue
    b = max(behind, key=lambda r: float(r["platen_velocity_m_s"]))
    a = min(ahead, key=lambda r: float(r["platen_velocity_m_s"]))
    vb, va = float(b["platen_velocity_m_s"]), float(a["platen_velocity_m_s"])
    print(f"| {seed} | {disks_of(seed, disks)} | {lb} | {tol} | {(tp - starts[-1]) * 1e6:.0f} "
          f"| {vb:.4f}, {float(b['error_over_scale']):+.3f}, {b['cracks']} "
          f"| {va:.4f}, {float(a['error_over_scale']):+.3f}, {a['cracks']} "
          f"| {va - vb:.2g} | {curve[ip]['cracks']} |")
EOF
