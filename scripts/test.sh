#!/usr/bin/env bash
# Builds flocksim and runs the whole test suite twice: a Release build with
# warnings as errors, then an AddressSanitizer + UBSan build (set
# FLOCKSIM_SKIP_SANITIZERS=1 to skip the second pass locally).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh ci
ctest --preset ci -j "$(nproc)"
if [ "${FLOCKSIM_SKIP_SANITIZERS:-0}" != "1" ]; then
  bash scripts/build.sh asan
  ctest --preset asan -j "$(nproc)"
fi
