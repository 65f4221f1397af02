#!/usr/bin/env bash
# Regenerates the generated part of docs/comparison.md (between its
# "<!-- BEGIN generated -->" and "<!-- END generated -->" markers) and
# docs/figures/comparison/<world>.png: `flocksim compare` of every registered
# method (from `flocksim list`) on the four shared worlds of
# scenarios/baselines/compare/. Builds nothing.
#
#   scripts/comparison.sh [--runs N] [--quick] [--worlds "W ..."]
#
# --worlds: regenerate only these worlds' sections (of kim3d cheng2d
# open_migration); the others are kept as they are in the doc.
# --runs N: runs per method and world (default 100); --quick: 3 runs, for a
# check that the machinery works (the numbers then mean little).
# The binary: $FLOCKSIM_BIN, else build/release/flocksim.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
bin=${FLOCKSIM_BIN:-$root/build/release/flocksim}
runs=""
quick=0
worlds="kim3d cheng2d open_migration dense2d"
while [[ $# -gt 0 ]]; do
  case $1 in
    --runs) runs=${2:?--runs needs a number}; shift 2 ;;
    --quick) quick=1; shift ;;
    --worlds) worlds=${2:?--worlds needs a list}; shift 2 ;;
    *) echo "usage: $0 [--runs N] [--quick] [--worlds \"W ...\"]" >&2; exit 2 ;;
  esac
done
[[ -n $runs ]] || { [[ $quick == 1 ]] && runs=3 || runs=100; }
[[ -x $bin ]] || { echo "$0: no flocksim binary at $bin (build it, or set FLOCKSIM_BIN)" >&2; exit 2; }

# The registered methods: the names under "controllers:" in `flocksim list`.
methods=$("$bin" list | awk '/^controllers:/ {f = 1; next} /^[^ ]/ {f = 0} f && $1 != "success:" {print $1}' | paste -sd, -)
[[ -n $methods ]] || { echo "$0: $bin list names no method" >&2; exit 1; }

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir -p "$root/docs/figures/comparison"
for w in $worlds; do
  echo "== $w: $methods, $runs runs" >&2
  "$bin" compare "$root/scenarios/baselines/compare/$w.yaml" --methods "$methods" --runs "$runs" --out "$work/$w" >&2
  cp "$work/$w/comparison.png" "$root/docs/figures/comparison/$w.png"
done

/usr/bin/python3 - "$work" "$root/docs/comparison.md" "$runs" $worlds <<'PY'
import json, math, sys

work, doc, runs, worlds = sys.argv[1], sys.argv[2], sys.argv[3], sys.argv[4:]
BEGIN, END = "<!-- BEGIN generated -->", "<!-- END generated -->"
FIXED = {"method", "reason", "runs", "successes", "success_rate", "success_ci95_low", "success_ci95_high",
         "time_to_goal_mean_s", "time_to_goal_sd_s", "time_to_goal_runs", "min_interrobot_min_m",
         "min_interrobot_mean_m", "min_interrobot_sd_m", "robot_contacts_mean", "robot_contacts_sd",
         "runs_with_robot_contact", "obstacle_contacts_mean", "obstacle_contacts_sd", "runs_with_collision", "runs_diverged",
         "successes_no_contact", "failure_reasons",
         "min_clearance_min_m", "min_clearance_mean_m", "min_clearance_sd_m", "wall_per_run_s", "information"}


LABEL = {"swarm_safety_min_mean": "safety (run min)", "swarm_safety_obs_min_mean": "safety_obs (run min)",
         "swarm_order_final_mean": "order (end)", "swarm_union_final_mean": "union (end)",
         "swarm_largest_cluster_final_mean": "largest cluster (end)", "swarm_speed_mean_mps_mean": "speed (m/s)"}
SWARM = list(LABEL)

# Why a method cannot be collision-free on these worlds, by its paper (printed under a
# world's table for each method that had contacts there).
WHY = {
    "vicsek": "Vicsek particles have no avoidance, by the paper (Vicsek et al. 1995): each moves at a "
              "constant speed along its neighbours' mean heading plus noise, and nothing in the model "
              "senses a body or an obstacle.",
    "argos_flocking": "ARGoS's foot-bot flocking example has no obstacle avoidance (its controller sees "
                      "only the other robots' LEDs and a light) and keeps robots apart only by its "
                      "Lennard-Jones term, which the hysteretic turning rule does not always obey.",
}
SOFT = ("Not a limit of its model but no guarantee either: its separation is a soft term (a steering or "
        "velocity request under the world's acceleration limit), and at the tuned setting a close approach "
        "now and then goes unstopped, too rarely for the tune's 10-run trials and margin terms (docs/tune.md) to see.")
for m in ("olfati_saber", "reynolds", "vasarhelyi"):
    WHY[m] = SOFT
WHY["leader_flocking"] = (
    "Obstacle contacts: Kim's followers have no obstacle sensing, by the paper (only the leader has a sonar, "
    "docs/method-b.md §B.2), so a follower cutting toward its target can drive into an obstacle the leader went "
    "around, and that ends the run. Robot–robot contacts: the paper's agents are points; the separation that "
    "flocksim mode adds (docs/method-b.md §11) keeps d_s only from the robots a follower senses, and its "
    "tuned ranges are the best of the budget, not a guarantee.")


def num(v):
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


def f(v, digits=2, unit=""):
    return f"{v:.{digits}f}{unit}" if num(v) else "—"


def pm(row, mean, sd, digits=2, unit=""):
    m, s = row.get(mean), row.get(sd)
    return f"{m:.{digits}f} ± {s:.{digits}f}{unit}" if num(m) and num(s) else f(m, digits, unit)


def clearance(r):
    # A negative clearance is a body inside an obstacle: say so, do not print "-0.53".
    lo = r.get("min_clearance_min_m")
    if not num(lo):
        return "— (no obstacle in range)"
    worst = f"penetration {-lo:.2f} m" if lo < 0 else f"{lo:.2f} m"
    mean = r.get("min_clearance_mean_m")
    if num(mean) and mean < 0:
        return f"{worst}; mean penetration {-mean:.2f} m"
    return f"{worst}; {pm(r, 'min_clearance_mean_m', 'min_clearance_sd_m')} m"


parts = []
for w in worlds:
    data = json.load(open(f"{work}/{w}/comparison.json"))
    rows = data["rows"]
    # The swarm metrics every method has (docs/metrics.md §M); comparison.csv/json keep every column.
    extra = [c for c in data["columns"] if c["name"] in SWARM and any(num(r.get(c["name"])) for r in rows)]
    extra.sort(key=lambda c: SWARM.index(c["name"]))
    head = ["method", "success", "success with no contact", "failures (end_reason)", "time to goal",
            "closest c-c (min; mean ± sd)", "robot contacts/run",
            "obstacle contacts/run", "min clearance (min; mean ± sd)"] + [LABEL[c["name"]] for c in extra] + ["wall/run", "information"]
    lines = [f"### {data['scenario']} (`scenarios/baselines/compare/{w}.yaml`)", "",
             f"{data['runs']} runs per method, seed {data['seed']}.", "",
             "| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for r in rows:
        if r.get("reason"):
            cells = [f"`{r['method']}`", f"did not run: {r['reason']}"] + [""] * (len(head) - 3) + [r.get("information") or ""]
        else:
            cells = [f"`{r['method']}`",
                     f"{int(r['successes'])}/{int(r['runs'])} [{f(r['success_ci95_low'])}, {f(r['success_ci95_high'])}]",
                     f"{int(r['successes_no_contact'])}/{int(r['runs'])}",
                     r.get("failure_reasons") or "none",
                     pm(r, "time_to_goal_mean_s", "time_to_goal_sd_s", 1, " s"),
                     f"{f(r['min_interrobot_min_m'], 3)}; {pm(r, 'min_interrobot_mean_m', 'min_interrobot_sd_m', 3)} m",
                     pm(r, "robot_contacts_mean", "robot_contacts_sd", 1),
                     pm(r, "obstacle_contacts_mean", "obstacle_contacts_sd", 2),
                     clearance(r)]
            cells += [f(r.get(c["name"]), 3) for c in extra]
            cells += [f(1e3 * r["wall_per_run_s"], 1, " ms") if num(r.get("wall_per_run_s")) else "—", r.get("information") or ""]
        lines.append("| " + " | ".join(c.replace("|", "\\|") for c in cells) + " |")
    # Every method with contacts at its (tuned) setting says why it cannot be collision-free (issue 21).
    why = []
    for r in rows:
        if r.get("reason"):
            continue
        rc, oc = r.get("robot_contacts_mean") or 0, r.get("obstacle_contacts_mean") or 0
        if rc > 0 or oc > 0:
            why.append(f"* `{r['method']}`: {rc:.2f} robot–robot and {oc:.2f} robot–obstacle contact onsets per run "
                       f"(in {int(r['runs_with_robot_contact'])} and {int(r['runs_with_collision'])} of {int(r['runs'])} runs). "
                       + WHY.get(r["method"], "No reason in its model: the best setting the tuning budget found still has them."))
    if why:
        lines += ["", "Contacts at the tuned setting, and why they remain:", ""] + why
    lines += ["", f"![{w}](figures/comparison/{w}.png)", ""]
    parts.append("\n".join(lines))

text = open(doc).read()
if BEGIN not in text or END not in text:
    sys.exit(f"{doc}: the markers {BEGIN} and {END} are missing")
head, rest = text.split(BEGIN, 1)
old, tail = rest.split(END, 1)
# The sections of the worlds not regenerated stay as they are (--worlds).
ALL = ["kim3d", "cheng2d", "open_migration", "dense2d"]
kept = {}
for sec in ("\n" + old).split("\n### ")[1:]:
    for w in ALL:
        if f"(`scenarios/baselines/compare/{w}.yaml`)" in sec.split("\n", 1)[0]:
            kept[w] = "### " + sec.rstrip("\n") + "\n"
new = dict(zip(worlds, parts))
parts = [new[w] if w in new else kept[w] for w in ALL if w in new or w in kept]
generated = (f"\n<!-- written by scripts/comparison.sh --runs {runs}; do not edit by hand -->\n\n"
             + "\n".join(parts))
open(doc, "w").write(head + BEGIN + generated + END + tail)
print(f"updated {doc}", file=sys.stderr)
PY
