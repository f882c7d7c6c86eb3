#!/usr/bin/env bash
# examples.minimal: examples/minimal runs at its defaults, exits 0 and prints a positive UCS, E
# and nu and "Class I", "Class II" or "Failed beyond control"; and since it composes the test by
# hand from the pieces that lab::run_paper_ucs uses, its numbers must be paper_ucs's on the same
# specimen (UCS, E and nu to
# the printed digits, and the same class), paper_ucs run at its defaults with minimal's particle
# count (read off minimal's --help).
#
# usage: minimal.sh MINIMAL PAPER_UCS WORK_DIR
set -u
minimal=$1 paper_ucs=$2 work=$3
for exe in "$minimal" "$paper_ucs"; do
  [ -x "$exe" ] || { echo "SKIP: $exe is not built"; exit 77; }
done
rm -rf "$work"
mkdir -p "$work"
failures=0
fail() {
  echo "FAIL: $*"
  failures=$((failures + 1))
}

"$minimal" >"$work/minimal.txt" 2>"$work/minimal.err" || fail "minimal exited with $?: $(cat "$work/minimal.err")"
cat "$work/minimal.txt"
ucs=$(sed -n 's/^UCS \([0-9.]*\) MPa$/\1/p' "$work/minimal.txt")
read -r E nu < <(sed -n 's/^E \([0-9.]*\) GPa, nu \([0-9.]*\)$/\1 \2/p' "$work/minimal.txt")
class=$(grep -E '^(Class (I|II)|Failed beyond control)$' "$work/minimal.txt")
awk -v u="${ucs:-0}" 'BEGIN { exit !(u > 0) }' || fail "no positive UCS printed"
awk -v e="${E:-0}" -v n="${nu:-0}" 'BEGIN { exit !(e > 0 && n > 0) }' || fail "no positive E and nu printed"
[ -n "$class" ] || fail "no 'Class I', 'Class II' or 'Failed beyond control' line printed"

particles=$("$minimal" --help | sed -n 's/^  --particles .*\[\([0-9]*\)\] (\[.*$/\1/p')
[ -n "$particles" ] || fail "no default particle count in minimal --help"
"$paper_ucs" --particles "${particles:-500}" --snapshots 0 --out "$work/paper_ucs" \
  >"$work/summary.json" 2>"$work/paper_ucs.err" || fail "paper_ucs exited with $?"
field() { sed -n "s/^  \"$1\": \"\{0,1\}\([^\",]*\)\"\{0,1\},\{0,1\}$/\1/p" "$work/summary.json"; }
want_ucs=$(awk -v x="$(field ucs_MPa)" 'BEGIN { printf "%.1f", x }')
want_E=$(awk -v x="$(field youngs_modulus_GPa)" 'BEGIN { printf "%.2f", x }')
want_nu=$(awk -v x="$(field poissons_ratio)" 'BEGIN { printf "%.3f", x }')
want_class=$(field behaviour | sed 's/^class_/Class /; s/^failed_beyond_control$/Failed beyond control/')
[ "$ucs" = "$want_ucs" ] || fail "minimal's UCS $ucs MPa, paper_ucs's $want_ucs"
[ "$E" = "$want_E" ] || fail "minimal's E $E GPa, paper_ucs's $want_E"
[ "$nu" = "$want_nu" ] || fail "minimal's nu $nu, paper_ucs's $want_nu"
[ "$class" = "$want_class" ] || fail "minimal's class '$class', paper_ucs's '$want_class'"
echo "paper_ucs --particles $particles: UCS $want_ucs MPa, E $want_E GPa, nu $want_nu, $want_class"
[ "$failures" -eq 0 ]
