#!/usr/bin/python3
"""ARGoS like for like: flocksim's N = 100 ARGoS foot-bot flocking workload
(scenarios/stress/argos_100.yaml) against ARGoS's own recording of it
(tests/data/peers/argos/). Runs the flocksim CLI for seeds 1-4 (and once more with
robot contacts off, to bound what the contact model changes), draws
docs/figures/argos_peer.png (scripts/argos_peer_figure.py) and prints the markdown
section of docs/baselines.md to stdout.

    /usr/bin/python3 scripts/baselines/argos.py --bin build/release/flocksim --out docs/figures/baselines
"""
import argparse
import os
import sys

import numpy as np
import pandas as pd

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
sys.path.insert(0, os.path.join(ROOT, "scripts"))
import argos_peer_figure as fig  # noqa: E402

TIMES = (10, 50, 90, 150, 300)
METRICS = (("mean_nn", "mean_nn_m", "mean NN [m]", "{:.3f}"), ("polarisation", "polarisation", "polarisation", "{:.2f}"),
           ("light_seen", "light_seen", "light seen", "{:.2f}"), ("dist_light", "mean_dist_light_m", "Δ light distance [m]", "{:+.2f}"))


def at(runs, t, key):
    v = np.array([float(r.loc[np.isclose(r["t"], t), key].iloc[0]) for r in runs])
    return v.mean(), v.min(), v.max()


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--bin", default="build/release/flocksim")
    ap.add_argument("--out", default="docs/figures/baselines")
    ap.add_argument("--quick", action="store_true", help="accepted for scripts/baselines.sh; the run is the same")
    args = ap.parse_args()
    os.chdir(ROOT)
    seeds = [1, 2, 3, 4]
    runs = fig.curves(args.bin, seeds, [])
    fig.draw(runs, "docs/figures/argos_peer.png")
    no_contacts = fig.curves(args.bin, seeds, ["world.robot_collisions=off"])
    peer = pd.read_csv(fig.PEER)
    d0 = float(peer["mean_dist_light_m"].iloc[0])
    p = lambda *a: print(*a)  # noqa: E731
    p("## ARGoS foot-bot flocking, like for like (`argos_flocking`)")
    p()
    p("`scenarios/stress/argos_100.yaml` is ARGoS's `footbot_flocking` example scaled to N = 100 exactly as")
    p("ARGoS's own recording was made (tests/data/peers/argos/: argos3 421bd7630f89, argos3-examples")
    p("261e22e27397, seed 124; docs/baseline-models.md §C.5). Metrics as that recording defines them;")
    p(f"flocksim's are the mean over seeds {seeds[0]}–{seeds[-1]} of each run's value (range in brackets).")
    p("Checked in CI by tests/test_argos_peer.cpp (label `peers`): at 50 s mean NN within ±0.02 m,")
    p("polarisation, light seen within ±0.10, distance-to-light change within ±0.15 m; at 300 s twice those.")
    p()
    p("Command: `scripts/baselines/argos.py --bin build/release/flocksim`")
    p()
    p("| t [s] | " + " | ".join(f"{label} flocksim | ARGoS" for _, _, label, _ in METRICS) + " |")
    p("|---|" + "---|---|" * len(METRICS))
    for t in TIMES:
        row = peer.loc[np.isclose(peer["t_s"], t)].iloc[0]
        cells = []
        for key, col, _, f in METRICS:
            m, lo, hi = at(runs, t, key)
            theirs = float(row[col]) - (d0 if key == "dist_light" else 0.0)
            cells.append(f"{f.format(m)} [{f.format(lo)}, {f.format(hi)}] | {f.format(theirs)}")
        p(f"| {t} | " + " | ".join(cells) + " |")
    p()
    p("![flocksim and ARGoS, N = 100](figures/argos_peer.png)")
    p()
    p("**Reproduced exactly** (the same rule, checked by tests/test_argos_flocking.cpp): the controller")
    p("(generalised Lennard-Jones over blobs closer than 1.8·D, the light vector 0.25·max_speed, the")
    p("hysteretic wheel rule of argos3-examples `8a9797ae`); the camera (every robot within 1.35 m, at the")
    p("horizontal centre distance; no body occlusion, as ARGoS's rays pass above the bodies); the light")
    p("sensor (zero beyond 7.5 m, blocked by a body the ray from the floor enters below the body's")
    p("0.1469 m top); a robot without a light reading flocks only (zero light vector); placement one by")
    p("one in [0, L]², redrawn while overlapping; the light at (L + 3.9, −1.3, 0.5) m; the foot-bot's")
    p("radius, wheel base, speeds and 10 ticks/s.")
    p()
    p("**Reproduced statistically**: the flock's figures over time (table and figure above). flocksim's")
    p("random streams are its own, so one seed is not ARGoS's seed 124; ARGoS's own seeds 1–3 spread at")
    p("50 s by 0.04 in polarisation and 0.11 in light seen (tests/data/peers/argos/seed_spread_50s.csv).")
    p()
    p("**Deliberately different**, each with its measured effect:")
    m50 = {k: at(runs, 50, k)[0] for k, *_ in METRICS}
    n50 = {k: at(no_contacts, 50, k)[0] for k, *_ in METRICS}
    m300 = {k: at(runs, 300, k)[0] for k, *_ in METRICS}
    n300 = {k: at(no_contacts, 300, k)[0] for k, *_ in METRICS}
    p("* contacts are a positional projection (`world.robot_collisions: resolve`), not Chipmunk's rigid")
    p("  bodies: the Lennard-Jones repulsion keeps the flock apart, so contacts are rare; turning contact")
    p("  handling off altogether moves the 50 s / 300 s means by " +
      ", ".join(f"{label} {n50[k] - m50[k]:+.3f} / {n300[k] - m300[k]:+.3f}" for k, _, label, _ in METRICS) +
      " — a bound on what any contact model changes here;")
    p("* the light's direction is the exact bearing where ARGoS sums 24 photodiodes: at most 0.017° apart;")
    p("* flocksim's random streams are its own (above).")
    p()
    p("Before this workload was corrected (every robot always saw the light, the camera hid neighbours")
    p("behind bodies, the start overlapped 53–64 pairs and the light sat 4.5 m beyond the square's edge),")
    p("flocksim's polarisation at 50 s was 0.996 against ARGoS's 0.51, and it closed on the light twice as")
    p("fast.")


if __name__ == "__main__":
    main()
