"""The records of a sweep's runs: completion markers and the summary table.

A finished run leaves ``run.json`` (or ``failed.json``) in its folder; :func:`read_marker`
reads it back, :func:`collect_rows` flattens the markers of an output folder into one row per
run and :func:`write_summary` writes them as ``summary.csv`` and ``summary.parquet``.
"""

from __future__ import annotations

import json
import warnings
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from pinneck.io.fileio import atomic_write_text

#: Marker written last (atomically) by a finished run; its presence means "done".
DONE_FILE = "run.json"
#: Written by a run that raised; the run counts as finished (with an error) unless retried.
FAILED_FILE = "failed.json"


def read_marker(run_dir: Path) -> dict[str, Any] | None:
    """The finished run's row (from ``run.json`` or ``failed.json``), or None."""
    for name in (DONE_FILE, FAILED_FILE):
        path = run_dir / name
        if path.is_file():
            try:
                return json.loads(path.read_text())
            except (OSError, ValueError):
                return None  # unreadable marker: treat as unfinished
    return None


def collect_rows(out: str | Path, ids: Sequence[str] | None = None) -> list[dict[str, Any]]:
    """Flat summary rows of the runs of an output folder, from their markers.

    Parameter columns keep their dotted keys; runs without a marker have status "missing".
    """
    runs = Path(out) / "runs"
    names = list(ids) if ids is not None else sorted(p.name for p in runs.iterdir()
                                                      if p.is_dir())
    rows = []
    for rid in names:
        marker = read_marker(runs / rid)
        if marker is None:
            rows.append({"run_id": rid, "status": "missing"})
            continue
        row = {"run_id": rid, "status": marker.get("status"), "error": marker.get("error", "")}
        row.update(marker.get("params", {}))
        row.update(marker.get("peaks", {}))
        row.update(marker.get("injury", {}))
        for key in ("nfev", "integration_wall_s", "wall_s", "injury_error"):
            if key in marker:
                row[key] = marker[key]
        rows.append(row)
    return rows


def write_summary(out: str | Path, ids: Sequence[str] | None = None) -> tuple[
        Path, Path | None, list[str]]:
    """Write ``summary.csv`` and ``summary.parquet`` from the runs' markers.

    Returns:
        (CSV path, Parquet path or None if pyarrow is missing, ids of failed runs).
    """
    import pandas as pd

    out = Path(out)
    rows = collect_rows(out, ids)
    frame = pd.DataFrame(rows)
    for col in frame.columns:  # mixed-type parameter columns (e.g. lock names) as text
        if frame[col].dtype == object and col not in ("run_id", "status", "error"):
            kinds = {type(v) for v in frame[col] if v is not None and v == v}
            if len(kinds) > 1:
                frame[col] = frame[col].astype(str)
    csv = out / "summary.csv"
    atomic_write_text(csv, frame.to_csv(index=False))
    target = out / "summary.parquet"
    parquet: Path | None = target
    try:
        tmp = out / ".summary.parquet.tmp"
        frame.to_parquet(tmp, index=False)
        tmp.replace(target)
    except ImportError:
        warnings.warn("pyarrow is not installed: summary.parquet not written", stacklevel=2)
        parquet = None
    failed = [r["run_id"] for r in rows if r.get("status") == "failed"]
    return csv, parquet, failed
