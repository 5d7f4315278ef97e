"""Checks of the columns of input tables (pulse CSVs, NBDL files): numbers, times, ranges.

Each message names the file, the column and the 1-based line of the file (the header is
line 1). Time columns are checked for finiteness, start, order and unit plausibility: a time
column whose steps or span do not fit its declared unit (seconds under a ``time_ms`` header,
say) is refused with a message that names the likely unit, instead of a run on a pulse a
thousand times too short.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from pinneck.checks import limits
from pinneck.checks.csvtable import CsvTable, read_csv_table
from pinneck.exceptions import InputError

#: Factor to seconds of each declared time unit.
TIME_UNITS: Mapping[str, float] = {"s": 1.0, "ms": 1e-3}
_DOCS = "docs/inputs.md"


def read_csv_frame(path: Path) -> CsvTable:
    """The cells of a UTF-8 CSV file with a header row, every cell as text (NaN if missing).

    :func:`pinneck.checks.csvtable.read_csv_table`: ``frame.columns``, ``frame[column]`` (a
    list of cells), ``len(frame)`` and ``frame.lines`` (the file line of each row).

    Raises:
        InputError: Not readable, not UTF-8, empty, or not parsable as CSV (with the line).
    """
    return read_csv_table(path)


def numeric_column(path: str | Path, column: str, cells: Sequence[Any],
                   first_line: int = 2) -> np.ndarray:
    """The cells of a column as floats; raise naming the line of the first non-number."""
    out = np.empty(len(cells))
    for k, cell in enumerate(cells):
        try:
            x = float(str(cell).strip()) if cell is not None else float("nan")
        except ValueError:
            x = None
        if x is None or not np.isfinite(x):
            raise InputError(path, column, cell, "a finite number", line=first_line + k)
        out[k] = x
    return out


def check_time_column(path: str | Path, column: str, t_file: np.ndarray, unit: str,
                      lines: Sequence[int], *, min_samples: int = 2) -> np.ndarray:
    """Check a time column in its declared unit; return it in seconds.

    Args:
        path: The file.
        column: The column's name.
        t_file: The times in the file's unit.
        unit: The declared unit (``"s"`` or ``"ms"``).
        lines: 1-based file line of each row.
        min_samples: Fewest rows allowed.

    Raises:
        InputError: Too few rows, a negative first time, a time not after the one before, or
            steps and span that do not fit the unit (naming the likely unit).
    """
    if len(t_file) < min_samples:
        raise InputError(path, column, f"{len(t_file)} rows", f"at least {min_samples} rows")
    t = np.asarray(t_file, dtype=float) * TIME_UNITS[unit]
    if t[0] < 0.0:
        raise InputError(path, column, float(t_file[0]), f"times >= 0 {unit} (the run starts "
                         "at t = 0; rows before are not used)", line=lines[0])
    steps = np.diff(t)
    bad = np.flatnonzero(steps <= 0.0)
    if bad.size:
        k = int(bad[0]) + 1
        raise InputError(path, column, float(t_file[k]), f"times after the row before "
                         f"(line {lines[k - 1]}: {float(t_file[k - 1])!r} {unit})",
                         line=lines[k])
    step = float(np.median(steps))
    span = float(t[-1] - t[0])
    other = {"s": "ms", "ms": "s"}[unit]
    hint = f"; is the column in {other}, not {unit}? ({_DOCS})"
    if step < limits.MIN_TABLE_STEP_S:
        raise InputError(path, column, f"a median step of {step / TIME_UNITS[unit]:.3g} {unit}",
                         f"steps of at least {limits.MIN_TABLE_STEP_S:g} s (1 MHz){hint}",
                         line=lines[1])
    if step > limits.MAX_TABLE_STEP_S:
        raise InputError(path, column, f"a median step of {step / TIME_UNITS[unit]:.3g} {unit}",
                         f"steps of at most {limits.MAX_TABLE_STEP_S:g} s{hint}", line=lines[1])
    if span < limits.MIN_TABLE_SPAN_S:
        raise InputError(path, column, f"a span of {span / TIME_UNITS[unit]:.3g} {unit}",
                         f"a span of at least {limits.MIN_TABLE_SPAN_S:g} s{hint}",
                         line=lines[-1])
    return t


def check_magnitude(path: str | Path, column: str, values: np.ndarray, bound: float,
                    unit: str, lines: Sequence[int], why: str) -> None:
    """Raise naming the line of the first value with ``|value| > bound`` (file units)."""
    over = np.flatnonzero(np.abs(values) > bound)
    if over.size:
        k = int(over[0])
        raise InputError(path, column, float(values[k]),
                         f"|value| <= {bound:g} {unit} ({why}; {_DOCS})", line=lines[k])


def check_nbdl_columns(source: str, columns: Mapping[str, np.ndarray], lines: Sequence[int],
                       units: Mapping[str, str], time_column: str) -> None:
    """Check an NBDL file's time column (start at 0 ms, unit) and every channel's range.

    Args:
        source: The file.
        columns: Column name -> values in the file's units.
        lines: 1-based file line of each row.
        units: Column name -> file unit (``g``, ``mm``, ``deg``, ``rad/s^2``).
        time_column: Name of the time column (in ms).
    """
    t = columns[time_column]
    if abs(float(t[0])) > limits.NBDL_START_TOLERANCE_S / 1e-3:
        raise InputError(source, time_column, float(t[0]),
                         "a first time of 0 ms (the run starts at t = 0 on the file's time "
                         "base; the bundled files start at 0 ms)", line=lines[0])
    check_time_column(source, time_column, t, "ms", lines)
    for name, unit in units.items():
        bound = limits.MAX_MEASURED.get(unit)
        if bound is not None:
            check_magnitude(source, name, columns[name], bound, unit, lines,
                            "beyond any volunteer test")
