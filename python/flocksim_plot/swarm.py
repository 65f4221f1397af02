"""The swarm metrics of a run over time (docs/metrics.md §M; metrics.csv or
trajectory.h5's metrics/, docs/metrics.md#in-runs), drawn for every method."""

from __future__ import annotations

import numpy as np

from flocksim_plot import style

#: File name of the figure (figures/swarm_metrics.png, .svg).
FIGURE = "swarm_metrics"

#: The panels: (title, y label, [(column, legend label), ...]); absent columns are left out.
PANELS = (
    ("alignment", "", [("order", "order"), ("polarisation", "polarisation")]),
    ("safety", "fraction", [("safety", "agent-agent"), ("safety_obs", "agent-obstacle")]),
    ("connectivity", "fraction", [("union", "union"), ("largest_cluster", "largest cluster"),
                                  ("algebraic_connectivity", "λ₂ / N")]),
    ("lattice", "deviation energy [m²]", [("deviation_energy_m2", "deviation energy")]),
    ("cohesion", "distance [m]", [("cohesion_radius_m", "cohesion radius"),
                                 ("min_obstacle_distance_m", "min obstacle gap")]),
    ("speed", "speed [m/s]", [("speed_mean_mps", "mean")]),
)


def swarm_metrics(series: dict, summary: dict):
    """Six panels of the metric time series against time."""
    fig = style.new_figure((12.0, 6.4))
    axes = fig.subplots(2, 3, sharex=True)
    t = series["time"]
    for ax, (title, ylabel, lines) in zip(axes.flat, PANELS):
        for column, label in lines:
            if column in series:
                values = np.asarray(series[column], dtype=float)
                known = np.isfinite(values)
                if known.all():
                    ax.plot(t, values, label=label)
                elif known.any():
                    # A scheduled metric (λ₂ every k steps, docs/metrics.md#schedules): its
                    # computed values only, joined, with a marker at each.
                    ax.plot(np.asarray(t)[known], values[known], marker=".", label=label)
        if title == "speed" and "speed_mean_mps" in series and "speed_sd_mps" in series:
            mean, sd = series["speed_mean_mps"], series["speed_sd_mps"]
            ax.fill_between(t, mean - sd, mean + sd, alpha=0.3, label="± sd")
        if title in ("alignment", "safety", "connectivity"):
            ax.set_ylim(-1.05 if title == "alignment" and np.nanmin(series.get("order", [0.0])) < 0 else -0.05, 1.05)
        ax.set_title(title)
        ax.set_ylabel(ylabel)
        if ax.get_legend_handles_labels()[0]:
            ax.legend(fontsize="small")
    for ax in axes[-1]:
        ax.set_xlabel("time [s]")
    name = summary.get("scenario", "run")
    seed = summary.get("seed")
    fig.suptitle(f"{name}: swarm metrics" + (f", seed {seed}" if seed is not None else ""))
    return fig
