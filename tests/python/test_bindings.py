"""The Python module flocksim: load, ScenarioError, Simulation, run/mc/sweep,
methods — and the same numbers as the CLI for the same seed."""

import json
import os
import subprocess

import numpy as np
import pytest

import flocksim

SMALL = {"time.max_steps": 30}


def kim1(**overrides):
    o = dict(SMALL)
    o.update(overrides)
    return flocksim.load(flocksim.shipped("kim2023/scenario1"), overrides=o)


def without_wall(d):
    """A summary without its wall-clock figures (the only ones that differ between identical runs)."""
    if isinstance(d, dict):
        return {k: without_wall(v) for k, v in d.items() if not k.startswith("wall")}
    if isinstance(d, list):
        return [without_wall(v) for v in d]
    return d


def test_load_file_dict_and_overrides(scenarios_dir):
    path = os.path.join(scenarios_dir, "kim2023", "scenario1.yaml")
    a = flocksim.load(path)
    assert a.controller == "leader_flocking" and a.robots == 10 and a.path == path
    b = flocksim.load(path, overrides={"swarm.count": 6, "time.max_steps": 40})
    assert b.robots == 6 and b.max_steps == 40
    assert b.overrides == ["swarm.count=6", "time.max_steps=40"]
    c = flocksim.load(path, overrides=["swarm.count=7"])
    assert c.robots == 7
    d = flocksim.load({"name": "tiny", "controller": "sa_flocking", "time": {"dt": 0.5, "max_steps": 5},
                       "swarm": {"count": 3, "kinematics": "unicycle", "process_noise_sigma": 0.0,
                                 "deployment": {"positions": [[0, 0], [1, 0], [2, 0]]}}})
    assert d.name == "tiny" and d.robots == 3 and d.path == "<dict>"
    assert flocksim.run(d, seed=1).steps == 5


def test_scenario_error_lists_issues_as_the_cli(cli, tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("name: bad\ncontroller: leader_flocking\nswarm:\n  count: -3\n  follower_rang: 4\n")
    with pytest.raises(flocksim.ScenarioError) as info:
        flocksim.load(str(bad))
    e = info.value
    assert isinstance(e, ValueError)
    assert len(e.issues) >= 2
    keys = [i.key_path for i in e.issues]
    assert "swarm.count" in keys
    count = e.issues[keys.index("swarm.count")]
    assert (count.file, count.line) == (str(bad), 4) and count.column > 0 and count.reason
    file, line, column, key, reason = count.location
    assert key == "swarm.count"
    cli_run = subprocess.run([cli, "validate", str(bad)], capture_output=True, text=True)
    assert cli_run.returncode != 0
    assert str(e) == cli_run.stderr.strip()


def test_override_error_says_set():
    with pytest.raises(flocksim.ScenarioError) as info:
        kim1(**{"swarm.count": "many"})
    assert info.value.issues[0].option == "--set"
    assert "--set swarm.count" in str(info.value)


def test_simulation_state_views():
    sc = kim1()
    sim = flocksim.Simulation(sc, seed=3)
    n = sc.robots
    pos = sim.positions
    assert pos.shape == (n, 3) and pos.dtype == np.float64 and not pos.flags.writeable
    with pytest.raises(ValueError):
        pos[0, 0] = 1.0
    before = np.array(pos)
    assert sim.step(5) == 5 and sim.step_index == 5
    assert sim.time == pytest.approx(5 * sc.dt)
    # A zero-copy view: the same array shows the new state.
    assert not np.array_equal(before, pos)
    assert np.array_equal(pos, sim.positions)
    assert sim.velocities.shape == (n, 3) and sim.headings.shape == (n,)
    status = sim.status
    assert set(status) == set(flocksim.methods()[[m["name"] for m in flocksim.methods()].index("leader_flocking")]["status_columns"])
    for col in status.values():
        assert col.shape == (n,)
    m = sim.metrics
    assert m["steps"] == 5 and m["end_reason"] == "running"
    sw = sim.swarm_metrics()
    assert 0.0 <= sw["polarisation"] <= 1.0 and 0.0 <= sw["union_fraction"] <= 1.0 and sw["links"] >= 0
    with pytest.raises(RuntimeError):
        sim.summary()


def test_simulation_to_the_end_equals_run():
    sc = kim1()
    sim = flocksim.Simulation(sc, seed=4)
    while not sim.done:
        sim.step(7)
    s = sim.summary()
    assert sim.end_reason == s.end_reason
    r = flocksim.run(sc, seed=4)
    assert without_wall(s.data) == without_wall(r.data)


@pytest.mark.parametrize("name", ["kim2023/scenario1", "baselines/vicsek", "cheng2020/mobilesim"])
def test_swarm_metrics_defaults_are_the_runs(name):
    """Unset, swarm_metrics() links and measures as the run's metrics.csv does (a
    periodic world's links cross the seam), so its values at the last step are
    the summary's *_final figures."""
    sc = flocksim.load(flocksim.shipped(name), overrides={"time.max_steps": 40})
    sim = flocksim.Simulation(sc, seed=2)
    while not sim.done:
        sim.step(40)
    sw = sim.swarm_metrics()
    data = sim.summary().data
    fig = data.get("figures", data)
    assert sw["union_fraction"] == pytest.approx(fig["swarm_union_final"], abs=1e-12)
    assert sw["largest_cluster_fraction"] == pytest.approx(fig["swarm_largest_cluster_final"], abs=1e-12)
    assert sw["order"] == pytest.approx(fig["swarm_order_final"], abs=1e-12)


def test_run_equals_cli_summary(cli, tmp_path, scenarios_dir):
    path = os.path.join(scenarios_dir, "kim2023", "scenario1.yaml")
    out = tmp_path / "cli"
    subprocess.run([cli, "run", path, "--seed", "7", "--set", "time.max_steps=30", "--out", str(out)],
                   check=True, capture_output=True)
    cli_summary = json.loads((out / "summary.json").read_text())
    py_out = tmp_path / "py"
    s = flocksim.run(flocksim.load(path, overrides={"time.max_steps": 30}), seed=7, out=py_out)
    assert without_wall(s.data) == without_wall(cli_summary)
    assert (py_out / "summary.json").exists() and (py_out / "model.json").exists()
    assert (py_out / "trajectory.csv").exists()
    assert (py_out / "scenario.yaml").read_text() == (out / "scenario.yaml").read_text()
    df = s.to_dataframe()
    assert len(df) == 1 and df["seed"][0] == 7


def test_mc_equals_cli_and_threads_do_not_matter(cli, tmp_path, scenarios_dir):
    path = os.path.join(scenarios_dir, "kim2023", "scenario1.yaml")
    out = tmp_path / "mc"
    subprocess.run([cli, "mc", path, "--runs", "4", "--seed", "11", "--threads", "1", "--set", "time.max_steps=30",
                    "--out", str(out)], check=True, capture_output=True)
    cli_mc = json.loads((out / "mc_summary.json").read_text())
    sc = flocksim.load(path, overrides={"time.max_steps": 30})
    one = flocksim.mc(sc, runs=4, seed=11, threads=1)
    two = flocksim.mc(sc, runs=4, seed=11, threads=2)
    assert without_wall(one.data) == without_wall(cli_mc)
    a, b = without_wall(one.data), without_wall(two.data)
    a.pop("threads"), b.pop("threads")
    assert a == b
    df = one.to_dataframe()
    assert len(df) == 4
    assert list(df["seed"]) == [flocksim.batch_run_seed(11, i) for i in range(4)]


def test_sweep_to_dataframe(cli, tmp_path, scenarios_dir):
    path = os.path.join(scenarios_dir, "kim2023", "scenario1.yaml")
    sc = flocksim.load(path, overrides={"time.max_steps": 20})
    s = flocksim.sweep(sc, {"swarm.count": [4, 6]}, runs=2, seed=3, threads=2)
    assert len(s.cells) == 2
    df = s.to_dataframe()
    assert len(df) == 2 and "success_rate" in " ".join(df.columns)
    # The CLI's sweep.json gives the same cells.
    out = tmp_path / "sw"
    subprocess.run([cli, "sweep", path, "--param", "swarm.count=4,6", "--runs", "2", "--seed", "3",
                    "--set", "time.max_steps=20", "--out", str(out)], check=True, capture_output=True)
    cli_cells = json.loads((out / "sweep.json").read_text())["cells"]
    assert without_wall(cli_cells) == without_wall(s.cells)


def test_methods_lists_params():
    ms = {m["name"]: m for m in flocksim.methods()}
    assert {"leader_flocking", "sa_flocking", "external"} <= set(ms)
    keys = [p["key"] for p in ms["sa_flocking"]["params"]]
    assert "desired_spacing" in keys
    p = ms["sa_flocking"]["params"][keys.index("desired_spacing")]
    assert p["unit"] == "m" and p["doc"]


def test_docstrings():
    assert "flocksim run" in flocksim.__doc__
    for obj in (flocksim.load, flocksim.run, flocksim.mc, flocksim.sweep, flocksim.methods, flocksim.register_method,
                flocksim.Simulation, flocksim.ParallelEnv, flocksim.Controller, flocksim.Decision):
        assert obj.__doc__ and len(obj.__doc__) > 40


def test_bad_arguments():
    sc = kim1()
    with pytest.raises(ValueError):
        flocksim.mc(sc, runs=0)
    with pytest.raises(ValueError):
        flocksim.load(flocksim.shipped("kim2023/scenario1"), overrides=["no_equals_sign"])
    with pytest.raises(KeyError):
        flocksim.shipped("nope/nothing")
