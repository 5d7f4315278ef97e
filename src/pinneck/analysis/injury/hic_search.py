r"""HIC's window search: the maximum of :math:`(t_j - t_i)\,(\Delta v / \Delta t)^{2.5}`.

Both searches take the sample times ``t`` [s], the cumulative integral ``v`` of the resultant
acceleration [g·s] and the longest window ``limit`` [s], and return ``(value, i, j)``: the
largest value over every pair of samples ``i < j`` with ``t[j] - t[i] <= limit`` and the
window that gives it, with one tie rule (windows within :data:`TIE_RTOL` of the best are
ties: the earliest one of a lag wins, and across lags the shorter one).

:func:`window_search_pairwise` is the obviously correct one: one lag ``j - i`` after the
other, every window of the lag evaluated, O(N·W). :func:`window_search` gives the same
result: the compiled core (``hic_candidates``, GIL released) visits every window but keeps
only those of each lag that can be the lag's best or tie with it (within a lag the window
length varies by the rounding of the sample times only, so the value grows with ``Δv``),
and the values of those few are computed here with the pairwise search's own NumPy
operations, so the same floats decide. Without the core it is the pairwise search.
``tests/test_injury_hic.py`` holds the two together.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

#: HIC values of two windows closer than this (relative) are a tie [-].
TIE_RTOL = 1e-12
#: Relative margin of the core's candidate threshold (the rounding of its powers) [-].
MARGIN = 1e-9

Search = tuple[float, int, int]


def window_search_pairwise(t: NDArray[np.float64], v: NDArray[np.float64],
                           limit: float) -> Search:
    """The best window by evaluating every window of every lag (the reference)."""
    best, best_i, best_j = 0.0, 0, 1
    for lag in range(1, t.size):
        dt = t[lag:] - t[:-lag]
        inside = dt <= limit
        if not inside.any():
            break
        dv = np.maximum(v[lag:] - v[:-lag], 0.0)
        value = np.where(inside, dt * (dv / dt) ** 2.5, -1.0)
        top = float(value.max())
        i = int(np.flatnonzero(value >= top - TIE_RTOL * abs(top))[0])
        if value[i] > best * (1.0 + TIE_RTOL):
            best, best_i, best_j = float(value[i]), i, i + lag
    return best, best_i, best_j


def compiled_finder() -> Any:
    """The compiled core's ``hic_candidates``, or None (not built, or a build before it)."""
    from pinneck.physics.core import extension_attribute

    return extension_attribute("hic_candidates")


def window_search(t: NDArray[np.float64], v: NDArray[np.float64], limit: float) -> Search:
    """The best window, as :func:`window_search_pairwise`, from the core's candidates."""
    find = compiled_finder()
    if find is None or t.size < 2:
        return window_search_pairwise(t, v, limit)
    t = np.ascontiguousarray(t, dtype=np.float64)
    v = np.ascontiguousarray(v, dtype=np.float64)
    lag_c, start_c, flat_lag, flat_start, lags = find(t, v, float(limit), TIE_RTOL, MARGIN)
    tops: dict[int, tuple[float, int]] = dict(zip(flat_lag, ((0.0, i) for i in flat_start),
                                                  strict=True))
    if lag_c:
        lag = np.array(lag_c, dtype=np.intp)
        start = np.array(start_c, dtype=np.intp)
        dt = t[start + lag] - t[start]
        dv = np.maximum(v[start + lag] - v[start], 0.0)
        value = dt * (dv / dt) ** 2.5  # the pairwise search's operations, element by element
        first = np.flatnonzero(np.diff(lag, prepend=-1))  # each lag's first candidate
        top = np.maximum.reduceat(value, first)
        group = np.repeat(np.arange(first.size), np.diff(np.append(first, value.size)))
        tied = value >= (top - TIE_RTOL * np.abs(top))[group]
        pick = np.minimum.reduceat(np.where(tied, np.arange(value.size), value.size), first)
        tops.update(zip(lag[first].tolist(), zip(value[pick].tolist(), start[pick].tolist(),
                                                 strict=True), strict=True))
    best, best_i, best_j = 0.0, 0, 1
    for lag_k in range(1, int(lags) + 1):  # the pairwise search's rule across lags
        value_k, i = tops[lag_k]
        if value_k > best * (1.0 + TIE_RTOL):
            best, best_i, best_j = value_k, i, i + lag_k
    return best, best_i, best_j
