"""Vicsek et al. (1995) in plain numpy: a timing baseline for scripts/vs_reference.sh.

The model as docs/baseline-models.md §C.3 states it, written independently of
flocksim (no shared code, no shared random streams): N particles at speed v0 in
a periodic L×L box; each step every particle takes the mean direction of the
particles within r (itself included, minimum-image distances) plus uniform
noise in [−η/2, η/2], then moves v0·Δt along it. Neighbours come from
scipy's periodic k-d tree (cKDTree with boxsize: the pairs within r, then
np.bincount sums the headings), the fastest of the usual numpy forms at
N = 400; `--dense` uses all-pairs N×N arrays instead (numpy alone, ~10× slower). Prints one JSON line with the wall time of the
loop (set-up excluded) and v_a at the end, so a caller can check it is alive.
"""
import argparse
import json
import time

import numpy as np


def run(n, box, r, eta, v0, dt, steps, seed, dense=False):
    if not dense:
        from scipy.spatial import cKDTree
    rng = np.random.default_rng(seed)
    x = rng.uniform(0.0, box, size=(n, 2))
    theta = rng.uniform(-np.pi, np.pi, size=n)
    r2 = r * r
    t0 = time.perf_counter()
    for _ in range(steps):
        if not dense:
            # Pairs i < j with distance <= r (minimum image); each adds to both ends.
            pairs = cKDTree(x, boxsize=box).query_pairs(r, output_type="ndarray")
            i, j = pairs[:, 0], pairs[:, 1]
            st, ct = np.sin(theta), np.cos(theta)
            s = st + np.bincount(i, st[j], n) + np.bincount(j, st[i], n)
            c = ct + np.bincount(i, ct[j], n) + np.bincount(j, ct[i], n)
            theta = np.arctan2(s, c) + rng.uniform(-0.5 * eta, 0.5 * eta, size=n)
            x += v0 * dt * np.column_stack((np.cos(theta), np.sin(theta)))
            x %= box
            continue
        dx = x[None, :, 0] - x[:, None, 0]
        dy = x[None, :, 1] - x[:, None, 1]
        dx -= box * np.rint(dx / box)
        dy -= box * np.rint(dy / box)
        near = (dx * dx + dy * dy <= r2).astype(np.float64)  # includes j = i; float for BLAS
        s = near @ np.sin(theta)
        c = near @ np.cos(theta)
        theta = np.arctan2(s, c) + rng.uniform(-0.5 * eta, 0.5 * eta, size=n)
        x += v0 * dt * np.column_stack((np.cos(theta), np.sin(theta)))
        x %= box
    wall = time.perf_counter() - t0
    va = float(np.hypot(np.cos(theta).sum(), np.sin(theta).sum()) / n)
    return wall, va


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--n", type=int, default=400)
    p.add_argument("--box", type=float, default=10.0)
    p.add_argument("--r", type=float, default=1.0)
    p.add_argument("--eta", type=float, default=2.0)
    p.add_argument("--v0", type=float, default=0.03)
    p.add_argument("--dt", type=float, default=1.0)
    p.add_argument("--steps", type=int, default=1000)
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--dense", action="store_true", help="all-pairs N×N arrays instead of the k-d tree")
    a = p.parse_args()
    wall, va = run(a.n, a.box, a.r, a.eta, a.v0, a.dt, a.steps, a.seed, a.dense)
    print(json.dumps({"model": "vicsek", "neighbours": "dense" if a.dense else "kdtree", "n": a.n, "steps": a.steps, "wall_s": wall, "va_final": va}))


if __name__ == "__main__":
    main()
