"""Drawing obstacles and fitting axis limits, for 2D and 3D axes."""

from __future__ import annotations

import numpy as np
from matplotlib.patches import Circle, Patch, Polygon, Rectangle
from mpl_toolkits.mplot3d.art3d import Poly3DCollection

from flocksim_plot import style
from flocksim_plot.rundir import Obstacles

_AXES = {"x": 0, "y": 1, "z": 2}


def obstacle_legend_handle() -> Patch:
    """A legend entry for obstacles."""
    return Patch(facecolor=style.OBSTACLE_FACE, edgecolor=style.OBSTACLE_EDGE, alpha=0.5, label="obstacle")


def box_faces(lo: np.ndarray, hi: np.ndarray) -> list[np.ndarray]:
    """The six faces of an axis-aligned box as 4×3 vertex arrays."""
    c = np.array([[x, y, z] for x in (lo[0], hi[0]) for y in (lo[1], hi[1]) for z in (lo[2], hi[2])])
    quads = [(0, 1, 3, 2), (4, 5, 7, 6), (0, 1, 5, 4), (2, 3, 7, 6), (0, 2, 6, 4), (1, 3, 7, 5)]
    return [c[list(q)] for q in quads]


def draw_obstacles_3d(ax, obstacles: Obstacles) -> None:
    """Spheres as shaded surfaces and boxes as translucent faces."""
    u, v = np.meshgrid(np.linspace(0, 2 * np.pi, 28), np.linspace(0, np.pi, 15))
    for center, r in obstacles.spheres:
        ax.plot_surface(center[0] + r * np.cos(u) * np.sin(v), center[1] + r * np.sin(u) * np.sin(v),
                        center[2] + r * np.cos(v), color=style.OBSTACLE_FACE, alpha=0.3, linewidth=0,
                        shade=True, rstride=1, cstride=1)
    for lo, hi in obstacles.boxes:
        ax.add_collection3d(Poly3DCollection(box_faces(lo, hi), facecolor=style.OBSTACLE_FACE,
                                             edgecolor=style.OBSTACLE_EDGE, alpha=0.25, linewidth=0.5))


def draw_obstacles_2d(ax, obstacles: Obstacles, plane: str = "xy") -> None:
    """Every obstacle projected on ``plane`` ("xy", "xz" or "yz")."""
    i, j = _AXES[plane[0]], _AXES[plane[1]]
    kw = {"facecolor": style.OBSTACLE_FACE, "edgecolor": style.OBSTACLE_EDGE, "alpha": 0.5, "linewidth": 0.8}
    for center, r in obstacles.spheres:
        ax.add_patch(Circle((center[i], center[j]), r, **kw))
    for lo, hi in obstacles.boxes:
        ax.add_patch(Rectangle((lo[i], lo[j]), hi[i] - lo[i], hi[j] - lo[j], **kw))
    if plane == "xy":
        for center, r in obstacles.circles:
            ax.add_patch(Circle((center[0], center[1]), r, **kw))
        for vertices in obstacles.polygons:
            ax.add_patch(Polygon(vertices, closed=True, **kw))


def obstacle_bounds(obstacles: Obstacles) -> np.ndarray:
    """Points (k×3) spanning every obstacle; 2D obstacles lie at z = 0."""
    pts = []
    for center, r in obstacles.spheres:
        pts += [center - r, center + r]
    for lo, hi in obstacles.boxes:
        pts += [lo, hi]
    for center, r in obstacles.circles:
        pts += [np.r_[center - r, 0.0], np.r_[center + r, 0.0]]
    for vertices in obstacles.polygons:
        pts += [np.r_[v, 0.0] for v in vertices]
    return np.array(pts, dtype=float).reshape(-1, 3)


def cube_limits(points: np.ndarray, pad: float = 0.05, min_span: float = 1.0) -> tuple[np.ndarray, np.ndarray]:
    """Per-axis (lo, hi) of finite ``points`` (k×3), padded, each span ≥ ``min_span``."""
    finite = points[np.isfinite(points).all(axis=1)]
    if len(finite) == 0:
        finite = np.zeros((1, 3))
    lo, hi = finite.min(axis=0), finite.max(axis=0)
    span = np.maximum(hi - lo, min_span)
    mid = 0.5 * (lo + hi)
    half = 0.5 * span * (1 + 2 * pad)
    return mid - half, mid + half
