"""Reading trajectory.h5 (src/io/trajectory_hdf5.cpp; layout in
docs/architecture.md, "Run directory") with h5py and numpy.

The datasets are turned into the columns of trajectory.csv, each an array
indexed [step, robot], so that the plot and view readers build the same
arrays from either file. h5py and numpy are imported when such a file is
read: a CSV run directory needs neither.
"""

from __future__ import annotations

import json
import os
import zlib
from dataclasses import dataclass

from flocksim_common import ErrorType, RunDirError

TRAJECTORY_H5 = "trajectory.h5"
FORMAT = "flocksim-trajectory/1"
INSTALL_HINT = "apt-get install python3-h5py"
#: The checksum record beside trajectory.h5 (src/io/trajectory_hdf5.cpp, write_checksum_record).
CHECKSUM_SUFFIX = ".sum"
CHECKSUM_FORMAT = "flocksim-trajectory-checksum/1"

#: trajectory.csv columns after step and robot, as (dataset, component) of trajectory.h5;
#: speed is |velocity| and leader one flag per robot.
VECTOR_COLUMNS = {"x": ("position", 0), "y": ("position", 1), "z": ("position", 2),
                  "vx": ("velocity", 0), "vy": ("velocity", 1), "vz": ("velocity", 2)}
REQUIRED = ("step", "time", "position", "velocity", "heading", "clearance", "leader")


@dataclass
class H5Trajectory:
    """The columns of a trajectory.h5 as numpy arrays [step, robot] (float64)."""

    steps: object        # (T,) int64
    time: object         # (T,) float64
    n_robots: int
    header: list         # the trajectory.csv header the file corresponds to
    columns: dict        # name -> (T, N) float64, every header entry but step and robot
    attrs: dict


def _text(v) -> str:
    return v.decode("utf-8") if isinstance(v, bytes) else str(v)


def checksum_record(path: str) -> dict:
    """The checksum record of the file ``path`` as the writer makes it (size and CRC-32)."""
    crc, size = 0, 0
    with open(path, "rb") as f:
        while block := f.read(1 << 20):
            crc = zlib.crc32(block, crc)
            size += len(block)
    return {"format": CHECKSUM_FORMAT, "file": os.path.basename(path), "bytes": size, "crc32": f"{crc:08x}"}


#: Files verify() has passed, by (device, inode, size, mtime): `view` opens a file twice.
_verified: set = set()


def verify(path: str, error: ErrorType = RunDirError) -> None:
    """Raises ``error`` unless ``path`` has the size and CRC-32 its checksum record
    (``path + CHECKSUM_SUFFIX``) says. libhdf5 1.10.8 can hang on a corrupted
    file (docs/fuzzing.md#corrupted-trajectoryh5), so no file reaches h5py
    before this has passed; a file without a record is refused too."""
    record_path = path + CHECKSUM_SUFFIX
    try:
        st = os.stat(path)
    except OSError as e:
        raise error(f"{path}: cannot read the HDF5 trajectory ({e})") from e
    key = (st.st_dev, st.st_ino, st.st_size, st.st_mtime_ns)
    if key in _verified:
        return
    try:
        with open(record_path, "rb") as f:
            text = f.read(4096)
    except FileNotFoundError as e:
        raise error(f"{path}: no checksum record {record_path} beside it (flocksim run writes one with every "
                    "trajectory.h5; a file without it is not opened, as libhdf5 can hang on a corrupted file)") from e
    except OSError as e:
        raise error(f"{path}: cannot read its checksum record {record_path} ({e})") from e
    try:
        record = json.loads(text)
    except (ValueError, RecursionError) as e:
        raise error(f"{path}: its checksum record {record_path} is not JSON ({e})") from e
    if (not isinstance(record, dict) or record.get("format") != CHECKSUM_FORMAT
            or type(record.get("bytes")) is not int or not isinstance(record.get("crc32"), str)):
        raise error(f"{path}: its checksum record {record_path} is not a {CHECKSUM_FORMAT} record "
                    "(expected {\"format\", \"bytes\": integer, \"crc32\": 8 hex digits})")
    if record["bytes"] != st.st_size:
        raise error(f"{path}: the file has {st.st_size} bytes, its checksum record {record_path} says "
                    f"{record['bytes']}: truncated or changed since flocksim wrote it")
    try:
        actual = checksum_record(path)["crc32"]
    except OSError as e:
        raise error(f"{path}: cannot read the HDF5 trajectory ({e})") from e
    if actual != record["crc32"].lower():
        raise error(f"{path}: CRC-32 {actual} differs from {record['crc32']!r} in its checksum record "
                    f"{record_path}: corrupted or changed since flocksim wrote it")
    _verified.add(key)


#: What h5py and numpy raise on a corrupted file, past the first open (found by
#: fuzz/fuzz_rundir.cpp: a flipped byte made `name in file` a RuntimeError).
_CORRUPT = (OSError, RuntimeError, KeyError, ValueError, TypeError, IndexError, AttributeError)


def load(path: str, error: ErrorType = RunDirError, wanted: tuple | None = None,
         rows=None) -> H5Trajectory:
    """Reads ``path``; ``wanted`` limits the columns read (None: all), ``rows``
    (increasing step indices) the steps. Any problem is raised as ``error("PATH: WHAT")``."""
    try:
        import h5py
        import numpy as np
    except ImportError as e:
        raise error(f"{path}: reading an HDF5 trajectory needs h5py and numpy ({e}; {INSTALL_HINT})") from e
    verify(path, error)
    try:
        f = h5py.File(path, "r")
    except _CORRUPT as e:
        raise error(f"{path}: cannot read the HDF5 trajectory ({e})") from e
    try:
        with f:
            fmt = _text(f.attrs.get("format", ""))
            if fmt != FORMAT:
                raise error(f"{path}: not a flocksim trajectory.h5 (format attribute '{fmt}', expected '{FORMAT}')")
            missing = [d for d in REQUIRED if d not in f]
            if missing:
                raise error(f"{path}: the file lacks dataset{'s' if len(missing) > 1 else ''} {', '.join(missing)}")
            steps = f["step"][()]
            if len(steps) == 0:
                raise error(f"{path}: no data rows")
            sel = slice(None) if rows is None else np.asarray(rows, dtype=np.int64)
            status_names = [_text(c) for c in f["status"].attrs["columns"]] if "status" in f else []
            header = ["step", "time", "robot", "leader", "x", "y", "z", "heading", "vx", "vy", "vz", "speed",
                      "clearance"] + status_names
            want = set(header if wanted is None else wanted)
            steps = steps[sel]
            time = f["time"][sel]
            n = int(f["leader"].shape[0])
            cols: dict = {}
            if "time" in want:
                cols["time"] = np.repeat(time[:, None], n, axis=1).astype(float)
            if "leader" in want:
                cols["leader"] = np.repeat(f["leader"][()].astype(float)[None, :], len(steps), axis=0)
            cache: dict = {}

            def dataset(name):
                # float32 files (large runs, attribute precision) read as float64 like the others.
                if name not in cache:
                    cache[name] = np.asarray(f[name][sel], dtype=np.float64)
                return cache[name]

            for name, (ds, k) in VECTOR_COLUMNS.items():
                if name in want:
                    cols[name] = np.ascontiguousarray(dataset(ds)[:, :, k])
            if "heading" in want:
                cols["heading"] = dataset("heading")
            if "speed" in want:
                cols["speed"] = np.linalg.norm(dataset("velocity"), axis=2)
            if "clearance" in want:
                cols["clearance"] = dataset("clearance")
            for j, name in enumerate(status_names):
                if name in want:
                    cols[name] = np.ascontiguousarray(dataset("status")[:, :, j])
            attrs = {k: (_text(v) if isinstance(v, (bytes, str)) else v.item() if hasattr(v, "item") else v)
                     for k, v in f.attrs.items()}
    except _CORRUPT as e:
        # HDF5 found the file readable at first but broken inside (a corrupted
        # symbol table, a truncated dataset, a shape that does not match).
        raise error(f"{path}: cannot read the HDF5 trajectory ({type(e).__name__}: {e})") from e
    # Order as in the header, the order trajectory.csv gives.
    columns = {name: cols[name] for name in header if name in cols}
    return H5Trajectory(steps=steps, time=time, n_robots=n, header=header, columns=columns, attrs=attrs)


def step_count(path: str, error: ErrorType = RunDirError) -> tuple[int, int]:
    """(logged steps, robots) of ``path`` without reading the data."""
    try:
        import h5py
    except ImportError as e:
        raise error(f"{path}: reading an HDF5 trajectory needs h5py ({e}; {INSTALL_HINT})") from e
    verify(path, error)
    try:
        with h5py.File(path, "r") as f:
            return int(f["step"].shape[0]), int(f["leader"].shape[0])
    except _CORRUPT as e:
        raise error(f"{path}: cannot read the HDF5 trajectory ({e})") from e


def load_metrics(path: str, error: ErrorType = RunDirError) -> dict | None:
    """The metrics time series of ``path`` (group ``metrics/``, one row per logged
    step) as {"step": (T,), "time": (T,), column: (T,) ...} in the file's column
    order, the same as metrics.csv's; None when the file has no metrics."""
    try:
        import h5py
        import numpy as np
    except ImportError as e:
        raise error(f"{path}: reading an HDF5 trajectory needs h5py and numpy ({e}; {INSTALL_HINT})") from e
    verify(path, error)
    try:
        with h5py.File(path, "r") as f:
            if "metrics" not in f:
                return None
            group = f["metrics"]
            names = [_text(c) for c in group.attrs["columns"]]
            sparse = {_text(c) for c in group.attrs["sparse_columns"]} if "sparse_columns" in group.attrs else set()
            steps = f["step"][()]
            out = {"step": steps.astype(float), "time": f["time"][()].astype(float)}
            for name in names:
                values = np.asarray(group[name][()], dtype=float)
                if name in sparse:
                    # Only the rows it was computed at (docs/metrics.md#schedules): NaN
                    # elsewhere, as metrics.csv's empty cells read.
                    at = np.asarray(group[name + "_step"][()], dtype=np.int64)
                    full = np.full(len(steps), np.nan)
                    rows = np.searchsorted(steps, at)
                    ok = (rows < len(steps)) & (steps[np.minimum(rows, len(steps) - 1)] == at)
                    if len(at) != len(values) or not ok.all():
                        raise error(f"{path}: metrics/{name}_step does not match the file's steps")
                    full[rows] = values
                    values = full
                out[name] = values
            return out
    except _CORRUPT as e:
        raise error(f"{path}: cannot read the metrics of the HDF5 trajectory ({e})") from e
