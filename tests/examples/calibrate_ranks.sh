#!/usr/bin/env bash
# examples.calibrate_ranks: calibrate gives the same calibration.json, byte for byte, whether the
# simulations of each trial (2 packings x the compression and the Brazilian test) and of the seed
# study run one after the other (--jobs 1), on two threads (--jobs 2) or, where calibrate is
# built with MPI, over two ranks (mpirun -np 2 --oversubscribe). The counts of simulations are
# those of the trials: 2 trials x 2 packings x 2 tests, and of the seed study of 3 packings, whose
# first 2 are the best trial's: 1 seed x 2 tests.
# Arguments: CALIBRATE WORK_DIR MPIEXEC (MPIEXEC: the launcher, or "none" without MPI).
set -euo pipefail
calibrate=$1
work=$2
mpiexec=$3
rm -rf "$work"
mkdir -p "$work"
cd "$work"

fail() {
  echo "FAIL: $*" >&2
  exit 1
}
args=(--particles 300 --max_trials 2 --seeds 3 --calibration_seeds 2)

# Exit status 3: two trials do not meet the targets; that is not what is checked here.
run() {
  local out=$1
  shift
  set +e
  "$@" "${args[@]}" --out "$out" >"$out.stdout" 2>"$out.log"
  local rc=$?
  set -e
  [ "$rc" -eq 0 ] || [ "$rc" -eq 3 ] || fail "$out: exit status $rc: $(tail -3 "$out.log")"
  [ -f "$out/calibration.json" ] || fail "$out: no calibration.json"
}

run serial "$calibrate" --jobs 1
grep -q '"simulations": 8,' serial/calibration.json || fail "simulations is not 8"
grep -q '"seed_simulations": 2,' serial/calibration.json || fail "seed_simulations is not 2"
run jobs2 "$calibrate" --jobs 2
cmp serial/calibration.json jobs2/calibration.json || fail "--jobs 2 differs from --jobs 1"
if [ "$mpiexec" != none ]; then
  # In the sanitizer build, no leak check of the MPI processes: Open MPI unloads its plugins
  # before LeakSanitizer reports what they keep, so those allocations cannot be told apart.
  export ASAN_OPTIONS="${ASAN_OPTIONS:+$ASAN_OPTIONS:}detect_leaks=0"
  export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
  run mpi "$mpiexec" -np 2 --oversubscribe "$calibrate"
  cmp serial/calibration.json mpi/calibration.json || fail "mpirun -np 2 differs from --jobs 1"
  echo "mpirun -np 2: the same calibration.json as --jobs 1"
fi
echo "calibrate_ranks: all checks passed"
