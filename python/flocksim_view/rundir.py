"""Reading a run directory with the standard library (and PyYAML for the
scenario): trajectory.csv into per-column grids, summary.json, and the parts
of scenario.yaml the viewer draws.

Every problem is raised as :class:`ViewError` naming the file.
"""

from __future__ import annotations

import csv
import json
import math
import os
from array import array
from dataclasses import dataclass, field

from flocksim_view import ViewError

TRAJECTORY = "trajectory.csv"
SUMMARY = "summary.json"
SCENARIO = "scenario.yaml"

#: Columns every trajectory.csv starts with that the viewer needs.
REQUIRED_COLUMNS = ("step", "time", "robot", "leader", "x", "y", "z", "heading")

#: Controller status columns the viewer shows (Method B's; a Method A file has none of them).
STATUS_COLUMNS = ("gathering", "mode", "parent")

#: sa_flocking and leader_flocking are the two methods the viewer knows.
CONTROLLER_METHOD = {"leader_flocking": "B", "sa_flocking": "A"}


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

    def value(self, name: str, k: int, i: int) -> float:
        """Column ``name`` of robot index ``i`` at step index ``k``."""
        return self.grids[name][k * len(self.robots) + i]


@dataclass
class Scenario:
    """What the viewer draws from scenario.yaml; every field has a default so
    that a run directory without the file still replays."""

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
    obstacles: dict[str, list] = field(default_factory=lambda: {
        "spheres": [], "boxes": [], "circles": [], "polygons": []})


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


def load_trajectory(path: str, status: tuple[str, ...] = STATUS_COLUMNS) -> Trajectory:
    """Reads ``path`` into per-column [step][robot] grids (see :class:`Trajectory`)."""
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
    if not os.path.exists(path):
        return None
    try:
        with open(path, encoding="utf-8") as f:
            data = json.load(f)
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as e:
        raise _fail(path, f"cannot read JSON ({e})") from e
    if not isinstance(data, dict):
        raise _fail(path, f"expected a JSON object, got {type(data).__name__}")
    return data


# --------------------------------------------------------------------------
# scenario.yaml


def _is_number(v) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


def _number(path: str, where: str, value) -> float:
    if not _is_number(value):
        raise _fail(path, f"{where}: expected a number, got {value!r}")
    return float(value)


def _point(path: str, where: str, value, dims: tuple[int, ...]) -> list[float]:
    if not isinstance(value, list) or len(value) not in dims or not all(_is_number(v) for v in value):
        raise _fail(path, f"{where}: expected a list of {' or '.join(map(str, dims))} numbers, got {value!r}")
    return [float(v) for v in value]


def regular_polygon(center: list[float], circumradius: float, sides: int, rotation_deg: float) -> list[list[float]]:
    """Vertices of a regular polygon; vertex 0 at ``rotation_deg`` from +x, CCW."""
    a0 = math.radians(rotation_deg)
    return [[center[0] + circumradius * math.cos(a0 + 2 * math.pi * k / sides),
             center[1] + circumradius * math.sin(a0 + 2 * math.pi * k / sides)] for k in range(sides)]


def rectangle(center: list[float], width: float, height: float, rotation_deg: float) -> list[list[float]]:
    """Corners (CCW) of a ``width`` × ``height`` rectangle rotated CCW by ``rotation_deg``."""
    a = math.radians(rotation_deg)
    ux, uy = 0.5 * width * math.cos(a), 0.5 * width * math.sin(a)
    wx, wy = -0.5 * height * math.sin(a), 0.5 * height * math.cos(a)
    cx, cy = center[0], center[1]
    return [[cx - ux - wx, cy - uy - wy], [cx + ux - wx, cy + uy - wy],
            [cx + ux + wx, cy + uy + wy], [cx - ux + wx, cy - uy + wy]]


def _obstacle(path: str, where: str, shape: str, p: dict, out: dict[str, list]) -> None:
    """Appends the obstacle ``{shape: p}`` to ``out`` in the viewer's flat form."""
    def get(key: str):
        if key not in p:
            raise _fail(path, f"{where}.{shape}: missing key '{key}'")
        return p[key]

    def num(key: str, default=None) -> float:
        return _number(path, f"{where}.{shape}.{key}", p.get(key, default) if default is not None else get(key))

    def pt(key: str, dims: tuple[int, ...]) -> list[float]:
        return _point(path, f"{where}.{shape}.{key}", get(key), dims)

    if shape == "sphere":
        out["spheres"].append(pt("center", (3,)) + [num("radius")])
    elif shape == "box":
        out["boxes"].append(pt("min", (3,)) + pt("max", (3,)))
    elif shape == "circle":
        out["circles"].append(pt("center", (2, 3))[:2] + [num("radius")])
    elif shape == "polygon":
        vertices = get("vertices")
        if not isinstance(vertices, list) or len(vertices) < 3:
            raise _fail(path, f"{where}.polygon.vertices: expected a list of at least 3 [x, y] points")
        out["polygons"].append([_point(path, f"{where}.polygon.vertices[{i}]", v, (2,))
                                for i, v in enumerate(vertices)])
    elif shape == "regular_polygon":
        sides = get("sides")
        if not isinstance(sides, int) or isinstance(sides, bool) or sides < 3:
            raise _fail(path, f"{where}.regular_polygon.sides: expected an integer >= 3, got {sides!r}")
        out["polygons"].append(regular_polygon(pt("center", (2, 3)), num("circumradius"), sides,
                                               num("rotation_deg", 0.0)))
    elif shape == "rectangle":
        out["polygons"].append(rectangle(pt("center", (2, 3)), num("width"), num("height"),
                                         num("rotation_deg", 0.0)))
    else:
        raise _fail(path, f"{where}: unknown obstacle shape '{shape}'")


def _obstacles(path: str, doc: dict) -> dict[str, list]:
    out: dict[str, list] = {"spheres": [], "boxes": [], "circles": [], "polygons": []}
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
        _obstacle(path, where, str(shape), params, out)
    return out


def _section(doc: dict, name: str) -> dict:
    value = doc.get(name)
    return value if isinstance(value, dict) else {}


def _optional_number(path: str, where: str, section: dict, key: str, default: float | None = None) -> float | None:
    return _number(path, f"{where}.{key}", section[key]) if key in section else default


def load_scenario(path: str) -> Scenario:
    """The drawable parts of ``path``; an absent file gives an empty world."""
    if not os.path.exists(path):
        return Scenario()
    try:
        import yaml
    except ImportError as e:
        raise ViewError(f"{path}: reading it needs PyYAML, which is missing ({e}); "
                        "install it with: apt-get install python3-yaml") from e
    try:
        with open(path, encoding="utf-8") as f:
            doc = yaml.safe_load(f)
    except (OSError, UnicodeDecodeError, yaml.YAMLError) as e:
        raise _fail(path, f"cannot read the scenario YAML ({e})") from e
    if not isinstance(doc, dict):
        raise _fail(path, "expected a scenario map at the top level")
    time, swarm, mission = _section(doc, "time"), _section(doc, "swarm"), _section(doc, "mission")
    lf, sa = _section(doc, "leader_flocking"), _section(doc, "sa_flocking")
    goal = mission.get("goal")
    return Scenario(
        path=path,
        name=str(doc.get("name", "")),
        description=str(doc.get("description", "")),
        controller=str(doc.get("controller", "")),
        dt=_optional_number(path, "time", time, "dt"),
        body_radius=_optional_number(path, "swarm", swarm, "body_radius"),
        follower_range=_optional_number(path, "leader_flocking", lf, "follower_range", 10.0),
        desired_spacing=_optional_number(path, "sa_flocking", sa, "desired_spacing", 1.0),
        comm_range=_optional_number(path, "swarm", swarm, "comm_range"),
        goal=None if goal is None else _point(path, "mission.goal", goal, (2, 3)),
        goal_tolerance=_optional_number(path, "mission", mission, "goal_tolerance"),
        obstacles=_obstacles(path, doc),
    )


def method_of(scenario: Scenario, header: list[str]) -> str:
    """"B" (leader_flocking), "A" (sa_flocking) or "" for another controller;
    the trajectory's status columns decide when the scenario does not say."""
    if scenario.controller in CONTROLLER_METHOD:
        return CONTROLLER_METHOD[scenario.controller]
    if scenario.controller:
        return ""
    if {"gathering", "parent"} <= set(header):
        return "B"
    if "V_alpha" in header:
        return "A"
    return ""
