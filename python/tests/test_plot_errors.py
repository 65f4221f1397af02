"""Exit codes and messages of flocksim_plot for bad run directories and missing packages."""

from __future__ import annotations

import os
import unittest

import plot_test_util as util

from flocksim_plot import rundir  # noqa: E402  (plot_test_util puts it on sys.path)


def write(path: str, text: str | bytes) -> None:
    """Writes ``text`` to ``path``."""
    mode = "wb" if isinstance(text, bytes) else "w"
    with open(path, mode) as f:
        f.write(text)


class BadRunDirectories(unittest.TestCase):
    """A missing or malformed run directory is exit 2 with its path in the message."""

    def assert_bad(self, run_dir: str, named: str, reason: str) -> None:
        result = util.run_plot(run_dir)
        self.assertEqual(result.returncode, 2, result.stderr)
        self.assertIn(named, result.stderr)
        self.assertIn(reason, result.stderr)
        self.assertFalse(os.path.exists(os.path.join(run_dir, "figures")))

    def test_an_empty_directory(self):
        d = util.temp_dir(self)
        self.assert_bad(d, d, "not a flocksim run directory")

    def test_a_directory_that_does_not_exist(self):
        d = os.path.join(util.temp_dir(self), "nothing-here")
        self.assert_bad(d, d, "no such directory")

    def test_a_trajectory_without_its_summary(self):
        d = util.temp_dir(self)
        write(os.path.join(d, "trajectory.csv"), "step,time\n")
        self.assert_bad(d, d, "no summary.json")

    def test_a_garbage_trajectory(self):
        d = util.temp_dir(self)
        write(os.path.join(d, "summary.json"), "{}")
        write(os.path.join(d, "trajectory.csv"), "this is,not\na trajectory\n")
        self.assert_bad(d, os.path.join(d, "trajectory.csv"), "not a flocksim trajectory CSV")

    def test_binary_garbage_as_the_trajectory(self):
        d = util.temp_dir(self)
        write(os.path.join(d, "summary.json"), "{}")
        write(os.path.join(d, "trajectory.csv"), bytes(range(256)) * 4)
        self.assert_bad(d, os.path.join(d, "trajectory.csv"), "cannot read")

    def test_a_value_that_is_not_a_number(self):
        d = util.temp_dir(self)
        write(os.path.join(d, "summary.json"), "{}")
        write(os.path.join(d, "trajectory.csv"), ",".join(rundir.BASE_COLUMNS) + "\n"
              + "0,0,0,1,1,2,x3,0,0,0,0,0,5\n")
        self.assert_bad(d, os.path.join(d, "trajectory.csv"), "line 2, column z")

    def test_a_malformed_mc_summary(self):
        d = util.temp_dir(self)
        write(os.path.join(d, "mc_summary.json"), '{"runs": 3, ')
        self.assert_bad(d, os.path.join(d, "mc_summary.json"), "cannot read JSON")

    def test_an_mc_summary_without_its_keys(self):
        d = util.temp_dir(self)
        write(os.path.join(d, "mc_summary.json"), '{"runs": 3}')
        self.assert_bad(d, os.path.join(d, "mc_summary.json"), "success_rate")

    def test_a_malformed_scenario_copy(self):
        d = util.temp_dir(self)
        write(os.path.join(d, "summary.json"), "{}")
        write(os.path.join(d, "trajectory.csv"), ",".join(rundir.BASE_COLUMNS) + "\n"
              + "0,0,0,1,1,2,3,0,0,0,0,0,5\n")
        write(os.path.join(d, "scenario.yaml"), "world: {obstacles: [{sphere: {center: [1, 2], radius: 1}}]}\n")
        self.assert_bad(d, os.path.join(d, "scenario.yaml"), "world.obstacles[0].sphere.center")


class MissingPackages(unittest.TestCase):
    """Without matplotlib the command says what to install and exits 1."""

    def test_missing_matplotlib_names_the_debian_packages(self):
        d = util.temp_dir(self)
        write(os.path.join(d, "mc_summary.json"), "{}")
        result = util.run_plot(d, prelude="import sys\nsys.modules['matplotlib'] = None")
        self.assertEqual(result.returncode, 1, result.stderr)
        self.assertIn("matplotlib", result.stderr)
        self.assertIn("apt-get install python3-matplotlib python3-numpy python3-yaml", result.stderr)


if __name__ == "__main__":
    unittest.main()
