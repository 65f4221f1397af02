#!/usr/bin/env python3
"""Both papers' scenarios in `paper` and `flocksim` mode, as Monte-Carlo batches.

Usage: reproduction_modes.py FLOCKSIM_BINARY OUT_DIR [RUNS] [--method A|B]

With `--method A` only Method A's table is rerun and replaced, with
`--method B` only Method B's; the other stays as it is in
docs/reproduction.md: what a change to one controller alone needs.

Runs every shipped paper scenario RUNS times (default 200) per mode and
replaces the text between the `modes:begin` / `modes:end` markers of
docs/reproduction.md with the tables. `paper` is the method exactly as
published (every flocksim addition off, the paper's own gains); `flocksim` is
the default rule set. Method A's shipped file sits in between (paper mechanics
with our gains), so it gets its own column. The command lines of each column
are printed in the tables, so any number can be rerun by hand.
"""
import argparse
import json
import pathlib
import statistics
import subprocess
import sys

ROOT = pathlib.Path(__file__).resolve().parent.parent

# Method B: the mode key alone switches every rule (docs/method-b.md).
KIM_MODES = {
    "paper": ["leader_flocking.mode=paper"],
    "flocksim": ["leader_flocking.mode=flocksim"],
}
# Method A: the shipped file states our gains on top of the paper's mechanics;
# `paper` undoes them too (the values the paper gives or implies, docs/method-a.md §A.4-A.5).
CHENG_MODES = {
    "paper": ["sa_flocking.mode=paper", "sa_flocking.k_w=1", "sa_flocking.rho_min=0.05",
              "sa_flocking.obstacle_distance=centre", "sa_flocking.obstacle_cluster_gap=0"],
    "shipped file": [],
    "flocksim": ["sa_flocking.mode=flocksim"],
}


def mc(binary, scenario, sets, out, runs):
    cmd = [str(binary), "mc", str(scenario), "--runs", str(runs), "--out", str(out)]
    for s in sets:
        cmd += ["--set", s]
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    return json.loads((out / "mc_summary.json").read_text())


def fmt(x, digits=1, unit=""):
    return "—" if x is None else f"{x:.{digits}f}{unit}"


def kim_table(binary, out, runs):
    rows = ["| scenario | mode | success | time to goal, mean | gathered (eq. 2) | obstacle contact | "
            "robot contact (runs) | min clearance | end reasons |",
            "|---|---|---|---|---|---|---|---|---|"]
    for i in range(1, 5):
        scenario = ROOT / f"scenarios/kim2023/scenario{i}.yaml"
        for mode, sets in KIM_MODES.items():
            m = mc(binary, scenario, sets, out / f"kim{i}-{mode}", runs)
            reasons = ", ".join(f"{k} {v}" for k, v in sorted(m["end_reasons"].items()))
            rows.append(
                f"| {i} | {mode} | {m['successes']}/{m['runs']} | {fmt(m['time_to_goal_s']['mean'], 1, ' s')} | "
                f"{100 * m['gathered_fraction_mean']:.0f} % | {m['runs_with_collision']} | "
                f"{m['robot_contacts']['runs_with_contact']} | {fmt(m['min_clearance_m']['min'], 2, ' m')} | {reasons} |")
    return rows


def cheng_table(binary, out, runs):
    rows = ["| scenario | mode | success | obstacle contact | robot contact | heading spread, median | "
            "≤ 15° at the end | max final V_α | end reasons |",
            "|---|---|---|---|---|---|---|---|---|"]
    for name in ("mobilesim", "migration"):
        scenario = ROOT / f"scenarios/cheng2020/{name}.yaml"
        for mode, sets in CHENG_MODES.items():
            if name == "migration" and mode == "shipped file":
                continue  # migration.yaml is flocksim mode as shipped
            m = mc(binary, scenario, sets, out / f"{name}-{mode.replace(' ', '_')}", runs)
            per = m["per_run"]
            done = [r for r in per if r["end_reason"] == "time_limit"]
            spreads = [r["heading_spread_deg_final"] for r in done]
            within = sum(s <= 15.0 for s in spreads)
            vmax = max((max(r["final_V_alpha"]) for r in done if r["final_V_alpha"]), default=None)
            reasons = ", ".join(f"{k} {v}" for k, v in sorted(m["end_reasons"].items()))
            rows.append(
                f"| {name} | {mode} | {m['successes']}/{m['runs']} | {m['runs_with_collision']} | "
                f"{m['robot_contacts']['runs_with_contact']} | "
                f"{fmt(statistics.median(spreads) if spreads else None, 1, '°')} | {within}/{len(done)} | "
                f"{fmt(vmax, 1)} | {reasons} |")
    return rows


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n", 1)[0])
    parser.add_argument("binary", type=pathlib.Path)
    parser.add_argument("out", type=pathlib.Path)
    parser.add_argument("runs", type=int, nargs="?", default=200)
    parser.add_argument("--method", choices=("A", "B"), help="rerun only this method's table")
    opts = parser.parse_args()
    binary, out, runs = opts.binary, opts.out, opts.runs
    out.mkdir(parents=True, exist_ok=True)
    doc = ROOT / "docs/reproduction.md"
    text = doc.read_text()
    begin, end = text.find("<!-- modes:begin"), text.find("<!-- modes:end -->")
    if begin < 0 or end < 0:
        sys.exit("docs/reproduction.md has no modes:begin/modes:end markers")
    block = text[begin:end]
    at = block.find("**Method A**")
    if opts.method and at < 0:
        sys.exit("docs/reproduction.md: no Method A table between the modes markers")
    lines = [f"<!-- modes:begin (generated by scripts/reproduction_modes.py, {runs} runs per row) -->", ""]
    if opts.method == "A":
        lines = block[:at].rstrip("\n").split("\n")  # Method B's table as it stands
    else:
        lines += [f"**Method B** — `flocksim mc scenarios/kim2023/scenarioN.yaml --runs {runs} "
                  "--set leader_flocking.mode=MODE`:", ""]
        lines += kim_table(binary, out, runs)
    if opts.method == "B":
        lines += [""] + block[at:].rstrip("\n").split("\n")  # Method A's table as it stands
    else:
        lines += ["", f"**Method A** — `flocksim mc scenarios/cheng2020/NAME.yaml --runs {runs}` with, for `paper`, "
                  "`--set` " + ", ".join(f"`{s}`" for s in CHENG_MODES["paper"]) +
                  "; for `flocksim`, `--set sa_flocking.mode=flocksim`. Heading figures are over the runs that "
                  "completed every period (a run ended by a contact has no final flock).", ""]
        lines += cheng_table(binary, out, runs)
    lines += ["", "<!-- modes:end -->"]
    doc.write_text(text[:begin] + "\n".join(lines) + text[end + len("<!-- modes:end -->"):])
    print("\n".join(lines))


if __name__ == "__main__":
    main()
