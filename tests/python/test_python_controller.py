"""Controllers written in Python, registered as methods and run by the C++ engine."""

import numpy as np
import pytest

import flocksim


class Straight(flocksim.Controller):
    """Every robot flies at `speed` along +x; counts its neighbours."""

    def __init__(self, params, robot):
        super().__init__(params, robot)
        self.seen = 0

    def decide(self, obs):
        self.seen = len(obs.neighbour_ids)
        assert not obs.neighbour_positions.flags.writeable
        return flocksim.Decision(velocity=[self.params["speed"], 0.0, 0.0])

    def status(self):
        return [self.seen]


class Gossip(flocksim.Controller):
    """Broadcasts its id; remembers the largest id heard (messages as dicts)."""

    def __init__(self, params, robot):
        super().__init__(params, robot)
        self.best = robot["id"]

    def decide(self, obs):
        for sender, payload in obs.inbox:
            self.best = max(self.best, payload["best"])
        d = flocksim.Decision(velocity=(0.0, 0.0))
        d.send({"best": self.best})
        return d

    def status(self):
        return [self.best]


class Broken(flocksim.Controller):
    def decide(self, obs):
        raise ZeroDivisionError("boom")


flocksim.register_method("py_straight", Straight, params={"speed": (0.5, "m/s", "speed along +x")},
                         status_columns=["seen"], information="nothing sensed is used")
flocksim.register_method("py_gossip", Gossip, status_columns=["best"], information="broadcasts the largest id heard")
flocksim.register_method("py_broken", Broken)


def scenario(controller, **section):
    d = {"name": "py-test", "controller": controller, "time": {"dt": 1.0, "max_steps": 10},
         "swarm": {"count": 4, "process_noise_sigma": 0.0,
                   "deployment": {"positions": [[0, 0, 0], [2, 0, 0], [4, 0, 0], [6, 0, 0]]}}}
    if section:
        d[controller] = section
    return flocksim.load(d)


def test_python_method_listed():
    m = {m["name"]: m for m in flocksim.methods()}["py_straight"]
    assert m["status_columns"] == ["seen"]
    assert m["params"][0]["key"] == "speed" and m["params"][0]["unit"] == "m/s"


def test_python_controller_moves_robots_with_scenario_params():
    sim = flocksim.Simulation(scenario("py_straight", speed=0.25), seed=1)
    start = np.array(sim.positions)
    sim.step(4)
    assert np.allclose(sim.positions - start, [[1.0, 0, 0]] * 4)
    assert list(sim.status["seen"]) == [3, 3, 3, 3]  # 2 m apart, all within the default sensing range
    assert sim.scenario.controller == "py_straight"


def test_unknown_param_is_a_scenario_error():
    with pytest.raises(flocksim.ScenarioError) as info:
        scenario("py_straight", sped=1.0)
    assert any(i.key_path.startswith("py_straight.") for i in info.value.issues)


def test_messages_between_python_controllers():
    sim = flocksim.Simulation(scenario("py_gossip"), seed=1)
    sim.step(10)
    assert list(sim.status["best"]) == [3, 3, 3, 3]


def test_python_method_run_and_mc_threads():
    sc = scenario("py_straight", speed=0.5)
    s = flocksim.run(sc, seed=2)
    assert s.success and s.steps == 10
    one = flocksim.mc(sc, runs=6, seed=5, threads=1)
    two = flocksim.mc(sc, runs=6, seed=5, threads=2)
    strip = lambda d: [{k: v for k, v in r.items() if not k.startswith("wall")} for r in d["per_run"]]
    assert strip(one.data) == strip(two.data)
    assert one.successes == 6


def test_python_exception_is_reported():
    with pytest.raises(RuntimeError, match="py_broken.*robot 0.*boom"):
        flocksim.run(scenario("py_broken"), seed=1)
    with pytest.raises(RuntimeError, match="boom"):
        flocksim.mc(scenario("py_broken"), runs=3, threads=2)


def test_duplicate_name_refused():
    with pytest.raises(ValueError, match="already registered"):
        flocksim.register_method("py_straight", Straight)
