#!/usr/bin/env bash
# Builds flocksim (warnings as errors) and runs the whole test suite.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh ci
ctest --preset ci -j "$(nproc)"
