#!/usr/bin/env bash
# The Brazilian test between flat platens and between curved jaws (paper_brazilian
# --jaw_radius_ratio), at the paper's size (9,401 disks asked) on Table 2's and Table 4's own
# parameters (nu_p 0.2, the paper's bond criteria), packing seeds 1-5:
# docs/laboratory-tension-brazilian.md, "Curved jaws". Prints two tables: the strengths and
# their shares of sigma_c over the seeds, and the cracks before the peak on seed 1 (tensile /
# shear, and of the shear those in compression and within 0.1 D of a platen). About 11 minutes on
# 2 cores.
#
#   bash scripts/jaw_study.sh [OUT]   (OUT: default out/jaw_study)
#
# A second run with the same OUT skips the runs whose output is there.
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-out/jaw_study}
jobs=${JOBS:-2}
build=${BUILD:-build}

[ -f "$build/CMakeCache.txt" ] || cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release
cmake --build "$build" --target paper_brazilian -j"$jobs"
mkdir -p "$out"

# One line per case: name, tau_c / sigma_c, E_p (GPa), sigma_c (MPa), tau_c (MPa), the paper's
# Brazilian strength (MPa; Table 3 for Case 1, Table 4 for the others).
cases="1 4.08 146 60 245 15.51
2 10 170 32 320 8.59
3 5 150 51 255 13.69
4 2 140 99.25 198.5 26.56
5 1 142 162.5 162.5 43.5"
seeds="1 2 3 4 5"
jaws="0 1.5"
# Further jaw radii, on Case 5 and seed 1 only.
extra="1.2 3"

{
  echo "$cases" | while read -r c ratio E sc tc paper; do
    for s in $seeds; do
      for j in $jaws; do echo "$c $E $sc $tc $s $j"; done
    done
    if [ "$c" = 5 ]; then for j in $extra; do echo "$c $E $sc $tc 1 $j"; done; fi
  done
} | while read -r c E sc tc s j; do
  d="$out/case-$c-seed-$s-jaw-$j"
  [ -s "$d/summary.json" ] && continue
  echo "$build/examples/paper_brazilian --particles 9401 --seed $s --particle_poissons_ratio 0.2 --particle_youngs_modulus_GPa $E --bond_tensile_strength_MPa $sc --bond_shear_strength_MPa $tc --jaw_radius_ratio $j --out $d > $d.log 2>&1"
done | xargs -P "$jobs" -I{} sh -c '{}'

python3 - "$out" "$cases" "$seeds" "$jaws" "$extra" <<'EOF'
import csv, json, os, statistics, sys
out, cases, seeds, jaws, extra = sys.argv[1:6]
seeds, jaws, extra = seeds.split(), jaws.split(), extra.split()

def run(c, s, j):
    d = os.path.join(out, f"case-{c}-seed-{s}-jaw-{j}")
    with open(os.path.join(d, "summary.json")) as f:
        summary = json.load(f)
    return d, summary

def name(j):
    return "flat" if float(j) == 0 else f"jaws {j}"

rows = [line.split() for line in cases.splitlines()]
print("| case | tau_c / sigma_c | platens | paper (MPa) | seeds 1-5 (MPa) | mean (MPa) | seed sd | over sigma_c, paper / mean | mean against the paper |")
print("|" + "---|" * 9)
means = {}
for c, ratio, E, sc, tc, paper in rows:
    for j in jaws:
        v = [run(c, s, j)[1]["tensile_strength_MPa"] for s in seeds]
        m, sd = statistics.mean(v), statistics.stdev(v)
        means[(c, j)] = m
        print(f"| {c} | {ratio} | {name(j)} | {paper} | {', '.join(f'{x:.2f}' for x in v)} | {m:.2f} | "
              f"{sd:.2f} ({100 * sd / m:.1f}%) | {float(paper) / float(sc):.3f} / {m / float(sc):.3f} | "
              f"{100 * (m / float(paper) - 1):+.1f}% |")
for j in jaws:
    print(f"\nRise from ratio 10 (Case 2) to ratio 1 (Case 5), {name(j)}: x{means[('5', j)] / means[('2', j)]:.2f} (paper x{43.5 / 8.59:.2f})")

print()
print("| case | platens | strength (MPa), seed 1 | over sigma_c | cracks before the peak: tensile / shear | of the shear: in compression / near a platen |")
print("|" + "---|" * 6)
for c, ratio, E, sc, tc, paper in rows:
    for j in sorted(jaws + (extra if c == "5" else []), key=float):
        d, summary = run(c, "1", j)
        D, peak = summary["diameter_m"], summary["peak_step"]
        tens = shear = pressed = rim = 0
        with open(os.path.join(d, "cracks.csv")) as f:
            for k in csv.DictReader(f):
                if int(k["step"]) > peak:
                    continue
                if k["mode"] == "tensile":
                    tens += 1
                    continue
                shear += 1
                pressed += float(k["sigma_MPa"]) >= 0
                y = float(k["y_m"])
                rim += y < 0.1 * D or y > 0.9 * D
        st = summary["tensile_strength_MPa"]
        print(f"| {c} | {name(j)} | {st:.2f} | {st / float(sc):.3f} | {tens} / {shear} | {pressed} / {rim} |")
EOF
