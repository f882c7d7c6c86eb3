#!/usr/bin/env bash
# examples.sweep: the sweep program runs an ensemble the same way in each of its modes.
#   - A sweep file of 3 paper_ucs runs (a grid over seeds), a paper_brazilian and a paper_tension
#     run, with --jobs 1 (the reference), --jobs 2, one --index at a time and, where the sweep is
#     built with MPI, under `mpirun -np 2 --oversubscribe`: every run's directory (every file but
#     timing.json, the wall-clock facts) and the merged summary.csv and summary.json are the same
#     byte for byte.
#   - Faults: a run that fails at run time (exit status 2) is recorded with its message, the others
#     finish, the sweep exits 3; a sweep killed with SIGKILL after its first finished run and
#     started again skips the finished runs and ends with the reference's outputs.
#   - Bad sweep files (bad JSON, an unknown option, an unknown program, a duplicate run) are
#     refused with one line and exit status 2 before any run starts, the output directory not made.
# Arguments: SWEEP WORK_DIR MPIEXEC (MPIEXEC: the launcher, or "none" without MPI).
set -euo pipefail
sweep=$1
work=$2
mpiexec=$3
rm -rf "$work"
mkdir -p "$work"
cd "$work"

fail() {
  echo "FAIL: $*" >&2
  exit 1
}

cat >sweep.json <<'EOF'
{
  "program": "paper_ucs",
  "options": {"particles": 300},
  "grid": "seed 1-3 x control axial x snapshots 0",
  "runs": [
    {"program": "paper_brazilian", "particles": 300, "seed": 2},
    {"program": "paper_tension", "particles": 300, "seed": 3, "cost": 1}
  ]
}
EOF

# Every output of sweep directory $1 against the reference, but the wall-clock files.
same_as_reference() {
  local dir=$1
  cmp ref/summary.csv "$dir/summary.csv" || fail "$dir/summary.csv differs from the reference"
  cmp ref/summary.json "$dir/summary.json" || fail "$dir/summary.json differs from the reference"
  [ "$(ls ref/runs)" = "$(ls "$dir/runs")" ] || fail "$dir/runs holds other runs than the reference"
  local n=0
  for d in ref/runs/*/; do
    local name
    name=$(basename "$d")
    diff -r -x timing.json "$d" "$dir/runs/$name" || fail "$dir/runs/$name differs"
    n=$((n + 1))
  done
  [ "$n" -eq 5 ] || fail "the reference has $n run directories, not 5"
}

"$sweep" --file sweep.json --out ref --jobs 1 2>ref.log || fail "--jobs 1: $(tail -3 ref.log)"
grep -q 'sweep: 5/5 done, 0 failed' ref.log || fail "no final progress line: $(cat ref.log)"
[ "$(grep -c ',ok,' ref/summary.csv)" -eq 5 ] || fail "summary.csv: not 5 ok rows"
head -1 ref/summary.csv | grep -q ',seed,' || fail "summary.csv: no seed column"
head -1 ref/summary.csv | grep -q ',ucs_MPa,' || fail "summary.csv: no ucs_MPa column"
head -1 ref/summary.csv | grep -q ',tensile_strength_MPa,' || fail "summary.csv: no tensile column"
[ -f ref/runs/paper_ucs_seed-2_control-axial_snapshots-0/curve.csv ] || fail "no runs/paper_ucs_seed-2/curve.csv"
[ -f ref/runs/paper_ucs_seed-2_control-axial_snapshots-0/timing.json ] || fail "no runs/paper_ucs_seed-2/timing.json"

"$sweep" --file sweep.json --out jobs2 --jobs 2 2>jobs2.log || fail "--jobs 2: $(tail -3 jobs2.log)"
same_as_reference jobs2

for i in 0 1 2 3 4; do
  "$sweep" --file sweep.json --out index --index "$i" 2>>index.log || fail "--index $i"
done
same_as_reference index

if [ "$mpiexec" != none ]; then
  # In the sanitizer build, no leak check of the MPI processes: Open MPI unloads its plugins
  # before LeakSanitizer reports what they keep, so those allocations cannot be told apart.
  export ASAN_OPTIONS="${ASAN_OPTIONS:+$ASAN_OPTIONS:}detect_leaks=0"
  export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
  "$mpiexec" -np 2 --oversubscribe "$sweep" --file sweep.json --out mpi 2>mpi.log ||
    fail "mpirun -np 2: $(tail -5 mpi.log)"
  cut -d, -f5 mpi/timing.csv | grep -qx 1 || fail "mpirun -np 2: rank 1 ran nothing"
  cut -d, -f5 mpi/timing.csv | grep -qx 0 || fail "mpirun -np 2: rank 0 ran nothing"
  same_as_reference mpi
  echo "mpirun -np 2: the same outputs as --jobs 1"
fi

# A run that fails at run time (paper_ucs refuses 60 particles once it packs them).
cat >faulty.json <<'EOF'
{"program": "paper_ucs", "options": {"control": "axial", "snapshots": 0},
 "runs": [{"particles": 300, "seed": 1}, {"particles": 60, "seed": 1}]}
EOF
set +e
"$sweep" --file faulty.json --out faulty --jobs 2 2>faulty.log
rc=$?
set -e
[ "$rc" -eq 3 ] || fail "a failed run: exit status $rc, not 3"
grep -q 'failed: exit status 2: paper_ucs: error: r_max' faulty.log || fail "no failure line: $(cat faulty.log)"
grep -q ',failed,exit status 2,' faulty/summary.csv || fail "summary.csv does not record the failure"
[ "$(grep -c ',ok,' faulty/summary.csv)" -eq 1 ] || fail "the good run of faulty.json is not ok"

# Killed after its first finished run, then started again.
"$sweep" --file sweep.json --out killed --jobs 1 2>killed.log &
pid=$!
for _ in $(seq 1 600); do
  if compgen -G 'killed/runs/*.json' >/dev/null; then break; fi
  sleep 0.05
done
kill -9 "$pid"
wait "$pid" 2>/dev/null || true
finished=$(find killed/runs -maxdepth 1 -name '*.json' | wc -l)
[ "$finished" -ge 1 ] || fail "the killed sweep finished no run"
"$sweep" --file sweep.json --out killed --jobs 1 2>resumed.log || fail "resume: $(tail -3 resumed.log)"
grep -q "runs already complete" resumed.log || fail "the resumed sweep did not skip: $(cat resumed.log)"
same_as_reference killed
echo "killed after $finished finished runs, resumed: the reference's outputs"

# Bad sweep files: one line, exit status 2, nothing made.
refuse() {
  local what=$1 text=$2 expect=$3
  printf '%s' "$text" >bad.json
  set +e
  "$sweep" --file bad.json --out bad_out 2>bad.log
  local rc=$?
  set -e
  [ "$rc" -eq 2 ] || fail "$what: exit status $rc, not 2"
  [ "$(wc -l <bad.log)" -eq 1 ] || fail "$what: not one line: $(cat bad.log)"
  grep -q "$expect" bad.log || fail "$what: '$(cat bad.log)' does not say '$expect'"
  [ ! -e bad_out ] || fail "$what: the output directory was made"
}
refuse "bad JSON" '{"program": "paper_ucs", "grid": "seed 1-3",' "not valid JSON"
refuse "unknown option" '{"program": "paper_ucs", "grid": "seed 1-2 x particle {300}"}' \
  "unknown option --particle"
refuse "out of range" '{"program": "paper_ucs", "grid": "seed 1-2 x particles {10}"}' \
  "particles"
refuse "unknown program" '{"program": "paper_ucss", "grid": "seed 1-2"}' "is not one of"
refuse "duplicate run" '{"program": "paper_ucs", "runs": [{"seed": 1}, {"seed": 1}]}' \
  "are the same"
refuse "no runs" '{"program": "paper_ucs"}' "names no runs"
refuse "bad grid" '{"program": "paper_ucs", "grid": "seed 5-1"}' "runs backwards"
echo "sweep: all checks passed"
