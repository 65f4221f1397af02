"""Figure size, fonts, colours and saving (PNG + SVG), shared by every figure."""

from __future__ import annotations

import os

import matplotlib

matplotlib.use("Agg")

from matplotlib.figure import Figure  # noqa: E402

#: Paper size of a single-panel figure, inches, and the PNG resolution.
FIGSIZE = (6.4, 4.8)
WIDE_FIGSIZE = (9.6, 4.8)
DPI = 150

LEADER_COLOR = "tab:red"
OBSTACLE_FACE = "0.6"
OBSTACLE_EDGE = "0.35"

_RC = {
    "font.size": 10,
    "axes.titlesize": 10,
    "axes.labelsize": 10,
    "legend.fontsize": 8,
    "xtick.labelsize": 9,
    "ytick.labelsize": 9,
    "axes.grid": True,
    "axes.axisbelow": True,
    "grid.alpha": 0.3,
    "lines.linewidth": 1.2,
    "svg.hashsalt": "flocksim",
    "svg.fonttype": "none",
}

# tab10 without its red, which marks the leader.
_ROBOT_COLORS = ["tab:blue", "tab:orange", "tab:green", "tab:purple", "tab:brown",
                 "tab:pink", "tab:gray", "tab:olive", "tab:cyan"]


def apply() -> None:
    """Sets the shared matplotlib style."""
    matplotlib.rcParams.update(_RC)


def robot_color(k: int) -> str:
    """Colour of the k-th non-leader robot."""
    return _ROBOT_COLORS[k % len(_ROBOT_COLORS)]


def new_figure(figsize: tuple[float, float] = FIGSIZE) -> Figure:
    """A figure with constrained layout, not attached to any GUI."""
    return Figure(figsize=figsize, layout="constrained")


def save(fig: Figure, out_dir: str, name: str) -> list[str]:
    """Writes ``out_dir/name.png`` and ``out_dir/name.svg``; returns both paths."""
    os.makedirs(out_dir, exist_ok=True)
    paths = []
    for ext, extra in (("png", {"dpi": DPI, "metadata": {"Software": None}}),
                       ("svg", {"metadata": {"Date": None}})):
        path = os.path.join(out_dir, f"{name}.{ext}")
        tmp = os.path.join(out_dir, f".{name}.tmp.{ext}")
        fig.savefig(tmp, format=ext, **extra)
        os.replace(tmp, path)
        paths.append(path)
    return paths
