#!/usr/bin/env bash
# ctest examples.bad_input: every example program refuses bad input the same way. Usage:
#
#   bash tests/examples/bad_input.sh PROGRAM...
#
# For each program the flags are read from its --help (so a new example or a new flag is covered
# without editing this file), and the program is run with bad input of every kind:
#   - unknown flags, stray arguments, a flag without its value;
#   - for every numeric flag: non-numeric text and values outside the range its --help shows,
#     in a flag and in a config file; for two of them also an empty value, nan, inf, -inf,
#     1e999 (beyond a double) and a missing value;
#   - for every choice: a word not among the choices; for every other text flag: an empty value,
#     and for a comma-separated list a word not in it;
#   - per program, options that are each in range but do not fit together;
#   - --config: a file that is missing, a directory, empty, blank, truncated, not JSON, nested,
#     with an unknown key, a string for a number, nan or 1e999, and --config given twice;
#   - --out: a path under a regular file, a regular file, and (unless run as root, whom
#     permissions do not bind) a read-only directory;
#   - --resume, where a program has it: missing, empty, foreign, truncated and corrupted
#     checkpoints (bad magic, wrong version, length and checksum mismatches).
# Each run must exit non-zero (not by a signal, not by the time limit: a program that took bad
# input for good would start its run), print nothing on stdout, print exactly one non-blank
# line on stderr, "<program>: error: ...", that names the flag, key or file (and, for a number,
# the allowed range as --help shows it), and leave nothing behind in its working directory,
# where both its --out and its default output directory lie. Exit 77 (ctest: skipped) when a
# program has not been built.
set -uo pipefail

if [[ $# -eq 0 ]]; then
  echo "usage: $0 PROGRAM..." >&2
  exit 2
fi
programs=()
for prog in "$@"; do
  if [[ ! -x $prog ]]; then
    echo "skipped: $prog is not built (build the examples: cmake --build <dir>)"
    exit 77
  fi
  programs+=("$(cd "$(dirname "$prog")" && pwd)/$(basename "$prog")") # the runs cd elsewhere
done

limit=${BAD_INPUT_TIMEOUT:-60} # s per run; a refusal takes milliseconds (more under ASan)
runner=()
command -v timeout >/dev/null && runner=(timeout -k 5 "$limit")

scratch=$(mktemp -d "${TMPDIR:-/tmp}/rockdem-bad-input.XXXXXX")
cleanup() {
  chmod -R u+w "$scratch" 2>/dev/null
  rm -rf "$scratch"
}
trap cleanup EXIT
fixtures=$scratch/fixtures
work=$scratch/work
mkdir -p "$fixtures" "$work"

failures=0
runs=0

# run_case NAME 'WORD|WORD...' ARGS...: run $prog in the empty $work (the working directory)
# with ARGS; the stderr line must contain every WORD ('|'-separated; a WORD a~b is either a or
# b). Bash builtins only, but for the program itself: the checks of a thousand runs should not
# cost more than the runs.
run_case() {
  local name=$1 words=$2
  shift 2
  runs=$((runs + 1))
  local out=$scratch/stdout err=$scratch/stderr rc
  "${runner[@]}" "$prog" "$@" >"$out" 2>"$err"
  rc=$?
  local problems=()
  if [[ $rc -eq 0 ]]; then
    problems+=("exit status 0: the bad input was accepted")
  elif [[ $rc -eq 124 || $rc -eq 137 ]]; then
    problems+=("ran into the ${limit} s limit: the bad input was taken for good")
  elif [[ $rc -gt 128 ]]; then
    problems+=("killed by signal $((rc - 128))")
  fi
  [[ -s $out ]] && problems+=("wrote to stdout")
  local all=() l line="" lines=0
  mapfile -t all <"$err"
  for l in "${all[@]}"; do
    if [[ $l == *[^[:space:]]* ]]; then
      lines=$((lines + 1))
      [[ -z $line ]] && line=$l
    fi
  done
  [[ $lines -ne 1 ]] && problems+=("$lines non-blank lines on stderr, not 1")
  [[ $line == "$progname: error: "* ]] ||
    problems+=("the message does not start with '$progname: error: '")
  local w rest=$words alt found
  while [[ -n $rest ]]; do
    w=${rest%%|*}
    [[ $rest == *"|"* ]] && rest=${rest#*|} || rest=""
    found=0
    alt=$w
    while :; do # a~b~c: any of them
      [[ $line == *"${alt%%~*}"* ]] && found=1
      [[ $alt == *"~"* ]] && alt=${alt#*~} || break
    done
    [[ $found -eq 1 ]] || problems+=("the message does not name '${w//\~/' or '}'")
  done
  local left=("$work"/*) # nullglob, dotglob: every entry, hidden ones too
  if [[ ${#left[@]} -gt 0 ]]; then
    problems+=("left behind: ${left[*]}")
    rm -rf "${left[@]}"
  fi
  if [[ ${#problems[@]} -gt 0 ]]; then
    failures=$((failures + 1))
    printf 'FAIL %s: %s\n  args:' "$progname" "$name"
    printf ' %q' "$@"
    printf '\n  exit %s, stderr: %s\n' "$rc" "${all[*]:0:5}"
    printf '  - %s\n' "${problems[@]}"
  fi
}

# A number strictly below lo / above hi (as --help prints them; awk's doubles suffice).
below() { awk -v x="$1" 'BEGIN { printf "%.17g", x - 1 - (x < 0 ? -x : x) }'; }
above() { awk -v x="$1" 'BEGIN { printf "%.17g", x + 1 + 10 * (x < 0 ? -x : x) }'; }

# Fixed fixtures, shared by every program.
printf 'x' >"$fixtures/plain"
: >"$fixtures/empty.json"
printf ' \n\t\n' >"$fixtures/blank.json"
printf '[1, 2]' >"$fixtures/array.json"
printf '{"no_such_key": 1}' >"$fixtures/unknown.json"
printf '\177ELF\002\001\001' >"$fixtures/binary.json"
mkdir -p "$fixtures/dir.json" "$fixtures/readonly"
chmod 555 "$fixtures/readonly"
# Checkpoints: nothing, text, a truncated header, another version, a length that disagrees with
# the size, and a checksum that does not match (magic, version 1, a zero-length payload).
: >"$fixtures/empty.ckpt"
printf 'not a checkpoint\n' >"$fixtures/text.ckpt"
for magic in RDEMRUNS RDEMCKPT; do
  printf '%s\001\000' "$magic" >"$fixtures/truncated-$magic.ckpt"
  printf '%s\002\000\000\000' "$magic" >"$fixtures/version-$magic.ckpt"
  head -c 64 /dev/zero >>"$fixtures/version-$magic.ckpt"
  # header: magic, version 1, 4 (RDEMRUNS: section count) or 8 (RDEMCKPT: signature) bytes, then
  # a payload length, all zero, and an 8-byte checksum of zeros: the sizes agree, the sum not.
  zeros=16
  [[ $magic == RDEMRUNS ]] && zeros=12
  {
    printf '%s\001\000\000\000' "$magic"
    head -c "$zeros" /dev/zero
    head -c 8 /dev/zero
  } >"$fixtures/checksum-$magic.ckpt"
  { cat "$fixtures/checksum-$magic.ckpt"; printf 'tail'; } >"$fixtures/length-$magic.ckpt"
done

shopt -s nullglob dotglob
cd "$work" || exit 1

is_root=0
[[ $(id -u) -eq 0 ]] && is_root=1

for prog in "${programs[@]}"; do
  progname=$(basename "$prog")
  help=$("$prog" --help 2>&1)
  rc=$?
  if [[ $rc -ne 0 || $help != usage:* ]]; then
    failures=$((failures + 1))
    echo "FAIL $progname: --help exited $rc or printed no usage: ${help:0:300}"
    continue
  fi
  rm -rf "${work:?}"/*

  numeric=() # name lo hi bracket
  choices=()
  texts=()
  # "  --name   help [current] ([lo, hi])" or "((lo, hi])", "(a|b|c)", or nothing for a text.
  re_flag='^  --([A-Za-z0-9_-]+) '
  re_range='\] \(([[(])([^,]+), ([^]]+)\]\)$'
  re_choice='\] \(([^ ()]+)\)$'
  while IFS= read -r l; do
    [[ $l =~ $re_flag ]] || continue
    name=${BASH_REMATCH[1]}
    [[ $name == help || $name == config ]] && continue
    if [[ $l =~ $re_range ]]; then
      numeric+=("$name ${BASH_REMATCH[2]} ${BASH_REMATCH[3]} ${BASH_REMATCH[1]}")
    elif [[ $l =~ $re_choice ]]; then
      choices+=("$name")
    elif [[ $l =~ \]$ ]]; then
      texts+=("$name")
    fi
  done <<<"$help"
  if [[ ${#numeric[@]} -eq 0 ]]; then
    failures=$((failures + 1))
    echo "FAIL $progname: no numeric flag found in --help (has its format changed?)"
    continue
  fi
  has_out=0
  for t in "${texts[@]}"; do [[ $t == out ]] && has_out=1; done
  out=()
  [[ $has_out -eq 1 ]] && out=(--out "$work/out")

  # --- flags in general ---
  run_case "unknown flag" "unknown option --no-such-flag" "${out[@]}" --no-such-flag 1
  run_case "unknown flag with =" "unknown option --no_such_flag" "${out[@]}" --no_such_flag=1
  run_case "stray argument" "unexpected argument 'stray'" "${out[@]}" stray
  run_case "single dash" "unexpected argument '-x'" "${out[@]}" -x 1
  run_case "bare --" "unexpected argument '--'" "${out[@]}" --
  run_case "--config without a file" "--config: missing value" "${out[@]}" --config

  # --- every numeric flag: its range; the first two get every kind of bad number (the same
  # parser reads them all) ---
  first_numeric=${numeric[0]%% *}
  k=0
  for entry in "${numeric[@]}"; do
    read -r name lo hi bracket <<<"$entry"
    range="$bracket$lo, $hi]"
    if [[ $k -lt 2 ]]; then
      run_case "--$name missing value" "--$name: missing value|$range" "${out[@]}" "--$name"
      run_case "--$name then a flag" "--$name: missing value|$range" "${out[@]}" "--$name" \
        "--$first_numeric" 1
      run_case "--$name empty" "--$name = '' is not a number|$range" "${out[@]}" "--$name="
      run_case "--$name 1.5x" "--$name = '1.5x' is not a number|$range" "${out[@]}" \
        "--$name" 1.5x
      run_case "--$name nan" "--$name = nan is not finite|$range" "${out[@]}" "--$name" nan
      run_case "--$name inf" "--$name = inf is not finite|$range" "${out[@]}" "--$name" inf
      run_case "--$name -inf" "--$name = -inf is not finite|$range" "${out[@]}" "--$name" -inf
      run_case "--$name 1e999" "--$name = '1e999' is not representable|$range" "${out[@]}" \
        "--$name" 1e999
    fi
    k=$((k + 1))
    run_case "--$name text" "--$name = 'abc' is not a number|$range" "${out[@]}" "--$name" abc
    low=$lo
    [[ $bracket == "[" ]] && low=$(below "$lo")
    run_case "--$name below the range" "--$name = |is outside the allowed range|$range" \
      "${out[@]}" "--$name" "$low"
    run_case "--$name above the range" "--$name = |is outside the allowed range|$range" \
      "${out[@]}" "--$name=$(above "$hi")"
  done

  # --- every choice and text flag ---
  for name in "${choices[@]}"; do
    run_case "--$name bad choice" "--$name = 'no-such-choice' is not one of" "${out[@]}" \
      "--$name" no-such-choice
    run_case "--$name missing value" "--$name: missing value" "${out[@]}" "--$name"
  done
  for name in "${texts[@]}"; do
    run_case "--$name empty" "--$name: empty value" "${out[@]}" "--$name="
    # A list of words (its help says "comma-separated"): a word not among them.
    if grep -E "^  --$name " <<<"$help" | grep -q 'comma-separated'; then
      run_case "--$name unknown word" "--$name|no-such-word" "${out[@]}" "--$name" no-such-word
    fi
  done

  # --- --out ---
  if [[ $has_out -eq 1 ]]; then
    run_case "--out under a regular file" "--out $fixtures/plain/sub:|Not a directory" \
      --out "$fixtures/plain/sub"
    run_case "--out a regular file" "--out $fixtures/plain:" --out "$fixtures/plain"
    if [[ $is_root -eq 0 ]]; then
      run_case "--out read-only" "--out $fixtures/readonly" --out "$fixtures/readonly"
      run_case "--out under read-only" "--out $fixtures/readonly/sub" \
        --out "$fixtures/readonly/sub"
    fi
  fi

  # --- --config ---
  f=$fixtures
  printf '{"%s": ' "$first_numeric" >"$f/truncated.json"
  printf '{"%s": 1,' "$first_numeric" >"$f/trailing-comma.json"
  printf '{"%s": {"a": 1}}' "$first_numeric" >"$f/nested.json"
  printf '{"%s": "1"}' "$first_numeric" >"$f/string.json"
  printf '{"%s": nan}' "$first_numeric" >"$f/nan.json"
  printf '{"%s": 1e999}' "$first_numeric" >"$f/huge.json"
  printf '{"%s": 1, "%s": 1}' "$first_numeric" "$first_numeric" >"$f/twice.json"
  run_case "--config missing" "--config: cannot read $f/missing.json|No such file" \
    "${out[@]}" --config "$f/missing.json"
  run_case "--config a directory" "--config: cannot read $f/dir.json|Is a directory" \
    "${out[@]}" --config "$f/dir.json"
  run_case "--config empty" "$f/empty.json:1:1: empty config" "${out[@]}" --config "$f/empty.json"
  run_case "--config blank" "$f/blank.json:3:1: empty config" "${out[@]}" --config "$f/blank.json"
  run_case "--config truncated" "$f/truncated.json:1:|unexpected end of input" "${out[@]}" \
    --config "$f/truncated.json"
  run_case "--config trailing comma" "$f/trailing-comma.json:1:|unexpected end of input" \
    "${out[@]}" --config "$f/trailing-comma.json"
  run_case "--config an array" "$f/array.json:1:1: expected '{'" "${out[@]}" \
    --config "$f/array.json"
  run_case "--config binary" "$f/binary.json:1:1: expected '{'" "${out[@]}" \
    --config "$f/binary.json"
  run_case "--config nested" "$f/nested.json:1:|nested objects" "${out[@]}" \
    --config "$f/nested.json"
  run_case "--config unknown key" "$f/unknown.json: unknown key \"no_such_key\"" "${out[@]}" \
    --config "$f/unknown.json"
  run_case "--config a string for a number" \
    "$f/string.json: key \"$first_numeric\" must be a number" "${out[@]}" --config "$f/string.json"
  run_case "--config nan" "$f/nan.json:1:|invalid literal" "${out[@]}" --config "$f/nan.json"
  run_case "--config 1e999" "$f/huge.json:1:|beyond the range of a double" "${out[@]}" \
    --config "$f/huge.json"
  run_case "--config duplicate key" "$f/twice.json:1:|appears twice" "${out[@]}" \
    --config "$f/twice.json"
  run_case "--config twice" "--config: given twice" "${out[@]}" --config "$f/empty.json" \
    --config "$f/empty.json"
  for entry in "${numeric[@]}"; do # the range applies to config values too
    read -r name lo hi bracket <<<"$entry"
    printf '{"%s": %s}' "$name" "$(above "$hi")" >"$f/range-$name.json"
    run_case "--config $name above the range" \
      "$f/range-$name.json: key \"$name\" = |is outside the allowed range|$bracket$lo, $hi]" \
      "${out[@]}" --config "$f/range-$name.json"
  done

  # --- options that are each in range but do not fit together, per program ---
  case $progname in
    paper_tension)
      run_case "grips deeper than half the specimen" "--grip_depth_mm|--height_mm" "${out[@]}" \
        --height_mm 100 --grip_depth_mm 50
      ;;
    calibrate)
      run_case "no target to calibrate" "--calibrate" "${out[@]}" --calibrate ,
      run_case "nu_p bounds crossed" "max_particle_poissons_ratio" "${out[@]}" \
        --min_particle_poissons_ratio 0.4 --max_particle_poissons_ratio 0.3
      run_case "start outside the nu_p bounds" "particle_poissons_ratio" "${out[@]}" \
        --particle_poissons_ratio 0.45 --max_particle_poissons_ratio 0.4
      ;;
  esac

  # --- --resume: checkpoints. --resume FILE, or --resume DIR (help "DIR: ...") with the file
  # that the help names as OUT/<name>. The message must name the file and what is wrong with it
  # (a~b: either word; a state or a run checkpoint reader may be the one refusing). ---
  for t in "${texts[@]}"; do
    [[ $t == resume ]] || continue
    resume_help=$(grep -m1 -E '^  --resume ' <<<"$help")
    file_name=""
    if [[ $resume_help =~ ^\ \ --resume\ +DIR ]]; then
      re_name='OUT/([A-Za-z0-9_.-]+)'
      if [[ $help =~ $re_name ]]; then
        file_name=${BASH_REMATCH[1]}
      else
        failures=$((failures + 1))
        echo "FAIL $progname: --resume takes a DIR, but --help names no OUT/<checkpoint file>"
        continue
      fi
    fi
    # (no --out: a resumed run takes its options from the checkpoint)
    run_case "--resume missing" "$f/missing.ckpt" --resume "$f/missing.ckpt"
    for c in "empty|truncated" "text|magic" "truncated-RDEMRUNS|truncated" \
      "truncated-RDEMCKPT|truncated~magic~not a run checkpoint" \
      "version-RDEMRUNS|version~magic" "version-RDEMCKPT|version~not a run checkpoint" \
      "checksum-RDEMRUNS|checksum~magic" "checksum-RDEMCKPT|checksum~magic~not a run checkpoint" \
      "length-RDEMRUNS|corrupted~magic" "length-RDEMCKPT|corrupted~magic~not a run checkpoint"; do
      fixture=${c%%|*}
      if [[ -n $file_name ]]; then
        d=$f/resume-$fixture
        mkdir -p "$d"
        cp "$f/$fixture.ckpt" "$d/$file_name"
        run_case "--resume DIR with $fixture" "$d/$file_name|${c#*|}" --resume "$d"
        others=("$d"/*)
        if [[ ${#others[@]} -ne 1 ]] || ! cmp -s "$f/$fixture.ckpt" "$d/$file_name"; then
          failures=$((failures + 1))
          echo "FAIL $progname: --resume $d changed the directory: ${others[*]}"
        fi
      else
        run_case "--resume $fixture" "$f/$fixture.ckpt|${c#*|}" --resume "$f/$fixture.ckpt"
      fi
    done
  done
  echo "$progname: ${#numeric[@]} numeric, ${#choices[@]} choice and ${#texts[@]} text flags"
done

echo "$runs runs of $# programs, $failures failed"
[[ $failures -eq 0 ]]
