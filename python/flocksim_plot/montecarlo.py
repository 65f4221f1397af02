"""Figures of a Monte-Carlo directory (mc_summary.json of ``flocksim mc``)."""

from __future__ import annotations

import math

import numpy as np

from flocksim_plot import style


def _title(mc: dict, what: str) -> str:
    return f"{mc.get('scenario', 'Monte-Carlo batch')}: {what} ({mc['runs']} runs)"


def _numbers(runs: list[dict], key: str, only_successful: bool = False) -> np.ndarray:
    """Finite values of ``key`` over ``runs`` (null and absent values are skipped)."""
    out = []
    for r in runs:
        v = r.get(key)
        if only_successful and r.get("success") is not True:
            continue
        if isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v):
            out.append(float(v))
    return np.array(out, dtype=float)


def _bins(values: np.ndarray) -> int | np.ndarray:
    """Histogram bins: about √n, at least 5, one bin around a single repeated value."""
    if values.size and np.ptp(values) == 0:
        v = values[0]
        half = max(abs(v) * 0.01, 0.5)
        return np.array([v - half, v + half])
    return int(np.clip(round(math.sqrt(max(values.size, 1))), 5, 40))


def _empty(ax, text: str) -> None:
    ax.text(0.5, 0.5, text, transform=ax.transAxes, ha="center", va="center")


def time_to_goal(mc: dict):
    """Histogram of the time to goal of the successful runs, with mean, median and p95."""
    fig = style.new_figure()
    ax = fig.add_subplot()
    t = _numbers(mc["per_run"], "time_to_goal_s", only_successful=True)
    ax.set_xlabel("time to goal [s]")
    ax.set_ylabel("runs")
    ax.set_title(f"{mc.get('scenario', 'Monte-Carlo batch')}: time to goal, {t.size} of {mc['runs']} runs "
                 "successful")
    if t.size == 0:
        _empty(ax, "no successful run")
        return fig
    ax.hist(t, bins=_bins(t), color="tab:blue", alpha=0.75, edgecolor="white", label="successful runs")
    stats = mc.get("time_to_goal_s") or {}
    for key, ls in (("mean", "-"), ("median", "--"), ("p95", ":")):
        v = stats.get(key) if isinstance(stats, dict) else None
        if isinstance(v, (int, float)) and not isinstance(v, bool):
            ax.axvline(v, color="k", ls=ls, lw=1.2, label=f"{key} {v:.1f} s")
    ax.yaxis.get_major_locator().set_params(integer=True)
    ax.legend(loc="upper right")
    return fig


def success(mc: dict):
    """Success rate as a bar with its 95 % Wilson interval as the error bar."""
    fig = style.new_figure()
    ax = fig.add_subplot()
    rate = float(mc["success_rate"])
    lo, hi = (float(v) for v in mc["success_ci95"])
    name = str(mc.get("scenario", "batch"))
    ax.bar([0], [rate], width=0.5, color="tab:green", alpha=0.8,
           label=f"success rate {mc['successes']}/{mc['runs']} = {rate:.2f}")
    ax.errorbar([0], [rate], yerr=[[max(rate - lo, 0.0)], [max(hi - rate, 0.0)]], fmt="none", ecolor="k",
                capsize=10, lw=1.5, label=f"95% Wilson interval [{lo:.2f}, {hi:.2f}]")
    ax.set_xticks([0], [name])
    ax.set_xlim(-1, 1)
    ax.set_ylim(0, 1.15)
    ax.set_ylabel("success rate (fraction of runs)")
    ax.set_title(_title(mc, "success rate"))
    ax.grid(axis="x", visible=False)
    ax.legend(loc="upper center", ncol=1)
    return fig


def clearance(mc: dict):
    """Distribution of the per-run minimum robot–obstacle clearance."""
    fig = style.new_figure()
    ax = fig.add_subplot()
    c = _numbers(mc["per_run"], "min_clearance_m")
    ax.set_xlabel("minimum robot–obstacle clearance of a run [m]")
    ax.set_ylabel("runs")
    ax.set_title(_title(mc, "minimum clearance per run"))
    if c.size == 0:
        _empty(ax, "no clearance recorded (no obstacles)")
        return fig
    ok = _numbers([r for r in mc["per_run"] if r.get("success") is True], "min_clearance_m")
    failed = _numbers([r for r in mc["per_run"] if r.get("success") is not True], "min_clearance_m")
    ax.hist([ok, failed], bins=_bins(c), stacked=True, color=["tab:orange", "tab:red"], alpha=0.75,
            edgecolor="white", label=[f"successful runs ({ok.size})", f"failed runs ({failed.size})"])
    ax.axvline(float(c.min()), color="k", ls="--", lw=1.2, label=f"minimum {c.min():.2f} m")
    ax.axvline(float(c.mean()), color="k", ls=":", lw=1.2, label=f"mean {c.mean():.2f} m")
    if c.min() <= 0.0:
        ax.axvline(0.0, color="tab:red", lw=1.2, label="contact (0 m)")
    ax.yaxis.get_major_locator().set_params(integer=True)
    ax.legend(loc="upper right")
    return fig


#: (file name, function) of every Monte-Carlo figure.
FIGURES = (("mc_time_to_goal", time_to_goal), ("mc_success", success), ("mc_clearance", clearance))
