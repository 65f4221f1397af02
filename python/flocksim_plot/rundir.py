"""Reading the files of a run directory: trajectory.csv, the JSON summaries
and scenario.yaml.

Every problem with a file is raised as :class:`RunDirError` with the file's
path in the message.
"""

from __future__ import annotations

import csv
import json
import math
import os
from dataclasses import dataclass, field

import numpy as np

from flocksim_plot import RunDirError

TRAJECTORY = "trajectory.csv"
SUMMARY = "summary.json"
MC_SUMMARY = "mc_summary.json"
SCENARIO = "scenario.yaml"

#: Columns every trajectory.csv starts with (io/output.cpp, TrajectoryWriter).
BASE_COLUMNS = ("step", "time", "robot", "leader", "x", "y", "z", "heading",
                "vx", "vy", "vz", "speed", "clearance")

#: Keys of mc_summary.json the Monte-Carlo figures read.
MC_KEYS = ("runs", "successes", "success_rate", "success_ci95", "per_run")


@dataclass
class Trajectory:
    """A trajectory as arrays indexed [step, robot].

    ``columns`` maps every CSV column except step and robot to a float array
    of shape (steps, robots); a missing (robot, step) row or an empty cell
    (clearance in a world without obstacles) is NaN.
    """

    path: str
    steps: np.ndarray
    time: np.ndarray
    robots: np.ndarray
    columns: dict[str, np.ndarray]

    @property
    def n_steps(self) -> int:
        """Number of logged steps."""
        return len(self.steps)

    @property
    def n_robots(self) -> int:
        """Number of robots."""
        return len(self.robots)

    def has(self, *names: str) -> bool:
        """Whether every column in ``names`` is present."""
        return all(n in self.columns for n in names)

    def leader_index(self) -> int | None:
        """Column index of the robot flagged ``leader`` = 1, or None."""
        flags = np.nan_to_num(self.columns["leader"], nan=0.0)
        hits = np.flatnonzero((flags > 0.5).any(axis=0))
        return int(hits[0]) if len(hits) else None


@dataclass
class Obstacles:
    """Obstacle geometry read from a scenario file (all lengths in m)."""

    spheres: list[tuple[np.ndarray, float]] = field(default_factory=list)
    boxes: list[tuple[np.ndarray, np.ndarray]] = field(default_factory=list)
    circles: list[tuple[np.ndarray, float]] = field(default_factory=list)
    polygons: list[np.ndarray] = field(default_factory=list)

    def count(self) -> int:
        """Total number of obstacles."""
        return len(self.spheres) + len(self.boxes) + len(self.circles) + len(self.polygons)


@dataclass
class Scenario:
    """The parts of a scenario file the figures use."""

    path: str | None
    obstacles: Obstacles
    goal: np.ndarray | None
    desired_spacing: float


def _fail(path: str, what: str) -> RunDirError:
    return RunDirError(f"{path}: {what}")


def _read_rows(path: str) -> tuple[list[str], list[list[str]]]:
    """Header and data rows of a CSV file."""
    try:
        with open(path, newline="", encoding="utf-8") as f:
            reader = csv.reader(f)
            header = next(reader, None)
            rows = [row for row in reader if row]
    except (OSError, UnicodeDecodeError, csv.Error) as e:
        raise _fail(path, f"cannot read the trajectory CSV ({e})") from e
    if not header:
        raise _fail(path, "empty file, expected a flocksim trajectory CSV")
    return [h.strip() for h in header], rows


def _check_header(path: str, header: list[str]) -> None:
    missing = [c for c in BASE_COLUMNS if c not in header]
    if missing:
        raise _fail(path, "not a flocksim trajectory CSV: the header lacks column"
                    f"{'s' if len(missing) > 1 else ''} {', '.join(missing)} "
                    f"(got '{','.join(header)[:120]}')")
    dupes = sorted({h for h in header if header.count(h) > 1})
    if dupes:
        raise _fail(path, f"duplicate column{'s' if len(dupes) > 1 else ''} {', '.join(dupes)}")


def _to_floats(path: str, header: list[str], rows: list[list[str]]) -> np.ndarray:
    """The data rows as a float matrix; empty cells become NaN."""
    for line, row in enumerate(rows, start=2):
        if len(row) != len(header):
            raise _fail(path, f"line {line}: {len(row)} fields, the header has {len(header)}")
    text = np.array(rows, dtype=str)
    text[np.char.strip(text) == ""] = "nan"
    try:
        return text.astype(float)
    except ValueError:
        for line, row in enumerate(rows, start=2):
            for name, cell in zip(header, row):
                try:
                    float(cell) if cell.strip() else math.nan
                except ValueError:
                    raise _fail(path, f"line {line}, column {name}: not a number ('{cell[:40]}')") from None
        raise


def load_trajectory(path: str) -> Trajectory:
    """Reads a trajectory.csv into arrays indexed [step, robot]."""
    header, rows = _read_rows(path)
    _check_header(path, header)
    if not rows:
        raise _fail(path, "no data rows")
    values = _to_floats(path, header, rows)
    step_col = values[:, header.index("step")]
    robot_col = values[:, header.index("robot")]
    time_col = values[:, header.index("time")]
    if not (np.isfinite(step_col).all() and np.isfinite(robot_col).all() and np.isfinite(time_col).all()):
        raise _fail(path, "every row needs a finite step, time and robot number")
    steps, step_idx = np.unique(step_col, return_inverse=True)
    robots, robot_idx = np.unique(robot_col, return_inverse=True)
    flat = step_idx * len(robots) + robot_idx
    if len(np.unique(flat)) != len(flat):
        raise _fail(path, "a (step, robot) pair appears more than once")
    columns: dict[str, np.ndarray] = {}
    for k, name in enumerate(header):
        if name in ("step", "robot"):
            continue
        grid = np.full((len(steps), len(robots)), np.nan)
        grid[step_idx, robot_idx] = values[:, k]
        columns[name] = grid
    time = np.nanmax(columns["time"], axis=1)  # every step has at least one row
    return Trajectory(path=path, steps=steps, time=time, robots=robots.astype(int), columns=columns)


def load_json(path: str) -> dict:
    """Reads a JSON object from ``path``."""
    try:
        with open(path, encoding="utf-8") as f:
            data = json.load(f)
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as e:
        raise _fail(path, f"cannot read JSON ({e})") from e
    if not isinstance(data, dict):
        raise _fail(path, f"expected a JSON object, got {type(data).__name__}")
    return data


def load_mc_summary(path: str) -> dict:
    """Reads mc_summary.json and checks the keys the figures use."""
    data = load_json(path)
    missing = [k for k in MC_KEYS if k not in data]
    if missing:
        raise _fail(path, f"not a flocksim mc_summary.json: missing key{'s' if len(missing) > 1 else ''} "
                    f"{', '.join(missing)}")
    ci = data["success_ci95"]
    if not (isinstance(ci, list) and len(ci) == 2 and all(_is_number(v) for v in ci)):
        raise _fail(path, "success_ci95: expected [lo, hi]")
    if not _is_number(data["success_rate"]):
        raise _fail(path, "success_rate: expected a number")
    if not isinstance(data["per_run"], list) or not all(isinstance(r, dict) for r in data["per_run"]):
        raise _fail(path, "per_run: expected a list of run summaries")
    return data


def _is_number(v) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def _point(path: str, where: str, value, dims: tuple[int, ...]) -> np.ndarray:
    if (not isinstance(value, list) or len(value) not in dims
            or not all(_is_number(v) for v in value)):
        raise _fail(path, f"{where}: expected a list of {' or '.join(map(str, dims))} numbers")
    return np.array(value, dtype=float)


def _number(path: str, where: str, value) -> float:
    if not _is_number(value):
        raise _fail(path, f"{where}: expected a number")
    return float(value)


def regular_polygon(center: np.ndarray, circumradius: float, sides: int, rotation_deg: float) -> np.ndarray:
    """Vertices of a regular polygon; vertex 0 at ``rotation_deg`` from +x, CCW."""
    a = math.radians(rotation_deg) + 2.0 * math.pi * np.arange(sides) / sides
    return np.column_stack([center[0] + circumradius * np.cos(a), center[1] + circumradius * np.sin(a)])


def rectangle(center: np.ndarray, width: float, height: float, rotation_deg: float) -> np.ndarray:
    """Corners of a ``width`` × ``height`` rectangle rotated CCW by ``rotation_deg``."""
    a = math.radians(rotation_deg)
    u = np.array([math.cos(a), math.sin(a)]) * 0.5 * width
    w = np.array([-math.sin(a), math.cos(a)]) * 0.5 * height
    c = center[:2]
    return np.array([c - u - w, c + u - w, c + u + w, c - u + w])


def _add_obstacle(path: str, where: str, shape: str, p: dict, out: Obstacles) -> None:
    """Parses one obstacle map ``{shape: p}`` into ``out``."""
    def get(key: str):
        if key not in p:
            raise _fail(path, f"{where}.{shape}: missing key '{key}'")
        return p[key]

    if shape == "sphere":
        out.spheres.append((_point(path, f"{where}.sphere.center", get("center"), (3,)),
                            _number(path, f"{where}.sphere.radius", get("radius"))))
    elif shape == "box":
        out.boxes.append((_point(path, f"{where}.box.min", get("min"), (3,)),
                          _point(path, f"{where}.box.max", get("max"), (3,))))
    elif shape == "circle":
        out.circles.append((_point(path, f"{where}.circle.center", get("center"), (2, 3))[:2],
                            _number(path, f"{where}.circle.radius", get("radius"))))
    elif shape == "polygon":
        vertices = get("vertices")
        if not isinstance(vertices, list) or len(vertices) < 3:
            raise _fail(path, f"{where}.polygon.vertices: expected a list of at least 3 [x, y] points")
        out.polygons.append(np.array([_point(path, f"{where}.polygon.vertices[{i}]", v, (2,))
                                      for i, v in enumerate(vertices)]))
    elif shape == "regular_polygon":
        sides = get("sides")
        if not isinstance(sides, int) or isinstance(sides, bool) or sides < 3:
            raise _fail(path, f"{where}.regular_polygon.sides: expected an integer >= 3")
        out.polygons.append(regular_polygon(
            _point(path, f"{where}.regular_polygon.center", get("center"), (2, 3)),
            _number(path, f"{where}.regular_polygon.circumradius", get("circumradius")), sides,
            _number(path, f"{where}.regular_polygon.rotation_deg", p.get("rotation_deg", 0.0))))
    elif shape == "rectangle":
        out.polygons.append(rectangle(
            _point(path, f"{where}.rectangle.center", get("center"), (2, 3)),
            _number(path, f"{where}.rectangle.width", get("width")),
            _number(path, f"{where}.rectangle.height", get("height")),
            _number(path, f"{where}.rectangle.rotation_deg", p.get("rotation_deg", 0.0))))
    else:
        raise _fail(path, f"{where}: unknown obstacle shape '{shape}'")


def parse_obstacles(path: str, doc: dict) -> Obstacles:
    """The obstacles of ``world.obstacles`` in a loaded scenario document."""
    out = Obstacles()
    world = doc.get("world") or {}
    items = world.get("obstacles") if isinstance(world, dict) else None
    if items is None:
        return out
    if not isinstance(items, list):
        raise _fail(path, "world.obstacles: expected a list")
    for i, item in enumerate(items):
        where = f"world.obstacles[{i}]"
        if not isinstance(item, dict) or len(item) != 1:
            raise _fail(path, f"{where}: expected a map with exactly one key naming the shape")
        (shape, params), = item.items()
        if not isinstance(params, dict):
            raise _fail(path, f"{where}.{shape}: expected a map")
        _add_obstacle(path, where, str(shape), params, out)
    return out


def load_scenario(path: str) -> Scenario:
    """Obstacles, goal and d_r from ``path``; an absent file gives an empty world."""
    if not os.path.exists(path):
        return Scenario(path=None, obstacles=Obstacles(), goal=None, desired_spacing=1.0)
    import yaml  # python3-yaml; cli.py checks it is installed

    try:
        with open(path, encoding="utf-8") as f:
            doc = yaml.safe_load(f)
    except (OSError, UnicodeDecodeError, yaml.YAMLError) as e:
        raise _fail(path, f"cannot read the scenario YAML ({e})") from e
    if not isinstance(doc, dict):
        raise _fail(path, "expected a scenario map at the top level")
    mission = doc.get("mission") or {}
    goal = mission.get("goal") if isinstance(mission, dict) else None
    sa = doc.get("sa_flocking") or {}
    spacing = sa.get("desired_spacing", 1.0) if isinstance(sa, dict) else 1.0
    return Scenario(path=path, obstacles=parse_obstacles(path, doc),
                    goal=None if goal is None else _point(path, "mission.goal", goal, (2, 3)),
                    desired_spacing=_number(path, "sa_flocking.desired_spacing", spacing))
