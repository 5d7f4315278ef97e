"""Acceleration profiles of the torso's driven point, one per world axis [m/s²].

Each profile carries its own first and second integrals (velocity [m/s], position [m]), so
the translation is integrated exactly. Tables use a shape-preserving cubic (PCHIP), zero
outside the table; see :mod:`pinneck.physics.excitation`.
"""

from __future__ import annotations

import math
from abc import ABC, abstractmethod
from bisect import bisect_right
from dataclasses import dataclass

import numpy as np

from pinneck.analysis.signals import cfc_filter, first_backward_step
from pinneck.checks.limits import MAX_TORSO_ACC_M_S2
from pinneck.checks.physical import (
    check_delta_v,
    check_peak,
    check_start,
    check_table_magnitude,
    table_arrays,
)
from pinneck.exceptions import InputError
from pinneck.physics.excitation.ppoly import PPoly, pchip


class FastPoly:
    """Scalar evaluation of a ``PPoly`` in plain Python (about 20x faster per call).

    scipy's vectorised evaluation costs some 10 µs per call, which dominates a right-hand
    side evaluated one time at a time; this keeps the same piecewise polynomial.
    """

    def __init__(self, poly: PPoly) -> None:
        self._x = [float(v) for v in poly.x]
        self._c = [tuple(float(v) for v in col) for col in np.asarray(poly.c).T]
        self._last = len(self._c) - 1
        self._hint = 0

    def __call__(self, t: float) -> float:
        """Value at t [s]; the end pieces extrapolate, as ``PPoly`` does."""
        i = min(max(bisect_right(self._x, t) - 1, 0), self._last)
        dt = t - self._x[i]
        acc = 0.0
        for coef in self._c[i]:
            acc = acc * dt + coef
        return acc

    def piece(self, t: float) -> tuple[int, float]:
        """Index of the piece that holds t [s] and the offset t - x_i [s] into it."""
        x = self._x
        i = self._hint  # integrators move forward in small steps: try the last piece first
        if i < self._last and x[i] <= t < x[i + 1]:
            return i, t - x[i]
        i = min(max(bisect_right(x, t) - 1, 0), self._last)
        self._hint = i
        return i, t - x[i]

    def at_piece(self, i: int, dt: float) -> float:
        """Value in piece ``i`` at offset ``dt`` [s].

        ``(i, dt)`` may come from :meth:`piece` of a twin with the same breakpoints (a
        derivative or an antiderivative of the same polynomial).
        """
        acc = 0.0
        for coef in self._c[i]:
            acc = acc * dt + coef
        return acc


class Profile(ABC):
    """A scalar acceleration a(t) with its exact integrals v(t) = ∫a and x(t) = ∫∫a."""

    @abstractmethod
    def acc(self, t: float) -> float:
        """Acceleration at time t [m/s²]."""

    @abstractmethod
    def vel(self, t: float) -> float:
        """Velocity change since t = 0 [m/s]."""

    @abstractmethod
    def pos(self, t: float) -> float:
        """Displacement since t = 0 [m]."""

    def avp(self, t: float) -> tuple[float, float, float]:
        """(acceleration [m/s²], velocity [m/s], displacement [m]) at t [s] in one call.

        Subclasses override it when the three share work (the hot path calls this).
        """
        return self.acc(t), self.vel(t), self.pos(t)

    def describe(self) -> dict:
        """JSON-able description for the results' meta.json."""
        return {"kind": type(self).__name__}


class ZeroProfile(Profile):
    """No motion along this axis."""

    def acc(self, t: float) -> float:  # noqa: D102
        return 0.0

    def vel(self, t: float) -> float:  # noqa: D102
        return 0.0

    def pos(self, t: float) -> float:  # noqa: D102
        return 0.0

    def avp(self, t: float) -> tuple[float, float, float]:  # noqa: D102
        return 0.0, 0.0, 0.0


@dataclass(frozen=True)
class HalfSine(Profile):
    """a(t) = peak·sin(π (t - start)/duration) on [start, start + duration], zero elsewhere.

    Attributes:
        peak: Peak acceleration [m/s²] (negative for a frontal-crash deceleration).
        duration: Pulse duration [s].
        start: Pulse onset [s].
    """

    peak: float
    duration: float
    start: float = 0.0

    def __post_init__(self) -> None:
        _positive("pulse", "duration", self.duration)
        _finite("pulse", "peak", self.peak)
        _finite("pulse", "start", self.start)
        check_peak("pulse", "peak", self.peak)
        check_start("pulse", "start", self.start)

    def _tau(self, t: float) -> float:
        return min(max(t - self.start, 0.0), self.duration)

    def acc(self, t: float) -> float:  # noqa: D102
        tau = t - self.start
        if tau <= 0.0 or tau >= self.duration:
            return 0.0
        return self.peak * math.sin(math.pi * tau / self.duration)

    def vel(self, t: float) -> float:  # noqa: D102
        w = math.pi / self.duration
        return self.peak / w * (1.0 - math.cos(w * self._tau(t)))

    def pos(self, t: float) -> float:  # noqa: D102
        w = math.pi / self.duration
        tau = self._tau(t)
        x = self.peak / w * (tau - math.sin(w * tau) / w)
        return x + self.vel(t) * max(t - self.start - self.duration, 0.0)

    def avp(self, t: float) -> tuple[float, float, float]:  # noqa: D102
        tau = t - self.start
        if tau <= 0.0:
            return 0.0, 0.0, 0.0
        w = math.pi / self.duration
        amp = self.peak / w
        if tau >= self.duration:
            v = 2.0 * amp
            return 0.0, v, amp * self.duration + v * (tau - self.duration)
        s, c = math.sin(w * tau), math.cos(w * tau)
        return self.peak * s, amp * (1.0 - c), amp * (tau - s / w)

    def describe(self) -> dict:  # noqa: D102
        return {"kind": "half_sine", "peak_m_s2": self.peak, "duration_s": self.duration,
                "start_s": self.start}


class SplineProfile(Profile):
    """Acceleration given by a piecewise polynomial, zero outside its breakpoints."""

    def __init__(self, poly: PPoly, description: dict) -> None:
        self._a = FastPoly(poly)
        self._v = FastPoly(poly.antiderivative(1))
        self._x = FastPoly(poly.antiderivative(2))
        self._t0 = float(poly.x[0])
        self._t1 = float(poly.x[-1])
        self._v1 = self._v(self._t1)
        self._x1 = self._x(self._t1)
        self._description = description

    def acc(self, t: float) -> float:  # noqa: D102
        if t <= self._t0 or t >= self._t1:
            return 0.0
        return self._a(t)

    def vel(self, t: float) -> float:  # noqa: D102
        if t <= self._t0:
            return 0.0
        if t >= self._t1:
            return self._v1
        return self._v(t)

    def pos(self, t: float) -> float:  # noqa: D102
        if t <= self._t0:
            return 0.0
        if t >= self._t1:
            return self._x1 + self._v1 * (t - self._t1)
        return self._x(t)

    def avp(self, t: float) -> tuple[float, float, float]:  # noqa: D102
        if t <= self._t0:
            return 0.0, 0.0, 0.0
        if t >= self._t1:
            return 0.0, self._v1, self._x1 + self._v1 * (t - self._t1)
        i, dt = self._a.piece(t)  # the antiderivatives share the breakpoints
        return self._a.at_piece(i, dt), self._v.at_piece(i, dt), self._x.at_piece(i, dt)

    def describe(self) -> dict:  # noqa: D102
        return dict(self._description)


def _finite(source: str, key: str, value: float) -> None:
    if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
        raise InputError(source, key, value, "a finite number")


def _positive(source: str, key: str, value: float) -> None:
    _finite(source, key, value)
    if value <= 0:
        raise InputError(source, key, value, "a positive number")


def check_table(time_s: np.ndarray, values: np.ndarray, *, source: str,
                key: str) -> tuple[np.ndarray, np.ndarray]:
    """Validate a time table: 1-D, same length >= 4, finite, strictly increasing, t >= 0.

    Positions in the messages are 0-based indices of the arrays (a file's tables are checked
    with their 1-based lines first, by :mod:`pinneck.checks.tables`).
    """
    t, y = table_arrays(time_s, values, source=source, key=key)
    if t.ndim != 1 or y.ndim != 1 or t.shape != y.shape:
        raise InputError(source, key, f"time shape {t.shape}, values shape {y.shape}",
                         "two 1-D arrays of the same length")
    if t.size < 4:
        raise InputError(source, key, f"{t.size} samples", "at least 4 samples")
    if not (np.all(np.isfinite(t)) and np.all(np.isfinite(y))):
        bad = int(np.flatnonzero(~(np.isfinite(t) & np.isfinite(y)))[0])
        raise InputError(source, key, f"non-finite value at index {bad}", "finite numbers")
    back = first_backward_step(t)
    if back is not None:
        raise InputError(source, key, f"time {t[back]} at index {back} after {t[back - 1]}",
                         "strictly increasing times")
    if t[0] < 0:
        raise InputError(source, key, f"first time {t[0]}", "times >= 0 s")
    return t, y


def acceleration_table(time_s: np.ndarray, acc_m_s2: np.ndarray, *, source: str = "table",
                       key: str = "acceleration", cfc: float | None = None) -> SplineProfile:
    """Profile from a sampled acceleration [m/s²] (PCHIP, zero outside the table).

    Args:
        time_s: Sample times [s], increasing (evenly spaced when ``cfc`` is given).
        acc_m_s2: Accelerations [m/s²].
        source: File or argument the table came from (for error messages).
        key: Its key (for error messages).
        cfc: Low-pass filter the samples first with the phaseless SAE J211/1 filter of this
            class [Hz] (:func:`pinneck.analysis.signals.cfc_filter`: the sample rate at least
            10 x CFC); ``None``: as sampled.
    """
    t, a = check_table(time_s, acc_m_s2, source=source, key=key)
    if cfc is not None:
        if isinstance(cfc, bool) or not isinstance(cfc, int | float) or not (
                math.isfinite(cfc) and cfc > 0):
            raise InputError(source, f"{key}.cfc", cfc, "a positive filter class [Hz]")
        try:
            a = cfc_filter(t, a, float(cfc))
        except InputError as exc:
            raise InputError(source, f"{key}.cfc", cfc, exc.allowed) from None
    check_table_magnitude(source, key, a, MAX_TORSO_ACC_M_S2, "m/s²", "200 g at the torso")
    poly = pchip(t, a)  # a PPoly: exact antiderivatives
    description = {"kind": "table", "samples": int(t.size), "t_first_s": t[0],
                   "t_last_s": t[-1], "interpolation": "pchip",
                   "peak_abs_m_s2": float(np.abs(a).max())}
    if cfc is not None:
        description["cfc_hz"] = float(cfc)
    return SplineProfile(poly, description)


def trapezoid(peak: float, *, rise: float, plateau: float, fall: float,
              start: float = 0.0) -> SplineProfile:
    """Trapezoidal pulse: linear rise [s] to ``peak`` [m/s²], plateau [s], linear fall [s]."""
    for key, value in (("rise", rise), ("fall", fall)):
        _positive("pulse", key, value)
    _finite("pulse", "plateau", plateau)
    if plateau < 0:
        raise InputError("pulse", "plateau", plateau, "a number >= 0 s")
    _finite("pulse", "peak", peak)
    check_peak("pulse", "peak", peak)
    _finite("pulse", "start", start)
    check_start("pulse", "start", start)
    knots = [start, start + rise]
    vals = [0.0, peak]
    if plateau > 0:
        knots.append(start + rise + plateau)
        vals.append(peak)
    knots.append(knots[-1] + fall)
    vals.append(0.0)
    k = np.array(knots)
    v = np.array(vals)
    slopes = np.diff(v) / np.diff(k)
    coeffs = np.vstack([slopes, v[:-1]])
    poly = PPoly(coeffs, k)
    return SplineProfile(poly, {"kind": "trapezoid", "peak_m_s2": peak, "rise_s": rise,
                                "plateau_s": plateau, "fall_s": fall, "start_s": start})


def delta_v_pulse(delta_v: float, *, duration: float, start: float = 0.0) -> HalfSine:
    """Half-sine acceleration whose integral is ``delta_v`` [m/s] over ``duration`` [s].

    The peak is π·ΔV/(2T), since ∫ sin(πt/T) dt over [0, T] is 2T/π.
    """
    _finite("pulse", "delta_v", delta_v)
    _positive("pulse", "duration", duration)
    check_delta_v("pulse", delta_v, duration)
    return HalfSine(peak=math.pi * delta_v / (2.0 * duration), duration=duration, start=start)
