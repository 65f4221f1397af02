"""flocksim — flocking simulator (C++20 engine) from Python.

The Python face of the `flocksim` command line (docs/python.md):

  flocksim run SCENARIO [--seed S] [--set K=V] [--out DIR]
      -> flocksim.run(flocksim.load(path, overrides={...}), seed=S, out=DIR)
  flocksim mc SCENARIO --runs R --threads T
      -> flocksim.mc(scenario, runs=R, seed=S, threads=T)
  flocksim sweep SCENARIO --param K=V1,V2 --runs R
      -> flocksim.sweep(scenario, {"K": [V1, V2]}, runs=R)
  flocksim list [--params]
      -> flocksim.methods()

Quick start:

  >>> import flocksim
  >>> sc = flocksim.load(flocksim.shipped("kim2023/scenario1"), overrides={"time.max_steps": 50})
  >>> sim = flocksim.Simulation(sc, seed=1)
  >>> sim.step(10); sim.positions.shape        # N×3, a zero-copy read-only view
  >>> flocksim.run(sc, seed=1).success          # the numbers of summary.json
  >>> flocksim.mc(sc, runs=8, threads=2).to_dataframe()

Beyond the CLI: Python controllers (flocksim.Controller, flocksim.register_method)
run inside the C++ engine next to the built-in methods, and flocksim.ParallelEnv
steps every robot as an agent (PettingZoo-parallel style).

Errors: a scenario that does not load raises flocksim.ScenarioError, whose
.issues lists (file, line, column, key_path, reason) and whose str() is the
CLI's message.
"""

import json as _json
import os as _os
import tempfile as _tempfile


def _installed_scenario_dir():
    """An installed package (PREFIX/lib/pythonX.Y/dist-packages/flocksim) finds the
    scenarios of its own prefix, even moved: the engine would look next to
    /usr/bin/python3 instead (flocksim/data_paths.hpp)."""
    here = _os.path.dirname(_os.path.abspath(__file__))
    prefix = _os.path.normpath(_os.path.join(here, "..", "..", "..", ".."))
    candidate = _os.path.join(prefix, "share", "flocksim", "scenarios")
    if _os.path.basename(_os.path.dirname(here)) in ("dist-packages", "site-packages") and _os.path.isdir(candidate):
        return candidate
    return None


if not _os.environ.get("FLOCKSIM_SCENARIO_DIR") and _installed_scenario_dir():
    _os.environ["FLOCKSIM_SCENARIO_DIR"] = _installed_scenario_dir()

from ._errors import ScenarioError, ScenarioIssue
from ._summaries import McSummary, RunSummary, SweepSummary
from . import _summaries
from ._flocksim import Decision, Observation, ParallelEnv, Scenario, Simulation, shipped_scenario_dir
from . import _flocksim

__all__ = [
    "load", "shipped", "shipped_scenarios", "run", "mc", "sweep", "methods", "register_method",
    "Scenario", "Simulation", "ParallelEnv", "Controller", "Observation", "Decision",
    "ScenarioError", "ScenarioIssue", "RunSummary", "McSummary", "SweepSummary", "batch_run_seed",
]


def _yaml_value(value):
    """A Python value as the YAML flow text of a --set override."""
    if isinstance(value, str):
        return value
    if isinstance(value, bool):
        return "true" if value else "false"
    if hasattr(value, "tolist"):  # numpy arrays and scalars
        value = value.tolist()
    return _json.dumps(value)


def _override_texts(overrides):
    if overrides is None:
        return []
    if isinstance(overrides, dict):
        return [f"{k}={_yaml_value(v)}" for k, v in overrides.items()]
    if isinstance(overrides, str):
        return [overrides]
    return [str(o) for o in overrides]


def load(source, overrides=None):
    """Loads and validates a scenario.

    source: a path (str or os.PathLike) of a scenario YAML file, or a dict with
    the file's content (as yaml.safe_load would give it).
    overrides: {"key.path": value} (value: a Python value or YAML text), or a
    list of "KEY=VALUE" strings: the CLI's --set, applied in order.

    Returns a flocksim.Scenario; raises flocksim.ScenarioError (every problem,
    each with file, line, column and key path) for bad input, and ValueError
    for a malformed override.
    """
    texts = _override_texts(overrides)
    if isinstance(source, Scenario):
        if not texts:
            return source
        return _flocksim._load_text(source.text, source.path, list(source.overrides) + texts)
    if isinstance(source, dict):
        # JSON is YAML's flow style: the loader reads it as the file it stands for.
        return _flocksim._load_text(_json.dumps(source, indent=1), "<dict>", texts)
    if isinstance(source, (str, _os.PathLike)):
        return _flocksim._load_file(_os.fspath(source), texts)
    raise TypeError(f"load(): expected a path, a dict or a Scenario, not {type(source).__name__}")


def _scenario(scenario):
    return scenario if isinstance(scenario, Scenario) else load(scenario)


def shipped_scenarios():
    """The shipped scenarios as [(name, path, description)], as `flocksim list` shows them."""
    return _flocksim.shipped_scenarios()


def shipped(name):
    """Path of a shipped scenario by name, e.g. shipped("kim2023/scenario1") or "cheng2020/migration"."""
    name = name[:-5] if name.endswith(".yaml") else name
    for n, path, _ in _flocksim.shipped_scenarios():
        if n == name:
            return path
    names = ", ".join(n for n, _, _ in _flocksim.shipped_scenarios())
    raise KeyError(f"no shipped scenario '{name}' (shipped: {names})")


def run(scenario, seed=None, out=None, log_every=1, format="auto"):
    """Runs one simulation (flocksim run) and returns its RunSummary.

    scenario: a Scenario, or anything load() takes. seed: the run seed (default:
    the scenario's seed:). out: a directory to write the CLI's run directory
    (trajectory.csv, or trajectory.h5 and its checksum record trajectory.h5.sum;
    summary.json, scenario.yaml, model.json); None
    writes nothing. The GIL is released while the engine runs.
    """
    sc = _scenario(scenario)
    text = _flocksim._run(sc, seed, "" if out is None else _os.fspath(out), int(log_every), format)
    return _summaries.run_summary(text)


def mc(scenario, runs=10, seed=None, threads=1, out=None):
    """A Monte-Carlo batch (flocksim mc): `runs` runs, run i seeded
    batch_run_seed(seed, i), on `threads` threads; the result does not depend
    on threads. Returns an McSummary (mc_summary.json); out: a directory to
    write mc_summary.json into. The GIL is released while the batch runs; a
    Python method's controllers take it for each call (see docs/python.md)."""
    sc = _scenario(scenario)
    return _summaries.mc_summary(_flocksim._mc(sc, int(runs), seed, int(threads), "" if out is None else _os.fspath(out)))


def _param_texts(grid):
    if isinstance(grid, dict):
        out = []
        for k, values in grid.items():
            if isinstance(values, (str, bytes)) or not hasattr(values, "__iter__"):
                values = [values]
            out.append(f"{k}=" + ",".join(_yaml_value(v) for v in values))
        return out
    if isinstance(grid, str):
        return [grid]
    return [str(g) for g in grid]


def sweep(scenario, grid, runs=1, seed=None, threads=1, out=None, force=False):
    """A parameter sweep (flocksim sweep): one Monte-Carlo batch of `runs` per
    cell of the Cartesian product `grid`.

    grid: {"key.path": [v1, v2, ...]} (the first key varies slowest), or a
    list of "KEY=V1,V2" strings (the CLI's --param). out: the sweep directory
    (cells/, sweep.csv, sweep.json; an existing sweep there resumes); None uses
    a temporary directory. Returns a SweepSummary (sweep.json's content).
    """
    sc = _scenario(scenario)
    params = _param_texts(grid)
    if out is None:
        with _tempfile.TemporaryDirectory(prefix="flocksim-sweep-") as tmp:
            result = _summaries.sweep_summary(_flocksim._sweep(sc, params, int(runs), seed, int(threads), tmp, bool(force)))
        return result
    result = _summaries.sweep_summary(
        _flocksim._sweep(sc, params, int(runs), seed, int(threads), _os.fspath(out), bool(force)))
    result.out = _os.fspath(out)
    return result


def batch_run_seed(seed, index):
    """Seed of run `index` of a batch seeded `seed` (mc_summary.json's per_run seeds)."""
    return _flocksim._batch_run_seed(seed, index)


def methods():
    """The registered methods (built-in, then registered ones), as `flocksim list
    --params` shows them: a list of dicts with name, description, success_rule,
    information, kinematics, status_columns, params (key, type, unit, default,
    range, doc) and figures."""
    return _flocksim._methods()


class Controller:
    """Base class of a controller written in Python (one instance per robot).

    Subclass it, define decide(self, obs) -> flocksim.Decision, and register
    the class with flocksim.register_method(name, cls, ...). The engine calls

      cls(params, robot)       once per robot: params is {key: value} from the
                               scenario's `<name>:` section (defaults filled in),
                               robot a dict (id, leader, kinematics, max_speed,
                               body_radius, sensing_range, comm_range, seed, ...)
      observe_initial(obs)     once, on the initial state (optional)
      decide(obs)              every step: obs is a read-only flocksim.Observation,
                               the only input (observation-only contract)
      status()                 after every step, when status_columns were
                               declared: one number per column

    Keep state on the instance only (not on the class): runs of a batch share
    the class, and with threads > 1 their order of calls is not fixed.
    """

    def __init__(self, params=None, robot=None):
        self.params = dict(params or {})
        self.robot = dict(robot or {})

    def observe_initial(self, obs):
        pass

    def decide(self, obs):
        raise NotImplementedError("a flocksim.Controller subclass defines decide(self, obs) -> flocksim.Decision")

    def status(self):
        return []


_KINEMATICS = ("holonomic", "unicycle", "double_integrator", "constant_speed")


def register_method(name, controller_class, kinematics="holonomic", params=None, status_columns=(),
                    information="", planar=False, description="", success_rule="", kinematics_allowed=(),
                    leader=False, localisation="all", goal_required=False, robot_contact_fails=False, **needs):
    """Registers a method whose controller is a Python class, so a scenario with
    `controller: <name>` runs it in the C++ engine (Simulation, run, mc, sweep)
    like the built-in methods.

    controller_class: a flocksim.Controller subclass (instantiated per robot).
    kinematics: the default swarm.kinematics (holonomic, unicycle,
    double_integrator, constant_speed); kinematics_allowed: others it drives.
    params: {key: (default, unit, doc)}: the keys of the scenario's `<name>:`
    section (numbers; an int default makes an integer key). status_columns: the
    names of the numbers status() returns. information: one line on who
    senses, knows and sends what. planar, leader, localisation ("all",
    "leader", "none"), goal_required, robot_contact_fails: as MethodNeeds and
    MethodInfo in registry.hpp; **needs: engine defaults (dt, max_steps,
    max_speed, body_radius, process_noise_sigma, comm_range, sonar_ring,
    line_of_sight, positions_required).

    A name can be registered once per process (ValueError otherwise).
    """
    if not isinstance(controller_class, type):
        raise TypeError("register_method: controller_class must be a class")
    if not callable(getattr(controller_class, "decide", None)):
        raise TypeError("register_method: the controller class needs a decide(self, obs) method")
    if kinematics not in _KINEMATICS:
        raise ValueError(f"register_method: kinematics must be one of {', '.join(_KINEMATICS)}")
    rows = []
    for key, spec in (params or {}).items():
        if not isinstance(spec, tuple):
            spec = (spec, "", "")
        default, unit, doc = (tuple(spec) + ("", ""))[:3]
        if isinstance(default, bool) or not isinstance(default, (int, float)):
            raise TypeError(f"register_method: parameter '{key}' needs a number default (got {default!r})")
        rows.append((str(key), default, str(unit), str(doc)))
    _flocksim._register_method(
        name, controller_class, rows, [str(c) for c in status_columns], kinematics, list(kinematics_allowed),
        bool(planar), bool(leader), localisation, bool(goal_required), information,
        description or f"Python method {controller_class.__module__}.{controller_class.__qualname__}",
        success_rule or "with a goal, reaching it; without one, completing the run; never touching an obstacle",
        bool(robot_contact_fails), dict(needs))
