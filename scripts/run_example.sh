#!/usr/bin/env bash
# Builds the paper_ucs example (Release, in build/; installs missing Debian packages first) and
# runs it, writing its results to out/paper_ucs. Extra arguments are passed to paper_ucs.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

bash scripts/build.sh --target paper_ucs
mkdir -p out
build/examples/paper_ucs --out out/paper_ucs "$@"
