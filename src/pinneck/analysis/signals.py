"""Crash-signal processing: SAE J211/1 channel frequency class filters and input checks.

The CFC filter is the one of SAE J211/1 (MAR95) Appendix C: a 2-pole Butterworth low-pass
difference equation with the standard's coefficients,

.. code-block:: text

    wd = 2*pi*CFC*2.0775          wa = sin(wd*T/2) / cos(wd*T/2)
    a0 = wa**2 / (1 + sqrt(2)*wa + wa**2)     a1 = 2*a0     a2 = a0
    b1 = -2*(wa**2 - 1) / (1 + sqrt(2)*wa + wa**2)
    b2 = (-1 + sqrt(2)*wa - wa**2) / (1 + sqrt(2)*wa + wa**2)
    Y[t] = a0*X[t] + a1*X[t-1] + a2*X[t-2] + b1*Y[t-1] + b2*Y[t-2]

run once forward and once backward over the data, which makes the whole filter phaseless
(4-pole, zero phase shift). Its exact amplitude gain is
``1 / (1 + (tan(pi*f*T) / tan(pi*2.0775*CFC*T))**4)``, -3 dB at 5/3 CFC.

**Padding.** J211 asks for pre- and post-event data so that the filter's start-up transient
falls outside the record. pinneck pads each end with a *point reflection* of the data about
the end sample (``2*x[0] - x[k]``), which keeps the end value and slope, so a constant or a
straight line passes unchanged. The length of each pad is ``max(10 ms, 10 time constants of
the analog poles)`` (10 x sqrt(2)/wd: 18 ms for CFC 60, 10 ms for the others), shortened to the
record length minus one sample for shorter records (a :class:`SignalWarning` says so). Each
pass starts in the steady state of its first padded value, and the pads are cut off after the
backward pass.

**Sample rate.** J211/1 asks for a sample rate of at least ten times F_H (= the CFC) when only
simple reconstruction is used; :func:`cfc_filter` refuses a lower rate unless
``strict_rate=False`` (then only the hard limit of the design, 2.0775 CFC below the Nyquist
frequency, is enforced).
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from numpy.typing import ArrayLike, NDArray

from pinneck.analysis.iir import lfilter, lfilter_zi
from pinneck.exceptions import InputError

#: Channel frequency classes defined by SAE J211/1 [Hz].
CFC_CLASSES: tuple[int, ...] = (60, 180, 600, 1000)
#: Ratio of the filter design frequency to the CFC in SAE J211/1 Appendix C.
J211_DESIGN_RATIO = 2.0775
#: SAE J211/1: the sample rate should be at least ten times F_H (= the CFC).
J211_MIN_RATE_FACTOR = 10.0
#: Shortest pad at each end of a filtered record [s].
MIN_PADDING_S = 0.010
#: Relative spread of the time steps tolerated by :func:`check_time`.
UNIFORM_RTOL = 1e-3


class SignalWarning(UserWarning):
    """A signal could be processed, but not exactly as the standard asks."""


@dataclass(frozen=True)
class CFCCoefficients:
    """Coefficients of the SAE J211/1 Appendix C difference equation.

    Attributes:
        cfc: Channel frequency class [Hz].
        dt: Sample period [s].
        a0: Coefficient of X[t].
        a1: Coefficient of X[t-1].
        a2: Coefficient of X[t-2].
        b1: Coefficient of Y[t-1] (J211 writes the feedback terms with a plus sign).
        b2: Coefficient of Y[t-2].
    """

    cfc: float
    dt: float
    a0: float
    a1: float
    a2: float
    b1: float
    b2: float

    def ba(self) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """Return ``(b, a)`` in the convention of :func:`scipy.signal.lfilter`."""
        return np.array([self.a0, self.a1, self.a2]), np.array([1.0, -self.b1, -self.b2])


def first_backward_step(t: NDArray[np.float64]) -> int | None:
    """Index k of the first sample that does not come after the one before it, or None.

    Args:
        t: Sample times, shape (N,).

    Returns:
        The smallest k >= 1 with ``t[k] <= t[k - 1]``, or None if ``t`` strictly increases.
    """
    back = np.flatnonzero(np.diff(t) <= 0.0)
    return int(back[0]) + 1 if back.size else None


def first_uneven_step(t: NDArray[np.float64], rtol: float = UNIFORM_RTOL
                      ) -> tuple[int, float] | None:
    """The first step off the median sample period by more than ``rtol`` of it, or None.

    Args:
        t: Strictly increasing sample times, shape (N,), N >= 2.
        rtol: Relative tolerance on each step [-].

    Returns:
        ``(k, median_step)`` with k >= 1 the sample that ends the first uneven step
        ``t[k] - t[k - 1]``, or None if every step is within tolerance.
    """
    steps = np.diff(t)
    step = float(np.median(steps))
    off = np.flatnonzero(np.abs(steps - step) > rtol * step)
    return (int(off[0]) + 1, step) if off.size else None


def require_uniform_steps(t: NDArray[np.float64], *, source: str | Path,
                          sample: Callable[[int], str], unit: str = "s",
                          rtol: float = UNIFORM_RTOL) -> float:
    """Refuse times that do not increase strictly in uniform steps; return the median step.

    The one check of every time base read (arrays, NBDL files, ISO/TS 18571 inputs).

    Args:
        t: Sample times, shape (N,), N >= 2, finite.
        source: What the times come from: an argument name or a file (the error's first part).
        sample: Names sample ``k`` in messages (``"sample 3"``, ``"time_ms, line 12"``).
        unit: Unit of ``t`` in messages.
        rtol: Allowed relative deviation of each step from the median step (``inf``: any
            increasing steps).

    Raises:
        InputError: At the first sample that does not come after the one before it, or that
            ends a step off the median step by more than ``rtol`` of it (the sample named).
    """
    k = first_backward_step(t)
    if k is not None:
        raise InputError(source, sample(k), float(t[k]),
                         f"strictly increasing times ({sample(k - 1)}: {float(t[k - 1])!r} "
                         f"{unit})")
    uneven = first_uneven_step(t, rtol) if math.isfinite(rtol) else None
    if uneven is not None:
        k, step = uneven
        raise InputError(source, sample(k), float(t[k]),
                         f"uniform time steps of {step:.6g} {unit} (±{rtol:.1%}); the step "
                         f"from {sample(k - 1)} is {float(t[k] - t[k - 1]):.6g} {unit}: "
                         "resample the record first")
    return float(np.median(np.diff(t)))


def check_time(
    time_s: ArrayLike, *, name: str = "time_s", min_samples: int = 2, uniform: bool = True
) -> NDArray[np.float64]:
    """Check a time vector and return it as a float array.

    Args:
        time_s: Sample times [s].
        name: Argument name used in error messages.
        min_samples: Fewest samples allowed.
        uniform: Require a constant sample period (within 0.1 %).

    Returns:
        The times as a 1-D float64 array.

    Raises:
        InputError: If the vector is not 1-D, too short, not finite, not strictly increasing,
            or (with ``uniform``) not evenly spaced.
    """
    t = _as_float_array(time_s, name)
    if t.ndim != 1:
        raise InputError(name, None, f"array of shape {t.shape}", "a 1-D array of times [s]")
    if t.size < min_samples:
        raise InputError(name, None, f"{t.size} samples", f"at least {min_samples} samples")
    bad = np.flatnonzero(~np.isfinite(t))
    if bad.size:
        raise InputError(name, f"sample {bad[0]}", float(t[bad[0]]), "finite times [s]")
    require_uniform_steps(t, source=name, sample=lambda k: f"sample {k}",
                          rtol=UNIFORM_RTOL if uniform and t.size > 2 else math.inf)
    return t


def check_signal(
    values: ArrayLike, n: int, *, name: str, columns: int | None = None
) -> NDArray[np.float64]:
    """Check a sampled signal against its time vector and return it as a float array.

    Args:
        values: Samples, shape ``(n,)`` or ``(n, k)``.
        n: Number of samples of the time vector.
        name: Argument name used in error messages.
        columns: Required number of columns (``None``: a 1-D array is required).

    Returns:
        The samples as a float64 array.

    Raises:
        InputError: On a wrong shape or a non-finite sample.
    """
    x = _as_float_array(values, name)
    want = (n,) if columns is None else (n, columns)
    if x.shape != want:
        raise InputError(
            name, None, f"array of shape {x.shape}", f"shape {want} (one row per time)"
        )
    bad = np.argwhere(~np.isfinite(x))
    if bad.size:
        where = f"sample {bad[0][0]}" + (f", column {bad[0][1]}" if x.ndim == 2 else "")
        raise InputError(name, where, float(x[tuple(bad[0])]), "finite values")
    return x


def sample_rate(time_s: ArrayLike) -> float:
    """Return the sample rate [Hz] of an evenly sampled time vector [s]."""
    t = check_time(time_s)
    return float((t.size - 1) / (t[-1] - t[0]))


def resultant(components: ArrayLike, *, name: str = "components") -> NDArray[np.float64]:
    """Return the Euclidean norm of each row of an ``(n, 3)`` array of vector components."""
    x = _as_float_array(components, name)
    if x.ndim != 2 or x.shape[1] != 3:
        raise InputError(name, None, f"array of shape {x.shape}", "shape (n, 3): x, y, z per row")
    return np.sqrt(np.einsum("ij,ij->i", x, x))


def cfc_coefficients(cfc: float, dt: float) -> CFCCoefficients:
    """Return the SAE J211/1 Appendix C coefficients for a class and a sample period.

    Args:
        cfc: Channel frequency class [Hz] (60, 180, 600 or 1000 are the standard classes).
        dt: Sample period [s].

    Raises:
        InputError: If ``cfc`` or ``dt`` is not positive, or the design frequency 2.0775 CFC
            is not below the Nyquist frequency.
    """
    if not (isinstance(cfc, int | float) and math.isfinite(cfc) and cfc > 0):
        raise InputError("cfc", None, cfc, f"a positive class in Hz, usually one of {CFC_CLASSES}")
    if not (math.isfinite(dt) and dt > 0):
        raise InputError("dt", None, dt, "a positive sample period [s]")
    wd = 2.0 * math.pi * cfc * J211_DESIGN_RATIO
    if wd * dt / 2.0 >= math.pi / 2.0:
        raise InputError(
            "cfc", None, cfc,
            f"a class whose design frequency {J211_DESIGN_RATIO} x CFC is below the Nyquist "
            f"frequency {0.5 / dt:g} Hz",
        )
    wa = math.sin(wd * dt / 2.0) / math.cos(wd * dt / 2.0)
    den = 1.0 + math.sqrt(2.0) * wa + wa**2
    a0 = wa**2 / den
    return CFCCoefficients(
        cfc=float(cfc), dt=float(dt), a0=a0, a1=2.0 * a0, a2=a0,
        b1=-2.0 * (wa**2 - 1.0) / den, b2=(-1.0 + math.sqrt(2.0) * wa - wa**2) / den,
    )


def cfc_min_sample_rate(cfc: float) -> float:
    """Return the lowest sample rate [Hz] SAE J211/1 recommends for a class: 10 x CFC."""
    return J211_MIN_RATE_FACTOR * float(cfc)


def cfc_padding_s(cfc: float) -> float:
    """Return the pad length [s] used at each end: max(10 ms, 10 analog time constants)."""
    tau = math.sqrt(2.0) / (2.0 * math.pi * cfc * J211_DESIGN_RATIO)
    return max(MIN_PADDING_S, 10.0 * tau)


def cfc_filter(
    time_s: ArrayLike, values: ArrayLike, cfc: float, *, strict_rate: bool = True
) -> NDArray[np.float64]:
    """Filter a signal with the phaseless SAE J211/1 CFC filter (forward, then backward).

    Args:
        time_s: Evenly spaced sample times [s].
        values: Samples, shape ``(n,)`` or ``(n, k)`` (each column filtered alone).
        cfc: Channel frequency class [Hz].
        strict_rate: Refuse sample rates below 10 x CFC (SAE J211/1). With ``False`` any rate
            at which the design frequency lies below the Nyquist frequency is accepted.

    Returns:
        The filtered samples, same shape as ``values``.

    Raises:
        InputError: On a bad time vector or signal, or a sample rate too low for the class.
    """
    t = check_time(time_s)
    x = _as_float_array(values, "values")
    check_signal(x, t.size, name="values", columns=None if x.ndim == 1 else x.shape[1])
    dt = float((t[-1] - t[0]) / (t.size - 1))
    if strict_rate and 1.0 / dt < cfc_min_sample_rate(cfc) * (1.0 - 1e-9):
        raise InputError(
            "time_s", "sample rate", 1.0 / dt,
            f"at least 10 x CFC = {cfc_min_sample_rate(cfc):g} Hz for CFC {cfc:g} (SAE J211/1)",
        )
    b, a = cfc_coefficients(cfc, dt).ba()
    pad = int(math.ceil(cfc_padding_s(cfc) / dt - 1e-9))
    if pad > t.size - 1:
        warnings.warn(
            f"record of {t.size} samples is shorter than the {pad}-sample pad CFC {cfc:g} asks "
            f"for; padding with {t.size - 1} samples, the ends may carry start-up transients",
            SignalWarning, stacklevel=2,
        )
        pad = t.size - 1
    column = x.reshape(t.size, -1)
    out = np.empty_like(column)
    zi = lfilter_zi(b, a)
    for j in range(column.shape[1]):
        out[:, j] = _filtfilt_padded(b, a, zi, column[:, j], pad)
    return out.reshape(x.shape)


def _filtfilt_padded(
    b: NDArray[np.float64], a: NDArray[np.float64], zi: NDArray[np.float64],
    x: NDArray[np.float64], pad: int,
) -> NDArray[np.float64]:
    """Point-reflect ``pad`` samples at each end, filter forward and backward, cut the pads."""
    if pad > 0:
        left = 2.0 * x[0] - x[pad:0:-1]
        right = 2.0 * x[-1] - x[-2 : -pad - 2 : -1]
        x = np.concatenate([left, x, right])
    forward = lfilter(b, a, x, zi * x[0])
    backward = lfilter(b, a, forward[::-1], zi * forward[-1])
    y = backward[::-1]
    return y[pad : y.size - pad] if pad > 0 else y


def cumulative_trapezoid(y: ArrayLike, x: ArrayLike) -> NDArray[np.float64]:
    """Running trapezoid integral of 1-D samples y(x) from x[0], zero at the first sample.

    ``scipy.integrate.cumulative_trapezoid(y, x, initial=0.0)`` with the same operations (the
    same bits; ``tests/test_iir.py``), without importing ``scipy.integrate`` (0.25 s).
    """
    values = np.asarray(y)
    steps = np.diff(np.asarray(x))
    running = np.cumsum(steps * (values[1:] + values[:-1]) / 2.0)
    return np.concatenate((np.zeros(1, dtype=running.dtype), running))


def _as_float_array(values: ArrayLike | Sequence[float], name: str) -> NDArray[np.float64]:
    """Convert to a float64 array, turning conversion failures into :class:`InputError`."""
    try:
        return np.array(values, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise InputError(
            name, None, type(values).__name__, f"an array of numbers ({exc})"
        ) from None
