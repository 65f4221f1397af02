#!/usr/bin/python3
"""Method B's robot-robot contact risk (docs/method-b.md §11, issue 21).

Two measures over the six files of scripts/method_b_contacts.sh:

* expected (default): for every pair of robots and every step, the chance
  that the process noise N(0, 2σ²I) of the two robots, added to where the
  commands alone would take them (positions before the step plus the
  velocities applied in it), leaves the centres closer than r_i + r_j: the
  noncentral chi distribution with three degrees of freedom. Summed over all
  pair-steps it is the number of contact onsets the noise is expected to
  cause, a continuous figure that tells settings apart in a few hundred runs
  where counting onsets needs tens of thousands. Runs `flocksim mc` for the
  per-run seeds, then `flocksim run --seed` of each with a float64 HDF5
  trajectory. tests/test_method_b_claims.cpp computes the same sum.
* --count "S1 S2 ...": `flocksim mc FILE --runs R --seed S` for every batch
  seed S and file: contact onsets counted by the engine, runs at the goal.

  scripts/method_b_contact_risk.py [--bin PATH] [--runs N] [--seed S] [--count "SEEDS"] [--set KEY=VALUE ...]

--runs: runs per file (default 100 for the expected measure, 200 with
--count); --seed: the batch seed of the expected measure (default 7); --set:
passed to every flocksim call. The binary: --bin, else $FLOCKSIM_BIN, else
build/release/flocksim. Needs python3-numpy and python3-h5py (Debian).
"""
import argparse
import json
import math
import os
import subprocess
import sys
import tempfile

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
FILES = ["kim2023/scenario1", "kim2023/scenario2", "kim2023/scenario3", "kim2023/scenario4",
         "baselines/compare/kim3d", "baselines/compare/open_migration"]
NODES = 64  # midpoint rule over [0, c], as the test's contact_chance


def contact_chance(p, c, sigma):
    """P(‖p·ê + n‖ < c) for n ~ N(0, 2σ²I) in 3D, for an array of offsets p (m)."""
    s = math.sqrt(2.0) * sigma
    p = np.asarray(p, dtype=float)
    out = np.zeros_like(p)
    near = p <= c + 7.0 * s  # beyond, below 1e-10
    if not near.any():
        return out
    q = np.maximum(p[near][:, None], 1e-9)
    r = c * (np.arange(NODES) + 0.5) / NODES
    density = r / (q * s * math.sqrt(2 * math.pi)) * (np.exp(-(r - q) ** 2 / (2 * s * s)) -
                                                      np.exp(-(r + q) ** 2 / (2 * s * s)))
    out[near] = density.sum(axis=1) * c / NODES
    return out


def flocksim(binary, args):
    subprocess.run([binary] + args, check=True, stdout=subprocess.DEVNULL)


def expected(binary, runs, seed, sets, work):
    import h5py  # only this measure needs it
    total = 0.0
    for f in FILES:
        mc_dir = os.path.join(work, "mc-" + os.path.basename(f))
        flocksim(binary, ["mc", os.path.join(ROOT, "scenarios", f + ".yaml"), "--runs", str(runs), "--seed", str(seed),
                          "--quiet", "--out", mc_dir] + sets)
        seeds = [r["seed"] for r in json.load(open(os.path.join(mc_dir, "mc_summary.json")))["per_run"]]
        file_sum, onsets = 0.0, 0
        for run_seed in seeds:
            run_dir = os.path.join(work, "run")
            flocksim(binary, ["run", os.path.join(ROOT, "scenarios", f + ".yaml"), "--seed", str(run_seed), "--threads",
                              "1", "--quiet", "--format", "hdf5", "--precision", "float64", "--log-every", "1",
                              "--out", run_dir] + sets)
            with h5py.File(os.path.join(run_dir, "trajectory.h5"), "r") as h:
                positions, velocities = h["position"][:], h["velocity"][:]
            with open(os.path.join(run_dir, "summary.json")) as s:
                onsets += json.load(s)["robot_contacts"]
            model = model_figures(os.path.join(run_dir, "model.json"))
            # A step's row holds the velocity applied during it: row k + 1's, from row k's positions.
            commanded = positions[:-1] + model["dt"] * velocities[1:]
            n = commanded.shape[1]
            i, j = np.triu_indices(n, 1)
            d = np.linalg.norm(commanded[:, i, :] - commanded[:, j, :], axis=2).ravel()
            file_sum += contact_chance(d, 2.0 * model["body_radius"], model["sigma"]).sum()
        print(f"{f}: expected onsets {file_sum:.4f} in {runs} runs, counted {onsets}")
        total += file_sum
    runs_all = runs * len(FILES)
    print(f"all: expected {total:.4f} in {runs_all} runs = {total * 14400 / runs_all:.2f} per 14,400 runs")


def model_figures(model_json):
    """dt, the process noise σ and the body radius of a run, from its model.json (the model as resolved)."""
    with open(model_json) as m:
        model = json.load(m)
    radii = {r["body_radius"] for r in model["robots"]}
    if len(radii) != 1:
        sys.exit(f"{model_json}: bodies of different radii; the measure takes one r for every pair")
    return {"dt": model["dt"], "sigma": model["process_noise_sigma"], "body_radius": radii.pop()}


def count(binary, runs, seeds, sets, work):
    onsets = successes = total_runs = 0
    lines = []
    for s in seeds:
        for f in FILES:
            out = os.path.join(work, f"count-{os.path.basename(f)}-{s}")
            flocksim(binary, ["mc", os.path.join(ROOT, "scenarios", f + ".yaml"), "--runs", str(runs), "--seed", s,
                              "--quiet", "--out", out] + sets)
            d = json.load(open(os.path.join(out, "mc_summary.json")))
            c = d["robot_contacts"]["total"]
            onsets += c
            successes += d["successes"]
            total_runs += d["runs"]
            if c:
                lines.append(f"{os.path.basename(f)} at batch seed {s}: {c}")
    print(f"{onsets} contact onsets in {total_runs} runs, {successes} at the goal")
    for line in lines:
        print("  " + line)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--bin", default=os.environ.get("FLOCKSIM_BIN", os.path.join(ROOT, "build/release/flocksim")))
    ap.add_argument("--runs", type=int)
    ap.add_argument("--seed", type=int, default=7)
    ap.add_argument("--count", help="batch seeds to count onsets over, space-separated")
    ap.add_argument("--set", action="append", default=[], help="KEY=VALUE, passed to flocksim")
    a = ap.parse_args()
    if not os.access(a.bin, os.X_OK):
        sys.exit(f"{sys.argv[0]}: no flocksim binary at {a.bin} (build it, or set FLOCKSIM_BIN / --bin)")
    sets = [x for kv in a.set for x in ("--set", kv)]
    with tempfile.TemporaryDirectory() as work:
        if a.count:
            count(a.bin, a.runs or 200, a.count.split(), sets, work)
        else:
            expected(a.bin, a.runs or 100, a.seed, sets, work)


if __name__ == "__main__":
    main()
