#!/usr/bin/python3
"""flocksim next to minimal numpy implementations of the same models, in one sitting.

Times, alternately and --reps times each (the median is reported):

* Vicsek (scenarios/baselines/vicsek.yaml: N = 400, L = 10, r = 1, η = 2,
  v₀ = 0.03, Δt = 1) for --vicsek-steps steps, against
  scripts/reference/vicsek_numpy.py with the same N, box, r, η, v₀, Δt and steps;
* Olfati-Saber Algorithm 2 (scenarios/baselines/olfati_saber_alg2.yaml: N = 50,
  dt = 0.05, 1,600 steps), against scripts/reference/olfati_saber_numpy.py.

Each flocksim row is the whole `flocksim run` process on 1 thread: "as
shipped" writes what the scenario writes by default (trajectory.csv,
metrics.csv, summary.json, model.json); "engine only" turns the swarm
metrics off and logs the trajectory only at the first and last step. Each
numpy row is its whole process (interpreter start and imports included) and,
separately, its time-step loop alone. Wall time and the child's CPU time
(user + sys, from getrusage) are both recorded: on a loaded machine the CPU
time is the steadier figure, and the ratios are given for both.

The numpy programs are timing baselines written from docs/baseline-models.md,
not reference results: their random streams differ from flocksim's.

Writes the table between <!-- vs-reference:begin --> and <!-- vs-reference:end -->
in docs/performance.md (unless --no-docs).

Usage: /usr/bin/python3 scripts/vs_reference.py [--bin build/ci/flocksim] [--reps 3]
"""
import argparse
import json
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
PY = "/usr/bin/python3"


def timed(cmd, env=None):
    """(wall s, child CPU s, stdout) of one process."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    out = subprocess.run(cmd, cwd=ROOT, env=env, check=True, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return wall, cpu, out.stdout


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--bin", default="build/ci/flocksim")
    ap.add_argument("--reps", type=int, default=3)
    ap.add_argument("--vicsek-steps", type=int, default=1000)
    ap.add_argument("--no-docs", action="store_true", help="print the table only")
    args = ap.parse_args()
    flocksim = os.path.join(ROOT, args.bin) if not os.path.isabs(args.bin) else args.bin
    # numpy's BLAS and the scenario both on one thread: the comparison is per core.
    env = dict(os.environ, OPENBLAS_NUM_THREADS="1", OMP_NUM_THREADS="1", MKL_NUM_THREADS="1")
    tmp = tempfile.mkdtemp(prefix="vs_reference.")
    vs = args.vicsek_steps
    os_steps = 1600

    def fs(scenario, extra, tag):
        out = os.path.join(tmp, tag)
        return [flocksim, "run", scenario, "--threads", "1", "--quiet", "--out", out] + extra

    engine_only = ["--set", "metrics.enabled=false", "--format", "hdf5", "--log-every", "1000000"]
    cases = {
        "vicsek_numpy": [PY, "scripts/reference/vicsek_numpy.py", "--n", "400", "--box", "10", "--r", "1",
                         "--eta", "2", "--v0", "0.03", "--dt", "1", "--steps", str(vs)],
        "vicsek_shipped": fs("scenarios/baselines/vicsek.yaml", ["--set", f"time.max_steps={vs}"], "v1"),
        "vicsek_engine": fs("scenarios/baselines/vicsek.yaml", ["--set", f"time.max_steps={vs}"] + engine_only, "v2"),
        "olfati_numpy": [PY, "scripts/reference/olfati_saber_numpy.py", "--n", "50", "--steps", str(os_steps),
                         "--dt", "0.05"],
        "olfati_shipped": fs("scenarios/baselines/olfati_saber_alg2.yaml", [], "o1"),
        "olfati_engine": fs("scenarios/baselines/olfati_saber_alg2.yaml", engine_only, "o2"),
    }
    # --quiet exists only where the progress line does; without it the run is silent anyway.
    probe = subprocess.run([flocksim, "run", "--help"], stdout=subprocess.PIPE, text=True).stdout
    if "--quiet" not in probe:
        for k, c in cases.items():
            if c[0] == flocksim:
                c.remove("--quiet")
    load_before = open("/proc/loadavg").read().split()[:3]
    samples = {k: [] for k in cases}
    loops = {k: [] for k in cases}
    for _ in range(args.reps):
        for k, cmd in cases.items():  # interleaved, so load drifts hit every case alike
            wall, cpu, out = timed(cmd, env)
            samples[k].append((wall, cpu))
            if k.endswith("numpy"):
                loops[k].append(json.loads(out.strip().splitlines()[-1])["wall_s"])
    load_after = open("/proc/loadavg").read().split()[:3]

    def med(k, i):
        return statistics.median(s[i] for s in samples[k])

    rows = []
    for model, n, steps, scen in (("Vicsek", 400, vs, "vicsek.yaml"), ("Olfati-Saber Alg. 2", 50, os_steps,
                                                                        "olfati_saber_alg2.yaml")):
        key = "vicsek" if model == "Vicsek" else "olfati"
        np_wall, np_cpu = med(f"{key}_numpy", 0), med(f"{key}_numpy", 1)
        np_loop = statistics.median(loops[f"{key}_numpy"])
        ps = n * steps
        rows.append(f"| {model} | numpy, whole process | {n} | {steps:,} | {np_wall:.3f} | {np_cpu:.3f} | "
                    f"{ps / np_cpu / 1e6:.2f} M | 1 | 1 |")
        rows.append(f"| {model} | numpy, time-step loop only | {n} | {steps:,} | {np_loop:.3f} | | "
                    f"{ps / np_loop / 1e6:.2f} M (wall) | | |")
        for tag, label in (("shipped", "flocksim, as shipped (default output)"),
                           ("engine", "flocksim, engine only (no metrics, no trajectory)")):
            w, c = med(f"{key}_{tag}", 0), med(f"{key}_{tag}", 1)
            rows.append(f"| {model} | {label} | {n} | {steps:,} | {w:.3f} | {c:.3f} | {ps / c / 1e6:.2f} M | "
                        f"{np_wall / w:.2f}× | {np_cpu / c:.2f}× |")
    table = "\n".join([
        f"Generated by `scripts/vs_reference.py --reps {args.reps}` on {time.strftime('%Y-%m-%d', time.gmtime())} "
        f"({os.cpu_count()} cores; load average {' '.join(load_before)} before, {' '.join(load_after)} after; "
        f"`{args.bin}`, 1 thread; numpy {subprocess.run([PY, '-c', 'import numpy; print(numpy.__version__)'], stdout=subprocess.PIPE, text=True).stdout.strip()}). "
        f"Median of {args.reps} interleaved repetitions; a ratio above 1 means flocksim is faster "
        f"(numpy's whole-process time over flocksim's).",
        "",
        "| model | implementation | N | steps | wall (s) | CPU (s) | particle-steps / CPU s | speed-up, wall | speed-up, CPU |",
        "|---|---|---|---|---|---|---|---|---|",
    ] + rows)
    print(table)
    if not args.no_docs:
        subprocess.run([PY, "scripts/docs_block.py", "docs/performance.md", "vs-reference"], cwd=ROOT,
                       input=table + "\n", text=True, check=True)


if __name__ == "__main__":
    sys.exit(main())
