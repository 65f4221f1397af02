#!/usr/bin/env python3
"""Surface-to-surface gaps between the 2D obstacles of a scenario file.

    /usr/bin/python3 scripts/obstacle_gaps.py scenarios/baselines/compare/dense2d.yaml [--below 2.5]

Prints every pair of obstacles closer than --below metres (surface to
surface) and the smallest gap: the width of the narrowest passage the field
leaves, which docs/comparison.md uses to say that every method can get a
body through ("can reach"). Circles and regular polygons only (the shapes of
the 2D compare worlds); circles are measured exactly, polygons by their
vertices and edges.
"""
import argparse
import math
import sys

import yaml


def shape(o):
    """('circle', centre, r) or ('poly', [vertices]) for one world.obstacles entry."""
    if "circle" in o:
        c = o["circle"]
        return ("circle", tuple(c["center"][:2]), float(c["radius"]))
    if "regular_polygon" in o:
        p = o["regular_polygon"]
        cx, cy = p["center"][:2]
        r, n = float(p["circumradius"]), int(p["sides"])
        rot = math.radians(float(p.get("rotation_deg", 0.0)))
        # The vertex convention of src/world/shapes/convex_polygon.cpp: rotation + 2πk/n.
        return ("poly", [(cx + r * math.cos(rot + 2 * math.pi * k / n), cy + r * math.sin(rot + 2 * math.pi * k / n))
                         for k in range(n)])
    sys.exit(f"unsupported obstacle {o}")


def seg_point(a, b, p):
    ax, ay = a
    bx, by = b
    dx, dy = bx - ax, by - ay
    t = max(0.0, min(1.0, ((p[0] - ax) * dx + (p[1] - ay) * dy) / (dx * dx + dy * dy)))
    return math.hypot(ax + t * dx - p[0], ay + t * dy - p[1])


def edges(v):
    return [(v[i], v[(i + 1) % len(v)]) for i in range(len(v))]


def gap(s, t):
    if s[0] == "circle" and t[0] == "circle":
        return math.dist(s[1], t[1]) - s[2] - t[2]
    if s[0] == "circle":
        s, t = t, s
    if t[0] == "circle":  # polygon s, circle t (disjoint shapes: the centre lies outside the polygon)
        return min(seg_point(a, b, t[1]) for a, b in edges(s[1])) - t[2]
    return min(min(seg_point(a, b, p) for a, b in edges(s[1]) for p in t[1]),
               min(seg_point(a, b, p) for a, b in edges(t[1]) for p in s[1]))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("scenario")
    ap.add_argument("--below", type=float, default=2.5, help="list the pairs closer than this (m)")
    a = ap.parse_args()
    obs = yaml.safe_load(open(a.scenario))["world"]["obstacles"]
    shapes = [shape(o) for o in obs]
    pairs = sorted((gap(shapes[i], shapes[j]), i, j) for i in range(len(shapes)) for j in range(i + 1, len(shapes)))
    for g, i, j in pairs:
        if g < a.below:
            print(f"obstacles {i:2d} and {j:2d}: gap {g:.3f} m")
    print(f"{len(shapes)} obstacles; smallest gap {pairs[0][0]:.3f} m (obstacles {pairs[0][1]} and {pairs[0][2]})")


if __name__ == "__main__":
    main()
