#!/usr/bin/env bash
# examples.paper_ucs_resume: a paper_ucs run killed with SIGKILL after a checkpoint and resumed
# with --resume writes the same curve.csv and cracks.csv, byte for byte, as an uninterrupted run,
# under the radial (rollback) control and under axial control; a damaged, truncated or
# wrong-version checkpoint is refused with one line naming the file, a non-zero exit and nothing
# in the directory changed.
#
# usage: paper_ucs_resume.sh PAPER_UCS WORK_DIR
# Specimen: the paper's rectangle with 300 particles (radial control: about 95,000 steps, 5 s in
# Release on one core; axial at 0.025 m/s: about 100,000 steps, 3 s).
set -u
exe=$(realpath "$1" 2>/dev/null) && [ -x "$exe" ] || { echo "SKIP: $1 is not built"; exit 77; }
work=$2
rm -rf "$work"
mkdir -p "$work"
cd "$work" || exit 1
common=(--particles 300 --snapshots 0)
failures=0
fail() {
  echo "FAIL: $*"
  failures=$((failures + 1))
}

# The step a run resumed from, from its summary.json.
resumed_from() { sed -n 's/.*"resumed_from_step": *\([0-9]*\).*/\1/p' "$1/summary.json"; }

# run_case NAME EVERY OPTIONS...: uninterrupted; killed after its first checkpoint; resumed.
run_case() {
  local name=$1 every=$2
  shift 2
  "$exe" "${common[@]}" "$@" --out "$name.full" >/dev/null 2>"$name.full.err" ||
    fail "$name: the uninterrupted run exited with $? ($(tail -c 300 "$name.full.err"))"

  "$exe" "${common[@]}" "$@" --checkpoint-every "$every" --out "$name.killed" \
    >/dev/null 2>"$name.killed.err" &
  local pid=$!
  # Poll for the checkpoint (it appears whole: written to a temporary name, then renamed), let
  # the run go on a little past it, then kill it without warning.
  local polls=0
  while [ ! -f "$name.killed/checkpoint.rdem" ] && kill -0 "$pid" 2>/dev/null; do
    sleep 0.02
    polls=$((polls + 1))
  done
  sleep 0.1
  kill -KILL "$pid" 2>/dev/null
  wait "$pid" 2>/dev/null
  [ -f "$name.killed/checkpoint.rdem" ] || fail "$name: no checkpoint was written"
  [ ! -e "$name.killed/curve.csv" ] || fail "$name: the run finished before it was killed"

  "$exe" --resume "$name.killed" >/dev/null 2>"$name.resumed.err" ||
    fail "$name: the resumed run exited with $? ($(tail -c 300 "$name.resumed.err"))"
  local from
  from=$(resumed_from "$name.killed")
  [ -n "$from" ] && [ "$from" -gt 0 ] || fail "$name: summary.json says resumed_from_step '$from'"
  for f in curve.csv cracks.csv; do
    cmp -s "$name.full/$f" "$name.killed/$f" ||
      fail "$name: $f of the resumed run differs from the uninterrupted run's"
  done
  echo "$name: killed after the checkpoint at step $from, resumed; curve.csv $(wc -l <"$name.full/curve.csv") lines, cracks.csv $(wc -l <"$name.full/cracks.csv") lines, identical"
}

run_case radial 10000 --control radial
# The axial run at a quarter of the default speed: at 0.1 m/s it takes under a second, and can
# finish in the 0.1 s it is given past its first checkpoint.
run_case axial 2000 --control axial --platen_velocity 0.025

# A refused --resume: exit status not 0, one message line naming the checkpoint and saying
# `words`, and the directory exactly as it was.
refused() {
  local dir=$1 words=$2
  local before after status
  before=$(ls -l --time-style=+%s.%N "$dir"; md5sum "$dir"/*)
  "$exe" --resume "$dir" >"$dir.out" 2>"$dir.err"
  status=$?
  after=$(ls -l --time-style=+%s.%N "$dir"; md5sum "$dir"/*)
  local lines
  lines=$(grep -c . "$dir.err")
  [ "$status" -ne 0 ] || fail "$dir: --resume exited with 0"
  [ "$lines" -eq 1 ] || fail "$dir: $lines message lines: $(cat "$dir.err")"
  grep -q "checkpoint $dir/checkpoint.rdem.*$words" "$dir.err" ||
    fail "$dir: the message does not name the file or say '$words': $(cat "$dir.err")"
  [ "$before" == "$after" ] || fail "$dir: the directory changed"
  echo "$dir: refused (exit $status): $(grep . "$dir.err")"
}

good=radial.killed/checkpoint.rdem
size=$(stat -c %s "$good")
mkdir flipped truncated newer
cp "$good" flipped/ && cp "$good" truncated/ && cp "$good" newer/
# One byte in the middle changed, the file cut in half, the container version set to 2.
printf '\x5a' | dd of=flipped/checkpoint.rdem bs=1 seek=$((size / 2)) conv=notrunc status=none
cmp -s "$good" flipped/checkpoint.rdem && printf '\x5b' |
  dd of=flipped/checkpoint.rdem bs=1 seek=$((size / 2)) conv=notrunc status=none
truncate -s $((size / 2)) truncated/checkpoint.rdem
printf '\x02' | dd of=newer/checkpoint.rdem bs=1 seek=8 conv=notrunc status=none
refused flipped "corrupted (checksum mismatch)"
refused truncated "truncated"
refused newer "format version 2, this build reads 1"

mkdir empty
"$exe" --resume empty >/dev/null 2>empty.err && fail "empty: --resume without a checkpoint exited with 0"
grep -q "cannot read empty/checkpoint.rdem" empty.err || fail "empty: $(cat empty.err)"
[ -z "$(ls empty)" ] || fail "empty: files were written"

"$exe" --resume radial.killed --seed 2 >/dev/null 2>options.err
status=$?
[ "$status" -eq 2 ] || fail "--resume with --seed exited with $status, not 2"
grep -q -- "--seed cannot be given with --resume" options.err || fail "options: $(cat options.err)"

if [ "$failures" -ne 0 ]; then
  echo "$failures failure(s)"
  exit 1
fi
echo "all passed"
