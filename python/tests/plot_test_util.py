"""Helpers of the flocksim_plot tests: running the package and checking PNG files."""

from __future__ import annotations

import os
import subprocess
import sys
import tempfile

PYTHON_DIR = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
if PYTHON_DIR not in sys.path:
    sys.path.insert(0, PYTHON_DIR)

#: A figure whose pixel variance is below this is taken to be blank.
MIN_VARIANCE = 1e-4


def run_plot(run_dir: str, *, prelude: str = "") -> subprocess.CompletedProcess:
    """Runs ``python -m flocksim_plot run_dir`` (after ``prelude``) in a child interpreter."""
    env = dict(os.environ, PYTHONPATH=PYTHON_DIR, PYTHONDONTWRITEBYTECODE="1", MPLBACKEND="Agg")
    code = (f"{prelude}\nimport runpy, sys\nsys.argv = ['flocksim_plot', {run_dir!r}]\n"
            "runpy.run_module('flocksim_plot', run_name='__main__', alter_sys=True)")
    return subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, timeout=300)


def png_problem(path: str, min_width: int = 400, min_height: int = 300) -> str | None:
    """Why ``path`` is not a non-blank PNG of at least the given size, or None if it is."""
    import matplotlib.image
    import numpy as np

    with open(path, "rb") as f:
        head = f.read(24)
    if head[:8] != b"\x89PNG\r\n\x1a\n" or head[12:16] != b"IHDR":
        return f"{path}: not a PNG"
    width, height = int.from_bytes(head[16:20], "big"), int.from_bytes(head[20:24], "big")
    if width < min_width or height < min_height:
        return f"{path}: {width}x{height} is smaller than {min_width}x{min_height}"
    pixels = matplotlib.image.imread(path)[..., :3]
    if float(np.var(pixels)) <= MIN_VARIANCE:
        return f"{path}: blank (pixel variance {float(np.var(pixels)):.2e})"
    return None


def temp_dir(test) -> str:
    """A temporary directory removed when ``test`` ends."""
    d = tempfile.TemporaryDirectory(prefix="flocksim_plot_test_")
    test.addCleanup(d.cleanup)
    return d.name
