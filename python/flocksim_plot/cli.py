"""Command line of ``python3 -m flocksim_plot RUN_DIR``: find what the directory
holds, check the Python packages, draw and save the figures."""

from __future__ import annotations

import argparse
import importlib
import os
import sys
import traceback

from flocksim_plot import EXIT_BAD_INPUT, EXIT_FAILURE, EXIT_OK, RunDirError

PROG = "flocksim plot"
INSTALL_HINT = "apt-get install python3-matplotlib python3-numpy python3-yaml python3-h5py"

# File names, repeated here so that detection needs no third-party package.
TRAJECTORY, SUMMARY, MC_SUMMARY, SCENARIO = "trajectory.csv", "summary.json", "mc_summary.json", "scenario.yaml"
TRAJECTORY_H5 = "trajectory.h5"  # `flocksim run --format hdf5`; read in place of the CSV
MODEL = "model.json"
COMPARISON = "comparison.json"  # `flocksim compare`: DIR/comparison.png beside it
SWEEP_CSV, SWEEP_JSON = "sweep.csv", "sweep.json"  # `flocksim sweep`
TUNE_JSON, TRIALS_CSV = "tune.json", "trials.csv"  # `flocksim tune`
FIGURE_DIR = "figures"

DESCRIPTION = """\
Write the figures of a flocksim run or Monte-Carlo directory as PNG and SVG
into RUN_DIR/figures/.

  run dir: the plot kinds its method lists in RUN_DIR/model.json ("method":
           {"plots": [...]}; `flocksim plot --help` lists every method's), of
           paths3d, views, gathering, clearance, trajectories, graph_snapshots,
           v_alpha, v_beta, headings, speeds; and, for every method,
           swarm_metrics from RUN_DIR/metrics.csv (or trajectory.h5's metrics/)
  Monte-Carlo dir (mc_summary.json): mc_time_to_goal, mc_success, mc_clearance
  comparison dir (comparison.json of `flocksim compare`): comparison, written
           as RUN_DIR/comparison.png and .svg (beside the table it draws)
  sweep dir (sweep.csv and sweep.json of `flocksim sweep`): sweep_success and
           sweep_metrics: lines with the Wilson band for one --param, heat maps
           for two (a point per cell for more)
  tune dir (tune.json and trials.csv of `flocksim tune`): tune_convergence
           (objective and best so far per trial, held-out marks) and tune_params

A run of more than 50 robots is drawn through the tracks of 50 of them
(evenly spaced ids, the same at every seed) over a density image of every
position; above 10 robots the legend has one entry for them all. A 3D run
(z varies) also gets paths3d and views, whatever its method lists.

Obstacles, the goal and d_r are read from RUN_DIR/model.json (written by
`flocksim run`; an older run directory without it falls back to its
scenario.yaml). Exit codes: 0 done, 1 a missing Python package or an internal
error, 2 a missing or malformed RUN_DIR."""


def detect(run_dir: str) -> list[str]:
    """What ``run_dir`` holds: ["run"], ["mc"] or both, ["comparison"], ["sweep"] or ["tune"]; raises RunDirError otherwise."""
    if not os.path.exists(run_dir):
        raise RunDirError(f"{run_dir}: no such directory")
    if not os.path.isdir(run_dir):
        raise RunDirError(f"{run_dir}: not a directory")
    if os.path.isfile(os.path.join(run_dir, COMPARISON)):
        return ["comparison"]
    if os.path.isfile(os.path.join(run_dir, SWEEP_CSV)) and os.path.isfile(os.path.join(run_dir, SWEEP_JSON)):
        return ["sweep"]
    if os.path.isfile(os.path.join(run_dir, TUNE_JSON)) and os.path.isfile(os.path.join(run_dir, TRIALS_CSV)):
        return ["tune"]
    has = {name: os.path.isfile(os.path.join(run_dir, name)) for name in (TRAJECTORY, SUMMARY, MC_SUMMARY)}
    h5 = os.path.isfile(os.path.join(run_dir, TRAJECTORY_H5))
    has[TRAJECTORY] = has[TRAJECTORY] or h5
    kinds = []
    if has[TRAJECTORY] and has[SUMMARY]:
        kinds.append("run")
    elif has[TRAJECTORY] != has[SUMMARY]:
        present, absent = (TRAJECTORY_H5 if h5 else TRAJECTORY, SUMMARY) if has[TRAJECTORY] else (SUMMARY, TRAJECTORY)
        raise RunDirError(f"{run_dir}: has {present} but no {absent}; a `flocksim run` directory holds both")
    if has[MC_SUMMARY]:
        kinds.append("mc")
    if not kinds:
        raise RunDirError(f"{run_dir}: not a flocksim run directory: it has neither {TRAJECTORY} and {SUMMARY} "
                          f"(from `flocksim run`) nor {MC_SUMMARY} (from `flocksim mc`) nor {COMPARISON} "
                          "(from `flocksim compare`)")
    return kinds


def missing_packages(names: list[str]) -> list[tuple[str, str]]:
    """(package, reason) of every module in ``names`` that cannot be imported."""
    missing = []
    for name in names:
        try:
            importlib.import_module(name)
        except ImportError as e:
            missing.append((name, str(e)))
    return missing


def plot_run(run_dir: str, out_dir: str) -> list[str]:
    """Draws and saves the figures of a `flocksim run` directory."""
    from flocksim_plot import kinds, rundir, style

    traj = rundir.load_trajectory(rundir.trajectory_path(run_dir))
    summary = rundir.load_json(os.path.join(run_dir, SUMMARY))
    if not os.path.exists(os.path.join(run_dir, MODEL)) and not os.path.exists(os.path.join(run_dir, SCENARIO)):
        print(f"{PROG}: note: {os.path.join(run_dir, MODEL)} not found; drawing without obstacles or goal",
              file=sys.stderr)
    scenario = rundir.load_scenario_of(run_dir)
    wanted = kinds.with_3d(scenario.plots if scenario.plots is not None else kinds.legacy_kinds(traj), traj)
    written = []
    for name, draw in kinds.select(wanted, traj, lambda msg: print(f"{PROG}: note: {msg}", file=sys.stderr)):
        written += style.save(draw(traj, summary, scenario), out_dir, name)
    # Whatever the method: the closest inter-robot distance over time, and the
    # swarm metrics' time series when the run logged them.
    if traj.n_robots >= 2:
        from flocksim_plot import interrobot

        written += style.save(interrobot.closest_distance(traj, summary, scenario), out_dir, interrobot.FIGURE)
    series = rundir.load_metrics(run_dir)
    if series is not None:
        from flocksim_plot import swarm

        written += style.save(swarm.swarm_metrics(series, summary), out_dir, swarm.FIGURE)
    return written


def plot_mc(run_dir: str, out_dir: str) -> list[str]:
    """Draws and saves the figures of a `flocksim mc` directory."""
    from flocksim_plot import montecarlo, rundir, style

    mc = rundir.load_mc_summary(os.path.join(run_dir, MC_SUMMARY))
    written = []
    for name, draw in montecarlo.FIGURES:
        written += style.save(draw(mc), out_dir, name)
    return written


def _error(message: str) -> None:
    print(f"{PROG}: error: {message}", file=sys.stderr)


def main(argv: list[str] | None = None) -> int:
    """Runs the command; returns its exit code."""
    parser = argparse.ArgumentParser(prog=PROG, description=DESCRIPTION,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("run_dir", metavar="RUN_DIR", help="directory written by `flocksim run` or `flocksim mc`")
    args = parser.parse_args(argv)
    run_dir = args.run_dir
    try:
        kinds = detect(run_dir)
    except RunDirError as e:
        _error(str(e))
        return EXIT_BAD_INPUT
    # PyYAML only for the scenario.yaml of a run directory older than model.json.
    legacy = not os.path.exists(os.path.join(run_dir, MODEL)) and os.path.exists(os.path.join(run_dir, SCENARIO))
    h5 = "run" in kinds and os.path.isfile(os.path.join(run_dir, TRAJECTORY_H5))
    needed = ["numpy", "matplotlib"] + (["yaml"] if legacy else []) + (["h5py"] if h5 else [])
    missing = missing_packages(needed)
    if missing:
        _error(f"{sys.executable} cannot import " + "; ".join(f"{n} ({why})" for n, why in missing)
               + f".\nInstall the Debian packages with: {INSTALL_HINT}\n"
               "(or point FLOCKSIM_PYTHON at a Python 3 that has matplotlib, numpy and PyYAML)")
        return EXIT_FAILURE
    from flocksim_plot import style

    style.apply()
    out_dir = os.path.join(run_dir, FIGURE_DIR)
    written = []
    try:
        if "run" in kinds:
            written += plot_run(run_dir, out_dir)
        if "mc" in kinds:
            written += plot_mc(run_dir, out_dir)
        if "comparison" in kinds:
            from flocksim_plot import comparison

            written += comparison.plot(run_dir)
        if "sweep" in kinds:
            from flocksim_plot import sweep

            written += sweep.plot(run_dir, out_dir)
        if "tune" in kinds:
            from flocksim_plot import tune

            written += tune.plot(run_dir, out_dir)
    except RunDirError as e:
        _error(str(e))
        return EXIT_BAD_INPUT
    except OSError as e:
        _error(f"cannot write the figures in {out_dir}: {e}")
        return EXIT_FAILURE
    except Exception:  # noqa: BLE001 — report any drawing failure as an internal error, exit 1
        traceback.print_exc()
        _error(f"internal error while drawing the figures of {run_dir}")
        return EXIT_FAILURE
    for path in written:
        print(f"wrote {path}")
    return EXIT_OK
