"""What the replay packs for its inspector, ranges, light and metrics panel
(python/flocksim_view/pack.py), from a small hand-written run directory."""

from __future__ import annotations

import json
import math
import os
import unittest

import plot_test_util as util

from flocksim_view import pack, rundir  # noqa: E402  (plot_test_util puts it on sys.path)

HEADER = "step,time,robot,leader,x,y,z,heading,vx,vy,vz,speed,clearance,turning"


def write_run_dir(path: str, metrics_steps=(0, 1, 2), sensing=(1.5, 1.5, 1.5)) -> None:
    rows = []
    for k in range(3):
        for i in range(3):
            # Robots 0 and 1 close in by 0.1 m a step; robot 2 stays far.
            x = [0.0, 1.0 - 0.1 * k, 9.0][i]
            rows.append(f"{k},{k * 0.5},{i},0,{x},0,0,0,{0.25 * i},-0.5,0,0.5,,{(k + i) % 2}")
    with open(os.path.join(path, "trajectory.csv"), "w", encoding="utf-8") as f:
        f.write(HEADER + "\n" + "\n".join(rows) + "\n")
    with open(os.path.join(path, "metrics.csv"), "w", encoding="utf-8") as f:
        f.write("step,time,order,safety,union\n")
        f.write("".join(f"{s},{s * 0.5},{0.1 * s},1,{1 - 0.25 * s}\n" for s in metrics_steps))
    model = {"format": 1, "name": "inspect", "controller": "argos_flocking", "dt": 0.5,
             "method": {"name": "argos_flocking", "plots": [], "status_columns": ["turning"], "planar": True, "leader": False},
             "params": {},
             "robots": [{"id": i, "leader": False, "body_radius": 0.1, "sensing_range": sensing[i], "comm_range": 1e9,
                         "sonar_range": 5.0, "sonar_ring": None} for i in range(3)],
             "mission": {"goal": None, "goal_tolerance": 1.0}, "world": {"obstacles": [], "light": [6.5, -1.0, 0.5]}}
    with open(os.path.join(path, "model.json"), "w", encoding="utf-8") as f:
        json.dump(model, f)


def packed(path: str) -> dict:
    scenario = rundir.load_scenario_of(path)
    wanted = rundir.STATUS_COLUMNS + rundir.MOTION_COLUMNS + tuple(scenario.status_columns)
    traj = rundir.load_trajectory(os.path.join(path, "trajectory.csv"), status=wanted)
    return pack.pack(traj, scenario, None, rundir.features_of(scenario, traj.header), "t",
                     metrics=rundir.load_metrics(path))


class ViewInspection(unittest.TestCase):
    def test_metrics_are_matched_to_frames_by_step_and_the_closest_distance_comes_from_positions(self):
        run_dir = util.temp_dir(self)
        write_run_dir(run_dir, metrics_steps=(0, 2))  # step 1 has no metrics row
        m = packed(run_dir)["metrics"]
        self.assertEqual(m["order"], [0.0, None, 0.2])
        self.assertEqual(m["union"], [1.0, None, 0.5])
        for got, want in zip(m["closest_m"], [1.0, 0.9, 0.8]):
            self.assertTrue(math.isclose(got, want, rel_tol=1e-12), (got, want))

    def test_the_inspector_gets_the_velocity_and_the_status_columns_but_not_an_empty_clearance(self):
        run_dir = util.temp_dir(self)
        write_run_dir(run_dir)
        doc = packed(run_dir)
        self.assertEqual(doc["columns"]["names"], ["vx", "vy", "vz", "speed", "turning"])
        first = doc["columns"]["rows"][0]  # frame 0 absolute, in 1e-3 units, robot-major
        self.assertEqual(first[5:10], [250, -500, 0, 500, 1000])  # robot 1: vx, vy, vz, speed, turning (1 = 1000 thousandths)

    def test_ranges_pack_to_one_number_when_every_robot_agrees_and_the_light_is_the_worlds(self):
        run_dir = util.temp_dir(self)
        write_run_dir(run_dir)
        doc = packed(run_dir)
        self.assertEqual(doc["ranges"], {"sensing": 1.5, "radio": 1e9, "sonar": 5.0, "sonarRing": None})
        self.assertEqual(doc["light"], [6.5, -1.0, 0.5])
        write_run_dir(run_dir, sensing=(1.0, 2.0, 3.0))
        self.assertEqual(packed(run_dir)["ranges"]["sensing"], [1.0, 2.0, 3.0])


if __name__ == "__main__":
    unittest.main()
