#!/usr/bin/python3
"""Per-robot state of a Method A run over time, and which term of the controller holds each robot
(docs/method-a.md §11, "What remains").

Reads a flocksim run directory's trajectory.csv (sa_flocking status columns) and prints, at every
--every-th step (and the last): per robot its position (m), heading (deg), speed (mm/s), heading
relative to the flock's mean (deg), the distance to its SA target ‖δr‖ (m, after the safety layer),
V_β at its position, the mean V_ij over its 6 nearest robots (from true positions: the gate's
input up to the shared states' staleness), and the regime the flocksim defaults put it in:
  obstacle  V_β > 0: the alignment law holds off (alignment_obstacle_hold 0), eq. (15) steers at r*
  unsettled mean V_ij > 3 with the paper's proposal: the gate holds the law off
  held      speed < 10 mm/s and ‖δr‖ ≥ ρ_min: a candidate for alignment_blocked
  aligned   otherwise: the alignment law steers
With --tally it prints instead, per 50-step window, how many robots are in each regime and how far
the least-aligned robot of each regime is from the flock's mean heading.
"""
import argparse, csv, math
from collections import defaultdict

ap = argparse.ArgumentParser()
ap.add_argument("run_dir")
ap.add_argument("--every", type=int, default=100)
ap.add_argument("--tally", action="store_true")
ap.add_argument("--symmetric", action="store_true", help="the run used the symmetric proposal (no gate)")
ap.add_argument("--rho-min", type=float, default=0.25)
a = ap.parse_args()

steps = defaultdict(list)
with open(a.run_dir + "/trajectory.csv") as f:
    for row in csv.DictReader(f):
        steps[int(row["step"])].append(row)

def vij(r, dr=1.0):
    r = max(r, 1e-9)
    return dr * dr / (r * r) + math.log(r * r) + math.exp(min((r - dr) ** 2, 600))

def analyse(rows):
    n = len(rows)
    p = [(float(x["x"]), float(x["y"])) for x in rows]
    h = [float(x["heading"]) for x in rows]
    mc, ms = sum(math.cos(t) for t in h), sum(math.sin(t) for t in h)
    mean = math.atan2(ms, mc)
    out = []
    for i, x in enumerate(rows):
        d = sorted(math.dist(p[i], p[j]) for j in range(n) if j != i)[:6]
        gate = sum(vij(r) for r in d) / len(d) if d else 0.0
        tx, ty = float(x["target_x"]), float(x["target_y"])
        dr = math.hypot(tx - p[i][0], ty - p[i][1])
        vb = float(x["V_beta"] or 0.0)
        v = float(x["speed"])
        if vb > 0.0:
            regime = "obstacle"
        elif not a.symmetric and gate > 3.0:
            regime = "unsettled"
        elif v < 0.01 and dr >= a.rho_min:
            regime = "held"
        else:
            regime = "aligned"
        rel = math.degrees(math.remainder(h[i] - mean, 2 * math.pi))
        out.append(dict(id=int(x["robot"]), x=p[i][0], y=p[i][1], h=math.degrees(h[i]), v=v * 1000, rel=rel, dr=dr,
                        vb=vb, gate=gate, regime=regime, clear=float(x["clearance"] or "nan")))
    spread = max(abs(math.remainder(h[i] - h[j], 2 * math.pi)) for i in range(n) for j in range(n))
    return out, math.degrees(mean), math.degrees(spread)

keys = sorted(steps)
if a.tally:
    print(" steps       spread  obstacle(n, max|rel|)  unsettled       held            aligned         mean v(mm/s)")
    for k0 in range(0, keys[-1] + 1, 50):
        window = [k for k in keys if k0 <= k < k0 + 50]
        if not window:
            continue
        r, _, spread = analyse(steps[window[-1]])
        cells = []
        for reg in ("obstacle", "unsettled", "held", "aligned"):
            m = [q for q in r if q["regime"] == reg]
            cells.append(f"{len(m):3d} {max((abs(q['rel']) for q in m), default=0):6.1f}°   ")
        print(f"{k0:5d}-{window[-1]:5d} {spread:6.1f}° " + " ".join(cells) + f" {sum(q['v'] for q in r) / len(r):6.1f}")
else:
    for k in keys:
        if k % a.every and k != keys[-1]:
            continue
        r, mean, spread = analyse(steps[k])
        print(f"step {k}: mean heading {mean:.1f}°, spread {spread:.1f}°")
        print("  id      x      y  head   rel  v(mm/s)  |dr|(m)    V_beta  gateV  clear(m) regime")
        for q in sorted(r, key=lambda q: -abs(q["rel"])):
            print(f"  {q['id']:2d} {q['x']:6.2f} {q['y']:6.2f} {q['h']:5.1f} {q['rel']:5.1f} {q['v']:8.1f} {q['dr']:8.3f} "
                  f"{q['vb']:9.4f} {q['gate']:6.2f} {q['clear']:8.3f} {q['regime']}")
