#!/usr/bin/env bash
# Fuzz the input readers with libFuzzer (clang, ASan + UBSan): fuzz/config_reader.cpp (flat-JSON
# config files and command lines, io/options.hpp), fuzz/checkpoint_reader.cpp (state and run
# checkpoints, io/checkpoint.hpp) and fuzz/sweep_reader.cpp (sweep files,
# ensemble/sweep_plan.hpp), each for a bounded time, starting from the checked-in seed corpus
# fuzz/corpus/<target>/.
#
#   bash scripts/fuzz.sh [SECONDS] [TARGET...]     (default: 60 s each, every target)
#   bash scripts/fuzz.sh --coverage [0] [TARGET...] (line coverage of the readers by the corpus)
#
# Installs clang and the fuzzer runtime with apt-get when they are missing (Debian/Ubuntu), and
# builds into build-fuzz/ (FUZZ_BUILD_DIR to change). New inputs the fuzzer finds go to
# build-fuzz/corpus/<target>/ (not to the checked-in corpus: add a telling one by hand, or
# run `<target> -merge=1 fuzz/corpus/<target> build-fuzz/corpus/<target>` to keep the few that
# add coverage). A crash stops that target and leaves its input as build-fuzz/crash-<sha1>; the
# script then exits 1. Each target's executions per second and coverage are printed at the end.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

coverage=0
if [[ ${1:-} == --coverage ]]; then
  coverage=1
  shift
fi
seconds=${1:-60}
shift || true
targets=("$@")
[[ ${#targets[@]} -gt 0 ]] || targets=(config_reader checkpoint_reader sweep_reader)
build=${FUZZ_BUILD_DIR:-build-fuzz}

have_fuzzer() {
  command -v clang++ >/dev/null || return 1
  echo 'extern "C" int LLVMFuzzerTestOneInput(const char*, unsigned long) { return 0; }' |
    clang++ -x c++ -fsanitize=fuzzer,address,undefined - -o /dev/null 2>/dev/null
}
if ! have_fuzzer; then
  echo "fuzz.sh: installing clang and libFuzzer (apt-get install clang libclang-rt-14-dev)"
  sudo=""
  [[ $(id -u) -eq 0 ]] || sudo=sudo
  $sudo apt-get update -q
  $sudo apt-get install -y -q clang libclang-rt-14-dev || $sudo apt-get install -y -q clang
  have_fuzzer || {
    echo "fuzz.sh: clang++ cannot link -fsanitize=fuzzer" >&2
    exit 2
  }
fi

cmake -S fuzz -B "$build" -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_EXPORT_COMPILE_COMMANDS=ON >/dev/null
cmake --build "$build" --target "${targets[@]}" -j"${FUZZ_JOBS:-1}"

if [[ $coverage -eq 1 ]]; then
  # Line coverage of the readers by the checked-in corpus and what the last runs found.
  cov=$build/coverage
  cmake -S fuzz -B "$cov" -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DROCKDEM_FUZZ_COVERAGE=ON >/dev/null
  cmake --build "$cov" --target "${targets[@]}" -j"${FUZZ_JOBS:-1}" >/dev/null
  for t in "${targets[@]}"; do
    mkdir -p "$build/corpus/$t"
    LLVM_PROFILE_FILE="$cov/$t.profraw" "$cov/$t" -runs=0 "fuzz/corpus/$t" "$build/corpus/$t" \
      >"$cov/$t.log" 2>&1
    llvm-profdata merge -sparse "$cov/$t.profraw" -o "$cov/$t.profdata"
    echo "fuzz.sh: line coverage of $t (fuzz/corpus/$t + $build/corpus/$t):"
    header=options.hpp
    [[ $t == checkpoint_reader ]] && header=checkpoint.hpp
    llvm-cov report "$cov/$t" -instr-profile="$cov/$t.profdata" \
      "$PWD/include/rockdem/io/$header" | sed "s|$PWD/||"
  done
  exit 0
fi

status=0
summary=()
for t in "${targets[@]}"; do
  mkdir -p "$build/corpus/$t"
  log=$build/$t.log
  echo "fuzz.sh: $t for $seconds s (log: $log)"
  set +e
  # -timeout: one input may take 60 s. The largest inputs the readers accept are linear work
  # (a sweep of 100,000 runs takes about 1.3 s without instrumentation, over 10 s under
  # AddressSanitizer on a loaded machine); what runs longer is a hang or worse than linear.
  (cd "$build" && "./$t" "corpus/$t" "../fuzz/corpus/$t" -max_total_time="$seconds" \
    -print_final_stats=1 -timeout=60 -rss_limit_mb=2048 -artifact_prefix=./) >"$log" 2>&1
  rc=$?
  set -e
  execs=$(grep -a 'stat::average_exec_per_sec' "$log" | awk '{print $2}')
  runs=$(grep -a 'stat::number_of_executed_units' "$log" | awk '{print $2}')
  cov=$(grep -aoE 'cov: [0-9]+ ft: [0-9]+' "$log" | tail -1)
  pcs=$(grep -aoE '\([0-9]+ PCs\)' "$log" | head -1 | tr -d '()')
  if [[ $rc -ne 0 ]]; then
    status=1
    grep -aE 'ERROR|SUMMARY|_reader: |Test unit written' "$log" | head -5
    summary+=("$t: FAILED after ${runs:-?} runs (see $log)")
  else
    summary+=("$t: ${runs:-?} runs, ${execs:-?} exec/s, ${cov:-cov: ?} of ${pcs:-? PCs}, no crash")
  fi
done
printf '%s\n' "${summary[@]}"
exit $status
