#!/usr/bin/python3
"""Robot-steps per second of every method with big swarms (issue 12, docs/performance.md).

Each method runs on its own shipped scenario, grown to N robots at the
scenario's density (the swarm's area or volume scales with N), with a finite
sensing and communication range so a step is O(N*k):

  sa_flocking      Method A, scenarios/cheng2020/migration.yaml without obstacles:
                   a jittered square lattice at d_r = 1 m; comm_range and
                   neighbour_range 3 m (the paper's network is unlimited).
  leader_flocking  Method B, scenarios/kim2023/scenario1.yaml: the follower cube
                   grown at constant density (scripts/method_b_scale.sh), scaled_timeouts on.
  vicsek           scenarios/baselines/vicsek.yaml at rho = 4 (L = sqrt(N/4)).
  olfati_saber     scenarios/baselines/olfati_saber_alg2.yaml: a jittered square
                   lattice at the alpha-lattice distance d = 7 m.

Rates are robot-steps over summary.json's wall time (set-up included), metrics
off, HDF5 output logged once; peak RSS from /usr/bin/time -v. The markdown
table replaces the one between <!-- method-scaling:begin --> and
<!-- method-scaling:end --> in docs/performance.md. Timings are comparable only
on a quiet machine; the load average is written with the table.

Usage: /usr/bin/python3 scripts/method_scaling.py [--bin build/ci/flocksim] [--quick] [--no-write]
"""
import argparse
import json
import math
import os
import random
import re
import subprocess
import sys
import tempfile
import time

import yaml

from docs_block import replace_block

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def lattice(n, spacing, jitter, seed):
    """n points on a centred square lattice, each moved uniformly by ±jitter (m)."""
    rng = random.Random(seed)
    side = math.ceil(math.sqrt(n))
    half = 0.5 * (side - 1) * spacing
    pts = []
    for k in range(n):
        x = (k % side) * spacing - half + rng.uniform(-jitter, jitter)
        y = (k // side) * spacing - half + rng.uniform(-jitter, jitter)
        pts.append([round(x, 4), round(y, 4)])
    return pts


def load(rel):
    with open(os.path.join(ROOT, rel)) as f:
        return yaml.safe_load(f)


def method_a(n):
    s = load("scenarios/cheng2020/migration.yaml")
    s["world"].pop("obstacles", None)
    s["swarm"]["count"] = n
    s["swarm"]["comm_range"] = 3.0
    s["swarm"]["deployment"]["positions"] = lattice(n, 1.0, 0.1, n)
    s["sa_flocking"]["neighbour_range"] = 3.0
    return s


def method_b(n):
    s = load("scenarios/kim2023/scenario1.yaml")
    s["swarm"]["count"] = n
    s["swarm"]["deployment"]["follower_half_width"] = round(5 * ((n - 1) / 9) ** (1 / 3), 2)
    s["leader_flocking"]["scaled_timeouts"] = "on"
    return s


def vicsek(n):
    s = load("scenarios/baselines/vicsek.yaml")
    s["swarm"]["count"] = n
    side = round(math.sqrt(n / 4.0), 6)
    s["world"]["periodic"] = [side, side]
    return s


def olfati_saber(n):
    s = load("scenarios/baselines/olfati_saber_alg2.yaml")
    s["swarm"]["count"] = n
    s["swarm"]["deployment"]["positions"] = [p + [0] for p in lattice(n, 7.0, 1.0, n)]
    return s


# method: (label, scenario builder, {N: steps})
METHODS = {
    "sa_flocking": ("Method A (Cheng & Wang), range 3 m", method_a, {100: 200, 1000: 40, 10000: 6}),
    "leader_flocking": ("Method B (Kim)", method_b, {100: 300, 1000: 40, 10000: 4}),
    "vicsek": ("Vicsek", vicsek, {100: 2000, 1000: 300, 10000: 40}),
    "olfati_saber": ("Olfati-Saber, Algorithm 2", olfati_saber, {100: 1000, 1000: 200, 10000: 30}),
}


def measure(binary, scenario, steps, threads, work):
    """Runs one scenario; returns (steps/s, peak RSS kB)."""
    out = os.path.join(work, f"run_{threads}")
    tfile = os.path.join(work, "time")
    cmd = ["/usr/bin/time", "-v", "-o", tfile, binary, "run", scenario, "--threads", str(threads),
           "--set", f"time.max_steps={steps}", "--set", "metrics.enabled=false", "--format", "hdf5",
           "--log-every", "1000000", "--out", out]
    res = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    if res.returncode != 0:
        sys.exit(f"method_scaling.py: {' '.join(cmd)} failed:\n{res.stderr}")
    with open(os.path.join(out, "summary.json")) as f:
        summary = json.load(f)
    with open(tfile) as f:
        rss = int(re.search(r"Maximum resident set size \(kbytes\): (\d+)", f.read()).group(1))
    return steps / summary["wall_time_s"], rss


def rate(r):
    return f"{r / 1e3:.3g} k" if r < 1e6 else f"{r / 1e6:.3g} M"


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--bin", default=os.path.join(ROOT, "build/ci/flocksim"))
    ap.add_argument("--quick", action="store_true", help="10^2 and 10^3 robots, few steps; never writes the docs")
    ap.add_argument("--no-write", action="store_true", help="print the table only")
    ap.add_argument("--methods", default=",".join(METHODS), help="comma-separated subset")
    args = ap.parse_args()
    if not os.access(args.bin, os.X_OK):
        sys.exit(f"method_scaling.py: no binary at {args.bin} (build the ci or release preset)")
    write = not (args.quick or args.no_write)
    load_before = open("/proc/loadavg").read().split()[:3]
    rows = []
    with tempfile.TemporaryDirectory() as work:
        for name in args.methods.split(","):
            label, build, cases = METHODS[name]
            base = None
            for n, steps in cases.items():
                if args.quick:
                    if n > 1000:
                        continue
                    steps = max(2, steps // 10)
                path = os.path.join(work, f"{name}_{n}.yaml")
                with open(path, "w") as f:
                    yaml.safe_dump(build(n), f, default_flow_style=None, sort_keys=False)
                print(f"{name} N={n}: {steps} steps, 1 and 2 threads", file=sys.stderr, flush=True)
                r1, _ = measure(args.bin, path, steps, 1, work)
                r2, rss = measure(args.bin, path, steps, 2, work)
                r1 *= n
                r2 *= n
                us = 1e6 / r2
                base = base or us
                rows.append(f"| {label} | {n:,} | {steps:,} | {rate(r1)} | {rate(r2)} | {us:.1f} | "
                            f"{us / base:.2f} | {rss / 1024:.0f} MB ({rss * 1.024 / n:.1f} kB/robot) |")
    load_after = open("/proc/loadavg").read().split()[:3]
    table = (f"Generated by `scripts/method_scaling.py` on {time.strftime('%Y-%m-%d', time.gmtime())} "
             f"({os.cpu_count()} cores; load average {' '.join(load_before)} before, {' '.join(load_after)} after; "
             f"`{os.path.relpath(args.bin, ROOT)}`).\n\n"
             "| method | robots | steps | 1 thread (robot-steps/s) | 2 threads | cost per robot-step, 2 threads (µs) "
             "| cost / cost at 10² | peak RSS (2 threads) |\n|---|---|---|---|---|---|---|---|\n" + "\n".join(rows))
    print(table)
    if write:
        replace_block(os.path.join(ROOT, "docs/performance.md"), "method-scaling", table)
        print("wrote docs/performance.md", file=sys.stderr)


if __name__ == "__main__":
    main()
