"""Banded dynamic time warping (DTW) path, the kernel of ISO/TS 18571's magnitude score.

The accumulated cost ``D(i, j) = (x_i - y_j)² + min(D(i-1, j), D(i, j-1), D(i-1, j-1))`` is
filled one anti-diagonal ``d = i + j`` at a time (each depends on the two before it) over the
band ``|i - j| < r``. Every anti-diagonal is kept, one row each, its cells from its first
``i`` on, so a diagonal costs five NumPy calls on views (two minima, the local cost's
difference and square, one sum: no copies, no index arrays; about half the time of the
earlier rolling-row loop that also recorded each step). The path is then followed back from
``(n-1, n-1)`` to ``(0, 0)`` on the kept costs, stepping to the first of equal costs among
(i-1, j), (i, j-1), (i-1, j-1). Cells outside the band or the square hold +inf. The same
operations on the same numbers as a cell-by-cell loop: the same costs and path to the bit.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

#: Columns kept free before each anti-diagonal's first cell (reads of i - 1 land there).
_PAD = 1


def banded_dtw_path(x: NDArray[np.float64], y: NDArray[np.float64], band: int
                    ) -> tuple[NDArray[np.intp], NDArray[np.intp]]:
    """The DTW path between ``x`` (index i) and ``y`` (index j), of equal length n >= 1.

    Args:
        x: First curve, shape (n,).
        y: Second curve, shape (n,).
        band: Half-width r of the band, 1 <= r <= n: cells with ``|i - j| < r``.

    Returns:
        The path's indices into ``x`` and into ``y``, from (0, 0) to (n-1, n-1).
    """
    n = x.size
    r = band
    d = np.arange(2 * n - 1)
    lo = np.maximum.reduce([np.zeros_like(d), d - n + 1, (d - r) // 2 + 1])
    hi = np.minimum.reduce([np.full_like(d, n - 1), d, (d + r + 1) // 2 - 1]) + 1
    count = hi - lo
    width = int(count.max()) + 2 * _PAD + 1
    acc = np.full((2 * n - 1, width), np.inf)
    acc[0, _PAD] = (x[0] - y[0]) ** 2
    y_rev = y[::-1].copy()  # y[k - i] for i = a .. b - 1 is y_rev[n - 1 - k + a : ...]
    local = np.empty(width)
    lo_l, hi_l = lo.tolist(), hi.tolist()
    minimum, add, subtract, multiply = np.minimum, np.add, np.subtract, np.multiply
    for k in range(1, 2 * n - 1):
        a, b = lo_l[k], hi_l[k]
        p1 = lo_l[k - 1]
        out = acc[k, _PAD:_PAD + b - a]
        prev1 = acc[k - 1]
        minimum(prev1[a - 1 - p1 + _PAD:b - 1 - p1 + _PAD],  # D(i-1, j)
                prev1[a - p1 + _PAD:b - p1 + _PAD], out=out)  # D(i, j-1)
        if k > 1:
            p2 = lo_l[k - 2]
            minimum(out, acc[k - 2, a - 1 - p2 + _PAD:b - 1 - p2 + _PAD], out=out)  # D(i-1, j-1)
        cost = local[:b - a]
        subtract(x[a:b], y_rev[n - 1 - k + a:n - 1 - k + b], out=cost)
        multiply(cost, cost, out=cost)  # (x_i - y_j)², as ** 2 computes it
        add(cost, out, out=out)
    return _backtrack(acc, lo_l, n)


def _backtrack(acc: NDArray[np.float64], lo: list[int], n: int
               ) -> tuple[NDArray[np.intp], NDArray[np.intp]]:
    """Follow the cheapest steps back from (n-1, n-1) to (0, 0)."""
    width = acc.shape[1]
    flat = np.ascontiguousarray(acc).reshape(-1).data  # indexing gives Python floats, fast

    def cost(i: int, j: int) -> float:
        if i < 0 or j < 0:
            return float("inf")
        k = i + j
        c = i - lo[k] + _PAD
        return flat[k * width + c] if 0 <= c < width else float("inf")

    path_i = np.empty(2 * n - 1, dtype=np.intp)
    path_j = np.empty(2 * n - 1, dtype=np.intp)
    i = j = n - 1
    steps = 0
    while True:
        path_i[steps] = i
        path_j[steps] = j
        steps += 1
        if i == 0 and j == 0:
            break
        vertical, horizontal, diagonal = cost(i - 1, j), cost(i, j - 1), cost(i - 1, j - 1)
        best = min(min(vertical, horizontal), diagonal)
        if not vertical > best:
            i -= 1
        elif not horizontal > best:
            j -= 1
        else:
            i -= 1
            j -= 1
    return path_i[steps - 1::-1], path_j[steps - 1::-1]
