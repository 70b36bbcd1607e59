# SPDX-License-Identifier: GPL-2.0-or-later
"""Proximity-based control (Thomas & Chaumette, RA-L 2023) from Python, with NumPy arrays.

The servo library (ThinFieldSensor, ProximityArray, ServoProximity, ProximityPlaneEstimator,
ProximityStability, ProximityCertificate), the simulator (PandaModel, RobotPandaSim,
PandaPaperScene, SimProximitySensors, SceneRenderer) and the case-study runner (runCase,
runSweep). Vectors and matrices are float64 NumPy arrays; an input of the wrong shape, dtype or
with a NaN raises ValueError naming the argument; the library's errors raise VispError
subclasses carrying its code and message. See docs/python.md.
"""
import csv as _csv
import json as _json
import os as _os

import numpy as _np

from ._core import *  # noqa: F401,F403
from ._core import __version__, _runCase, _runSweep, CaseRun  # noqa: F401


def runCase(case, array, law, config=None, plant="bullet", overrides=(), csv=None):
    """Runs one case of the configuration, as ``vpprox_case --case case --array array --law law``.

    config: the YAML file (None: the package's config/paper.yaml), or the configuration as a dict
    (the YAML file's structure, e.g. from yaml.safe_load; relative paths in it are relative to
    the package root, vp.packageRoot()); overrides: "key=value" strings
    as ``--set``; csv: where to keep the run's CSV (None: a temporary, removed). The GIL is
    released during the run. Returns a CaseRun: status, summary numbers and ``rows`` (dict column
    -> float64 array, the CSV's numbers to the last bit). Raises ConfigError, WriteError.
    """
    text = None
    if isinstance(config, dict):
        text, config = _json.dumps(config), None  # JSON is YAML: yaml-cpp reads it
    return _runCase(str(config) if config is not None else "", int(case), str(array), str(law), str(plant),
                    [str(o) for o in overrides], None if csv is None else str(csv), text)


def rowsToStructured(run):
    """The rows of a CaseRun as one NumPy structured array (one float64 field per CSV column)."""
    rows = run.rows
    out = _np.empty(len(next(iter(rows.values()))) if rows else 0, dtype=[(c, "f8") for c in run.columns])
    for c in run.columns:
        out[c] = rows[c]
    return out


def rowsToDataFrame(run):
    """The rows of a CaseRun as a pandas DataFrame (ImportError when pandas is not installed)."""
    import pandas  # noqa: PLC0415 (optional dependency)
    return pandas.DataFrame(run.rows, columns=run.columns)


def readPoints(path):
    """points.csv of a sweep as a dict column -> array: float64 for numeric columns (NaN where
    empty), str otherwise (array, law, status, message, ...)."""
    with open(path, newline="") as f:
        reader = _csv.reader(f)
        header = next(reader)
        cols = [[] for _ in header]
        for row in reader:
            for k, v in enumerate(row):
                cols[k].append(v)
    out = {}
    for name, values in zip(header, cols):
        try:
            out[name] = _np.array([float(v) if v != "" else _np.nan for v in values], dtype=_np.float64)
        except ValueError:
            out[name] = _np.array(values, dtype=object)
    return out


def runSweep(sweep, out_dir, config=None, jobs=1, overrides=(), quiet=True):
    """Runs a sweep, as ``vpprox_sweep -c config sweep -o out_dir -j jobs``: writes points.csv
    and summary.md in out_dir (the CLI's bytes; a journal to resume from when interrupted) on
    ``jobs`` threads with the GIL released. Returns readPoints(out_dir/points.csv), or None when
    the sweep was interrupted."""
    done = _runSweep(str(config) if config is not None else "", str(sweep), str(out_dir), int(jobs),
                     [str(o) for o in overrides], bool(quiet))
    return readPoints(_os.path.join(str(out_dir), "points.csv")) if done else None
