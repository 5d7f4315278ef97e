r"""Head Injury Criterion (HIC15, HIC36) by exact search over every pair of sample times.

.. math::

    HIC = \max_{t_1 < t_2,\; t_2 - t_1 \le \Delta}
          (t_2 - t_1)\left[\frac{1}{t_2 - t_1}\int_{t_1}^{t_2} a\,dt\right]^{2.5}

with ``a`` the resultant head (mass centre) acceleration in g and ``Δ`` = 15 ms (HIC15,
49 CFR 571.208 S6.2) or 36 ms (HIC36). The integral is the cumulative trapezoid of the samples,
and the maximum is taken over every pair of sample times ``t_i < t_j`` with
``t_j - t_i <= Δ``: no grid, no golden-section search, so the result is the exact maximum for
the piecewise-linear signal between samples at sample-time window ends
(:mod:`pinneck.analysis.injury.hic_search`: every window visited in the compiled core, the
few that can win evaluated in NumPy; the pairwise NumPy search is its twin).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from pinneck.analysis.injury.hic_search import window_search
from pinneck.analysis.signals import check_signal, check_time, cumulative_trapezoid, resultant
from pinneck.exceptions import InputError
from pinneck.occupant.seed_tables import STANDARD_GRAVITY

#: Largest head acceleration [g] accepted without an explicit ``units="g"``. A human head in a
#: crash stays far below it; a larger value is most likely a signal in m/s².
MAX_PLAUSIBLE_HEAD_G = 1000.0
#: Units accepted for the acceleration argument of :func:`hic`.
ACCELERATION_UNITS: tuple[str, ...] = ("g", "m/s^2")


@dataclass(frozen=True)
class HICResult:
    """Result of :func:`hic`.

    Attributes:
        value: HIC [-] (the unit convention is acceleration in g and time in s).
        t1: Start of the maximising window [s].
        t2: End of the maximising window [s].
        max_window_s: Longest window allowed [s].
        mean_acceleration_g: Mean resultant acceleration over the window [g].
    """

    value: float
    t1: float
    t2: float
    max_window_s: float
    mean_acceleration_g: float

    @property
    def window_s(self) -> float:
        """Length of the maximising window [s]."""
        return self.t2 - self.t1


def hic(
    time_s: ArrayLike,
    acceleration_g: ArrayLike,
    max_window_s: float = 0.015,
    *,
    units: str | None = None,
) -> HICResult:
    """Compute the Head Injury Criterion by exact search over sample-time windows.

    Args:
        time_s: Evenly spaced sample times [s].
        acceleration_g: Resultant head acceleration [g], shape ``(n,)`` and non-negative, or
            its components, shape ``(n, 3)``, of which the resultant is taken.
        max_window_s: Longest window ``t2 - t1`` [s]: 0.015 for HIC15, 0.036 for HIC36.
        units: ``"g"`` or ``"m/s^2"``. ``None`` means g, and then a peak above
            1000 g is refused as a probable signal in m/s²; pass ``units="g"`` to accept it.

    Returns:
        The HIC value and its window. A signal that is zero everywhere gives HIC 0 with the
        window at the first two samples.

    Raises:
        InputError: On a bad time vector, a wrong shape, non-finite or negative resultant
            values, a bad window or units, or an implausible peak when ``units`` is ``None``.
    """
    t = check_time(time_s)
    if units is not None and units not in ACCELERATION_UNITS:
        raise InputError("units", None, units, f"one of {', '.join(ACCELERATION_UNITS)} or None")
    if not (isinstance(max_window_s, int | float) and np.isfinite(max_window_s)):
        raise InputError("max_window_s", None, max_window_s, "a positive window length [s]")
    step = float(np.median(np.diff(t)))
    if max_window_s < step * (1.0 - 1e-6):
        raise InputError(
            "max_window_s", None, max_window_s,
            f"a window of at least one sample period ({step!r} s)",
        )
    a = _resultant_g(acceleration_g, t.size, units)
    velocity = cumulative_trapezoid(a, t)  # [g·s]
    limit = float(max_window_s) + 1e-6 * step  # tolerate rounding of the sample times
    best, best_i, best_j = window_search(t, velocity, limit)
    t1, t2 = float(t[best_i]), float(t[best_j])
    mean = float((velocity[best_j] - velocity[best_i]) / (t2 - t1))
    return HICResult(value=best, t1=t1, t2=t2, max_window_s=float(max_window_s),
                     mean_acceleration_g=mean)


def hic15(time_s: ArrayLike, acceleration_g: ArrayLike, *, units: str | None = None) -> HICResult:
    """HIC with a 15 ms window limit (49 CFR 571.208 S6.2): see :func:`hic`."""
    return hic(time_s, acceleration_g, 0.015, units=units)


def hic36(time_s: ArrayLike, acceleration_g: ArrayLike, *, units: str | None = None) -> HICResult:
    """HIC with a 36 ms window limit: see :func:`hic`."""
    return hic(time_s, acceleration_g, 0.036, units=units)


def _resultant_g(values: ArrayLike, n: int, units: str | None) -> NDArray[np.float64]:
    """Return the checked resultant acceleration in g."""
    if np.ndim(values) == 2:
        a = resultant(check_signal(values, n, name="acceleration_g", columns=3),
                      name="acceleration_g")
    else:
        a = check_signal(values, n, name="acceleration_g")
        negative = np.flatnonzero(a < 0.0)
        if negative.size:
            raise InputError(
                "acceleration_g", f"sample {negative[0]}", float(a[negative[0]]),
                "a non-negative resultant [g]; pass the (n, 3) components for signed axes",
            )
    if units == "m/s^2":
        return a / STANDARD_GRAVITY
    peak = float(a.max())
    if units is None and peak > MAX_PLAUSIBLE_HEAD_G:
        raise InputError(
            "acceleration_g", "peak", peak,
            f"at most {MAX_PLAUSIBLE_HEAD_G:g} g for a head: this looks like m/s²; pass "
            "units='m/s^2' to convert, or units='g' if the values really are in g",
        )
    return a
