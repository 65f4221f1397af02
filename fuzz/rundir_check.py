"""The body of fuzz/fuzz_rundir.cpp and python/tests/test_rundir_corruption.py.

A run directory (a copy of tests/data/rundir/csv or .../h5, both written by
`flocksim run`) gets one file replaced by the input, then the readers of
`flocksim view` and `flocksim plot` read it as those commands do. The
expected outcomes are success or the package's own RunDirError with a
message naming the file's path; anything else is a bug, returned as text.

Input layout: byte 0 picks the file (FILES[b % len]) and the template
(csv for an even b // len, h5 for an odd one, and always h5 for the files
only it has: trajectory.h5 and its checksum record); the rest is the file's
content. A changed trajectory.h5 no longer matches its checksum record, so
the readers refuse it before libhdf5 sees it (docs/fuzzing.md#corrupted-trajectoryh5).
"""

from __future__ import annotations

import os
import sys
import tempfile
import traceback

FILES = ("trajectory.csv", "trajectory.h5", "model.json", "summary.json", "scenario.yaml", "metrics.csv",
         "trajectory.h5.sum")
#: Files only the h5 template has: they pick it whatever byte 0 says.
H5_ONLY = ("trajectory.h5", "trajectory.h5.sum")

_templates: dict[str, dict[str, bytes]] = {}
_work = ""
#: The clean errors of the last check(), one per reader that refused the directory.
last_errors: list[str] = []


def setup(template_root: str) -> None:
    """Reads the template run directories once and makes the scratch directory."""
    global _work
    for kind in ("csv", "h5"):
        d = os.path.join(template_root, kind)
        _templates[kind] = {}
        for n in sorted(os.listdir(d)):
            with open(os.path.join(d, n), "rb") as f:
                _templates[kind][n] = f.read()
    # tmpfs where there is one: thousands of small writes a minute.
    _work = tempfile.mkdtemp(prefix="fuzz_rundir.", dir="/dev/shm" if os.path.isdir("/dev/shm") else None)
    # Everything the readers import, imported now: the first input must not pay
    # seconds of imports (under the fuzzer's line tracing) against its -timeout.
    import flocksim_plot.rundir  # noqa: F401
    import flocksim_view.pack  # noqa: F401
    import flocksim_view.page  # noqa: F401
    import flocksim_view.rundir  # noqa: F401
    for kind in _templates:
        name = "summary.json"
        check(bytes([FILES.index(name) + (len(FILES) if kind == "h5" else 0)]) + _templates[kind][name])


def layout(data: bytes) -> tuple[str, str, bytes]:
    """(template, file name, content) of one input."""
    if not data:
        return "csv", FILES[0], b""
    name = FILES[data[0] % len(FILES)]
    kind = "h5" if (data[0] // len(FILES)) % 2 or name in H5_ONLY else "csv"
    return kind, name, data[1:]


def make_run_dir(kind: str, name: str, content: bytes) -> str:
    """Template ``kind``'s run directory with ``name`` holding ``content``
    (restore_run_dir() puts the template back: only what changed is written)."""
    d = os.path.join(_work, kind)
    if not os.path.isdir(d):
        os.mkdir(d)
        for n, text in _templates[kind].items():
            with open(os.path.join(d, n), "wb") as f:
                f.write(text)
    with open(os.path.join(d, name), "wb") as f:
        f.write(content)
    if name == "scenario.yaml" and "model.json" in _templates[kind]:  # read only without model.json
        os.remove(os.path.join(d, "model.json"))
    return d


def restore_run_dir(kind: str, name: str) -> None:
    """Undoes make_run_dir(kind, name, ...)."""
    d = os.path.join(_work, kind)
    for n in (name, "model.json"):
        path = os.path.join(d, n)
        if n in _templates[kind]:
            with open(path, "wb") as f:
                f.write(_templates[kind][n])
        elif os.path.exists(path):
            os.remove(path)


def read_as_view(run_dir: str) -> None:
    """What `flocksim view` reads, packs and renders (flocksim_view.__main__.build without the bundle)."""
    from flocksim_view import page, rundir
    from flocksim_view.pack import MAX_ROBOT_STEPS, pack

    traj_path = rundir.trajectory_path(run_dir)
    scenario = rundir.load_scenario_of(run_dir)
    summary = rundir.load_summary(os.path.join(run_dir, rundir.SUMMARY))
    traj = rundir.load_trajectory(traj_path, max_robot_steps=MAX_ROBOT_STEPS)
    features = rundir.features_of(scenario, traj.header)
    doc = pack(traj, scenario, summary, features, "fuzz", MAX_ROBOT_STEPS)
    page.render(doc, "")  # json.dumps(allow_nan=False): a NaN would break the page


def read_as_plot(run_dir: str) -> None:
    """What `flocksim plot` reads before drawing (flocksim_plot.cli.plot_run)."""
    from flocksim_plot import rundir

    rundir.load_trajectory(rundir.trajectory_path(run_dir))
    rundir.load_json(os.path.join(run_dir, "summary.json"))
    rundir.load_scenario_of(run_dir)
    rundir.load_metrics(run_dir)


def check(data: bytes) -> str | None:
    """None if every reader succeeded or failed cleanly; else what went wrong."""
    import flocksim_common

    kind, name, content = layout(data)
    run_dir = make_run_dir(kind, name, content)
    last_errors.clear()
    try:
        for reader in (read_as_view, read_as_plot):
            try:
                reader(run_dir)
            except flocksim_common.RunDirError as e:
                text = str(e)
                last_errors.append(text)
                if run_dir not in text:
                    return f"{reader.__name__}: {name} ({kind}): a RunDirError that names no path: {text!r}"
            except Exception:  # noqa: BLE001 -- the point: any other exception is a traceback for the user
                return f"{reader.__name__}: {name} ({kind}):\n{traceback.format_exc()}"
        return None
    finally:
        restore_run_dir(kind, name)


if __name__ == "__main__":  # replay saved inputs: python3 fuzz/rundir_check.py TEMPLATE_ROOT FILE...
    sys.path[:0] = [os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "python")]
    setup(sys.argv[1])
    bad = 0
    for path in sys.argv[2:]:
        with open(path, "rb") as f:
            problem = check(f.read())
        print(f"{path}: {problem or 'ok'}")
        bad += problem is not None
    sys.exit(1 if bad else 0)
