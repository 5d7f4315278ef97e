"""Reference curves of a validation case: a specimen's curve, a mean of specimens, a corridor.

Two file layouts are read:

* ``columns``: a CSV file with one header row (``,`` or ``;``-separated: the NBDL files, Kang's
  frontal corridors): a time column and one column a quantity (or paired time/value columns);
* ``multiheader``: the ``;``-separated layout of the SAFER HBM validation catalogue (Kang 2018,
  Stemper 2004): several header rows, the first naming the quantity, the row ``specimen_row``
  naming the specimen (or segment), the last saying ``X`` (time) or ``Y`` (value); each curve
  is a pair of columns, digitised and unevenly spaced.

A reference is reduced to one curve on a uniform time base (the rating's):

* ``curve``: the specimen's curve, linearly interpolated;
* ``mean``: the mean of the specimens' curves, each interpolated first (only where all are
  defined);
* ``corridor``: a closed outline, out along one bound and back along the other. It is split
  at its latest point into the two bounds; each is interpolated and the mid-line is their
  mean. The band (lower, upper) is kept for the figures and the inside-the-corridor time.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from pinneck.exceptions import InputError

#: Reference kinds.
KINDS: tuple[str, ...] = ("curve", "mean", "corridor")
#: File layouts.
FORMATS: tuple[str, ...] = ("columns", "multiheader")


@dataclass(frozen=True)
class ReferenceCurve:
    """A reference reduced to one curve on a time base.

    Attributes:
        time_s: Sample times [s], shape (N,).
        values: The curve (the specimen's, the mean or the corridor's mid-line), shape (N,).
        lower: Lower bound of the band (corridor; for a mean the smallest specimen), or None.
        upper: Upper bound, or None.
        curves: The specimens' own curves on the time base (for the figures), each (N,).
    """

    time_s: NDArray[np.float64]
    values: NDArray[np.float64]
    lower: NDArray[np.float64] | None = None
    upper: NDArray[np.float64] | None = None
    curves: tuple[NDArray[np.float64], ...] = ()


@dataclass(frozen=True)
class RawCurve:
    """One digitised curve: times [ms] and values (file units), in file order."""

    time_ms: NDArray[np.float64]
    values: NDArray[np.float64]


def read_columns(path: Path, time_column: str, column: str) -> RawCurve:
    """Read a time column and a value column of a one-header-row CSV file."""
    import pandas as pd

    try:
        frame = pd.read_csv(path, encoding="utf-8-sig", sep=None, engine="python")  # , or ;
    except Exception as exc:  # pandas raises many parser errors
        raise InputError(path, None, "unreadable CSV", f"a CSV file with a header row ({exc})"
                         ) from None
    for c in (time_column, column):
        if c not in frame.columns:
            raise InputError(path, c, "missing column", "one of " + ", ".join(frame.columns))
    t, y = frame[time_column].to_numpy(float), frame[column].to_numpy(float)
    ok = np.isfinite(t) & np.isfinite(y)  # paired columns of different lengths end in blanks
    return RawCurve(t[ok], y[ok])


def read_multiheader(path: Path, quantity: str, specimen: str, *, rows: int,
                     specimen_row: int = 1, x_tag: str = "X", quantity_row: int = 0
                     ) -> RawCurve:
    """Read one curve (X, Y column pair) of a SAFER-catalogue ``;`` file.

    Args:
        path: The file.
        quantity: Name in the first header row (``ax``, ``corr``...).
        specimen: Name in header row ``specimen_row`` (``1``, ``C23``...).
        rows: Number of header rows (the last one says X or Y).
        specimen_row: Index of the header row naming the specimen.
        quantity_row: Index of the header row naming the quantity.
        x_tag: Last header row's name of the abscissa column (``X``; ``M`` for moments).
    """
    try:
        lines = path.read_text(encoding="utf-8-sig").splitlines()
    except OSError as exc:
        raise InputError(path, None, f"unreadable ({exc})", "a readable text file") from None
    head = [line.split(";") for line in lines[:rows]]
    body = [line.split(";") for line in lines[rows:] if line.strip()]
    pairs = [(q.strip(), k.strip()) for q, k in zip(head[quantity_row], head[specimen_row],
                                                     strict=False)]
    for j in range(0, len(pairs) - 1, 2):
        if pairs[j] == (quantity, specimen) and head[-1][j].strip() == x_tag:
            t = [float(r[j]) for r in body if j + 1 < len(r) and r[j].strip()
                 and r[j + 1].strip()]
            y = [float(r[j + 1]) for r in body if j + 1 < len(r) and r[j].strip()
                 and r[j + 1].strip()]
            return RawCurve(np.array(t), np.array(y))
    known = sorted({f"{q}/{s}" for q, s in pairs})
    raise InputError(path, f"{quantity}/{specimen}", "no such curve", "one of " + ", ".join(known))


def _interp(curve: RawCurve, t_ms: NDArray[np.float64], source: str) -> NDArray[np.float64]:
    order = np.argsort(curve.time_ms, kind="stable")
    t, y = curve.time_ms[order], curve.values[order]
    if t.size < 2:
        raise InputError(source, None, f"{t.size} samples", "a curve of at least 2 samples")
    return np.interp(t_ms, t, y, left=np.nan, right=np.nan)


def corridor_bounds(outline: RawCurve, t_ms: NDArray[np.float64], source: str
                    ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """The (lower, upper) bounds of a closed corridor outline on the times ``t_ms``."""
    k = int(np.argmax(outline.time_ms))
    j = k  # the way back starts at the last of the points at the latest time
    while j + 1 < outline.time_ms.size and outline.time_ms[j + 1] == outline.time_ms[k]:
        j += 1
    first = RawCurve(outline.time_ms[: k + 1], outline.values[: k + 1])
    second = RawCurve(outline.time_ms[j:], outline.values[j:])
    a, b = _interp(first, t_ms, source), _interp(second, t_ms, source)
    return np.fmin(a, b), np.fmax(a, b)


def reduce(kind: str, curves: list[RawCurve], t_ms: NDArray[np.float64], source: str
           ) -> ReferenceCurve:
    """Reduce raw curves to one :class:`ReferenceCurve` on ``t_ms`` [ms].

    Times where the reference is undefined (outside the digitised range) are dropped.

    Raises:
        InputError: An unknown kind, a wrong number of curves, or no common time.
    """
    if kind not in KINDS:
        raise InputError(source, "validation.reference_kind", kind, "one of " + ", ".join(KINDS))
    lower = upper = None
    if kind == "corridor":
        if len(curves) != 1:
            raise InputError(source, "specimens", len(curves), "one corridor outline")
        lower, upper = corridor_bounds(curves[0], t_ms, source)
        values = 0.5 * (lower + upper)
        own: list[NDArray[np.float64]] = []
    else:
        if kind == "curve" and len(curves) != 1:
            raise InputError(source, "specimens", len(curves), "one specimen for a curve")
        own = [_interp(c, t_ms, source) for c in curves]
        stack = np.vstack(own)
        values = stack.mean(axis=0)
        if kind == "mean":
            lower, upper = stack.min(axis=0), stack.max(axis=0)
    ok = np.isfinite(values)
    if ok.sum() < 3:
        raise InputError(source, "validation.window_ms", f"[{t_ms[0]}, {t_ms[-1]}] ms",
                         "a window inside the reference's digitised time range")
    # keep the longest run of defined samples (a uniform base for the rating)
    idx = np.flatnonzero(ok)
    runs = np.split(idx, np.flatnonzero(np.diff(idx) > 1) + 1)
    keep = max(runs, key=len)

    def cut(a: NDArray[np.float64] | None) -> NDArray[np.float64] | None:
        return None if a is None else a[keep]

    return ReferenceCurve(t_ms[keep] * 1e-3, values[keep], cut(lower), cut(upper),
                          tuple(c[keep] for c in own))
