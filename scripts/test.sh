#!/usr/bin/env bash
# Builds rockdem (Release, in build/; installs missing Debian packages first) and runs the whole
# test suite. This is the README's test command, and .ci/run calls it too.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

bash scripts/build.sh
ctest --test-dir build --output-on-failure -j2
