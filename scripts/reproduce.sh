#!/usr/bin/env bash
# The main job: build, run Kim (2023) scenario 1 once and as a 20-run
# Monte-Carlo batch, and print the result table. Outputs go to runs/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh release
bin=build/release/flocksim
"$bin" run scenarios/kim2023/scenario1.yaml --out runs/kim2023-scenario1
echo
"$bin" mc scenarios/kim2023/scenario1.yaml --runs 20 --out runs/kim2023-scenario1-mc
