#!/usr/bin/env bash
# Regenerates docs/figures/ (the figures of docs/reproduction.md) and prints the
# numbers of its tables: one run of each paper scenario with its figures, and a
# 20-run Monte-Carlo batch of each.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh release
bin=build/release/flocksim
out=runs/reproduction
rm -rf "$out"
mkdir -p "$out" docs/figures

for i in 1 2 3 4; do
  "$bin" run "scenarios/kim2023/scenario$i.yaml" --out "$out/kim$i" --plot >/dev/null
  "$bin" mc "scenarios/kim2023/scenario$i.yaml" --runs 20 --out "$out/kim$i-mc" | sed -n 2p
  for f in paths3d views gathering clearance; do cp "$out/kim$i/figures/$f.png" "docs/figures/kim$i-$f.png"; done
done
for s in mobilesim migration; do
  "$bin" run "scenarios/cheng2020/$s.yaml" --out "$out/$s" --plot >/dev/null
  "$bin" mc "scenarios/cheng2020/$s.yaml" --runs 20 --out "$out/$s-mc" >/dev/null
  for f in trajectories graph_snapshots v_alpha v_beta headings speeds; do
    cp "$out/$s/figures/$f.png" "docs/figures/$s-$f.png"
  done
done

# The numbers of the tables, from the summaries just written.
/usr/bin/python3 - "$out" <<'PY'
import json, statistics, sys
out = sys.argv[1]
print("\nMethod B, 20 Monte-Carlo runs per scenario")
print("scenario | success | time to goal mean [s] | gathered fraction mean | min clearance [m] | wall per run [ms]")
for i in range(1, 5):
    m = json.load(open(f"{out}/kim{i}-mc/mc_summary.json"))
    print(f"{i} | {m['successes']}/{m['runs']} | {m['time_to_goal_s']['mean']:.1f} | "
          f"{m['gathered_fraction_mean']:.2f} | {m['min_clearance_m']['min']:.2f} | "
          f"{1000 * m['wall_time_s']['per_run_mean']:.2f}")
for s in ("mobilesim", "migration"):
    r = json.load(open(f"{out}/{s}/summary.json"))
    m = json.load(open(f"{out}/{s}-mc/mc_summary.json"))
    runs = m["per_run"]
    print(f"\nMethod A, {s} (seed {r['seed']})")
    print("initial V_alpha:", [round(v, 2) for v in r["initial_V_alpha"]])
    print("final V_alpha:", [round(v, 2) for v in r["final_V_alpha"]])
    print(f"heading spread {r['heading_spread_deg_final']:.1f} deg, polarisation {r['polarisation_final']:.3f}, "
          f"speed spread {1000 * r['speed_spread_final_mps']:.1f} mm/s of mean {1000 * r['mean_speed_final_mps']:.1f} mm/s, "
          f"spacing error {r['spacing_error_final_m']:.2f} m, contacts {r['collisions']} obstacle / {r['robot_contacts']} robot")
    print(f"20 runs: {sum(x['collisions'] > 0 for x in runs)} with obstacle contact, "
          f"{sum(x['robot_contacts'] > 0 for x in runs)} with robot contact, "
          f"max final V_alpha {max(max(x['final_V_alpha']) for x in runs):.1f}, "
          f"median heading spread {statistics.median(x['heading_spread_deg_final'] for x in runs):.1f} deg, "
          f"wall per run {1000 * m['wall_time_s']['per_run_mean']:.0f} ms")
PY

# Fig. 5's V_αk and Fig. 7's V_β peak against ours (the potentials table).
echo
/usr/bin/python3 scripts/paper_potentials.py "$out/mobilesim"
