"""trajectory.csv and trajectory.h5 of the same run read into the same arrays
(plot and view readers), and --log-every keeps step 0, every K-th and the last."""

from __future__ import annotations

import math
import json
import os
import subprocess
import unittest

import plot_test_util as util

import numpy as np

from flocksim_common import trajectory_h5  # noqa: E402  (plot_test_util puts it on sys.path)
from flocksim_plot import rundir as plot_rundir  # noqa: E402
from flocksim_view import rundir as view_rundir  # noqa: E402
from flocksim_view.pack import pack  # noqa: E402

REPO = os.path.dirname(util.PYTHON_DIR)
# Method A (sa_flocking, its status columns V_alpha, ...) and Method B (a leader,
# gathering, mode, parent, an obstacle).
SCENARIOS = {"A": os.path.join(REPO, "scenarios", "cheng2020", "migration.yaml"),
             "B": os.path.join(REPO, "scenarios", "kim2023", "scenario1.yaml")}
# The CSV's rounding: 3 decimals for time, 6 for the rest, 6 significant digits ({:g}) for status columns.
ATOL, RTOL = 1e-6, 1e-5


def flocksim_bin() -> str | None:
    path = os.environ.get("FLOCKSIM_BIN") or os.path.join(REPO, "build", "release", "flocksim")
    return path if os.access(path, os.X_OK) else None


def have_h5py() -> bool:
    try:
        import h5py  # noqa: F401
    except ImportError:
        return False
    return True


@unittest.skipUnless(flocksim_bin() and have_h5py(), "needs the flocksim binary (FLOCKSIM_BIN) and h5py")
class TrajectoryFormats(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        import tempfile
        cls.tmp = tempfile.TemporaryDirectory(prefix="flocksim_formats_")
        cls.dirs = {}
        for method, scenario in SCENARIOS.items():
            for fmt, every in (("csv", 1), ("hdf5", 1), ("csv", 7), ("hdf5", 7)):
                out = os.path.join(cls.tmp.name, f"{method}-{fmt}-{every}")
                subprocess.run([flocksim_bin(), "run", scenario, "--set", "time.max_steps=60", "--format", fmt,
                                "--log-every", str(every), "--out", out], check=True, capture_output=True,
                               timeout=120)
                cls.dirs[method, fmt, every] = out
        # Large-run storage (float32) and λ₂ on a schedule (every 7th step: rows in between lack it).
        for fmt, precision in (("csv", "auto"), ("hdf5", "float32"), ("hdf5", "float64")):
            out = os.path.join(cls.tmp.name, f"B-{fmt}-{precision}-sparse")
            subprocess.run([flocksim_bin(), "run", SCENARIOS["B"], "--set", "time.max_steps=30", "--set",
                            "metrics.every=7", "--format", fmt, "--precision", precision, "--out", out],
                           check=True, capture_output=True, timeout=120)
            cls.dirs["sparse", fmt, precision] = out

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def test_each_format_writes_its_file(self):
        for m in SCENARIOS:
            self.assertEqual(os.path.basename(plot_rundir.trajectory_path(self.dirs[m, "csv", 1])), "trajectory.csv")
            self.assertEqual(os.path.basename(plot_rundir.trajectory_path(self.dirs[m, "hdf5", 1])), "trajectory.h5")
            self.assertFalse(os.path.exists(os.path.join(self.dirs[m, "hdf5", 1], "trajectory.csv")))

    def test_plot_reader_same_arrays(self):
        for m in SCENARIOS:
            for every in (1, 7):
                with self.subTest(method=m, log_every=every):
                    a = plot_rundir.load_trajectory(plot_rundir.trajectory_path(self.dirs[m, "csv", every]))
                    b = plot_rundir.load_trajectory(plot_rundir.trajectory_path(self.dirs[m, "hdf5", every]))
                    np.testing.assert_array_equal(a.steps, b.steps)
                    np.testing.assert_array_equal(a.robots, b.robots)
                    np.testing.assert_allclose(a.time, b.time, atol=ATOL)
                    self.assertEqual(list(a.columns), list(b.columns))
                    for name in a.columns:
                        self.assertEqual(a.columns[name].shape, b.columns[name].shape, name)
                        np.testing.assert_allclose(a.columns[name], b.columns[name], rtol=RTOL, atol=ATOL,
                                                   equal_nan=True, err_msg=name)
                    self.assertEqual(a.leader_index(), b.leader_index())

    def test_log_every_rule(self):
        t = plot_rundir.load_trajectory(plot_rundir.trajectory_path(self.dirs["B", "hdf5", 7]))
        # 60 steps: 0, 7, ..., 56 and the final 60.
        self.assertEqual(list(t.steps.astype(int)), list(range(0, 60, 7)) + [60])
        full = plot_rundir.load_trajectory(plot_rundir.trajectory_path(self.dirs["B", "hdf5", 1]))
        self.assertEqual(list(full.steps.astype(int)), list(range(61)))
        np.testing.assert_array_equal(t.columns["x"], full.columns["x"][t.steps.astype(int)])

    def test_view_reader_same_grids(self):
        for m in SCENARIOS:
            with self.subTest(method=m):
                a = view_rundir.load_trajectory(view_rundir.trajectory_path(self.dirs[m, "csv", 1]))
                b = view_rundir.load_trajectory(view_rundir.trajectory_path(self.dirs[m, "hdf5", 1]))
                self.assertEqual((a.steps, a.robots, a.header), (b.steps, b.robots, b.header))
                np.testing.assert_allclose(a.times, b.times, atol=ATOL)
                self.assertEqual(sorted(a.grids), sorted(b.grids))
                for name in a.grids:
                    np.testing.assert_allclose(np.array(a.grids[name]), np.array(b.grids[name]), rtol=RTOL,
                                               atol=ATOL, err_msg=name)
                scenario = view_rundir.load_scenario_of(self.dirs[m, "csv", 1])
                features = view_rundir.features_of(scenario, a.header)
                self.assertEqual(features, view_rundir.Features(planar=m == "A", leader=m == "B"))
                pa, pb = pack(a, scenario, None, features, "t"), pack(b, scenario, None, features, "t")
                self.assertEqual(sorted(pa), sorted(pb))
                for key in ("frameCount", "stride", "steps", "leader", "dims", "mode", "parent", "gathering"):
                    self.assertEqual(pa.get(key), pb.get(key), key)

    def test_float32_file_reads_as_the_csv(self):
        import h5py
        d32, d64 = self.dirs["sparse", "hdf5", "float32"], self.dirs["sparse", "hdf5", "float64"]
        with h5py.File(os.path.join(d32, "trajectory.h5"), "r") as f:
            self.assertEqual(f["position"].dtype, np.float32)
            self.assertEqual(f.attrs["precision"], "float32")
        with h5py.File(os.path.join(d64, "trajectory.h5"), "r") as f:
            self.assertEqual(f["position"].dtype, np.float64)
        csv = plot_rundir.load_trajectory(plot_rundir.trajectory_path(self.dirs["sparse", "csv", "auto"]))
        for reader in (plot_rundir.load_trajectory, view_rundir.load_trajectory):
            t = reader(os.path.join(d32, "trajectory.h5"))
            with self.subTest(reader=reader.__module__):
                if reader is plot_rundir.load_trajectory:
                    self.assertEqual(t.columns["x"].dtype, np.float64)
                    for name in ("x", "y", "z", "vx", "heading"):
                        # float32 keeps ~7 significant digits; the CSV 6 decimals.
                        np.testing.assert_allclose(t.columns[name], csv.columns[name], rtol=1e-6, atol=1e-5,
                                                   err_msg=name)
                else:
                    np.testing.assert_allclose(np.array(t.grids["x"]), csv.columns["x"].ravel(), rtol=1e-6, atol=1e-5)

    def test_scheduled_lambda2_is_absent_between_its_steps(self):
        series = {fmt: plot_rundir.load_metrics(self.dirs["sparse", fmt, p])
                  for fmt, p in (("csv", "auto"), ("hdf5", "float64"))}
        for fmt, s in series.items():
            with self.subTest(format=fmt):
                steps = s["step"].astype(int)
                self.assertEqual(list(steps), list(range(31)))
                known = np.isfinite(s["algebraic_connectivity"])
                # Steps 0, 7, 14, 21, 28 and the last, 30; nothing in between (no carried value).
                self.assertEqual(list(steps[known]), [0, 7, 14, 21, 28, 30])
                self.assertTrue(np.isfinite(s["order"]).all())
        np.testing.assert_array_equal(series["csv"]["algebraic_connectivity"], series["hdf5"]["algebraic_connectivity"])
        view = view_rundir.load_metrics(self.dirs["sparse", "csv", "auto"])
        self.assertEqual([math.isfinite(v) for v in view["algebraic_connectivity"]],
                         list(np.isfinite(series["csv"]["algebraic_connectivity"])))
        r = util.run_plot(self.dirs["sparse", "hdf5", "float32"])
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIsNone(util.png_problem(os.path.join(self.dirs["sparse", "hdf5", "float32"], "figures",
                                                        "swarm_metrics.png")))

    def test_plot_draws_an_hdf5_run(self):
        run_dir = self.dirs["B", "hdf5", 7]
        r = util.run_plot(run_dir)
        self.assertEqual(r.returncode, 0, r.stderr)
        for name in ("paths3d", "gathering", "clearance"):
            self.assertIsNone(util.png_problem(os.path.join(run_dir, "figures", f"{name}.png")))

    def test_view_reads_only_the_kept_frames_of_a_large_file(self):
        path = view_rundir.trajectory_path(self.dirs["B", "hdf5", 1])
        full = view_rundir.load_trajectory(path)
        limit = 10 * len(full.robots)  # 61 steps -> every 7th step
        some = view_rundir.load_trajectory(path, max_robot_steps=limit)
        self.assertEqual(some.stride, 7)
        self.assertEqual(some.source_step_count, 61)
        self.assertEqual(some.steps, list(range(0, 61, 7)) + [60])
        scenario = view_rundir.load_scenario_of(self.dirs["B", "hdf5", 1])
        # The same replay as reading every step and decimating in pack().
        features = view_rundir.features_of(scenario, full.header)
        self.assertEqual(pack(some, scenario, None, features, "t", limit), pack(full, scenario, None, features, "t", limit))


def write_checksum_record(path: str) -> None:
    """What the C++ writer puts beside a trajectory.h5 it finishes."""
    with open(path + trajectory_h5.CHECKSUM_SUFFIX, "w") as f:
        json.dump(trajectory_h5.checksum_record(path), f)


@unittest.skipUnless(have_h5py(), "needs h5py")
class BadHdf5(unittest.TestCase):
    def test_not_hdf5_names_the_file(self):
        d = util.temp_dir(self)
        path = os.path.join(d, "trajectory.h5")
        with open(path, "wb") as f:
            f.write(b"step,time\n0,0\n")
        write_checksum_record(path)
        for reader, error in ((plot_rundir.load_trajectory, plot_rundir.RunDirError),
                              (view_rundir.load_trajectory, view_rundir.ViewError)):
            with self.assertRaisesRegex(error, f"{path}: cannot read the HDF5 trajectory"):
                reader(path)

    def test_foreign_hdf5_is_refused(self):
        import h5py
        d = util.temp_dir(self)
        path = os.path.join(d, "trajectory.h5")
        with h5py.File(path, "w") as f:
            f["position"] = np.zeros((2, 3, 3))
        write_checksum_record(path)
        with self.assertRaisesRegex(plot_rundir.RunDirError, "not a flocksim trajectory.h5"):
            plot_rundir.load_trajectory(path)

    def test_a_file_that_does_not_match_its_checksum_record_is_not_opened(self):
        # libhdf5 1.10.8 can hang on a corrupted file (docs/fuzzing.md#corrupted-trajectoryh5).
        d = util.temp_dir(self)
        path = os.path.join(d, "trajectory.h5")
        with open(path, "wb") as f:
            f.write(b"\x89HDF\r\n\x1a\n" + bytes(100))
        for reader, error in ((plot_rundir.load_trajectory, plot_rundir.RunDirError),
                              (view_rundir.load_trajectory, view_rundir.ViewError)):
            with self.subTest(reader=reader.__module__):
                with self.assertRaisesRegex(error, f"{path}: no checksum record {path}.sum beside it"):
                    reader(path)
        write_checksum_record(path)
        with open(path, "r+b") as f:
            f.seek(20)
            f.write(b"\x01")
        with self.assertRaisesRegex(plot_rundir.RunDirError, f"{path}: CRC-32 [0-9a-f]{{8}} differs from"):
            plot_rundir.load_trajectory(path)
        with open(path, "ab") as f:
            f.write(b"\0")
        with self.assertRaisesRegex(plot_rundir.RunDirError, f"{path}: the file has 109 bytes, its checksum "
                                                             f"record {path}.sum says 108: truncated or changed"):
            plot_rundir.load_trajectory(path)
        with open(path + ".sum", "w") as f:
            f.write('{"format": "flocksim-trajectory-checksum/1", "bytes": "109", "crc32": "0"}')
        with self.assertRaisesRegex(plot_rundir.RunDirError, f"{path}: its checksum record {path}.sum is not a "
                                                             "flocksim-trajectory-checksum/1 record"):
            plot_rundir.load_trajectory(path)


if __name__ == "__main__":
    unittest.main()
