#!/usr/bin/env bash
# Shear localisation of the post-peak cracks under axial and under radial control (paper_ucs at
# the paper's size, 9,457 disks asked, the calibrated Case 1 parameters of docs/reproduction.md,
# packing seeds 1-5, each run to half the peak after it): docs/accuracy-cost.md, "Radial against
# axial control: shear localisation after the peak". Prints one table of the runs (summary.json's
# post_peak_band: the share of the post-peak crack energy in the best band a fifth of the width
# wide) and the paired differences. About 7 minutes on 2 cores.
#
#   bash scripts/band_study.sh [OUT]   (OUT: default out/band_study)
#
# A second run with the same OUT skips the runs whose output is there.
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-out/band_study}
jobs=${JOBS:-2}
build=${BUILD:-build}

[ -f "$build/CMakeCache.txt" ] || cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release
cmake --build "$build" --target paper_ucs -j"$jobs"
mkdir -p "$out"

model="--particles 9457 --particle_youngs_modulus_GPa 81.1 --particle_poissons_ratio -0.333 --bond_tensile_strength_MPa 30.4 --bond_shear_strength_MPa 157.6"
runs=$(for s in 1 2 3 4 5; do
  echo "axial-seed-$s $s --control axial --platen_velocity 0.1"
  echo "radial-seed-$s $s --control radial --radial_strain_rate 0.1 --interval 2500"
done)
echo "$runs" | while read -r name s flags; do
  d="$out/$name"
  [ -s "$d/summary.json" ] && continue
  echo "$build/examples/paper_ucs $model --seed $s $flags --snapshots 0 --out $d > $d.log 2>&1"
done | xargs -P "$jobs" -I{} sh -c '{}'

python3 - "$out" <<'EOF'
import json, os, statistics, sys
out = sys.argv[1]
def get(name):
    with open(os.path.join(out, name, "summary.json")) as f:
        return json.load(f)
print("| seed | control | UCS (MPa) | behaviour | post-peak cracks | post-peak crack energy (J/m) | best band | two bands | even spread | angle (deg) |")
print("|" + "---|" * 10)
share = {"axial": [], "radial": []}
for s in range(1, 6):
    for c in ("axial", "radial"):
        j = get(f"{c}-seed-{s}")
        b = j["post_peak_band"]
        share[c].append(b["fraction"])
        print(f"| {s} | {c} | {j['ucs_MPa']:.2f} | {j['behaviour']} | {b['cracks']} | {b['energy_J']:.1f} | "
              f"{b['fraction']:.2f} | {b['two_bands_fraction']:.2f} | {b['uniform_fraction']:.2f} | {b['angle_deg']:.0f} |")
d = [r - a for r, a in zip(share["radial"], share["axial"])]
print(f"\nBest-band share, mean over seeds 1-5: axial {statistics.mean(share['axial']):.2f} "
      f"(sd {statistics.stdev(share['axial']):.2f}), radial {statistics.mean(share['radial']):.2f} "
      f"(sd {statistics.stdev(share['radial']):.2f}); radial - axial {statistics.mean(d):+.2f} (sd {statistics.stdev(d):.2f})")
EOF
