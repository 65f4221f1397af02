"""Run, Monte-Carlo and sweep summaries: the CLI's JSON (summary.json,
mc_summary.json, sweep.json) as Python objects with .to_dataframe()."""

import json
import math


def _pandas():
    try:
        import pandas
    except ImportError as e:  # pragma: no cover - pandas is a Debian package here
        raise ImportError("to_dataframe() needs pandas (Debian: apt-get install python3-pandas)") from e
    return pandas


def _flat(d, prefix=""):
    """One level of {key: number}; nested dicts become 'outer.inner' keys, lists are kept."""
    out = {}
    for k, v in d.items():
        if isinstance(v, dict):
            out.update(_flat(v, prefix + k + "."))
        else:
            out[prefix + k] = v
    return out


def _number(text):
    """A swept value as given ("8", "0.5", "on") as a number where it is one."""
    try:
        return int(text)
    except (TypeError, ValueError):
        pass
    try:
        return float(text)
    except (TypeError, ValueError):
        return text


class _Summary:
    """A summary: its JSON as .data (a dict) and every top-level key as an attribute.
    JSON null (an undefined figure, e.g. time_to_goal without success) is None."""

    def __init__(self, data):
        self.data = data

    def __getattr__(self, name):
        data = self.__dict__.get("data", {})
        if name in data:
            return data[name]
        raise AttributeError(f"{type(self).__name__} has no field '{name}'")

    def __getitem__(self, key):
        return self.data[key]

    def __contains__(self, key):
        return key in self.data

    def keys(self):
        return self.data.keys()

    def to_dict(self):
        return json.loads(json.dumps(self.data))

    def to_json(self):
        return json.dumps(self.data, indent=2)

    def __dir__(self):
        return sorted(set(super().__dir__()) | set(self.data))


class RunSummary(_Summary):
    """One run's result: the content of summary.json (success, end_reason,
    steps, time_to_goal_s, min_clearance_m, ...)."""

    def to_dataframe(self):
        """A one-row DataFrame of the summary (nested keys flattened as 'a.b')."""
        return _pandas().DataFrame([_flat(self.data)])

    def __repr__(self):
        return f"<flocksim.RunSummary {self.data.get('scenario')!r} seed={self.data.get('seed')} " \
               f"success={self.data.get('success')} end={self.data.get('end_reason')}>"


class McSummary(_Summary):
    """A Monte-Carlo batch: the content of mc_summary.json (runs, successes,
    success_rate, ..., per_run: the runs' summaries)."""

    @property
    def runs_summaries(self):
        """The per-run summaries as RunSummary objects."""
        return [RunSummary(r) for r in self.data.get("per_run", [])]

    def to_dataframe(self):
        """One row per run (per_run), nested keys flattened as 'a.b'."""
        return _pandas().DataFrame([_flat(r) for r in self.data.get("per_run", [])])

    def __repr__(self):
        return f"<flocksim.McSummary {self.data.get('scenario')!r} runs={self.data.get('runs')} " \
               f"successes={self.data.get('successes')}>"


class SweepSummary(_Summary):
    """A sweep: the content of sweep.json (params, columns, cells); out is the
    directory holding sweep.csv, sweep.json and cells/ (None for a temporary one)."""

    out = None

    @property
    def cells(self):
        return self.data.get("cells", [])

    def to_dataframe(self):
        """One row per cell: a column per swept key (its value as given, converted
        to a number where it is one), then the statistics columns of sweep.csv."""
        rows = []
        for cell in self.cells:
            row = {k: _number(v) for k, v in cell.get("params", {}).items()}
            row.update({k: v for k, v in cell.items() if k != "params"})
            rows.append(row)
        return _pandas().DataFrame(rows)

    def __repr__(self):
        return f"<flocksim.SweepSummary {len(self.cells)} cells>"


def run_summary(text):
    return RunSummary(json.loads(text))


def mc_summary(text):
    return McSummary(json.loads(text))


def sweep_summary(text):
    return SweepSummary(json.loads(text))
