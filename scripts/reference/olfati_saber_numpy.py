"""Olfati-Saber (2006) Algorithm 2 in plain numpy: a timing baseline for scripts/vs_reference.sh.

The controller as docs/baseline-models.md §C.1 states it, written independently
of flocksim: double integrators, u_i = Σ_j φ_α(‖q_j − q_i‖_σ) n_ij
+ Σ_j a_ij (p_j − p_i) − c₁(q_i − q_r) − c₂(p_i − p_r) over the agents closer
than r, with the σ-norm, the bump ρ_h and the action function φ of the paper
(d = 7, r = 1.2 d, ε = 0.1, a = b = 5, h = 0.2) and a static γ-agent at the
origin (c₁ = 0.02, c₂ = 2√c₁, as scenarios/baselines/olfati_saber_alg2.yaml).
Semi-implicit Euler at dt. All pairs (N = 50): dense N×N arrays. Prints one JSON
line with the loop's wall time (set-up excluded) and the final mean speed.
"""
import argparse
import json
import time

import numpy as np


def sigma_norm(z2, eps):
    """‖z‖_σ from ‖z‖²."""
    return (np.sqrt(1.0 + eps * z2) - 1.0) / eps


def bump(s, h):
    out = np.where(s < h, 1.0, 0.5 * (1.0 + np.cos(np.pi * (s - h) / (1.0 - h))))
    return np.where((s >= 0.0) & (s < 1.0), out, 0.0)


def run(n, steps, dt, seed, d=7.0, r=8.4, eps=0.1, a=5.0, b=5.0, h=0.2, c1=0.02):
    rng = np.random.default_rng(seed)
    sd = 50.0 * np.sqrt(n / 150.0)  # the shipped scenario's spread for n = 50
    q = rng.normal(0.0, sd, size=(n, 2))
    p = rng.uniform(-2.0, -1.0, size=(n, 2))
    c2 = 2.0 * np.sqrt(c1)
    r_a = sigma_norm(r * r, eps)
    d_a = sigma_norm(d * d, eps)
    c = abs(a - b) / np.sqrt(4.0 * a * b)
    r2 = r * r
    t0 = time.perf_counter()
    for _ in range(steps):
        dq = q[None, :, :] - q[:, None, :]  # q_j − q_i
        z2 = (dq ** 2).sum(axis=2)
        near = (z2 < r2) & ~np.eye(n, dtype=bool)
        s = sigma_norm(z2, eps)
        x = s - d_a + c
        phi = 0.5 * ((a + b) * x / np.sqrt(1.0 + x * x) + (a - b))
        phi_a = np.where(near, bump(s / r_a, h) * phi, 0.0)
        nij = dq / np.sqrt(1.0 + eps * z2)[:, :, None]
        aij = np.where(near, bump(s / r_a, h), 0.0)
        u = (phi_a[:, :, None] * nij).sum(axis=1)
        u += aij @ p - aij.sum(axis=1)[:, None] * p
        u += -c1 * q - c2 * p
        p = p + dt * u
        q = q + dt * p
    wall = time.perf_counter() - t0
    return wall, float(np.linalg.norm(p, axis=1).mean())


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=50)
    ap.add_argument("--steps", type=int, default=1600)
    ap.add_argument("--dt", type=float, default=0.05)
    ap.add_argument("--seed", type=int, default=2006)
    args = ap.parse_args()
    wall, speed = run(args.n, args.steps, args.dt, args.seed)
    print(json.dumps({"model": "olfati_saber_alg2", "n": args.n, "steps": args.steps, "wall_s": wall,
                      "speed_mean_final": speed}))


if __name__ == "__main__":
    main()
