"""Checks of a results folder read back as input (``pinneck replay``, ``injury``, ``plot``).

``channels.csv`` must be UTF-8 CSV with a ``time_s`` column and a number in every cell (the
1-based line and column of the first that is not are named); ``meta.json`` must be UTF-8
JSON. The readers of :mod:`pinneck.apps.viz.results`, :mod:`pinneck.analysis.injury.channels` and
:meth:`pinneck.io.results.Result.load` read through these.
"""

from __future__ import annotations

import io
import json
from pathlib import Path
from typing import Any

import numpy as np

from pinneck.checks.files import read_text
from pinneck.exceptions import InputError


def read_channels_frame(path: str | Path) -> Any:
    """``channels.csv`` as a pandas DataFrame of floats.

    Raises:
        InputError: Not readable, not UTF-8, not CSV, no ``time_s`` column, or a cell that is
            not a number (naming its line and column).
    """
    import pandas as pd

    p = Path(path)
    text = read_text(p)
    try:
        frame = pd.read_csv(io.StringIO(text))
    except Exception as exc:  # pandas raises assorted parser errors; keep its first line
        first = (str(exc).strip().splitlines() or [type(exc).__name__])[0]
        raise InputError(p, None, "unreadable CSV", f"the CSV written by pinneck run ({first})"
                         ) from None
    if "time_s" not in frame.columns:
        found = ", ".join(map(str, frame.columns[:5]))
        raise InputError(p, "time_s", "missing column", f"a time_s column [s] (the CSV written "
                         f"by pinneck run; columns found: {found})")
    for name in frame.columns:
        if frame[name].dtype.kind not in "fiu":
            values = pd.to_numeric(frame[name], errors="coerce")
            bad = np.flatnonzero(values.isna().to_numpy() & frame[name].notna().to_numpy())
            if bad.size:
                k = int(bad[0])
                raise InputError(p, str(name), frame[name].iloc[k], "a number", line=k + 2)
            frame[name] = values
    return frame.astype(float)


#: Largest magnitude of a position [m] or rotation-vector [rad] channel drawn by the replay.
MAX_DRAWN = 1e4


def check_motion_channels(path: str | Path, frame: Any) -> None:
    """Raise unless the times increase and the drawn channels are finite and bounded.

    The drawn channels are every position and rotation channel; the bound is
    :data:`MAX_DRAWN`. The message names the line.
    """
    t = frame["time_s"].to_numpy()
    bad = np.flatnonzero(~np.isfinite(t) | np.r_[False, np.diff(t) <= 0])
    if bad.size:
        k = int(bad[0])
        raise InputError(path, "time_s", float(t[k]), "finite times increasing down the file",
                         line=k + 2)
    for name in frame.columns:
        if ".pos." in name or ".rot." in name:
            x = frame[name].to_numpy()
            over = np.flatnonzero(~np.isfinite(x) | (np.abs(x) > MAX_DRAWN))
            if over.size:
                k = int(over[0])
                raise InputError(path, str(name), float(x[k]),
                                 f"a finite value within ±{MAX_DRAWN:g} (m or rad)", line=k + 2)


def read_meta(path: str | Path) -> Any:
    """The parsed ``meta.json`` (UTF-8 JSON).

    Raises:
        InputError: Not readable, not UTF-8 or not JSON (naming the line).
    """
    p = Path(path)
    text = read_text(p)
    try:
        return json.loads(text)
    except json.JSONDecodeError as exc:
        raise InputError(p, f"column {exc.colno}", "invalid JSON", f"JSON ({exc.msg})",
                         line=exc.lineno) from None
