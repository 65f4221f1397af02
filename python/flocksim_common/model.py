"""Reading the model.json of a run directory: the resolved model the simulator
ran (``flocksim run`` writes it; docs/architecture.md, "Run directory").

The simulator has already applied every default and turned every shape into
its geometry (a ``regular_polygon`` or ``rectangle`` is a polygon with its
vertices), so nothing here re-derives the model: it only checks the types of
the values the figures and the viewer use.

Every problem is raised as ``error(f"{path}: {where}: {reason}")``.
"""

from __future__ import annotations

import os
from dataclasses import dataclass, field

from flocksim_common import ErrorType, RunDirError, jsonfile
from flocksim_common.scenario import empty_obstacles, is_number

MODEL = "model.json"


@dataclass
class Method:
    """model.json's ``method``: what the registered method says about its runs
    (``MethodInfo`` in include/flocksim/registry.hpp), so that no tool names a method."""

    name: str
    plots: list[str]
    status_columns: list[str]
    planar: bool
    leader: bool


@dataclass
class Model:
    """The parts of model.json the figures and the viewer use (lengths in m)."""

    path: str
    name: str
    controller: str
    dt: float
    params: dict
    robots: list[dict]
    goal: list[float] | None
    goal_tolerance: float | None
    obstacles: dict[str, list] = field(default_factory=empty_obstacles)
    #: None for a model.json written before it had the method's description.
    method: Method | None = None
    #: world.light, the one point light [x, y, z] robots' light sensors read; None without.
    light: list[float] | None = None

    def param(self, key: str, default=None):
        """The method parameter ``key`` (as the scenario's method section spells it), or ``default``."""
        return self.params.get(key, default)

    def body_radius(self) -> float | None:
        """The largest robot body radius, or None without robots."""
        radii = [r["body_radius"] for r in self.robots]
        return max(radii) if radii else None

    def comm_range(self) -> float | None:
        """The largest robot radio range, or None without robots."""
        ranges = [r["comm_range"] for r in self.robots if r.get("comm_range") is not None]
        return max(ranges) if ranges else None


class _Reader:
    def __init__(self, path: str, error: ErrorType):
        self.path, self.error = path, error

    def fail(self, what: str) -> Exception:
        return self.error(f"{self.path}: {what}")

    def number(self, where: str, value) -> float:
        if not is_number(value):
            raise self.fail(f"{where}: expected a number, got {value!r}")
        return float(value)

    def point(self, where: str, value, dims: int) -> list[float]:
        if not isinstance(value, list) or len(value) != dims or not all(is_number(v) for v in value):
            raise self.fail(f"{where}: expected a list of {dims} numbers, got {value!r}")
        return [float(v) for v in value]

    def map(self, where: str, value) -> dict:
        if not isinstance(value, dict):
            raise self.fail(f"{where}: expected an object")
        return value

    def obstacles(self, items) -> dict[str, list]:
        out = empty_obstacles()
        if not isinstance(items, list):
            raise self.fail("world.obstacles: expected a list")
        for i, o in enumerate(items):
            where = f"world.obstacles[{i}]"
            o = self.map(where, o)
            kind = o.get("type")
            if kind == "sphere":
                out["spheres"].append(self.point(f"{where}.center", o.get("center"), 3)
                                      + [self.number(f"{where}.radius", o.get("radius"))])
            elif kind == "box":
                out["boxes"].append(self.point(f"{where}.min", o.get("min"), 3)
                                    + self.point(f"{where}.max", o.get("max"), 3))
            elif kind == "circle":
                out["circles"].append(self.point(f"{where}.center", o.get("center"), 2)
                                      + [self.number(f"{where}.radius", o.get("radius"))])
            elif kind == "polygon":
                vertices = o.get("vertices")
                if not isinstance(vertices, list) or len(vertices) < 3:
                    raise self.fail(f"{where}.vertices: expected a list of at least 3 [x, y] points")
                out["polygons"].append([self.point(f"{where}.vertices[{k}]", v, 2) for k, v in enumerate(vertices)])
            elif kind == "plane":
                out["planes"].append(self.point(f"{where}.point", o.get("point"), 3)
                                     + self.point(f"{where}.normal", o.get("normal"), 3))
            elif kind == "cylinder":
                # An uncapped end is null in JSON and None here, as scenario.py reads it.
                caps = [None if o.get(k) is None else self.number(f"{where}.{k}", o.get(k)) for k in ("z_min", "z_max")]
                out["cylinders"].append(self.point(f"{where}.center", o.get("center"), 2)
                                        + [self.number(f"{where}.radius", o.get("radius"))] + caps)
            else:
                raise self.fail(f"{where}.type: unknown obstacle type {kind!r}")
        return out

    def strings(self, where: str, value) -> list[str]:
        if not isinstance(value, list) or not all(isinstance(v, str) for v in value):
            raise self.fail(f"{where}: expected a list of strings, got {value!r}")
        return list(value)

    def flag(self, where: str, value) -> bool:
        if not isinstance(value, bool):
            raise self.fail(f"{where}: expected true or false, got {value!r}")
        return value

    def method(self, value) -> Method | None:
        if value is None:
            return None
        m = self.map("method", value)
        return Method(name=str(m.get("name", "")),
                      plots=self.strings("method.plots", m.get("plots", [])),
                      status_columns=self.strings("method.status_columns", m.get("status_columns", [])),
                      planar=self.flag("method.planar", m.get("planar", False)),
                      leader=self.flag("method.leader", m.get("leader", False)))

    def robots(self, items) -> list[dict]:
        if not isinstance(items, list):
            raise self.fail("robots: expected a list")
        out = []
        for i, r in enumerate(items):
            r = self.map(f"robots[{i}]", r)
            out.append(dict(r, body_radius=self.number(f"robots[{i}].body_radius", r.get("body_radius"))))
        return out


def load(path: str, error: ErrorType = RunDirError) -> Model | None:
    """The model in ``path``, or None when the file does not exist (a run directory
    written before model.json existed)."""
    if not os.path.exists(path):
        return None
    doc = jsonfile.load_object(path, error)
    src = _Reader(path, error)
    mission = src.map("mission", doc.get("mission", {}))
    goal = mission.get("goal")
    tolerance = mission.get("goal_tolerance")
    world = src.map("world", doc.get("world", {}))
    light = world.get("light")
    return Model(
        path=path,
        name=str(doc.get("name", "")),
        controller=str(doc.get("controller", "")),
        dt=src.number("dt", doc.get("dt")),
        params=src.map("params", doc.get("params", {})),
        robots=src.robots(doc.get("robots", [])),
        goal=None if goal is None else src.point("mission.goal", goal, 3),
        goal_tolerance=None if tolerance is None else src.number("mission.goal_tolerance", tolerance),
        obstacles=src.obstacles(world.get("obstacles", [])),
        method=src.method(doc.get("method")),
        light=None if light is None else src.point("world.light", light, 3),
    )
