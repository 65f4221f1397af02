#!/usr/bin/env bash
# Method B with big swarms (docs/method-b.md "Big swarms"): scenario 1's world
# with N robots, the deployment cube grown at constant density
# (half width 5·((N − 1)/9)^(1/3) m), scaled_timeouts on.
# Usage: scripts/method_b_scale.sh [N...]   (default: 30 100 300; RUNS=20)
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${FLOCKSIM:-build/release/flocksim}
runs=${RUNS:-20}
for n in "${@:-30 100 300}"; do
  for m in $n; do
    hw=$(python3 -c "print(round(5*(($m-1)/9)**(1/3), 2))")
    echo "N=$m follower_half_width=$hw runs=$runs"
    "$bin" mc scenarios/kim2023/scenario1.yaml --runs "$runs" --threads "${THREADS:-2}" \
      --set swarm.count="$m" --set swarm.deployment.follower_half_width="$hw" \
      --set leader_flocking.scaled_timeouts=on --out "runs/method-b-scale-n$m"
  done
done
