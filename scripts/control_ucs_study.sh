#!/usr/bin/env bash
# The calibrated model's UCS under axial and under radial control (paper_ucs at the paper's
# size, 9,457 disks asked): docs/accuracy-cost.md, "Radial against axial control: the
# calibrated model's UCS". Packing seeds 1-5 under axial control at 0.1 and 0.05 m/s and the
# paper's rollback at 0.1 and 0.05 /s (2500-step intervals); on seed 1 the rollback's interval
# (10,000, 20,000 steps) and a slower rate (0.025 /s), and both controls with E_p 0.1 GPa either
# side. Each run stops once the stress is below 90% of its peak. Prints one table of the runs and
# one of the paired differences. About 30 minutes on 2 cores.
#
#   bash scripts/control_ucs_study.sh [OUT]   (OUT: default out/control_ucs)
#
# A second run with the same OUT skips the runs whose output is there.
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-out/control_ucs}
jobs=${JOBS:-2}
build=${BUILD:-build}

[ -f "$build/CMakeCache.txt" ] || cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release
cmake --build "$build" --target paper_ucs -j"$jobs"
mkdir -p "$out"

# The calibrated Case 1 parameters of docs/reproduction.md (Table 3), as printed there.
model="--particles 9457 --particle_poissons_ratio -0.333 --bond_tensile_strength_MPa 30.4 --bond_shear_strength_MPa 157.6"
axial="--control axial --platen_velocity"
radial="--control radial --radial_strain_rate"

# One line per run: name, E_p (GPa), seed, control flags.
runs=$(
  for s in 1 2 3 4 5; do
    echo "axial-0.1-seed-$s 81.1 $s $axial 0.1"
    echo "axial-0.05-seed-$s 81.1 $s $axial 0.05"
    echo "radial-0.1-seed-$s 81.1 $s $radial 0.1 --interval 2500"
    echo "radial-0.05-seed-$s 81.1 $s $radial 0.05 --interval 2500"
  done
  echo "radial-0.1-interval-10000-seed-1 81.1 1 $radial 0.1 --interval 10000"
  echo "radial-0.1-interval-20000-seed-1 81.1 1 $radial 0.1 --interval 20000"
  echo "radial-0.025-seed-1 81.1 1 $radial 0.025 --interval 2500"
  echo "radial-0.025-interval-20000-seed-1 81.1 1 $radial 0.025 --interval 20000"
  for E in 81.0 81.2; do
    echo "axial-0.1-Ep-$E-seed-1 $E 1 $axial 0.1"
    echo "radial-0.1-Ep-$E-seed-1 $E 1 $radial 0.1 --interval 2500"
  done
)
echo "$runs" | while read -r name E s flags; do
  d="$out/$name"
  [ -s "$d/summary.json" ] && continue
  echo "$build/examples/paper_ucs $model --particle_youngs_modulus_GPa $E --seed $s $flags --snapshots 0 --stop_fraction 0.9 --out $d > $d.log 2>&1"
done | xargs -P "$jobs" -I{} sh -c '{}'

python3 - "$out" "$runs" <<'EOF'
import json, os, statistics, sys
out, runs = sys.argv[1], sys.argv[2]
res = {}
print("| run | E_p (GPa) | seed | UCS (MPa) | E (GPa) | nu | steps | rollback reruns |")
print("|" + "---|" * 8)
for line in runs.splitlines():
    name, E, s = line.split()[:3]
    with open(os.path.join(out, name, "summary.json")) as f:
        j = json.load(f)
    res[name] = j
    label = name.rsplit("-seed-", 1)[0].replace("-Ep-" + E, "")
    print(f"| {label} | {E} | {s} | {j['ucs_MPa']:.2f} | {j['youngs_modulus_GPa']:.2f} | "
          f"{j['poissons_ratio']:.3f} | {j['steps']} | {j['rerun_intervals']} |")

def diff(a, b, seeds="12345"):
    d = [100 * (res[f"{a}-seed-{s}"]["ucs_MPa"] / res[f"{b}-seed-{s}"]["ucs_MPa"] - 1) for s in seeds]
    return d

print()
print("| UCS of | against | seeds 1-5 (%) | mean (%) | seed sd (%) |")
print("|" + "---|" * 5)
for a, b in [("radial-0.1", "axial-0.1"), ("radial-0.05", "axial-0.05"), ("radial-0.05", "radial-0.1"),
             ("axial-0.05", "axial-0.1"), ("radial-0.1", "axial-0.05")]:
    d = diff(a, b)
    print(f"| {a} | {b} | {', '.join(f'{x:+.1f}' for x in d)} | {statistics.mean(d):+.1f} | {statistics.stdev(d):.1f} |")
EOF
