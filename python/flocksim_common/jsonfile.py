"""Reading the JSON files of a run directory (summary.json, mc_summary.json)."""

from __future__ import annotations

import json

from flocksim_common import ErrorType, RunDirError


def load_object(path: str, error: ErrorType = RunDirError) -> dict:
    """The JSON object in ``path``; any problem is raised as ``error("PATH: WHAT")``."""
    try:
        with open(path, encoding="utf-8") as f:
            data = json.load(f)
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as e:
        raise error(f"{path}: cannot read JSON ({e})") from e
    if not isinstance(data, dict):
        raise error(f"{path}: expected a JSON object, got {type(data).__name__}")
    return data
