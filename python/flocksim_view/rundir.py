"""Reading a run directory with the standard library: trajectory.csv into
per-column grids (a trajectory.h5 needs h5py and numpy, see
:mod:`flocksim_common.trajectory_h5`, and is read into the same grids, only
the steps the replay keeps), summary.json, and the parts of model.json the viewer draws
(read by :mod:`flocksim_common.model`, whose plain-list obstacles the viewer
embeds as they are). A run directory written before model.json existed falls
back to its scenario.yaml (PyYAML).

Every problem is raised as :class:`ViewError` naming the file.
"""

from __future__ import annotations

import csv
import math
import os
from array import array
from dataclasses import dataclass, field

from flocksim_common import jsonfile, model, trajectory_h5
from flocksim_common.scenario import ScenarioFile, empty_obstacles, section
from flocksim_view import ViewError

TRAJECTORY = "trajectory.csv"
TRAJECTORY_H5 = trajectory_h5.TRAJECTORY_H5
SUMMARY = "summary.json"
SCENARIO = "scenario.yaml"
MODEL = model.MODEL

#: Columns every trajectory.csv starts with that the viewer needs.
REQUIRED_COLUMNS = ("step", "time", "robot", "leader", "x", "y", "z", "heading")

#: Controller status columns the viewer shows for a method with a leader (the
#: leader's gathering state, follower modes, the BFS tree's parents), when present.
STATUS_COLUMNS = ("gathering", "mode", "parent")

#: Per-robot columns the robot inspector shows (the velocity the robot moved
#: with after its last command, and its obstacle clearance).
MOTION_COLUMNS = ("vx", "vy", "vz", "speed", "clearance")

METRICS = "metrics.csv"


def _fail(path: str, what: str) -> ViewError:
    return ViewError(f"{path}: {what}")


@dataclass
class Trajectory:
    """Per-column grids of a trajectory, row-major [step][robot].

    ``grids[name]`` is an ``array('d')`` of ``len(steps) * len(robots)``
    values; a (step, robot) row missing from the file is filled from the
    robot's nearest earlier row (or its first row), so a replay never shows a
    robot jumping to the origin.
    """

    path: str
    steps: list[int]
    times: list[float]
    robots: list[int]
    grids: dict[str, array]
    header: list[str]
    #: Steps in the file when the reader kept only every ``stride``-th (None: all were read).
    source_step_count: int | None = None
    stride: int = 1

    def value(self, name: str, k: int, i: int) -> float:
        """Column ``name`` of robot index ``i`` at step index ``k``."""
        return self.grids[name][k * len(self.robots) + i]


@dataclass
class Scenario:
    """What the viewer draws from the run's model; every field has a default so
    that a run directory without model.json or scenario.yaml still replays."""

    path: str | None = None
    name: str = ""
    description: str = ""
    controller: str = ""
    dt: float | None = None
    body_radius: float | None = None
    follower_range: float = 10.0
    desired_spacing: float = 1.0
    comm_range: float | None = None
    goal: list[float] | None = None
    goal_tolerance: float | None = None
    obstacles: dict[str, list] = field(default_factory=empty_obstacles)
    #: model.json's method.planar and method.leader (or a robot flagged leader); None without them.
    planar: bool | None = None
    leader: bool | None = None
    #: model.json's method.status_columns (the controller's per-robot outputs).
    status_columns: list[str] = field(default_factory=list)
    #: Per robot (model.json's robots): sensing, radio (comm) and sonar ranges, m; the sonar ring.
    sensing_ranges: list[float] = field(default_factory=list)
    comm_ranges: list[float | None] = field(default_factory=list)
    sonar_ranges: list[float] = field(default_factory=list)
    sonar_ring: dict | None = None
    #: The light the robots' light sensors read (model.json world.light; params.light_position in
    #: run directories written before the light was the world's), [x, y, z]; None without.
    light: list[float] | None = None


@dataclass(frozen=True)
class Features:
    """How to draw the run, from what its method says about its runs (never from its name)."""

    planar: bool  #: 2D: a top view, robots as darts along their headings, the connection graph
    leader: bool  #: a leader: its gathering state, follower modes and the BFS tree (robot → parent)


# --------------------------------------------------------------------------
# trajectory.csv


def _column_indices(path: str, header: list[str], wanted: tuple[str, ...]) -> dict[str, int]:
    missing = [c for c in REQUIRED_COLUMNS if c not in header]
    if missing:
        raise _fail(path, "not a flocksim trajectory CSV: the header lacks column"
                    f"{'s' if len(missing) > 1 else ''} {', '.join(missing)} "
                    f"(got '{','.join(header)[:120]}')")
    return {name: header.index(name) for name in wanted if name in header}


def _parse_float(path: str, line: int, name: str, cell: str) -> float:
    # An empty cell is a value not computed at that step (metrics.csv, docs/metrics.md#schedules).
    if not cell.strip():
        return math.nan
    try:
        return float(cell)
    except ValueError:
        raise _fail(path, f"line {line}, column {name}: not a number ('{cell[:40]}')") from None


def _read_columns(path: str, status: tuple[str, ...]) -> tuple[list[str], dict[str, array]]:
    """Header and the wanted columns as flat arrays in file order."""
    try:
        f = open(path, newline="", encoding="utf-8")
    except OSError as e:
        raise _fail(path, f"cannot open the trajectory CSV ({e.strerror})") from e
    with f:
        reader = csv.reader(f)
        try:
            header = [h.strip() for h in next(reader, [])]
            if not header:
                raise _fail(path, "empty file, expected a flocksim trajectory CSV")
            index = _column_indices(path, header, REQUIRED_COLUMNS + status)
            cols = {name: array("d") for name in index}
            width = len(header)
            for row in reader:
                if not row:
                    continue
                if len(row) != width:
                    raise _fail(path, f"line {reader.line_num}: {len(row)} fields, the header has {width}")
                for name, j in index.items():
                    cell = row[j]
                    cols[name].append(_parse_float(path, reader.line_num, name, cell) if cell.strip() else math.nan)
        except (csv.Error, UnicodeDecodeError) as e:
            raise _fail(path, f"cannot read the trajectory CSV ({e})") from e
    if not cols["step"]:
        raise _fail(path, "no data rows")
    return header, cols


def _fill_gaps(grid: array, n_robots: int) -> None:
    """Replaces NaN cells by the robot's nearest earlier value, else its first value."""
    for i in range(n_robots):
        cells = range(i, len(grid), n_robots)
        last = next((grid[c] for c in cells if not math.isnan(grid[c])), None)
        if last is None:
            continue  # the robot never logs this column
        for c in cells:
            if math.isnan(grid[c]):
                grid[c] = last
            else:
                last = grid[c]


def trajectory_path(run_dir: str) -> str:
    """RUN_DIR/trajectory.h5 when there is one, else RUN_DIR/trajectory.csv."""
    h5 = os.path.join(run_dir, TRAJECTORY_H5)
    return h5 if os.path.isfile(h5) else os.path.join(run_dir, TRAJECTORY)


def _load_h5(path: str, status: tuple[str, ...], max_robot_steps: int | None) -> Trajectory:
    """A trajectory.h5 into the grids of :func:`load_trajectory`; with ``max_robot_steps``
    only the frames the replay keeps (:func:`flocksim_view.pack.frame_indices`) are read."""
    import numpy as np  # trajectory_h5.load has checked it is there

    from flocksim_view.pack import frame_indices

    rows, stride, total = None, 1, None
    if max_robot_steps:
        total, n = trajectory_h5.step_count(path, ViewError)
        frames, stride = frame_indices(total, n, max_robot_steps)
        rows = frames if stride > 1 else None
    t = trajectory_h5.load(path, ViewError, wanted=REQUIRED_COLUMNS + status, rows=rows)
    grids: dict[str, array] = {}
    for name, values in t.columns.items():
        grid = array("d")
        grid.frombytes(np.ascontiguousarray(values, dtype=np.float64).tobytes())
        if np.isnan(values).any():
            _fill_gaps(grid, t.n_robots)
        grids[name] = grid
    return Trajectory(path=path, steps=[int(s) for s in t.steps], times=[float(x) for x in t.time],
                      robots=list(range(t.n_robots)), grids=grids, header=t.header,
                      source_step_count=total if stride > 1 else None, stride=stride)


def load_trajectory(path: str, status: tuple[str, ...] = STATUS_COLUMNS,
                    max_robot_steps: int | None = None) -> Trajectory:
    """Reads ``path`` into per-column [step][robot] grids (see :class:`Trajectory`);
    a ``.h5`` file is read by :func:`_load_h5`, a CSV entirely."""
    if path.endswith(".h5"):
        return _load_h5(path, status, max_robot_steps)
    header, cols = _read_columns(path, status)
    for name in ("step", "robot", "time"):
        if not all(math.isfinite(v) for v in cols[name]):
            raise _fail(path, "every row needs a finite step, time and robot number")
    steps = sorted({int(v) for v in cols["step"]})
    robots = sorted({int(v) for v in cols["robot"]})
    step_at = {s: k for k, s in enumerate(steps)}
    robot_at = {r: i for i, r in enumerate(robots)}
    n, total = len(robots), len(steps) * len(robots)
    cells = [step_at[int(s)] * n + robot_at[int(r)] for s, r in zip(cols["step"], cols["robot"])]
    if len(set(cells)) != len(cells):
        raise _fail(path, "a (step, robot) pair appears more than once")
    grids: dict[str, array] = {}
    for name, values in cols.items():
        if name in ("step", "robot"):
            continue
        grid = array("d", [math.nan]) * total
        for cell, v in zip(cells, values):
            grid[cell] = v
        _fill_gaps(grid, n)
        grids[name] = grid
    times = [0.0] * len(steps)
    for cell, t in zip(cells, cols["time"]):
        times[cell // n] = t
    return Trajectory(path=path, steps=steps, times=times, robots=robots, grids=grids, header=header)


# --------------------------------------------------------------------------
# summary.json


def load_summary(path: str) -> dict | None:
    """summary.json as a dict, or None when the file is absent."""
    return jsonfile.load_object(path, ViewError) if os.path.exists(path) else None


# --------------------------------------------------------------------------
# model.json (scenario.yaml for older run directories)


def _description(path: str) -> str:
    """The ``description:`` of the scenario copy at ``path`` ("" without the file or PyYAML).

    The description is prose, not part of the model, so model.json does not carry it.
    """
    try:
        doc = ScenarioFile(path, ViewError).read()
    except ViewError:
        return ""
    return str((doc or {}).get("description", ""))


def load_scenario_of(run_dir: str) -> Scenario:
    """The drawable parts of the run in ``run_dir``, from its model.json."""
    m = model.load(os.path.join(run_dir, MODEL), ViewError)
    if m is None:
        return load_scenario(os.path.join(run_dir, SCENARIO))
    return Scenario(
        path=m.path,
        name=m.name,
        description=_description(os.path.join(run_dir, SCENARIO)),
        controller=m.controller,
        dt=m.dt,
        body_radius=m.body_radius(),
        follower_range=float(m.param("follower_range", 10.0)),
        desired_spacing=float(m.param("desired_spacing", 1.0)),
        comm_range=m.comm_range(),
        goal=m.goal,
        goal_tolerance=m.goal_tolerance,
        obstacles=m.obstacles,
        planar=None if m.method is None else m.method.planar,
        leader=None if m.method is None else m.method.leader or any(r.get("leader") is True for r in m.robots),
        status_columns=[] if m.method is None else list(m.method.status_columns),
        sensing_ranges=[_finite_or_none(r.get("sensing_range")) for r in m.robots],
        comm_ranges=[_finite_or_none(r.get("comm_range")) for r in m.robots],
        sonar_ranges=[_finite_or_none(r.get("sonar_range")) for r in m.robots],
        sonar_ring=next((r["sonar_ring"] for r in m.robots if isinstance(r.get("sonar_ring"), dict)), None),
        light=m.light if m.light is not None else _light(m.param("light_position")),
    )


def _finite_or_none(v) -> float | None:
    return float(v) if isinstance(v, (int, float)) and math.isfinite(v) else None


def _light(v) -> list[float] | None:
    """params.light_position ([x, y] or [x, y, z]) as [x, y, z]."""
    if isinstance(v, list) and len(v) in (2, 3) and all(isinstance(c, (int, float)) for c in v):
        return [float(c) for c in v] + [0.0] * (3 - len(v))
    return None


# --------------------------------------------------------------------------
# metrics.csv (or trajectory.h5's metrics/)


def load_metrics(run_dir: str) -> dict[str, list[float]] | None:
    """The swarm metrics' time series (docs/metrics.md#in-runs) as {column: values},
    "step" among them; None when the run logged none."""
    path = os.path.join(run_dir, METRICS)
    if os.path.isfile(path):
        try:
            with open(path, newline="", encoding="utf-8") as f:
                rows = [row for row in csv.reader(f) if row]
        except (OSError, csv.Error, UnicodeDecodeError) as e:
            raise _fail(path, f"cannot read the metrics ({e})") from e
        if not rows or "step" not in rows[0]:
            raise _fail(path, "not a flocksim metrics.csv: no header with a step column")
        header = [h.strip() for h in rows[0]]
        out: dict[str, list[float]] = {h: [] for h in header}
        for line, row in enumerate(rows[1:], start=2):
            if len(row) != len(header):
                raise _fail(path, f"line {line}: {len(row)} fields, the header has {len(header)}")
            for h, cell in zip(header, row):
                out[h].append(_parse_float(path, line, h, cell))
        return out
    h5 = os.path.join(run_dir, TRAJECTORY_H5)
    if os.path.isfile(h5):
        series = trajectory_h5.load_metrics(h5, ViewError)
        return None if series is None else {k: [float(x) for x in v] for k, v in series.items()}
    return None


def load_scenario(path: str) -> Scenario:
    """The drawable parts of the scenario file ``path``; an absent file gives an empty world.

    Deprecated: only for run directories written before model.json; it re-derives
    shapes and defaults the simulator has already resolved. Remove with them.
    """
    src = ScenarioFile(path, ViewError)
    doc = src.read()
    if doc is None:
        return Scenario()
    time, swarm, mission = section(doc, "time"), section(doc, "swarm"), section(doc, "mission")
    lf, sa = section(doc, "leader_flocking"), section(doc, "sa_flocking")
    goal = mission.get("goal")
    return Scenario(
        path=path,
        name=str(doc.get("name", "")),
        description=str(doc.get("description", "")),
        controller=str(doc.get("controller", "")),
        dt=src.optional_number("time", time, "dt"),
        body_radius=src.optional_number("swarm", swarm, "body_radius"),
        follower_range=src.optional_number("leader_flocking", lf, "follower_range", 10.0),
        desired_spacing=src.optional_number("sa_flocking", sa, "desired_spacing", 1.0),
        comm_range=src.optional_number("swarm", swarm, "comm_range"),
        goal=None if goal is None else src.point("mission.goal", goal, (2, 3)),
        goal_tolerance=src.optional_number("mission", mission, "goal_tolerance"),
        obstacles=src.obstacles(doc),
    )


def features_of(scenario: Scenario, header: list[str]) -> Features:
    """The run's :class:`Features`: model.json's method flags when it has them."""
    if scenario.planar is not None and scenario.leader is not None:
        return Features(planar=scenario.planar, leader=scenario.leader)
    return _legacy_features(scenario.controller, header)


def _legacy_features(controller: str, header: list[str]) -> Features:
    """DEPRECATED, for run directories without model.json's ``method`` (written
    before it existed): the flags guessed from the controller's name or, without
    one, the trajectory's status columns. Remove with those directories."""
    known = {"leader_flocking": Features(planar=False, leader=True),
             "sa_flocking": Features(planar=True, leader=False)}
    if controller:
        return known.get(controller, Features(planar=False, leader=False))
    if {"gathering", "parent"} <= set(header):
        return known["leader_flocking"]
    return known["sa_flocking"] if "V_alpha" in header else Features(planar=False, leader=False)
