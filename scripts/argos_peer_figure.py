#!/usr/bin/python3
"""Draws docs/figures/argos_peer.png: flocksim's N = 100 ARGoS foot-bot flocking workload
(scenarios/stress/argos_100.yaml) against ARGoS's own recording of the same workload
(tests/data/peers/argos/, seed 124, and its seeds 1-3 at 50 s), over 300 s: mean
nearest-neighbour distance, polarisation, fraction of robots reading the light, and the
change of the mean ground distance to the light. flocksim's curve is the mean over seeds
of each run's metric (as tests/test_argos_peer.cpp compares them), with the seeds' range
shaded. Metrics as ARGoS's recording defines them (tests/data/peers/argos/README.md).

Run from the repository root (≈ 1 min):
    /usr/bin/python3 scripts/argos_peer_figure.py [--bin build/ci/flocksim] [--seeds 1,2,3,4]
        [--set world.robot_collisions=resolve]
"""
import argparse
import os
import subprocess
import tempfile

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

PEER = "tests/data/peers/argos/footbot_flocking_n100_seed124.csv"
SPREAD = "tests/data/peers/argos/seed_spread_50s.csv"
SCENARIO = "scenarios/stress/argos_100.yaml"


def light_xy(scenario):
    # The one `light: [x, y, z]` line of the generated scenario.
    for line in open(scenario):
        s = line.strip()
        if s.startswith("light:"):
            return np.array([float(v) for v in s.split("[")[1].split("]")[0].split(",")][:2])
    raise SystemExit(f"{scenario}: no world.light")


def run_metrics(bin_path, seed, overrides, light, work):
    out = os.path.join(work, f"s{seed}")
    cmd = [bin_path, "run", SCENARIO, "--seed", str(seed), "--threads", "1", "--set", "time.max_steps=3000",
           "--format", "csv", "--log-every", "10", "--out", out]
    for o in overrides:
        cmd += ["--set", o]
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    d = pd.read_csv(os.path.join(out, "trajectory.csv"))
    rows = []
    for step, f in d.groupby("step"):
        p = f[["x", "y"]].to_numpy()
        th = f["heading"].to_numpy()
        dist = np.linalg.norm(p[:, None] - p[None], axis=2)
        np.fill_diagonal(dist, np.inf)
        rows.append({"t": step / 10.0, "mean_nn": dist.min(1).mean(),
                     "polarisation": np.hypot(np.cos(th).sum(), np.sin(th).sum()) / len(th),
                     "light_seen": f["light"].mean(),
                     "dist_light": np.linalg.norm(p - light, axis=1).mean()})
    m = pd.DataFrame(rows)
    m["dist_light"] -= m["dist_light"].iloc[0]
    return m


def curves(bin_path, seeds, overrides):
    """flocksim's per-seed metric curves (one DataFrame per seed, every 1 s)."""
    light = light_xy(SCENARIO)
    with tempfile.TemporaryDirectory() as work:
        return [run_metrics(bin_path, s, overrides, light, work) for s in seeds]


def draw(runs, out):
    t = runs[0]["t"].to_numpy()
    peer = pd.read_csv(PEER)
    peer_change = peer["mean_dist_light_m"] - peer["mean_dist_light_m"].iloc[0]
    spread = pd.read_csv(SPREAD)
    panels = [("mean_nn", "mean nearest-neighbour distance (m)", peer["mean_nn_m"], spread["mean_nn_m"]),
              ("polarisation", "polarisation ‖Σ unit headings‖ / N", peer["polarisation"], spread["polarisation"]),
              ("light_seen", "fraction reading the light", peer["light_seen"], spread["light_seen"]),
              ("dist_light", "change of mean distance to the light (m)", peer_change, None)]
    fig, axes = plt.subplots(2, 2, figsize=(10, 7), sharex=True)
    for ax, (key, label, peer_col, spread_col) in zip(axes.flat, panels):
        v = np.array([r[key].to_numpy() for r in runs])
        ax.fill_between(t, v.min(0), v.max(0), color="C0", alpha=0.25, lw=0)
        ax.plot(t, v.mean(0), color="C0", label=f"flocksim, mean of {len(runs)} seeds (range shaded)")
        ax.plot(peer["t_s"], peer_col, "o-", color="C3", ms=4, label="ARGoS 3, seed 124")
        if spread_col is not None:
            ax.plot([50] * len(spread_col), spread_col, "x", color="C1", ms=7, label="ARGoS 3, seeds 1–3 at 50 s")
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
    for ax in axes[1]:
        ax.set_xlabel("time (s)")
    axes[0, 0].legend(fontsize=8, loc="lower right")
    fig.suptitle("ARGoS foot-bot flocking, N = 100 (scenarios/stress/argos_100.yaml): flocksim and ARGoS")
    fig.tight_layout()
    fig.savefig(out, dpi=110)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--bin", default="build/ci/flocksim")
    ap.add_argument("--seeds", default="1,2,3,4")
    ap.add_argument("--set", action="append", default=[], help="a scenario override (e.g. the physics)")
    ap.add_argument("--out", default="docs/figures/argos_peer.png")
    args = ap.parse_args()
    draw(curves(args.bin, [int(s) for s in args.seeds.split(",")], args.set), args.out)
    print(args.out)


if __name__ == "__main__":
    main()
