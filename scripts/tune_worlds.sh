#!/usr/bin/env bash
# Puts every method at its tuned best on the four shared compare worlds
# (scenarios/baselines/compare/, docs/comparison.md "Tuning"): `flocksim tune`
# of each applicable method on each world with the SAME budget, the default
# objective (docs/tune.md: success x safety x margins x order x union x speed) and the
# same fixed seeds, then writes each best into the world's `compare:` section
# (tune's best.yaml entry) with the exact tune command as a comment above it.
#
#   scripts/tune_worlds.sh [--only "WORLD:METHOD ..."] [--out DIR] [--no-write] [--list] [--summary] [--check]
#
# --only: these combos of the table below (default: all); --out: where the
# tunes' directories go (default runs/tune_worlds; a rerun resumes the tunes
# found there, docs/tune.md "Resuming"); --no-write: tune, leave the worlds
# alone; --list: print the combos' tune commands and exit; --summary: print
# the markdown table of the finished tunes in DIR (the start and the best on
# the held-out runs, docs/comparison.md "Untuned and tuned") and exit;
# --check: exit 1 unless every combo's entry in its world carries, as its
# `# tune:` comment, the command this table gives (ctest tune_worlds_entries).
# The binary: $FLOCKSIM_BIN, else build/release/flocksim; threads: $THREADS (2).
#
# The budget, the same for every combo (fairness: every method gets as many
# batches of as many runs on the same seeds):
#   BUDGET=80 trials (the start point included) x RUNS=10 runs per trial,
#   seed 1 (run i of every trial of every method: batch_run_seed(1, i)),
#   then the start and the best re-run on HOLDOUT=20 held-out runs
#   (docs/tune.md --holdout): 80 x 10 + 2 x 20 = 840 runs per combo. The held-out
#   runs decide what is written: the best, unless its held-out objective is
#   below the start's (an overfit to the tuning seeds), then the start's values.
#
# The keys (2-4 per method, the ones that decide success and safety at the
# world's scale; ranges in SI units, log for gains and time constants). Each
# combo pins its start with --set (a --set of a tuned key only moves the start
# point, docs/tune.md), so the command in the world's comment reproduces the
# tune on the file as it stands after tuning too. The starts are the untuned
# entry's values (or the method's default).
#   olfati_saber  c1_gamma (navigation), c1_alpha (flocking), c1_beta (obstacle)
#                 gains of Algorithm 3 (the distances d, r, d', r' are tied by
#                 r > d, r' > d' and stay the world's; open_migration has no
#                 obstacle, so no c1_beta)
#   reynolds      look_ahead (avoidance cylinder length, s), avoid_margin (its
#                 radius beyond the body), scale (body scale: the separation /
#                 alignment / cohesion radii), w_sep; open_migration has no
#                 obstacle: scale, w_sep, w_coh. Its
#                 obstacle sensor must reach look_ahead·max_speed + body +
#                 margin, so it is fixed at Kim's leader's 40 m sonar in the
#                 3D worlds (8 m untuned: look-ahead at most 2.3 s) and 2 m
#                 in the 2D ones (1 m untuned)
#   vasarhelyi    p_rep (repulsion gain), r0_rep (repulsion range), with
#                 SwarmLab's attraction on (issue 21's setting); 3D worlds add
#                 c_frict (alignment), 2D worlds r0_shill and v_shill (the
#                 obstacle stand-off and the shill speed: the default 13.6 m/s
#                 is a drone's, against 0.1 m/s robots here; start 2, the
#                 box's top)
#   sa_flocking   c_agent.speed (the lead's speed), desired_spacing, obstacle_range
#   vicsek        eta (noise), swarm.comm_range (the interaction radius r);
#                 no goal-seeking and no avoidance, by the paper
#   argos_flocking target_distance (D), gain (G) of its Lennard-Jones flocking
#                 (the worlds have no light, so its light term is zero: no
#                 goal-seeking, and no obstacle avoidance, by the ARGoS example)
#   leader_flocking follower_range, leader_range, sonar_range (Kim's documented
#                 ranges, docs/method-b.md §B.2/§B.6); in the 2D worlds at the
#                 baselines' 0.1 m/s (swarm.max_speed, leader_max_speed; the
#                 untuned entry ran Kim's 3 m/s among 0.165 m bodies)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
bin=${FLOCKSIM_BIN:-$root/build/release/flocksim}
threads=${THREADS:-2}
BUDGET=80
RUNS=10
HOLDOUT=20
SEED=1
out=$root/runs/tune_worlds
only=""
write=1
list=0
summary=0
check=0
while [[ $# -gt 0 ]]; do
  case $1 in
    --only) only=${2:?--only needs a list}; shift 2 ;;
    --out) out=${2:?--out needs a directory}; shift 2 ;;
    --no-write) write=0; shift ;;
    --list) list=1; shift ;;
    --summary) summary=1; shift ;;
    --check) check=1; shift ;;
    *) echo "usage: $0 [--only \"WORLD:METHOD ...\"] [--out DIR] [--no-write] [--list] [--summary] [--check]" >&2; exit 2 ;;
  esac
done
if [[ $summary == 1 ]]; then
  /usr/bin/python3 - "$out" <<'PY'
import glob, json, os, sys

out = sys.argv[1]
order = ["kim3d", "open_migration", "cheng2d", "dense2d"]
rows = []
for f in glob.glob(f"{out}/*/tune.json"):
    d = json.load(open(f))
    w = os.path.basename(os.path.dirname(f)).rsplit("-", 1)[0]
    rows.append((order.index(w) if w in order else 99, w, d))
rows.sort(key=lambda r: (r[0], r[2]["method"]))


def cell(h, runs):
    g = h["figures"]
    ttg = f"{g['ttg_mean']:.0f} s" if g.get("ttg_mean") is not None else "—"
    return (f"{g['success_rate'] * runs:.0f}/{runs}", f"{g['robot_contacts_mean']:.2f}",
            f"{g['collisions_total'] / runs:.2f}", ttg, f"{h['objective']:.3f}")


print("| world | method | keys tuned: start → best | success | robot contacts/run | obstacle contacts/run | time to goal | objective |")
print("|---|---|---|---|---|---|---|---|")
for _, w, d in rows:
    h = d["holdout"]
    n = h["runs"]
    keys = "; ".join(f"`{p['key'].split('.', 1)[1] if p['key'].startswith(d['method'] + '.') else p['key']}` {p['start']} → {p['best']}"
                     for p in d["params"])
    s, b = cell(h["start"], n), cell(h["best"], n)
    if h["best"]["objective"] < h["start"]["objective"]:
        keys += " (the world keeps the start: the best is worse held out)"
    print(f"| {w} | `{d['method']}` | {keys} | " + " | ".join(f"{x} → {y}" for x, y in zip(s, b)) + " |")
PY
  exit 0
fi
[[ $list == 1 || $check == 1 || -x $bin ]] || { echo "$0: no flocksim binary at $bin (build it, or set FLOCKSIM_BIN)" >&2; exit 2; }

# WORLD METHOD | the tune arguments (--param ranges, then the start and any fixed key as --set).
# Sa_flocking, vicsek and argos_flocking are planar: they run on the 2D worlds only.
combos() {
  cat <<'EOF'
kim3d olfati_saber | --param olfati_saber.c1_gamma=0.5:20:log --param olfati_saber.c1_alpha=0.3:30:log --param olfati_saber.c1_beta=2:200:log --set olfati_saber.c1_gamma=5 --set olfati_saber.c1_alpha=3 --set olfati_saber.c1_beta=20
kim3d reynolds | --param reynolds.look_ahead=1:12:log --param reynolds.avoid_margin=0.2:3:log --param reynolds.scale=1:6 --param reynolds.w_sep=0.5:5 --set reynolds.look_ahead=2 --set reynolds.avoid_margin=0.5 --set reynolds.scale=2 --set reynolds.w_sep=1.5 --set swarm.ideal_sensor_range=40
kim3d vasarhelyi | --param vasarhelyi.p_rep=0.01:2:log --param vasarhelyi.r0_rep=1:10 --param vasarhelyi.c_frict=0.01:1:log --set vasarhelyi.attraction=on --set vasarhelyi.p_rep=0.03 --set vasarhelyi.r0_rep=10 --set vasarhelyi.c_frict=0.05
kim3d leader_flocking | --param leader_flocking.follower_range=6:15 --param leader_flocking.leader_range=16:30 --param leader_flocking.sonar_range=40:80 --set leader_flocking.follower_range=10 --set leader_flocking.leader_range=20 --set leader_flocking.sonar_range=40
open_migration olfati_saber | --param olfati_saber.c1_gamma=0.5:20:log --param olfati_saber.c1_alpha=0.3:30:log --set olfati_saber.c1_gamma=5 --set olfati_saber.c1_alpha=3
open_migration reynolds | --param reynolds.scale=1:6 --param reynolds.w_sep=0.5:5 --param reynolds.w_coh=0.2:3 --set reynolds.scale=2 --set reynolds.w_sep=1.5 --set reynolds.w_coh=1
open_migration vasarhelyi | --param vasarhelyi.p_rep=0.01:2:log --param vasarhelyi.r0_rep=1:10 --param vasarhelyi.c_frict=0.01:1:log --set vasarhelyi.attraction=on --set vasarhelyi.p_rep=0.03 --set vasarhelyi.r0_rep=10 --set vasarhelyi.c_frict=0.05
open_migration leader_flocking | --param leader_flocking.follower_range=6:15 --param leader_flocking.leader_range=16:30 --set leader_flocking.follower_range=10 --set leader_flocking.leader_range=20
EOF
  for w in cheng2d dense2d; do
    cat <<EOF
$w sa_flocking | --param sa_flocking.c_agent.speed=0.015:0.05 --param sa_flocking.desired_spacing=0.6:1.5 --param sa_flocking.obstacle_range=0.4:1.5 --set sa_flocking.c_agent.speed=0.03 --set sa_flocking.desired_spacing=1 --set sa_flocking.obstacle_range=1
$w olfati_saber | --param olfati_saber.c1_gamma=0.5:20:log --param olfati_saber.c1_alpha=0.3:30:log --param olfati_saber.c1_beta=2:200:log --set olfati_saber.c1_gamma=5 --set olfati_saber.c1_alpha=3 --set olfati_saber.c1_beta=20
$w vicsek | --param vicsek.eta=0:3 --param swarm.comm_range=0.3:3 --set vicsek.eta=2 --set swarm.comm_range=1
$w reynolds | --param reynolds.look_ahead=1:12:log --param reynolds.avoid_margin=0.05:0.5 --param reynolds.scale=0.2:1.2 --param reynolds.w_sep=0.5:5 --set reynolds.look_ahead=2 --set reynolds.avoid_margin=0.2 --set reynolds.scale=0.4 --set reynolds.w_sep=1.5 --set swarm.ideal_sensor_range=2
$w vasarhelyi | --param vasarhelyi.p_rep=0.01:2:log --param vasarhelyi.r0_rep=0.3:2 --param vasarhelyi.r0_shill=0.05:0.6 --param vasarhelyi.v_shill=0.02:2:log --set vasarhelyi.attraction=on --set vasarhelyi.p_rep=0.03 --set vasarhelyi.r0_rep=1 --set vasarhelyi.r0_shill=0.3 --set vasarhelyi.v_shill=2
$w argos_flocking | --param argos_flocking.target_distance=0.3:1.5 --param argos_flocking.gain=0.02:0.5:log --set argos_flocking.target_distance=0.75 --set argos_flocking.gain=0.1
$w leader_flocking | --param leader_flocking.follower_range=1.5:3.5 --param leader_flocking.leader_range=3.6:8 --param leader_flocking.sonar_range=10:20 --set swarm.max_speed=0.1 --set swarm.leader_max_speed=0.1 --set leader_flocking.follower_range=3 --set leader_flocking.leader_range=4 --set leader_flocking.sonar_range=10
EOF
  done
}

selected() {  # the combos of the table that --only names (all without it)
  combos | while IFS='|' read -r head args; do
    read -r w m <<<"$head"
    if [[ -z $only || " $only " == *" $w:$m "* ]]; then echo "$w $m|$args"; fi
  done
}

# The command as it is written into the world (no --threads/--out: they do not change the result).
command_text() {  # WORLD METHOD ARGS
  echo "flocksim tune scenarios/baselines/compare/$1.yaml --method $2 $3 --budget $BUDGET --runs $RUNS --holdout $HOLDOUT --seed $SEED"
}

if [[ $check == 1 ]]; then
  bad=0
  while IFS='|' read -r head args; do
    read -r w m <<<"$head"
    want="$(command_text "$w" "$m" "$(echo $args)") (scripts/tune_worlds.sh)"
    got=$(/usr/bin/python3 - "$root/scenarios/baselines/compare/$w.yaml" "$m" <<'PY'
import sys
lines = open(sys.argv[1]).read().split("\n")
at = next((i for i, l in enumerate(lines) if l.startswith(f"  {sys.argv[2]}:")), None)
block = []
i = -1 if at is None else at - 1
while i >= 0 and lines[i].startswith(("  # tune:", "  #   ")):
    block.insert(0, lines[i]); i -= 1
# The first comment of the block is the command (wrapped); the second starts with "default objective".
text = " ".join(l.split("#", 1)[1].replace("tune:", "", 1).strip() if l.startswith("  # tune:") else l.split("#", 1)[1].strip()
                for l in block)
print(text.split(" default objective:")[0].strip())
PY
)
    if [[ $got != "$want" ]]; then
      echo "$w.yaml: the $m entry's tune comment is not this table's command:" >&2
      echo "  want: $want" >&2; echo "  got:  $got" >&2
      bad=1
    fi
  done < <(selected)
  [[ $bad == 0 ]] && echo "tune_worlds: every entry carries its tune command" >&2
  exit $bad
fi
if [[ $list == 1 ]]; then
  selected | while IFS='|' read -r head args; do read -r w m <<<"$head"; command_text "$w" "$m" "$(echo $args)"; done
  exit 0
fi

# The tunes read snapshots of the worlds taken at the first run into $out, so
# that writing one method's best into a world does not change the file (and
# the resume fingerprint, docs/tune.md) under the next method's tune.
mkdir -p "$out/worlds"
for f in "$root"/scenarios/baselines/compare/*.yaml; do
  [[ -e $out/worlds/$(basename "$f") ]] || cp "$f" "$out/worlds/"
done

total_start=$(date +%s)
rm -f "$out/failed.txt"
selected | while IFS='|' read -r head args; do
  read -r w m <<<"$head"
  args=$(echo $args)
  dir=$out/$w-$m
  echo "== $w $m: $(command_text "$w" "$m" "$args")" >&2
  t0=$(date +%s)
  # shellcheck disable=SC2086  # the table's arguments are words
  /usr/bin/time -f "%U %S" -o "$dir.cpu" nice -n 10 "$bin" tune "$out/worlds/$w.yaml" --method "$m" $args \
    --budget "$BUDGET" --runs "$RUNS" --holdout "$HOLDOUT" --seed "$SEED" --threads "$threads" --out "$dir" \
    > "$dir.log" 2>&1 || { echo "$0: tune $w $m failed (see $dir.log)" >&2; tail -5 "$dir.log" >&2; echo "$w:$m" >> "$out/failed.txt"; continue; }
  read -r u s < "$dir.cpu"
  printf '%s %s: wall %d s, cpu %.0f s\n' "$w" "$m" $(( $(date +%s) - t0 )) "$(echo "$u + $s" | bc)" | tee -a "$out/cpu.txt" >&2
  grep -E '^(start|best)' "$dir.log" >&2 || true
  [[ $write == 1 ]] || continue
  /usr/bin/python3 - "$root/scenarios/baselines/compare/$w.yaml" "$m" "$dir/best.yaml" "$(command_text "$w" "$m" "$args")" <<'PY'
import json, os, re, sys

world, method, best, command = sys.argv[1:5]
text = open(best).read()
entry = re.search(r"^compare:\n  (\S+): \{(.*)\}\n", text, re.M)
assert entry and entry.group(1) == method, f"{best}: no compare entry for {method}"
obj = re.search(r"^# best: trial (\d+), objective (\S+) \(start: (\S+)\)", text, re.M)
held = re.search(r"^# held out \((\d+) runs, seed (\d+)\): best (\S+), start (\S+)", text, re.M)


def split_top(s):
    """The entry's `key: value` items, split at the commas outside brackets."""
    items, depth, cur = [], 0, ""
    for ch in s:
        depth += ch in "{[" and 1 or (ch in "}]" and -1 or 0)
        if ch == "," and depth == 0:
            items.append(cur.strip()); cur = ""
        else:
            cur += ch
    return items + [cur.strip()] if cur.strip() else items


def wrap(prefix, items, width=112):
    lines, cur = [], prefix + "{"
    for i, it in enumerate(items):
        piece = it + ("}" if i == len(items) - 1 else ",")
        if len(cur) + len(piece) + 1 > width and not cur.endswith("{"):
            lines.append(cur.rstrip()); cur = " " * (len(prefix) + 1)
        cur += piece + " "
    return lines + [cur.rstrip()]


def wrap_comment(words, width=112):
    lines, cur = [], "  # tune:"
    for w in words.split(" "):
        if len(cur) + len(w) + 1 > width:
            lines.append(cur); cur = "  #   "
        cur += " " + w
    return lines + [cur]


def fold(items):
    """`a.b.c: v` into an item `a.b: {..., c: v}` the entry already has (tune writes
    the tuned key after the entry's map; one value per key reads better and does not
    depend on the order the entry's keys apply in)."""
    out = []
    for it in items:
        key, value = it.split(":", 1)
        head, _, sub = key.rpartition(".")
        at = next((i for i, o in enumerate(out) if o.split(":", 1)[0] == head and o.split(":", 1)[1].strip().startswith("{")), None)
        if at is None or not head:
            out.append(it)
            continue
        inner = split_top(out[at].split(":", 1)[1].strip()[1:-1])
        inner = [f"{sub}: {value.strip()}" if i.split(":", 1)[0].strip() == sub else i for i in inner]
        if not any(i.split(":", 1)[0].strip() == sub for i in inner):
            inner.append(f"{sub}: {value.strip()}")
        out[at] = f"{head}: {{{', '.join(inner)}}}"
    return out


def g(x):
    return f"{float(x):.3g}"


items = split_top(entry.group(2))
note = f"default objective: start {g(obj.group(3))}, best {g(obj.group(2))} (trial {obj.group(1)})"
if held:
    note += f"; held out ({held.group(1)} runs): start {g(held.group(4))}, best {g(held.group(3))}"
    if float(held.group(3)) < float(held.group(4)):
        # The tuning seeds' best is worse than the start on seeds it never saw:
        # an overfit, so the entry keeps the start's values of the tuned keys.
        params = json.load(open(os.path.join(os.path.dirname(best), "tune.json")))["params"]
        start_of = {p["key"]: p["start"] for p in params}
        items = [f"{k}: {start_of[k.strip()]}" if (k := it.split(":", 1)[0]).strip() in start_of else it for it in items]
        note += "; the start kept (the best is worse held out)"
block = wrap_comment(command + " (scripts/tune_worlds.sh)") + wrap_comment(note) + wrap(f"  {method}: ", fold(items))

lines = open(world).read().split("\n")
start = next(i for i, l in enumerate(lines) if l.startswith("compare:"))
end = next((i for i in range(start + 1, len(lines)) if lines[i] and not lines[i].startswith((" ", "#"))), len(lines))
while end > start + 1 and not lines[end - 1].strip():
    end -= 1
# The method's entry (it may span lines until its braces close) and our tune comment above it.
at = next((i for i in range(start + 1, end) if lines[i].startswith(f"  {method}:")), None)
if at is None:
    first, last = end, end - 1
else:
    last, depth = at, 0
    for i in range(at, end):
        depth += lines[i].count("{") - lines[i].count("}")
        last = i
        if depth <= 0:
            break
    first = at
    while first - 1 > start and (lines[first - 1].startswith("  # tune:") or lines[first - 1].startswith("  #   ")):
        first -= 1
lines[first:last + 1] = block
open(world, "w").write("\n".join(lines))
print(f"wrote {method}'s tuned entry into {world}", file=sys.stderr)
PY
done
echo "tune_worlds: $(( $(date +%s) - total_start )) s wall; cpu per combo in $out/cpu.txt" >&2
if [[ -s $out/failed.txt ]]; then echo "tune_worlds: failed: $(paste -sd' ' "$out/failed.txt")" >&2; exit 1; fi
