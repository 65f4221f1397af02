"""Truncated and corrupted run-directory files give the readers of `flocksim
view` and `flocksim plot` a clean error naming the file, never a traceback
(issue 26). The checks are fuzz/rundir_check.py's, the body of the
fuzz_rundir libFuzzer target; here they run on fixed corruptions of the
template run directories tests/data/rundir/{csv,h5} and on the saved fuzz
inputs of tests/data/fuzz_rundir/."""

from __future__ import annotations

import os
import sys
import unittest

import plot_test_util  # noqa: F401  (puts python/ on sys.path)

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "fuzz"))

import rundir_check  # noqa: E402

TEMPLATES = os.path.join(ROOT, "tests", "data", "rundir")
SAVED = os.path.join(ROOT, "tests", "data", "fuzz_rundir")


def corruptions(text: bytes) -> list[tuple[str, bytes]]:
    """Named corruptions of a file's content: truncations, flipped bytes, hostile numbers."""
    n = len(text)
    out = [(f"truncated to {k} bytes", text[:k]) for k in sorted({0, 1, n // 3, n // 2, max(n - 1, 0)})]
    for at in sorted({n // 4, n // 2, (3 * n) // 4}):
        if at < n:
            out.append((f"byte {at} flipped", text[:at] + bytes([text[at] ^ 0xFF]) + text[at + 1:]))
    out.append(("a NUL in the middle", text[: n // 2] + b"\0" + text[n // 2:]))
    for number in (b"nan", b"inf", b"-1e999", b"1e308"):
        digit = next((i for i, c in enumerate(text) if chr(c).isdigit()), None)
        if digit is not None:
            out.append((f"first number replaced by {number.decode()}", text[:digit] + number + text[digit + 1:]))
    return out


class CorruptedRunFiles(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rundir_check.setup(TEMPLATES)

    def test_the_templates_read_cleanly(self):
        for kind in ("csv", "h5"):
            index = rundir_check.FILES.index("summary.json") + (len(rundir_check.FILES) if kind == "h5" else 0)
            data = bytes([index]) + rundir_check._templates[kind]["summary.json"]
            self.assertIsNone(rundir_check.check(data), kind)
            self.assertEqual(rundir_check.last_errors, [], kind)

    def test_every_corruption_is_a_clean_error_or_reads(self):
        refused = 0
        for kind in ("csv", "h5"):
            for name in rundir_check.FILES:
                if name not in rundir_check._templates[kind]:
                    continue
                index = rundir_check.FILES.index(name) + (len(rundir_check.FILES) if kind == "h5" else 0)
                for what, content in corruptions(rundir_check._templates[kind][name]):
                    with self.subTest(kind=kind, file=name, corruption=what):
                        self.assertIsNone(rundir_check.check(bytes([index]) + content))
                        for message in rundir_check.last_errors:
                            self.assertIn(name, message)
                        refused += bool(rundir_check.last_errors)
        # Most corruptions must be refused: a check that accepts everything proves nothing.
        self.assertGreater(refused, 40)

    def test_a_diverged_runs_summary_reads_cleanly(self):
        # summary.json of a run the engine stopped (docs/architecture.md#divergence).
        import json

        summary = json.loads(rundir_check._templates["csv"]["summary.json"])
        summary.update(end_reason="diverged", success=False,
                       diverged={"robot": 3, "quantity": "position", "step": 7, "value": "1.5e+09"})
        data = bytes([rundir_check.FILES.index("summary.json")]) + json.dumps(summary).encode()
        self.assertIsNone(rundir_check.check(data))
        self.assertEqual(rundir_check.last_errors, [])

    def test_saved_fuzz_inputs(self):
        if not os.path.isdir(SAVED):
            self.skipTest("no saved inputs")
        for f in sorted(f for f in os.listdir(SAVED) if os.path.isfile(os.path.join(SAVED, f))):
            with self.subTest(input=f):
                with open(os.path.join(SAVED, f), "rb") as stream:
                    self.assertIsNone(rundir_check.check(stream.read()))
                # Every saved input is a corrupted file the readers must refuse.
                self.assertTrue(rundir_check.last_errors)

    def test_a_corrupted_h5_is_refused_by_its_checksum(self):
        # h5_attribute_hang.bin hung libhdf5 1.10.8 inside h5py's attrs[...]:
        # the readers must refuse it before h5py opens it.
        with open(os.path.join(SAVED, "h5_attribute_hang.bin"), "rb") as stream:
            data = stream.read()
        self.assertEqual(rundir_check.layout(data)[1], "trajectory.h5")
        self.assertIsNone(rundir_check.check(data))
        self.assertEqual(len(rundir_check.last_errors), 2)  # view and plot
        for message in rundir_check.last_errors:
            self.assertRegex(message, r"trajectory\.h5: CRC-32 [0-9a-f]{8} differs from '[0-9a-f]{8}' in its "
                                      r"checksum record .*trajectory\.h5\.sum: corrupted")

    def test_an_h5_without_its_checksum_record_is_refused(self):
        index = rundir_check.FILES.index("trajectory.h5.sum")
        run_dir = rundir_check.make_run_dir("h5", "trajectory.h5.sum", b"")
        os.remove(os.path.join(run_dir, "trajectory.h5.sum"))
        try:
            for reader in (rundir_check.read_as_view, rundir_check.read_as_plot):
                with self.assertRaisesRegex(rundir_check_error(), r"trajectory\.h5: no checksum record .*"
                                                                  r"trajectory\.h5\.sum beside it"):
                    reader(run_dir)
        finally:
            rundir_check.restore_run_dir("h5", "trajectory.h5.sum")
        self.assertIsNone(rundir_check.check(bytes([index]) + rundir_check._templates["h5"]["trajectory.h5.sum"]))
        self.assertEqual(rundir_check.last_errors, [])


def rundir_check_error():
    import flocksim_common

    return flocksim_common.RunDirError


if __name__ == "__main__":
    unittest.main()
