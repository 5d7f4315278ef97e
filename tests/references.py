"""Slow, obviously correct references and small inputs shared by several test modules.

Imported by the tests as ``references`` (pytest puts ``tests/`` on ``sys.path``).
"""

from __future__ import annotations

import os
from collections.abc import Callable, Sequence
from typing import Any

import pytest

from pinneck.exceptions import InputError
from pinneck.physics import core

#: CI sets PINNECK_REQUIRE_CORE=1: then a missing compiled core fails the core's tests
#: instead of skipping them.
REQUIRED = os.environ.get("PINNECK_REQUIRE_CORE") == "1"
#: Marks a test that needs the compiled core (skipped without it, unless REQUIRED).
needs_core = pytest.mark.skipif(not core.available() and not REQUIRED,
                                reason=f"compiled core not built: {core.why_unavailable()}")


def dtw_path_cell_by_cell(x: Sequence[float], y: Sequence[float],
                    band: int) -> tuple[list[int], list[int]]:
    """Dynamic time warping path of ISO/TS 18571, cell by cell (x: candidate, y: reference).

    D(i, j) = (x_i - y_j)² + min(D(i-1, j), D(i, j-1), D(i-1, j-1)) on |i - j| < band; the path
    goes back from (n-1, n-1) taking the first of equal predecessors in that order (up, left,
    diagonal), as the standard's annex does.

    Returns:
        The path's candidate and reference indices, from (0, 0) to (n-1, n-1).
    """
    n = len(x)
    inf = float("inf")
    cost = [[inf] * n for _ in range(n)]

    def before(i: int, j: int) -> list[float]:
        return [cost[i - 1][j] if i else inf, cost[i][j - 1] if j else inf,
                cost[i - 1][j - 1] if i and j else inf]

    for i in range(n):
        for j in range(n):
            if abs(i - j) >= band:
                continue
            local = (float(x[i]) - float(y[j])) ** 2
            cost[i][j] = local if i == 0 and j == 0 else local + min(before(i, j))
    i = j = n - 1
    path_i, path_j = [i], [j]
    while i or j:
        prior = before(i, j)
        step = prior.index(min(prior))
        i, j = (i - 1, j) if step == 0 else (i, j - 1) if step == 1 else (i - 1, j - 1)
        path_i.append(i)
        path_j.append(j)
    return path_i[::-1], path_j[::-1]


def tiny_scenario(method: str, t_end: float, **integration: Any) -> dict[str, Any]:
    """A cheap scenario as a dict: plane lock, a -10 g, 50 ms half-sine at T1, loose tolerances.

    Args:
        method: The integration method ("BDF", "CORE", ...).
        t_end: The simulated time [s].
        **integration: More ``[integration]`` keys (e.g. ``dt_high_rate`` [s]).
    """
    return {
        "name": "tiny",
        "model": {"urdf": "head_neck", "lock": "plane"},
        "excitation": {"driven_point": "t1",
                       "x": {"kind": "half_sine", "peak_g": -10.0, "duration": 0.05}},
        "integration": {"t_end": t_end, "rtol": 1e-3, "atol": 1e-5, "method": method,
                        "dt_out": 0.002, **integration},
    }


def assert_error_names(call: Callable[[], object], *, key: str, allowed: str, file: str) -> None:
    """Assert that ``call()`` raises an InputError naming the file, the key and what is allowed."""
    with pytest.raises(InputError) as err:
        call()
    assert err.value.key == key
    assert allowed in str(err.value)
    assert file in str(err.value)
