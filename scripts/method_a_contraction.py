#!/usr/bin/python3
"""Contraction of a Method A run over time (docs/method-a.md, "the horizon question").

Reads a flocksim run directory's trajectory.csv and prints, every --every steps:
the flock's radius R (largest distance from the centroid, m), its span (largest
pairwise distance, m), the mean nearest-neighbour distance (m), the heading spread
(largest pairwise difference, deg), the mean speed (mm/s) and the mean logged V_α.
With --summary it prints one line: R at the start and the end, the closing speed
dR/dt over the run (mm/s) and over its last third, and the final spread.
"""
import argparse, csv, math, sys
from collections import defaultdict

ap = argparse.ArgumentParser()
ap.add_argument("run_dir")
ap.add_argument("--every", type=int, default=50)
ap.add_argument("--summary", action="store_true")
a = ap.parse_args()

steps = defaultdict(list)
with open(a.run_dir + "/trajectory.csv") as f:
    r = csv.DictReader(f)
    alpha_col = next((c for c in r.fieldnames if "alpha" in c.lower()), None)
    for row in r:
        steps[int(row["step"])].append(row)

def stats(rows):
    p = [(float(x["x"]), float(x["y"])) for x in rows]
    h = [float(x["heading"]) for x in rows]
    n = len(p)
    cx, cy = sum(q[0] for q in p) / n, sum(q[1] for q in p) / n
    R = max(math.hypot(q[0] - cx, q[1] - cy) for q in p)
    span = max(math.hypot(p[i][0] - p[j][0], p[i][1] - p[j][1]) for i in range(n) for j in range(n))
    nn = sum(min(math.hypot(p[i][0] - p[j][0], p[i][1] - p[j][1]) for j in range(n) if j != i) for i in range(n)) / n
    spread = max(abs(math.remainder(h[i] - h[j], 2 * math.pi)) for i in range(n) for j in range(n))
    v = sum(float(x["speed"]) for x in rows) / n
    al = sum(float(x[alpha_col]) for x in rows if x[alpha_col] != "") / n if alpha_col else float("nan")
    return dict(t=float(rows[0]["time"]), R=R, span=span, nn=nn, spread=math.degrees(spread), v=v * 1000, alpha=al)

keys = sorted(steps)
if a.summary:
    s0, s1 = stats(steps[keys[0]]), stats(steps[keys[-1]])
    sm = stats(steps[keys[(2 * len(keys)) // 3]])
    close = (s0["R"] - s1["R"]) / (s1["t"] - s0["t"]) * 1000
    late = (sm["R"] - s1["R"]) / (s1["t"] - sm["t"]) * 1000
    print(f"R {s0['R']:.2f}->{s1['R']:.2f} m  span {s0['span']:.2f}->{s1['span']:.2f} m  nn {s0['nn']:.2f}->{s1['nn']:.2f} m  "
          f"closing {close:.1f} mm/s (last third {late:.1f})  spread {s1['spread']:.1f} deg  v {s1['v']:.0f} mm/s")
else:
    print(" step   t(s)    R(m)  span(m)  nn(m)  spread(deg)  v(mm/s)  V_alpha")
    for k in keys:
        if k % a.every and k != keys[-1]:
            continue
        s = stats(steps[k])
        print(f"{k:5d} {s['t']:6.1f} {s['R']:7.2f} {s['span']:8.2f} {s['nn']:6.2f} {s['spread']:12.1f} {s['v']:8.1f} {s['alpha']:8.2f}")
