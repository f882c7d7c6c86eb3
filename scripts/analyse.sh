#!/usr/bin/env bash
# Static analysis of rockdem's headers: clang-tidy (checks in .clang-tidy) on one translation
# unit that includes every header under include/, and cppcheck on every header (options and
# justified suppressions in scripts/cppcheck-suppressions.txt). Exits non-zero on any finding.
#
#   bash scripts/analyse.sh [BUILD_DIR]        (default build-analyse; tidy | cppcheck to run one:
#                                               ANALYSE=tidy bash scripts/analyse.sh)
#
# The include paths and definitions come from BUILD_DIR/compile_commands.json (the entry of
# tests/static/all_headers.cpp); BUILD_DIR is configured (not built) when it has none yet.
# clang-tidy sees uninstantiated templates through its AST checks only; the clang static
# analyzer checks reach what the translation unit instantiates (the non-template code).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
root=$PWD
build=${1:-build-analyse}
what=${ANALYSE:-all}

for tool in clang-tidy cppcheck; do
  command -v "$tool" >/dev/null || {
    echo "analyse.sh: $tool not found (Debian: apt-get install clang-tidy cppcheck)" >&2
    exit 2
  }
done

if [[ ! -f $build/compile_commands.json ]]; then
  cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release -DCMAKE_EXPORT_COMPILE_COMMANDS=ON \
    -DROCKDEM_BUILD_BENCHMARKS=OFF >/dev/null
fi
# The flags of the all-headers test: -I, -isystem, -D and -std (the compiler may be GCC's).
entry=$(grep -E '"command": .*tests/static/all_headers\.cpp' "$build/compile_commands.json" |
  head -1)
if [[ -z $entry ]]; then
  echo "analyse.sh: no tests/static/all_headers.cpp in $build/compile_commands.json" \
    "(configure with -DCMAKE_EXPORT_COMPILE_COMMANDS=ON and the tests on)" >&2
  exit 2
fi
read -r -a flags <<<"$(grep -oE -- '(-I|-isystem |-D|-std=)[^ "]+' <<<"$entry" | tr '\n' ' ')"

status=0
if [[ $what == all || $what == tidy ]]; then
  # The translation unit lies in the build directory, under the repository, so that clang-tidy
  # finds the top-level .clang-tidy; it includes every header, the Odeint adapter too.
  tu=$build/analyse_all_headers.cpp
  # The MPI work queue only where the flags find <mpi.h> (a build with MPI).
  skip=rockdem/ensemble/mpi_work_queue.hpp
  for f in "${flags[@]}"; do
    d=${f#-I}
    d=${d#-isystem }
    [[ -f $d/mpi.h ]] && skip=none
  done
  (cd include && find rockdem -name '*.hpp' | LC_ALL=C sort | grep -vxF "$skip" |
    sed 's/.*/#include <&>/') >"$tu"
  echo "analyse.sh: clang-tidy on $(wc -l <"$tu") headers"
  start=$SECONDS
  if ! clang-tidy --quiet "$tu" -- "${flags[@]}" -I"$root/include" >"$build/clang-tidy.log" 2>&1 ||
    grep -qE '(warning|error):' "$build/clang-tidy.log"; then
    grep -E '(warning|error):' "$build/clang-tidy.log" | sed "s|$root/||" | sort -u
    status=1
  fi
  echo "analyse.sh: clang-tidy: $(grep -cE '(warning|error):' "$build/clang-tidy.log") findings" \
    "in $((SECONDS - start)) s (log: $build/clang-tidy.log)"
fi

if [[ $what == all || $what == cppcheck ]]; then
  echo "analyse.sh: cppcheck on include/"
  start=$SECONDS
  mapfile -t headers < <(find include -name '*.hpp' | LC_ALL=C sort)
  if ! cppcheck --std=c++20 --language=c++ --enable=warning,performance,portability,style \
    --inline-suppr --suppressions-list=scripts/cppcheck-suppressions.txt --error-exitcode=1 \
    -I include -j "${ANALYSE_JOBS:-2}" --quiet \
    --template='{file}:{line}: {severity}: {id}: {message}' "${headers[@]}" \
    >"$build/cppcheck.log" 2>&1; then
    cat "$build/cppcheck.log"
    status=1
  fi
  echo "analyse.sh: cppcheck: $(grep -c ': ' "$build/cppcheck.log" || true) findings in" \
    "$((SECONDS - start)) s (log: $build/cppcheck.log)"
fi
exit $status
