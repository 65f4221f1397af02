#!/usr/bin/env bash
# Builds flocksim and runs the whole test suite twice: a Release build with
# warnings as errors (including the viewer's browser tests in headless
# Chromium), then an AddressSanitizer + UBSan build of the C++ suites (set
# FLOCKSIM_SKIP_SANITIZERS=1 to skip the second pass locally; that pass builds
# no flocksim-mpi and skips the `mpi` label, since Open MPI, not built for the
# sanitizers, keeps allocations LeakSanitizer reports); then fuzzes the
# scenario loader for 60 s (FLOCKSIM_SKIP_FUZZ=1 skips it; docs/fuzzing.md).
# The Release pass includes the `install` label: the build installed to a
# moved temporary prefix, and its Debian package installed with apt-get (only
# as root with CI=true, which .ci/run sets; otherwise ctest reports it skipped).
# Both reuse build/ci; the sanitizer pass leaves them out.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh ci --test
ctest --preset ci -j "$(nproc)"
if [ "${FLOCKSIM_SKIP_SANITIZERS:-0}" != "1" ]; then
  bash scripts/build.sh asan --test
  ctest --preset asan -j "$(nproc)" -LE "browser|soak|mpi|install|claims|python"
fi
if [ "${FLOCKSIM_SKIP_FUZZ:-0}" != "1" ]; then
  bash scripts/fuzz.sh 60
fi
