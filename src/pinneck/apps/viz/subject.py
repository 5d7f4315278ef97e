"""NBDL volunteer curves to overlay on a run's plots, when the run is an NBDL run.

The subject's data is looked for, in order, in ``DIR/nbdl_subject.csv``, in the file named by
the run's metadata (:attr:`RunMeta.subject_file <pinneck.io.records.RunMeta.subject_file>`: a path,
or a bundled ``subject-1635.csv``), and, for folders written before that key, in a bundled file
the run's scenario reads (a string such as ``"pinneck:nbdl/subject-1635.csv"``). Columns follow
``pinneck/data/nbdl/README.md`` (``time_ms``, ``t1_ax_g``, ..., ``head_alphay_rad_s2``).

Time base: the subject's ``time_ms`` is taken as the run's time unless ``meta.json`` gives
``excitation.time_offset_s`` (or ``subject_time_offset_s``) [s]: run time = subject time - offset.
Axes are the lab's (X forward, Z up, flexion positive about Y) as in the run; whether the NBDL
accelerations are in a lab or a T1/head-fixed frame is not recorded, so they are overlaid as is.
"""

from __future__ import annotations

import re
from collections.abc import Mapping
from dataclasses import dataclass
from importlib import resources
from pathlib import Path

import numpy as np

from pinneck.apps.viz.results import Run


@dataclass
class Subject:
    """One NBDL subject's curves on the run's time base.

    Attributes:
        label: Legend label (``"NBDL subject-1635"``).
        data: The subject table: column name (``time_ms`` and the README columns) -> values.
        time: Subject sample times on the run's time base [s].
    """

    label: str
    data: dict[str, np.ndarray]
    time: np.ndarray

    def get(self, column: str, scale: float = 1.0) -> np.ndarray | None:
        """A subject column times ``scale``, or ``None`` when absent."""
        if column not in self.data:
            return None
        return self.data[column] * scale

    def diff(self, a: str, b: str, scale: float = 1.0) -> np.ndarray | None:
        """``(a - b) * scale`` for two subject columns, or ``None`` when either is absent."""
        va, vb = self.get(a), self.get(b)
        return None if va is None or vb is None else (va - vb) * scale


def _excitation(run: Run) -> dict:
    exc = run.meta.excitation if run.meta is not None else None
    return dict(exc) if exc else {}


_REFERENCE = re.compile(r"nbdl/(subject-[\w.-]+?\.csv)")


def _referenced(value: object) -> str | None:
    """The first bundled NBDL file named in a nested metadata value (``nbdl/subject-*.csv``)."""
    if isinstance(value, str):
        match = _REFERENCE.search(value)
        return match.group(1) if match else None
    items = (value.values() if isinstance(value, Mapping) else
             value if isinstance(value, list | tuple) else ())
    for item in items:
        found = _referenced(item)
        if found:
            return found
    return None


def _read_table(text: str) -> dict[str, np.ndarray]:
    """A numeric CSV with a header row as column -> float values (no pandas: 0.5 s to import).

    Raises:
        ValueError: A cell is not a number or a row has another number of cells.
    """
    lines = [line for line in text.splitlines() if line.strip()]
    if not lines:
        raise ValueError("empty table")
    names = [n.strip() for n in lines[0].split(",")]
    rows = [[float(c) if c.strip() else float("nan") for c in line.split(",")]
            for line in lines[1:]]
    values = np.array(rows, dtype=float).reshape(len(rows), len(names))
    return {n: values[:, k].copy() for k, n in enumerate(names)}


def load_subject(run: Run) -> Subject | None:
    """The NBDL subject of a run, or ``None`` when the run has none (or it cannot be read)."""
    exc = _excitation(run)
    meta = run.meta
    name = (meta.subject_file or _referenced(meta.scenario) or "") if meta is not None else ""
    local = run.directory / "nbdl_subject.csv"
    table = None
    try:
        if local.is_file():
            table = _read_table(local.read_text(encoding="utf-8"))
        elif name and Path(name).is_file():
            table = _read_table(Path(name).read_text(encoding="utf-8"))
        elif name:
            bundled = resources.files("pinneck") / "data" / "nbdl" / Path(name).name
            if bundled.is_file():
                table = _read_table(bundled.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None
    if table is None or "time_ms" not in table:
        return None
    offset = exc.get("time_offset_s", exc.get("subject_time_offset_s", 0.0))
    try:
        offset = float(offset)
    except (TypeError, ValueError):
        offset = 0.0
    stem = Path(name).name.removesuffix(".csv") if name else "subject"
    time = table["time_ms"] / 1000.0 - offset
    return Subject(f"NBDL {stem}", table, time)


def world_is_sled(run: Run) -> bool:
    """Whether ``meta.json`` says the world frame moves with the sled (``excitation.frame``)."""
    return str(_excitation(run).get("frame", "")).lower() in ("sled", "vehicle", "buck")
