"""Writes a synthetic `flocksim run --format hdf5` directory (trajectory.h5,
trajectory.h5.sum, summary.json, scenario.yaml) of a 10,000-robot Method B swarm, for the
viewer's large-swarm test: writing it as CSV and parsing that back would take
longer than the test itself.

    python3 tests/browser/synth_run_h5.py DIR [ROBOTS] [STEPS]

The layout is that of src/io/trajectory_hdf5.cpp (docs/architecture.md,
"Run directory"): a ball of robots drifting toward +x, +y, +z, the last
robot the leader, every follower a parent, gathering in the middle fifth.
"""

from __future__ import annotations

import json
import os
import sys

import h5py
import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "python"))
from flocksim_common import trajectory_h5  # noqa: E402

SCENARIO = """name: synthetic-swarm-10k
description: "synthetic Method B run for the viewer's 10,000-robot test"
controller: leader_flocking
time:
  dt: 1.0
mission:
  goal: [400, 400, 200]
leader_flocking:
  follower_range: 10
"""


def write(run_dir: str, robots: int = 10_000, steps: int = 400) -> str:
    os.makedirs(run_dir, exist_ok=True)
    rng = np.random.default_rng(12345)
    home = rng.normal(size=(robots, 3))
    home *= (60.0 * rng.random(robots) ** (1 / 3) / np.linalg.norm(home, axis=1))[:, None]
    k = np.arange(steps, dtype=float)
    drift = np.stack([0.6 * k, 0.6 * k, 0.3 * k], axis=1)
    pos = home[None, :, :] + drift[:, None, :] + rng.normal(scale=0.2, size=(steps, robots, 3))
    leader = robots - 1
    gathering = ((k >= 0.4 * steps) & (k < 0.6 * steps)).astype(float)
    mode = np.where(gathering[:, None] > 0, 1 + np.arange(robots)[None, :] % 4, 0).astype(float)
    mode[:, leader] = 3 * gathering
    parent = (np.arange(robots) * 7 + 3) % robots
    parent[parent == np.arange(robots)] = leader
    parent[leader] = -1
    status = np.stack([np.repeat(gathering[:, None], robots, axis=1), mode,
                       np.repeat(parent[None, :].astype(float), steps, axis=0)], axis=2)
    with h5py.File(os.path.join(run_dir, "trajectory.h5"), "w") as f:
        f.attrs.update({"format": "flocksim-trajectory/1", "controller": "leader_flocking", "dt": 1.0,
                        "n_robots": robots, "log_every": 1, "flocksim_version": "synthetic"})
        f["step"] = np.arange(steps, dtype=np.int64)
        f["time"] = k
        f["position"] = pos
        f["velocity"] = np.broadcast_to(np.array([0.6, 0.6, 0.3]), (steps, robots, 3))
        f["heading"] = np.zeros((steps, robots))
        f["clearance"] = np.full((steps, robots), np.nan)
        f["status"] = status
        f["status"].attrs["columns"] = ["gathering", "mode", "parent"]
        f["leader"] = (np.arange(robots) == leader).astype(np.uint8)
    # The checksum record the writer puts beside every trajectory.h5 (the readers refuse a file without it).
    h5 = os.path.join(run_dir, "trajectory.h5")
    with open(h5 + trajectory_h5.CHECKSUM_SUFFIX, "w", encoding="utf-8") as f:
        json.dump(trajectory_h5.checksum_record(h5), f)
    with open(os.path.join(run_dir, "scenario.yaml"), "w", encoding="utf-8") as f:
        f.write(SCENARIO)
    with open(os.path.join(run_dir, "summary.json"), "w", encoding="utf-8") as f:
        json.dump({"scenario": "synthetic-swarm-10k", "seed": 1, "success": False, "end_reason": "time_limit",
                   "collisions": 0, "steps": steps - 1}, f, indent=2)
    return run_dir


if __name__ == "__main__":
    args = sys.argv[1:]
    write(args[0], *(int(a) for a in args[1:3]))
