"""Helpers shared by the loaders of the bundled reference data.

Used by :mod:`pinneck.analysis.validation.nbdl_data` and
:mod:`pinneck.analysis.validation.panjabi_data`: unit factor, read-only arrays, reading a file and
parsing a cell, each with the :class:`~pinneck.exceptions.InputError` the loaders raise.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from pinneck.checks.files import path_of, read_text
from pinneck.exceptions import InputError

__all__ = ["_DEG", "_frozen", "_number", "_read_path"]

_DEG = math.pi / 180.0


def _frozen(values: NDArray[np.float64]) -> NDArray[np.float64]:
    """Return ``values`` made read-only (the dataclasses holding arrays are frozen)."""
    values.setflags(write=False)
    return values


def _read_path(path: Path) -> str:
    """Read a text file or raise an InputError naming it (and the line of a bad byte)."""
    path = path_of("file", None, path, "a CSV file path")
    try:
        if not path.is_file():
            raise InputError(path, None, "no such file", "an existing CSV file")
    except OSError as exc:
        raise InputError(path, None, f"unreadable ({exc.strerror})", "an existing CSV file"
                         ) from None
    return read_text(path)


def _number(cell: str, source: str, key: str) -> float:
    """Parse one cell as a finite float or raise an InputError at it."""
    try:
        value = float(cell)
    except ValueError:
        raise InputError(source, key, cell, "a finite number") from None
    if not math.isfinite(value):
        raise InputError(source, key, cell, "a finite number")
    return value
