"""`flocksim plot TUNE_DIR` (docs/tune.md): the convergence figure is trials.csv's
objective per trial with its running best, the held-out objectives marked;
tune_params draws each key per trial; a malformed directory is exit 2."""

from __future__ import annotations

import contextlib
import io
import json
import os
import unittest

import plot_test_util as util

import numpy as np

from flocksim_plot import cli, style, tune  # noqa: E402

OBJECTIVES = [0.2, "", 0.5, 0.4, 0.9, 0.3]  # "": an undefined objective (empty in trials.csv)


def write_tune(d: str, holdout: bool = True) -> None:
    best, rows = None, []
    for i, obj in enumerate(OBJECTIVES):
        if obj != "" and (best is None or obj > best):
            best = obj
        rows.append(f"{i},{0 if i < 3 else 1},{0.01 * 2 ** i},{1 + i},{obj},{best},3,3")
    with open(os.path.join(d, "trials.csv"), "w", encoding="utf-8") as f:
        f.write("trial,generation,v.p_rep,v.r0_rep,objective,best_so_far,runs,successes\n" + "\n".join(rows) + "\n")
    info = {"kind": "tune", "scenario": "world", "method": "vasarhelyi",
            "params": [{"key": "v.p_rep", "lo": 0.01, "hi": 1.0, "scale": "log"},
                       {"key": "v.r0_rep", "lo": 0.5, "hi": 10.0, "scale": "linear"}],
            "best": {"trial": 4, "objective": 0.9}}
    if holdout:
        info["holdout"] = {"runs": 4, "best": {"objective": 0.85}, "start": {"objective": 0.25}}
    with open(os.path.join(d, "tune.json"), "w", encoding="utf-8") as f:
        json.dump(info, f)


class TuneFigures(unittest.TestCase):
    def setUp(self):
        style.apply()
        self.dir = util.temp_dir(self)

    def test_convergence_is_every_objective_and_its_running_best(self):
        write_tune(self.dir)
        self.assertEqual(cli.detect(self.dir), ["tune"])
        ax = tune.convergence(tune.load(self.dir)).axes[0]
        lines = {ln.get_label(): ln for ln in ax.get_lines()}
        np.testing.assert_array_equal(lines["trial"].get_xdata(), np.arange(1, 7))
        np.testing.assert_array_equal(lines["trial"].get_ydata(), [0.2, np.nan, 0.5, 0.4, 0.9, 0.3])
        np.testing.assert_array_equal(lines["best so far"].get_ydata(), [0.2, 0.2, 0.5, 0.5, 0.9, 0.9])
        self.assertEqual(list(lines["best, 4 held-out runs"].get_ydata()), [0.85])
        self.assertEqual(list(lines["start, 4 held-out runs"].get_ydata()), [0.25])
        self.assertEqual(ax.get_xlabel(), "evaluation (trial)")

    def test_params_figure_has_a_log_axis_for_a_log_key_and_marks_the_best(self):
        write_tune(self.dir, holdout=False)
        axes = tune.params(tune.load(self.dir)).axes
        self.assertEqual([ax.get_yscale() for ax in axes], ["log", "linear"])
        star = [ln for ln in axes[1].get_lines() if ln.get_label().startswith("best")][0]
        self.assertEqual(list(star.get_ydata()), [5.0])  # trial 4's r0_rep

    def test_plot_writes_both_figures_and_a_bad_dir_is_exit_2(self):
        write_tune(self.dir)
        with contextlib.redirect_stdout(io.StringIO()):
            self.assertEqual(cli.main([self.dir]), 0)
        for name in ("tune_convergence", "tune_params"):
            self.assertTrue(os.path.isfile(os.path.join(self.dir, "figures", f"{name}.png")))
        with open(os.path.join(self.dir, "trials.csv"), "w", encoding="utf-8") as f:
            f.write("trial,objective\n0,1\n")
        err = io.StringIO()
        with contextlib.redirect_stderr(err):
            self.assertEqual(cli.main([self.dir]), 2)
        self.assertIn("not a flocksim trials.csv", err.getvalue())


if __name__ == "__main__":
    unittest.main()
