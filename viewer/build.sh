#!/usr/bin/env bash
# Builds viewer/dist/viewer.js: one minified IIFE with three.js, the viewer
# and its stylesheet, which `flocksim view` inlines into replay pages.
# Installs the pinned npm packages first when node_modules is missing or older
# than package-lock.json (npm ci rewrites node_modules/.package-lock.json).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")"

for tool in node npm; do
  if ! command -v "$tool" >/dev/null 2>&1; then
    echo "viewer/build.sh: $tool is missing; install Node.js 20 and npm (Debian: apt-get install -y nodejs npm)" >&2
    exit 1
  fi
done

if [[ ! -f node_modules/.package-lock.json || package-lock.json -nt node_modules/.package-lock.json ]]; then
  # No install scripts are needed (esbuild finds its binary in its @esbuild/* package without one).
  npm ci --no-audit --no-fund --ignore-scripts
fi

mkdir -p dist
node_modules/.bin/esbuild src/main.js \
  --bundle --minify --format=iife --target=es2022 \
  --loader:.css=text --legal-comments=eof --log-level=warning \
  --outfile=dist/viewer.js
echo "viewer/build.sh: wrote $(pwd)/dist/viewer.js ($(wc -c <dist/viewer.js) bytes)"
