#!/usr/bin/env bash
# Puts the accuracy-cost study's results (the CSVs that benchmarks/accuracy_cost writes) into
# docs/accuracy-cost.md: each table between its markers `<!-- table:NAME -->` and
# `<!-- /table -->` is replaced by the one made from OUT/NAME.csv, and the plots OUT/accuracy-*.svg
# are copied to docs/img/. Run it after scripts/accuracy_cost.sh; it can be rerun at any time.
#   bash scripts/accuracy_tables.sh [OUT=out/accuracy_cost] [DOC=docs/accuracy-cost.md]
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
out=${1:-out/accuracy_cost}
doc=${2:-docs/accuracy-cost.md}
[ -d "$out" ] || {
  echo "accuracy_tables: no directory $out (run scripts/accuracy_cost.sh first)" >&2
  exit 1
}

# table NAME: the markdown table of OUT/NAME.csv on stdout (nothing when the CSV is missing).
table() {
  local csv="$out/$1.csv"
  [ -f "$csv" ] || return 0
  awk -F, -v kind="$1" '
    function v(name) { return (name in col) ? $col[name] : "" }
    function num(x, f) {
      if (x == "" || x == "nan" || x == "-nan") return "-"
      return sprintf(f, x)
    }
    function pct(x) {
      if (x == "" || x == "nan" || x == "-nan") return "-"
      return sprintf("%+.2f", x)
    }
    NR == 1 { for (i = 1; i <= NF; ++i) col[$i] = i; head(); next }
    { row() }
    function head() {
      if (kind == "particles") {
        print "| disks (mean) | seeds | CPU s per run | UCS, MPa (sd) | E, GPa (sd) | nu (sd) | UCS vs ref, % | E vs ref, % | nu vs ref, % |"
        print "|---|---|---|---|---|---|---|---|---|"
      } else if (kind == "integrator") {
        print "| stepper | dt / bound | steps | CPU s | stable | final stress, MPa | E, GPa | nu | stress err, % | E err, % | nu err, % | RMS curve err, % |"
        print "|---|---|---|---|---|---|---|---|---|---|---|---|"
      } else if (kind == "integrator_free") {
        print "| stepper | dt / bound | steps | CPU s | stable | RMS position err, % | energy error |"
        print "|---|---|---|---|---|---|---|"
      } else if (kind == "radial" || kind == "radial_rate") {
        print "| setting | steps (+ rerun) | CPU s | class | UCS, MPa | E, GPa | nu | UCS err, % | E err, % | nu err, % | peak strain err, % | post-peak stress RMS, % | post-peak strain RMS, % | worst, % | E smoothed, GPa | E smoothed err, % |"
        print "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"
      } else {
        extra = (kind == "rate" || kind == "density")
        printf "%s", "| setting | steps | CPU s | class | UCS, MPa | E, GPa | nu | UCS err, % | E err, % | nu err, % | worst, %"
        if (extra) printf "%s", " | unbalanced ratio at peak | platen imbalance at peak"
        print " |"
        printf "|---|---|---|---|---|---|---|---|---|---|---"
        if (extra) printf "|---|---"
        print "|"
      }
    }
    function row() {
      ref = (v("reference") == "1") ? " (reference)" : ""
      if (kind == "particles") {
        printf "| %s%s | %s | %s | %s (%s) | %s (%s) | %s (%s) | %s | %s | %s |\n", \
          num(v("particles_mean"), "%.0f"), ref, v("seeds"), num(v("cpu_s"), "%.1f"), \
          num(v("ucs_MPa"), "%.1f"), num(v("ucs_sd_MPa"), "%.1f"), num(v("E_GPa"), "%.2f"), \
          num(v("E_sd_GPa"), "%.2f"), num(v("nu"), "%.3f"), num(v("nu_sd"), "%.3f"), \
          pct(v("err_ucs_pct")), pct(v("err_E_pct")), pct(v("err_nu_pct"))
      } else if (kind == "integrator") {
        printf "| %s%s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s |\n", \
          v("stepper"), ref, v("time_step_fraction"), v("steps"), num(v("cpu_s"), "%.2f"), \
          (v("stable") == "1" ? "yes" : "**no**"), num(v("stress_end_MPa"), "%.3f"), \
          num(v("E_GPa"), "%.3f"), num(v("nu"), "%.4f"), pct(v("err_stress_pct")), \
          pct(v("err_E_pct")), pct(v("err_nu_pct")), num(v("err_curve_rms_pct"), "%.3f")
      } else if (kind == "integrator_free") {
        printf "| %s%s | %s | %s | %s | %s | %s | %s |\n", v("stepper"), ref, \
          v("time_step_fraction"), v("steps"), num(v("cpu_s"), "%.2f"), \
          (v("stable") == "1" ? "yes" : "**no**"), num(v("err_position_pct"), "%.3g"), \
          num(v("energy_error"), "%.2g")
      } else if (kind == "radial" || kind == "radial_rate") {
        printf "| %s%s | %s (+%s) | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s |\n", \
          v("label"), ref, v("steps"), v("rerun_steps"), num(v("cpu_s"), "%.1f"), v("class"), \
          num(v("ucs_MPa"), "%.1f"), num(v("E_GPa"), "%.2f"), num(v("nu"), "%.3f"), \
          pct(v("err_ucs_pct")), pct(v("err_E_pct")), pct(v("err_nu_pct")), \
          pct(v("err_peak_strain_pct")), num(v("err_post_peak_stress_pct"), "%.2f"), \
          num(v("err_post_peak_strain_pct"), "%.2f"), num(v("worst_error_pct"), "%.2f"), \
          num(v("E_smoothed_GPa"), "%.2f"), pct(v("err_E_smoothed_pct"))
      } else {
        printf "| %s%s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s", v("label"), ref, \
          v("steps"), num(v("cpu_s"), "%.1f"), v("class"), num(v("ucs_MPa"), "%.1f"), \
          num(v("E_GPa"), "%.2f"), num(v("nu"), "%.3f"), pct(v("err_ucs_pct")), \
          pct(v("err_E_pct")), pct(v("err_nu_pct")), num(v("worst_error_pct"), "%.2f")
        if (extra) printf " | %s | %s", num(v("unbalanced_ratio_peak"), "%.2g"), \
          num(v("platen_imbalance_peak"), "%.2g")
        print " |"
      }
    }' "$csv"
}

tmp=$(mktemp "$doc.XXXXXX")
trap 'rm -f "$tmp"' EXIT
name=""
while IFS= read -r line || [ -n "$line" ]; do
  if [[ $line =~ ^'<!-- table:'([a-z_]+)' -->'$ ]]; then
    name=${BASH_REMATCH[1]}
    printf '%s\n' "$line" >>"$tmp"
    table "$name" >>"$tmp"
    continue
  fi
  if [ -n "$name" ]; then
    if [ "$line" = "<!-- /table -->" ]; then
      name=""
      printf '%s\n' "$line" >>"$tmp"
    fi
    continue
  fi
  printf '%s\n' "$line" >>"$tmp"
done <"$doc"
[ -z "$name" ] || {
  echo "accuracy_tables: $doc: table:$name has no closing <!-- /table -->" >&2
  exit 1
}
chmod --reference="$doc" "$tmp"
mv "$tmp" "$doc"
trap - EXIT
mkdir -p docs/img
for svg in "$out"/accuracy-*.svg; do
  [ -f "$svg" ] && cp "$svg" docs/img/
done
echo "accuracy_tables: $doc updated from $out"
