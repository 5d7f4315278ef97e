"""Checks of single values: numbers in a range, vectors, strings, and the types of arguments.

Each raises :class:`~pinneck.exceptions.InputError` naming the source (file or argument),
the key, the value found and what is allowed.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from pinneck.exceptions import InputError


def is_number(value: Any) -> bool:
    """Whether ``value`` is a real number (int or float, numpy scalars too, not bool)."""
    return (not isinstance(value, bool | np.bool_)
            and isinstance(value, int | float | np.integer | np.floating))


def number(source: str | Path, key: str | None, value: Any, *, lo: float = -math.inf,
           hi: float = math.inf, unit: str = "", lo_open: bool = False,
           why: str = "") -> float:
    """``value`` as a float, if it is a finite number within [lo, hi] (or (lo, hi]).

    Args:
        source: File or argument the value came from.
        key: Key or field name.
        value: The value.
        lo: Smallest value allowed.
        hi: Largest value allowed.
        unit: Unit, for the message ([s], [kg]...).
        lo_open: ``lo`` itself is not allowed.
        why: Reason of the bound, appended to the message (``"see docs/inputs.md"``).

    Raises:
        InputError: Not a number, not finite, or out of range.
    """
    u = f" {unit}" if unit else ""
    rng = _range_text(lo, hi, lo_open, u)
    if not is_number(value):
        raise InputError(source, key, value, f"a number{u}{rng}")
    try:
        x = float(value)
    except OverflowError:  # an int beyond float
        raise InputError(source, key, value, f"a finite number{u}{rng}") from None
    if not math.isfinite(x):
        raise InputError(source, key, value, f"a finite number{u}{rng}")
    if x < lo or x > hi or (lo_open and x == lo):
        raise InputError(source, key, value, f"a number{rng}{u}" + (f" ({why})" if why else ""))
    return x


def _range_text(lo: float, hi: float, lo_open: bool, unit: str) -> str:
    if math.isinf(lo) and math.isinf(hi):
        return ""
    if math.isinf(hi):
        return f" {'>' if lo_open else '>='} {lo:g}"
    if math.isinf(lo):
        return f" <= {hi:g}"
    return f" in {'(' if lo_open else '['}{lo:g}, {hi:g}]"


def vector(source: str | Path, key: str | None, value: Any, *, size: int = 3,
           max_norm: float = math.inf, unit: str = "", why: str = "") -> np.ndarray:
    """``value`` as a float array of ``size`` finite numbers, of norm at most ``max_norm``.

    Raises:
        InputError: Not a sequence of ``size`` finite numbers, or too long.
    """
    u = f" [{unit}]" if unit else ""
    bound = f", of length at most {max_norm:g}{u}" if math.isfinite(max_norm) else ""
    allowed = f"a list of {size} finite numbers{u}{bound}"
    if isinstance(value, str | bytes) or not isinstance(value, Sequence | np.ndarray):
        raise InputError(source, key, value, allowed)
    if len(value) != size or not all(is_number(v) for v in value):
        raise InputError(source, key, value, allowed)
    try:
        arr = np.array([float(v) for v in value])
    except OverflowError:
        raise InputError(source, key, value, allowed) from None
    if not np.all(np.isfinite(arr)) or float(np.max(np.abs(arr), initial=0.0)) > max_norm or (
            float(np.linalg.norm(arr)) > max_norm):
        raise InputError(source, key, value, allowed + (f" ({why})" if why else ""))
    return arr


def float_array(source: str | Path, key: str | None, value: Any) -> np.ndarray:
    """``value`` as a float array (any shape); raise naming ``key`` if it is not numbers."""
    if isinstance(value, str | bytes):
        raise InputError(source, key, value, "an array of numbers")
    try:
        return np.asarray(value, dtype=float)
    except (TypeError, ValueError, OverflowError):
        raise InputError(source, key, _short(value), "an array of numbers") from None


def string(source: str | Path, key: str | None, value: Any, allowed: str) -> str:
    """``value`` if it is a non-empty string without control characters."""
    if not isinstance(value, str) or not value.strip() or any(
            ord(c) < 32 for c in value):
        raise InputError(source, key, value, allowed)
    return value


def table(source: str | Path, key: str, value: Any, keys: Sequence[str]) -> Mapping[str, Any]:
    """``value`` if it is a TOML table (a mapping) whose keys are all among ``keys``.

    Args:
        source: File the table came from.
        key: The table's dotted key (``"muscles.activation"``); an unknown key is named
            ``key.unknown``.
        value: The table.
        keys: The keys allowed.

    Raises:
        InputError: Not a table, or a key not among ``keys``.
    """
    allowed = ", ".join(keys)
    if not isinstance(value, Mapping):
        raise InputError(source, key, value, "a table with keys " + allowed)
    for k in value:
        if k not in keys:
            raise InputError(source, f"{key}.{k}", k, "keys " + allowed)
    return value


def optional_text(source: str | Path, key: str, value: Mapping[str, Any], name: str) -> str:
    """``value[name]`` if it is a string, ``""`` if absent (a table's free-text field)."""
    text = value.get(name, "")
    if not isinstance(text, str):
        raise InputError(source, f"{key}.{name}", text, "a string")
    return text


def instance(source: str, key: str, value: Any, kinds: type | tuple[type, ...],
             allowed: str) -> None:
    """Raise unless ``value`` is an instance of ``kinds`` (Python API arguments)."""
    if not isinstance(value, kinds):
        raise InputError(source, key, f"{type(value).__name__} {_short(value)}", allowed)


def _short(value: Any) -> str:
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."
