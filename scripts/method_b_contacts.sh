#!/usr/bin/env bash
# Method B's robot-robot contacts (docs/method-b.md §11, issue 21): `flocksim mc`
# of each Kim scenario and of the two 3D compare worlds (0.5 m bodies), with
# the separation on (flocksim mode, the default) and, for the "before" column,
# off. Prints a markdown table, one row per scenario and setting: successes
# (and how the others ended), contact onsets over all runs (runs with one),
# closest centres, mean time to goal and its change against "off", obstacle
# contact runs.
#
#   scripts/method_b_contacts.sh [--runs N] [--only on|off] [--bin PATH] [--write-docs]
#
# --runs N: runs per scenario (default 200, seeds batch_run_seed(1, i), the
# same as `flocksim mc --runs N`); --only: one setting only. --write-docs
# replaces the table between the method_b_contacts markers of
# docs/method-b.md (needs both settings). The binary: --bin, else
# $FLOCKSIM_BIN, else build/release/flocksim. THREADS (default 2) is passed
# to mc; results do not depend on it. Builds nothing.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
bin=${FLOCKSIM_BIN:-$root/build/release/flocksim}
runs=200
only=""
write_docs=0
while [[ $# -gt 0 ]]; do
  case $1 in
    --runs) runs=${2:?--runs needs a number}; shift 2 ;;
    --only) only=${2:?--only needs on or off}; shift 2 ;;
    --bin) bin=${2:?--bin needs a path}; shift 2 ;;
    --write-docs) write_docs=1; shift ;;
    *) echo "usage: $0 [--runs N] [--only on|off] [--bin PATH] [--write-docs]" >&2; exit 2 ;;
  esac
done
[[ -x $bin ]] || { echo "$0: no flocksim binary at $bin (build it, or set FLOCKSIM_BIN / --bin)" >&2; exit 2; }
[[ -z $only || $only == on || $only == off ]] || { echo "$0: --only takes on or off" >&2; exit 2; }
[[ $write_docs == 0 || -z $only ]] || { echo "$0: --write-docs needs both settings (no --only)" >&2; exit 2; }

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
scenarios="kim2023/scenario1 kim2023/scenario2 kim2023/scenario3 kim2023/scenario4 baselines/compare/kim3d baselines/compare/open_migration"
settings=${only:-off on}
for s in $scenarios; do
  for sep in $settings; do
    # "off" is flocksim mode before issue 21: no separation, the leader moves at once.
    extra=()
    [[ $sep == off ]] && extra=(--set leader_flocking.separation.enabled=off --set leader_flocking.separation.leader_lockstep=off)
    nice -n 10 "$bin" mc "$root/scenarios/$s.yaml" --runs "$runs" --threads "${THREADS:-2}" --quiet "${extra[@]}" \
      --out "$work/${s//\//_}-$sep" >/dev/null
  done
done
table="$work/table.md"
/usr/bin/python3 - "$work" "$runs" "$scenarios" "$settings" >"$table" <<'PY'
import json, os, sys
work, runs, scenarios, settings = sys.argv[1], sys.argv[2], sys.argv[3].split(), sys.argv[4].split()
label = {"kim2023/scenario1": "Kim 1 (N = 10)", "kim2023/scenario2": "Kim 2 (N = 5)", "kim2023/scenario3": "Kim 3 (N = 7)",
         "kim2023/scenario4": "Kim 4 (N = 3)", "baselines/compare/kim3d": "compare kim3d (N = 10)",
         "baselines/compare/open_migration": "compare open_migration (N = 12)"}
print("| scenario | separation | success | robot contact onsets (runs with one) | closest centres | mean time to goal | obstacle contact (runs) |")
print("|---|---|---|---|---|---|---|")
totals = {}
for s in scenarios:
    ttg = {}
    for sep in settings:
        j = json.load(open(os.path.join(work, s.replace("/", "_") + "-" + sep, "mc_summary.json")))
        rc, t = j["robot_contacts"], j["time_to_goal_s"]
        ttg[sep] = t["mean"] if isinstance(t, dict) else None
        others = ", ".join(f"{n} {r}" for r, n in sorted(j["end_reasons"].items()) if r != "goal")
        success = f"{j['successes']}/{j['runs']}" + (f" ({others})" if others else "")
        closest = j["min_interrobot_m"]
        closest = closest.get("min") if isinstance(closest, dict) else closest
        time = f"{ttg[sep]:.1f} s" if ttg[sep] is not None else "-"
        if sep == "on" and ttg.get("off"):
            time += f" ({100 * (ttg['on'] / ttg['off'] - 1):+.1f} %)"
        print(f"| {label.get(s, s)} | {sep} | {success} | {rc['total']} ({rc['runs_with_contact']}) | {closest:.3f} m | {time} | {j['runs_with_collision']} |")
        tot = totals.setdefault(sep, [0, 0, 0, 0])
        tot[0] += j["runs"]; tot[1] += j["successes"]; tot[2] += rc["total"]; tot[3] += rc["runs_with_contact"]
for sep, (n, ok, onsets, with_contact) in totals.items():
    print(f"\nseparation {sep}: {ok}/{n} successful runs, {onsets} contact onsets in {with_contact} runs", file=sys.stderr)
PY
cat "$table"
if [[ $write_docs == 1 ]]; then
  doc="$root/docs/method-b.md"
  /usr/bin/python3 - "$doc" "$table" "$runs" <<'PY'
import re, sys
doc, table, runs = sys.argv[1], open(sys.argv[2]).read(), sys.argv[3]
text = open(doc).read()
begin, end = "<!-- method_b_contacts:begin -->", "<!-- method_b_contacts:end -->"
if begin not in text or end not in text:
    sys.exit(f"{doc}: no {begin} … {end} block to replace")
head, rest = text.split(begin, 1)
_, tail = rest.split(end, 1)
note = f"<!-- written by scripts/method_b_contacts.sh --runs {runs} --write-docs -->\n"
open(doc, "w").write(head + begin + "\n" + note + table + end + tail)
PY
  echo "wrote the table into $doc" >&2
fi
