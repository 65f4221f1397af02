#!/usr/bin/env bash
# Method B's robot-robot contacts (docs/method-b.md §11, issue 21): `flocksim mc`
# of each Kim scenario and of the two 3D compare worlds (0.5 m bodies), with
# the separation on (flocksim mode, the default) and, for the "before" column,
# off. Prints one line per scenario and setting: successes, contact onsets
# over all runs, runs with a contact, closest centres, mean time to goal.
#
#   scripts/method_b_contacts.sh [--runs N] [--only on|off] [--bin PATH]
#
# --runs N: runs per scenario (default 200, seeds batch_run_seed(1, i), the
# same as `flocksim mc --runs N`); --only: one setting only. The binary:
# --bin, else $FLOCKSIM_BIN, else build/release/flocksim. THREADS (default 2)
# is passed to mc; results do not depend on it. Builds nothing.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
bin=${FLOCKSIM_BIN:-$root/build/release/flocksim}
runs=200
only=""
while [[ $# -gt 0 ]]; do
  case $1 in
    --runs) runs=${2:?--runs needs a number}; shift 2 ;;
    --only) only=${2:?--only needs on or off}; shift 2 ;;
    --bin) bin=${2:?--bin needs a path}; shift 2 ;;
    *) echo "usage: $0 [--runs N] [--only on|off] [--bin PATH]" >&2; exit 2 ;;
  esac
done
[[ -x $bin ]] || { echo "$0: no flocksim binary at $bin (build it, or set FLOCKSIM_BIN / --bin)" >&2; exit 2; }
[[ -z $only || $only == on || $only == off ]] || { echo "$0: --only takes on or off" >&2; exit 2; }

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
scenarios="kim2023/scenario1 kim2023/scenario2 kim2023/scenario3 kim2023/scenario4 baselines/compare/kim3d baselines/compare/open_migration"
settings=${only:-off on}
printf '%-34s %-10s %9s %9s %12s %12s %10s %13s\n' scenario separation success contacts contact_runs closest_m ttg_mean_s obstacle_runs
for s in $scenarios; do
  for sep in $settings; do
    # "off" is flocksim mode before issue 21: no separation, the leader moves at once.
    extra=()
    [[ $sep == off ]] && extra=(--set leader_flocking.separation.enabled=off --set leader_flocking.separation.leader_lockstep=off)
    out="$work/${s//\//_}-$sep"
    nice -n 10 "$bin" mc "$root/scenarios/$s.yaml" --runs "$runs" --threads "${THREADS:-2}" "${extra[@]}" \
      --out "$out" >/dev/null
    /usr/bin/python3 - "$out/mc_summary.json" "$s" "$sep" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
rc = j["robot_contacts"]
ttg = j.get("time_to_goal_s") or j.get("ttg") or {}
mean = ttg.get("mean") if isinstance(ttg, dict) else None
closest = j.get("min_interrobot_m")
closest = closest.get("min") if isinstance(closest, dict) else closest
fmt = lambda v, d: f"{v:.{d}f}" if isinstance(v, (int, float)) else "-"
print(f"{sys.argv[2]:<34} {sys.argv[3]:<10} {j['successes']:>4}/{j['runs']:<4} {rc['total']:>9} "
      f"{rc['runs_with_contact']:>12} {fmt(closest, 3):>12} {fmt(mean, 1):>10} {j['runs_with_collision']:>13}")
PY
  done
done
