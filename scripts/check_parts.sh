#!/usr/bin/env bash
# Fails when a build leaves out a part CI must test (scripts/test.sh runs it in
# CI mode, CI=true): MPI (test_mpi), the Python module (pytest, examples, the
# install test's Python part), the browser tests, tune (pagmo2) and the viewer bundle.
# Reads BUILD_DIR/flocksim_parts.txt, the configure summary
# (cmake/configure_summary.cmake). Usage: check_parts.sh BUILD_DIR
set -euo pipefail
build=$1
root=$(cd "$(dirname "$0")/.." && pwd)
parts=$build/flocksim_parts.txt
[ -f "$parts" ] || { echo "check_parts.sh: no $parts (configure $build first)" >&2; exit 1; }
missing=0
# The bundle is built after the configure (scripts/build.sh), so it is checked as a file.
if [ ! -f "$root/viewer/dist/viewer.js" ]; then
  echo "check_parts.sh: CI must test the viewer, but viewer/dist/viewer.js was not built" >&2
  missing=1
fi
for part in mpi python browser tune; do
  line=$(grep "^$part " "$parts" || true)
  if [ "$(echo "$line" | cut -d' ' -f2)" != yes ]; then
    echo "check_parts.sh: CI must test '$part', which $build leaves out: ${line#"$part no "}" >&2
    missing=1
  fi
done
[ "$missing" = 0 ] && echo "check_parts.sh: every part CI must test is built in $build"
exit "$missing"
