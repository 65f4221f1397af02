#!/usr/bin/env bash
# Runs the viewer's browser tests: builds the bundle (viewer/build.sh), checks
# that Chromium is there, then `node --test` over tests/browser/test_*.mjs.
# Node 20's `node --test DIR` only picks up test-*/*.test.*/*_test.* names,
# so the files are passed explicitly.
#
# Environment (all optional): FLOCKSIM_CLI (the flocksim binary; default
# build/release/flocksim or the newest build/*/flocksim), FLOCKSIM_REPLAY (a
# Method B replay page to test), FLOCKSIM_ARTIFACT_DIR (screenshots; default
# tests/browser/artifacts/), FLOCKSIM_CHROMIUM (default /usr/bin/chromium),
# FLOCKSIM_PYTHON (default /usr/bin/python3), FLOCKSIM_KEEP_TMP (keep the
# generated run directories and pages).
#
# Software WebGL (headless Chromium has no GPU here) shares the CPU with
# everything else: run this serially, not next to other heavy tests.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
repo="$(cd "$here/../.." && pwd)"

bash "$repo/viewer/build.sh"

chromium="${FLOCKSIM_CHROMIUM:-/usr/bin/chromium}"
if [[ ! -x "$chromium" ]]; then
  echo "tests/browser/run.sh: no Chromium at $chromium; install it with: apt-get install -y chromium" >&2
  echo "(or set FLOCKSIM_CHROMIUM to a Chromium or Chrome binary)" >&2
  exit 1
fi
python="${FLOCKSIM_PYTHON:-/usr/bin/python3}"
if ! "$python" -c 'import yaml' 2>/dev/null; then
  echo "tests/browser/run.sh: $python cannot import yaml; install it with: apt-get install -y python3-yaml" >&2
  exit 1
fi

cd "$repo"
exec node --test tests/browser/test_*.mjs
