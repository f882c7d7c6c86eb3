#!/usr/bin/env bash
# ctest tutorials.snippets: every C++ block of the tutorial pages is a region of a source file
# that the test suite builds and runs, copied line for line.
#
#   bash check_snippets.sh DOCS_TUTORIALS_DIR           check every page (*.md)
#   bash check_snippets.sh --write DOCS_TUTORIALS_DIR   rewrite the pages' blocks from the sources
#
# In a page, a C++ block is preceded by the line
#   <!-- snippet: src/FILE NAME -->
# and holds the lines of src/FILE between the two lines `// [NAME]` (any indentation), less
# their common indentation and less the marker lines of other regions within. A ```cpp block
# without that line, a marker that appears other than twice in its file, a missing file or a
# block that differs from its region fails the check, with a diff.
set -uo pipefail
write=0
if [[ ${1:-} == --write ]]; then
  write=1
  shift
fi
dir=${1:?usage: check_snippets.sh [--write] DOCS_TUTORIALS_DIR}
failures=0
blocks=0
scratch=$(mktemp -d "${TMPDIR:-/tmp}/rockdem-snippets.XXXXXX")
trap 'rm -rf "$scratch"' EXIT

# region FILE NAME: the region's lines, dedented, on stdout; status 1 if the markers are not two.
region() {
  awk -v name="$2" '
    function marker(line) { return line ~ /^[ \t]*\/\/ \[[^]]+\][ \t]*$/ }
    function this(line) { sub(/^[ \t]*\/\/ \[/, "", line); sub(/\][ \t]*$/, "", line); return line }
    marker($0) && this($0) == name { marks++; next }
    marks == 1 && !marker($0) { lines[n++] = $0 }
    END {
      if (marks != 2) exit 1
      indent = -1
      for (i = 0; i < n; i++) {
        if (lines[i] ~ /^[ \t]*$/) continue
        match(lines[i], /^[ ]*/)
        if (indent < 0 || RLENGTH < indent) indent = RLENGTH
      }
      for (i = 0; i < n; i++) print (lines[i] ~ /^[ \t]*$/ ? "" : substr(lines[i], indent + 1))
    }' "$1"
}

for page in "$dir"/*.md; do
  name=$(basename "$page")
  expected=$scratch/$name
  : >"$expected"
  lineno=0 pending="" in_block=0 replaced=0
  while IFS= read -r line || [[ -n $line ]]; do
    lineno=$((lineno + 1))
    if [[ $in_block -eq 1 ]]; then
      if [[ $line == '```' ]]; then
        in_block=0 replaced=0
        printf '%s\n' "$line" >>"$expected"
      elif [[ $replaced -eq 0 ]]; then
        printf '%s\n' "$line" >>"$expected"
      fi
      continue
    fi
    printf '%s\n' "$line" >>"$expected"
    if [[ $line =~ ^\<!--\ snippet:\ ([^ ]+)\ (.+)\ --\>$ ]]; then
      pending="${BASH_REMATCH[1]} ${BASH_REMATCH[2]}"
      continue
    fi
    if [[ $line == '```'* ]]; then
      in_block=1
      if [[ $line == '```cpp' ]]; then
        blocks=$((blocks + 1))
        read -r src region_name <<<"$pending"
        if [[ -z $pending ]]; then
          echo "FAIL $name:$lineno: a C++ block without a '<!-- snippet: src/FILE NAME -->' line"
          failures=$((failures + 1))
        elif [[ ! -f $dir/$src ]]; then
          echo "FAIL $name:$lineno: $src does not exist"
          failures=$((failures + 1))
        elif ! region "$dir/$src" "$region_name" >>"$expected"; then
          echo "FAIL $name:$lineno: $src has not exactly two '// [$region_name]' lines"
          failures=$((failures + 1))
        else
          replaced=1
        fi
      fi
      pending=""
      continue
    fi
    [[ -n ${line//[[:space:]]/} ]] && pending="" # the marker must come right before its block
  done <"$page"
  if [[ $in_block -eq 1 ]]; then
    echo "FAIL $name: a code block that is not closed"
    failures=$((failures + 1))
  elif ! cmp -s "$page" "$expected"; then
    if [[ $write -eq 1 ]]; then
      cp "$expected" "$page"
      echo "rewrote the C++ blocks of $name"
    else
      echo "FAIL $name: C++ blocks differ from their sources (rewrite them with --write):"
      diff -u --label "$name" --label "$name from the sources" "$page" "$expected"
      failures=$((failures + 1))
    fi
  fi
done
echo "$blocks C++ blocks checked, $failures failed"
[[ $blocks -gt 0 && $failures -eq 0 ]]
