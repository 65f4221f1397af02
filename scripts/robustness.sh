#!/usr/bin/env bash
# Regenerates docs/robustness.md and docs/figures/robustness.png: Method B
# success and time to goal against process noise, message loss, sensor noise,
# disabled followers and a lost leader; Method A contacts and spacing error
# against sonar noise and T_share. The sweeps start afresh, so every number
# and timing comes from this run (cell files of another build are refused
# anyway); FLOCKSIM_RESUME=1 instead keeps the cells under
# runs/robustness/ and finishes an interrupted report.
# Usage: bash scripts/robustness.sh [RUNS_B] [RUNS_A]   (defaults 100, 40)
set -euo pipefail
cd "$(dirname "$0")/.."
runs_b="${1:-100}"
runs_a="${2:-40}"
bash scripts/build.sh release >/dev/null
bin=build/release/flocksim
out=runs/robustness
[ "${FLOCKSIM_RESUME:-0}" = "1" ] || rm -rf "$out"
threads="$(nproc)"
sweep() {  # NAME SCENARIO RUNS ARGS...
  local name="$1" scenario="$2" runs="$3"
  shift 3
  "$bin" sweep "$scenario" "$@" --runs "$runs" --seed 1 --threads "$threads" --out "$out/$name" >/dev/null
  echo "swept $name"
}
s1=scenarios/kim2023/scenario1.yaml
loss=scenarios/faults/follower-loss.yaml
sweep b-process-noise "$s1" "$runs_b" --param swarm.process_noise_sigma=0,0.25,0.5,1.0,1.5
sweep b-message-loss "$s1" "$runs_b" --param comms.loss_probability=0,0.1,0.3,0.5
sweep b-sensor-noise "$s1" "$runs_b" --param faults.sensor_noise.neighbour_sigma=0,0.5,1.0,2.0
for k in 0 1 2; do
  case $k in
    0) disable='[]' ;;
    1) disable='[{robot: 2, time: 60}]' ;;
    2) disable='[{robot: 2, time: 60}, {robot: 5, time: 120}]' ;;
  esac
  sweep "b-disabled-$k" "$loss" "$runs_b" --set "faults.disable=$disable" \
    --param leader_flocking.roster_timeout_steps=0,30 --param leader_flocking.parent_heartbeat=off,on
done
sweep b-leader-loss scenarios/faults/leader-loss.yaml "$runs_b" --param leader_flocking.leader_silent=stop,cohere
ms=scenarios/cheng2020/mobilesim.yaml
sweep a-sonar-noise "$ms" "$runs_a" --param faults.sensor_noise.sonar_sigma=0,0.02,0.05,0.1,0.2
sweep a-share-period "$ms" "$runs_a" --param sa_flocking.share_period=0.5,1,2,4
/usr/bin/python3 scripts/robustness_report.py "$out" docs/robustness.md docs/figures/robustness.png \
  --command "bash scripts/robustness.sh $runs_b $runs_a"
