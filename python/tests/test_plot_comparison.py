"""The comparison figure of a `flocksim compare` directory (comparison.json)."""

from __future__ import annotations

import json
import os
import tempfile
import unittest

import plot_test_util as util  # noqa: F401  (puts flocksim_plot on sys.path)

from flocksim_plot import cli


def row(method: str, **values) -> dict:
    keys = ["success_rate", "success_ci95_low", "success_ci95_high", "time_to_goal_mean_s", "time_to_goal_sd_s",
            "min_interrobot_mean_m", "min_interrobot_sd_m", "robot_contacts_mean", "robot_contacts_sd",
            "obstacle_contacts_mean", "obstacle_contacts_sd", "min_clearance_mean_m", "min_clearance_sd_m"]
    out = {"method": method, "reason": None}
    out.update({k: None for k in keys})
    out.update(values)
    return out


class ComparisonFigure(unittest.TestCase):
    def test_bars_for_methods_that_ran_and_a_named_gap_for_one_that_did_not(self):
        with tempfile.TemporaryDirectory() as d:
            data = {"kind": "comparison", "scenario": "w", "runs": 3, "seed": 1, "columns": [], "rows": [
                row("a", success_rate=1.0, success_ci95_low=0.44, success_ci95_high=1.0, time_to_goal_mean_s=10.0,
                    time_to_goal_sd_s=1.0, min_clearance_mean_m=-0.1, min_clearance_sd_m=0.05),
                row("b", reason="planar method in a 3D world"),
            ]}
            with open(os.path.join(d, "comparison.json"), "w") as f:
                json.dump(data, f)
            self.assertEqual(cli.detect(d), ["comparison"])
            self.assertEqual(cli.main([d]), 0)
            self.assertTrue(os.path.getsize(os.path.join(d, "comparison.png")) > 0)
            self.assertTrue(os.path.exists(os.path.join(d, "comparison.svg")))

    def test_a_malformed_comparison_is_exit_2(self):
        with tempfile.TemporaryDirectory() as d:
            with open(os.path.join(d, "comparison.json"), "w") as f:
                f.write("{\"rows\": 3}")
            self.assertEqual(cli.main([d]), 2)


if __name__ == "__main__":
    unittest.main()
