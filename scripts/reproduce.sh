#!/usr/bin/env bash
# The main job: build, then
#  * Kim (2023) scenario 1 once (figures + replay) and as a 20-run Monte-Carlo
#    batch (figures), printing the result table;
#  * Cheng & Wang (2020) MobileSim experiment once (figures + replay).
# Outputs go to runs/; open runs/*/replay.html in a browser.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh release
bin=build/release/flocksim
"$bin" run scenarios/kim2023/scenario1.yaml --out runs/kim2023-scenario1 --plot
"$bin" view runs/kim2023-scenario1
echo
"$bin" mc scenarios/kim2023/scenario1.yaml --runs 20 --out runs/kim2023-scenario1-mc --plot
echo
"$bin" run scenarios/cheng2020/mobilesim.yaml --out runs/cheng2020-mobilesim --plot
"$bin" view runs/cheng2020-mobilesim
echo
echo "figures: runs/*/figures/   replays: runs/kim2023-scenario1/replay.html, runs/cheng2020-mobilesim/replay.html"
