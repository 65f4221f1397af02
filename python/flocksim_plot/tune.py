"""Figures of a tune directory (tune.json and trials.csv of ``flocksim tune``),
written into DIR/figures/:

* ``tune_convergence``: every trial's objective (dots) and the best so far
  (a step line) against the trial number, the held-out objectives of the start
  and of the best (tune.json's ``holdout``) as horizontal marks at the right;
* ``tune_params``: each tuned key's value per trial (log axis for a ``:log``
  range), the best trial's value marked.

The numbers are read from trials.csv as written; tune.json names the keys,
their scales and the best trial.
"""

from __future__ import annotations

import math
import os

import numpy as np

from flocksim_plot import RunDirError, rundir, style

TUNE_JSON, TRIALS_CSV = "tune.json", "trials.csv"


def _number(text: str) -> float:
    try:
        return float(text) if text != "" else math.nan
    except ValueError:
        return math.nan


class Tune:
    """A tune: its tune.json and the trials.csv columns as float arrays (NaN where empty)."""

    def __init__(self, info: dict, columns: dict[str, np.ndarray]):
        self.info, self.columns = info, columns


def load(run_dir: str) -> Tune:
    info = rundir.load_json(os.path.join(run_dir, TUNE_JSON))
    for key in ("params", "best", "scenario", "method"):
        if key not in info:
            raise RunDirError(f"{os.path.join(run_dir, TUNE_JSON)}: not a flocksim tune.json: missing key {key}")
    path = os.path.join(run_dir, TRIALS_CSV)
    header, rows = rundir.read_rows(path, "tune trials CSV")
    keys = [p["key"] for p in info["params"]]
    missing = [c for c in ["trial", "objective", "best_so_far"] + keys if c not in header]
    if missing:
        raise RunDirError(f"{path}: not a flocksim trials.csv: the header lacks {', '.join(missing)}")
    if not rows:
        raise RunDirError(f"{path}: no trials")
    columns = {h: np.array([_number(r[i]) if i < len(r) else math.nan for r in rows]) for i, h in enumerate(header)}
    return Tune(info, columns)


def _title(t: Tune, what: str) -> str:
    return f"{t.info['method']} on {t.info['scenario']}: {what}"


def convergence(t: Tune):
    fig = style.new_figure()
    ax = fig.add_subplot()
    n = t.columns["trial"] + 1
    ax.plot(n, t.columns["objective"], "o", color="tab:blue", alpha=0.5, ms=4, label="trial")
    ax.step(n, t.columns["best_so_far"], where="post", color="tab:red", lw=2, label="best so far")
    start = t.columns["objective"][0]
    if math.isfinite(start):
        ax.axhline(start, color="0.5", ls=":", lw=1, label="start point (tuning seeds)")
    holdout = t.info.get("holdout")
    if holdout:
        x = n[-1] + max(1.0, 0.03 * n[-1])
        for which, marker, colour in (("start", "s", "0.4"), ("best", "D", "tab:red")):
            v = holdout[which].get("objective")
            if v is not None:
                ax.plot([x], [v], marker, color=colour, ms=8, mfc="none", mew=2,
                        label=f"{which}, {holdout['runs']} held-out runs")
    ax.set_xlabel("evaluation (trial)")
    ax.set_ylabel("objective")
    ax.set_title(_title(t, "convergence"))
    ax.legend(loc="best")
    return fig


def params(t: Tune):
    keys = t.info["params"]
    fig = style.new_figure((6.4, 2.2 + 1.8 * len(keys)))
    n = t.columns["trial"] + 1
    best = int(t.info["best"]["trial"])
    for i, p in enumerate(keys):
        ax = fig.add_subplot(len(keys), 1, i + 1)
        v = t.columns[p["key"]]
        ax.plot(n, v, "o", color="tab:blue", alpha=0.6, ms=4)
        if 0 <= best < len(v):
            ax.plot([n[best]], [v[best]], "*", color="tab:red", ms=12, label=f"best (trial {best})")
            ax.legend(loc="best")
        if p.get("scale") == "log":
            ax.set_yscale("log")
        ax.set_ylim(p["lo"], p["hi"]) if p.get("scale") != "log" else ax.set_ylim(p["lo"] / 1.1, p["hi"] * 1.1)
        ax.set_ylabel(p["key"])
        if i == 0:
            ax.set_title(_title(t, "the tuned keys per trial"))
    ax.set_xlabel("evaluation (trial)")
    return fig


FIGURES = (("tune_convergence", convergence), ("tune_params", params))


def plot(run_dir: str, out_dir: str) -> list[str]:
    t = load(run_dir)
    written = []
    for name, draw in FIGURES:
        written += style.save(draw(t), out_dir, name)
    return written
