"""ISO/TS 18571 objective rating of a candidate curve against a reference curve.

The rating compares two time histories (the reference: a test; the candidate: a simulation)
and returns four sub-ratings in [0, 1] and their weighted sum::

    overall = 0.4 * corridor + 0.2 * phase + 0.2 * magnitude + 0.2 * slope

Method (ISO/TS 18571, the parameters it fixes):

1. Both curves are taken on the evaluation interval ``[t_start, t_end]`` and put on a
   0.1 ms (10 kHz) time base, the sampling the standard is written for. A curve sampled on
   that grid is taken as it is; any other is linearly interpolated. Nothing is filtered:
   filter both curves alike (CFC, SAE J211 / ISO 6487) before rating; decimating a curve
   sampled finer than 10 kHz is done without an anti-alias filter.
2. Corridor score ``Z`` (unshifted curves): around the reference, an inner corridor of
   half-width ``a0 * T_norm`` and an outer one of ``b0 * T_norm``, ``T_norm`` the largest
   absolute value of the reference, ``a0 = 0.05``, ``b0 = 0.5``. Each sample scores 1 inside
   the inner corridor, 0 outside the outer one and ``((δo - |C - T|) / (δo - δi)) ** kz``
   between them, ``kz = 2``; ``Z`` is the mean over the samples.
3. Phase score ``E_P``: the candidate is shifted by whole samples, ``n`` from 0 to
   ``floor(ε_p N)`` either way (``ε_p = 0.2``, ``N`` samples), and the shift ``n_ε`` with the
   highest Pearson correlation of the overlapping parts is kept (on a tie the smallest shift,
   a left shift of the candidate before a right one). ``E_P = ((ε_p N - n_ε) / (ε_p N)) **
   kp``, ``kp = 1``; 0 from ``n_ε >= ε_p N`` on. The overlapping parts, truncated to the same
   length, are what magnitude and slope compare.
4. Magnitude score ``E_M`` (EEARTH): the shifted curves are aligned by dynamic time warping
   (squared local cost; steps (i-1, j), (i, j-1), (i-1, j-1) of weight 1, preferred in that
   order on a tie; Sakoe-Chiba band: cells with ``|i - j| < ceil(0.1 n)``; ``i`` indexes the
   candidate, ``j`` the reference). ``ε_mag = Σ|C_w - T_w| / Σ|T_w|`` over the warping path;
   ``E_M = ((ε_M - ε_mag) / ε_M) ** km``, ``ε_M = 0.5``, ``km = 1``; 0 from ``ε_mag > ε_M``.
5. Slope score ``E_S``: derivatives of the shifted curves by central differences
   (one-sided at the ends), smoothed by a centred 9-sample moving average (1, 3, 5 and 7
   samples at the 4 first and last points); ``ε_slope = Σ|C' - T'| / Σ|T'|``;
   ``E_S = ((ε_S - ε_slope) / ε_S) ** ks``, ``ε_S = 2.0``, ``ks = 1``; 0 from
   ``ε_slope >= ε_S``.

Which parts depend on which curve: the reference alone sets the corridor width and
normalises the magnitude and slope errors, so swapping the curves changes ``Z``, ``E_M``
and ``E_S``; ``E_P`` depends only on ``|n_ε|`` and is the same either way. Flipping the sign
of both curves, scaling both by the same positive factor (a change of unit) or moving the
time axis leaves every score unchanged.

Why our own implementation and not the PyPI package ``objective-rating-metrics`` 1.3
(TU Graz, MIT). We installed and read it (one module, ``rating.py``) and checked it against
cases whose rating follows from the definitions (identical, shifted, scaled, offset
curves): on ordinary curves it is right, and ours agrees with it to 1e-9 (parity tests in
``tests/test_iso18571.py``, run where the package is installed). An independent
implementation (github.com/yeonsoo-p/ISO18571) reports that a Python reference following
the same steps reproduces the 42 cases of the standard's Annex within 0.001; the Annex data
were not available to us. It was not taken as a dependency because:

- Ties in the phase search are decided by round-off. The search keeps a shift only when its
  correlation is strictly greater, so a shift whose correlation equals the best one in exact
  arithmetic wins whenever round-off puts it 1e-16 higher. An alternating curve ±1 against
  1.2 times itself (correlation exactly 1 at every even shift) gets ``n_ε = 152`` of 1000
  samples and ``E_P = 0.24`` instead of 1. Here, correlations within 1e-12 of the best
  count as ties.
- A constant candidate gets a phase score from noise: ``np.corrcoef`` of a constant segment
  is round-off divided by round-off, not NaN (a constant 0.3 against a Gaussian pulse: shift
  83, ``E_P = 0.585``). Here, a segment whose standard deviation is below 1e-6 of the
  curve's largest deviation from its mean has correlation 0, so no shift beats shift 0.
- It checks nothing but equal array shapes. It assumes 10 kHz samples without checking (its
  ``dt`` only scales the derivatives, which cancel), does not resample, and returns NaN for
  a curve with one NaN sample or for two equal constant curves, and 0.2 (with run-time
  warnings) for an all-zero reference. Here, such input raises :class:`InputError`.
- Its DTW builds the full N x N cost matrix. Measured here (2 cores): for 0.3 s of signal
  (N = 3000) 0.44 s a rating and a 248 MB peak (tracemalloc), for 1 s (N = 10000) 4.5 s
  and 2.8 GB; the first call takes 10.7 s (numba compiles), the import 1.9 s. This module:
  0.08 s and 2 MB, 0.55 s and 21 MB. The package pulls in numba, llvmlite (about 210 MB
  installed), seaborn, shapely, networkx, jsonschema, pyyaml and pillow, none of which its
  rating code needs.

Here the DTW runs over the band only, one anti-diagonal at a time (vectorised along the
diagonal), and keeps one byte per band cell for the way back.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from pinneck.analysis.signals import require_uniform_steps
from pinneck.analysis.validation.iso18571_scores import (
    A0,
    B0,
    DT,
    EPS_MAG,
    EPS_P,
    EPS_SLOPE,
    KM,
    KP,
    KS,
    KZ,
    _corridor_score,
    _magnitude_score,
    _phase_score,
    _phase_shift,
    _slope_score,
)
from pinneck.exceptions import InputError

__all__ = [
    "A0",
    "B0",
    "DT",
    "EPS_MAG",
    "EPS_P",
    "EPS_SLOPE",
    "KM",
    "KP",
    "KS",
    "KZ",
    "MAX_SAMPLES",
    "MIN_INPUT_SAMPLES",
    "MIN_SAMPLES",
    "WEIGHTS",
    "Rating",
    "rate",
]

#: Weights of corridor, phase, magnitude and slope in the overall rating [-].
WEIGHTS: tuple[float, float, float, float] = (0.4, 0.2, 0.2, 0.2)
#: Fewest samples of the input curves inside the evaluation interval.
MIN_INPUT_SAMPLES: int = 10
#: Fewest samples on the 10 kHz grid (the 9-sample slope filter must fit after a shift).
MIN_SAMPLES: int = 12
#: Most samples on the 10 kHz grid (3 s); the DTW band holds 0.2 N² bytes.
MAX_SAMPLES: int = 30_000

#: Grid positions closer than this to a sample (in samples) take the sample as it is.
_ON_GRID_TOL = 1.0e-6


@dataclass(frozen=True)
class Rating:
    """ISO/TS 18571 rating of a candidate curve against a reference curve.

    Attributes:
        overall: Weighted sum ``0.4 Z + 0.2 E_P + 0.2 E_M + 0.2 E_S`` [-], in [0, 1].
        corridor: Corridor score ``Z`` [-], in [0, 1].
        phase: Phase score ``E_P`` [-], in [0, 1].
        magnitude: Magnitude score ``E_M`` [-], in [0, 1].
        slope: Slope score ``E_S`` [-], in [0, 1].
    """

    overall: float
    corridor: float
    phase: float
    magnitude: float
    slope: float


def rate(
    time: ArrayLike,
    reference: ArrayLike,
    candidate: ArrayLike,
    *,
    t_start: float | None = None,
    t_end: float | None = None,
) -> Rating:
    """Rate a candidate curve against a reference curve by ISO/TS 18571.

    Args:
        time: Sample times shared by both curves [s], strictly increasing, uniform steps.
        reference: Reference curve (the test), one value per time [any unit].
        candidate: Candidate curve (the model), in the unit of ``reference``.
        t_start: Start of the evaluation interval [s]; ``None``: the first time.
        t_end: End of the evaluation interval [s]; ``None``: the last time.

    Returns:
        The five scores, each in [0, 1].

    Raises:
        InputError: An argument is not 1-D numbers, the shapes differ, a value is NaN or
            infinite, ``time`` is not strictly increasing with uniform steps, the interval
            lies outside ``time`` or holds too few (fewer than 10 input samples, or shorter
            than 1.1 ms) or too many (longer than 3 s) samples, or the reference is
            constant on it.
    """
    t = _as_1d("time", time)
    ref = _as_1d("reference", reference)
    cand = _as_1d("candidate", candidate)
    for name, values in (("reference", ref), ("candidate", cand)):
        if values.shape != t.shape:
            raise InputError(name, "shape", values.shape, f"the shape of time, {t.shape}")
    if t.size < MIN_INPUT_SAMPLES:
        raise InputError("time", "length", t.size, f"at least {MIN_INPUT_SAMPLES} samples")
    for name, values in (("time", t), ("reference", ref), ("candidate", cand)):
        _check_finite(name, values)
    step = require_uniform_steps(t, source="time", sample=lambda k: f"index {k}")

    start, end = _interval(t, t_start, t_end)
    # The argument to blame for a bad interval: the bound given, else time itself.
    culprit, culprit_value = "time", end
    if t_end is not None:
        culprit, culprit_value = "t_end", t_end
    elif t_start is not None:
        culprit, culprit_value = "t_start", t_start
    inside = int(np.count_nonzero((t >= start - 1e-9 * step) & (t <= end + 1e-9 * step)))
    if inside < MIN_INPUT_SAMPLES:
        raise InputError(
            culprit,
            None,
            culprit_value,
            f"an evaluation interval holding at least {MIN_INPUT_SAMPLES} samples of time "
            f"(it holds {inside})",
        )
    n = int(math.floor((end - start) / DT + 1e-6)) + 1
    if n < MIN_SAMPLES:
        raise InputError(
            culprit,
            None,
            culprit_value,
            f"an evaluation interval of at least {(MIN_SAMPLES - 1) * DT * 1e3:.1f} ms "
            f"({MIN_SAMPLES} samples at 10 kHz); [{start!r}, {end!r}] s is shorter",
        )
    if n > MAX_SAMPLES:
        raise InputError(
            culprit,
            None,
            culprit_value,
            f"an evaluation interval of at most {(MAX_SAMPLES - 1) * DT:.4f} s "
            f"({MAX_SAMPLES} samples at 10 kHz); [{start!r}, {end!r}] s is longer "
            "(is time in seconds?)",
        )
    ref10, cand10 = _resample(t, step, start, n, ref, cand)
    if float(np.ptp(ref10)) == 0.0:
        raise InputError(
            "reference",
            None,
            f"constant {float(ref10[0])!r} on [{start!r}, {end!r}] s",
            "a reference that varies on the evaluation interval (the corridor, magnitude "
            "and slope scores are relative to it)",
        )
    return _rate_10khz(ref10, cand10)


def _rate_10khz(ref: NDArray[np.float64], cand: NDArray[np.float64]) -> Rating:
    """Rate curves already on the 10 kHz grid (validated, reference not constant)."""
    corridor = _corridor_score(ref, cand)
    shift, ref_s, cand_s = _phase_shift(ref, cand)
    phase = _phase_score(shift, ref.size)
    magnitude = _magnitude_score(ref_s, cand_s)
    slope = _slope_score(ref_s, cand_s)
    scores = (corridor, phase, magnitude, slope)
    overall = float(sum(w * s for w, s in zip(WEIGHTS, scores, strict=True)))
    return Rating(
        overall=min(1.0, max(0.0, overall)),
        corridor=corridor,
        phase=phase,
        magnitude=magnitude,
        slope=slope,
    )


# --------------------------------------------------------------------------- input checks


def _as_1d(name: str, values: ArrayLike) -> NDArray[np.float64]:
    """Convert an argument to a 1-D float array or raise an InputError naming it."""
    try:
        array = np.asarray(values, dtype=np.float64)
    except (TypeError, ValueError):
        shown = values if len(repr(values)) <= 60 else f"<{type(values).__name__}>"
        raise InputError(name, None, shown, "a 1-D sequence of real numbers") from None
    if array.ndim != 1:
        raise InputError(name, "shape", array.shape, "a 1-D sequence of real numbers")
    return array


def _check_finite(name: str, values: NDArray[np.float64]) -> None:
    """Raise an InputError at the first NaN or infinite value."""
    bad = np.flatnonzero(~np.isfinite(values))
    if bad.size:
        k = int(bad[0])
        raise InputError(name, f"index {k}", float(values[k]), "finite numbers")


def _interval(
    t: NDArray[np.float64], t_start: float | None, t_end: float | None
) -> tuple[float, float]:
    """Return the evaluation interval [s], checked against the time range."""
    first, last = float(t[0]), float(t[-1])
    tol = 1e-9 * (last - first)
    span = f"a time in [{first!r}, {last!r}] s"
    start, end = first, last
    if t_start is not None:
        start = _as_time("t_start", t_start)
        if not first - tol <= start <= last + tol:
            raise InputError("t_start", None, t_start, span)
        start = min(max(start, first), last)
    if t_end is not None:
        end = _as_time("t_end", t_end)
        if not first - tol <= end <= last + tol:
            raise InputError("t_end", None, t_end, span)
        end = min(max(end, first), last)
    if end <= start:
        raise InputError("t_end", None, t_end, f"a time after t_start = {start!r} s")
    return start, end


def _as_time(name: str, value: float) -> float:
    """Convert an interval bound to a finite float or raise an InputError naming it."""
    try:
        result = float(value)
    except (TypeError, ValueError):
        raise InputError(name, None, value, "a finite time [s] or None") from None
    if not math.isfinite(result):
        raise InputError(name, None, value, "a finite time [s] or None")
    return result


def _resample(
    t: NDArray[np.float64],
    step: float,
    start: float,
    n: int,
    ref: NDArray[np.float64],
    cand: NDArray[np.float64],
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Put both curves on the grid ``start + k DT``, k < n: samples on it, else interpolated."""
    grid = start + DT * np.arange(n)
    position = (grid - t[0]) / step
    index = np.rint(position)
    if np.all(np.abs(position - index) <= _ON_GRID_TOL):
        index = np.clip(index.astype(np.intp), 0, t.size - 1)
        return ref[index].copy(), cand[index].copy()
    return np.interp(grid, t, ref), np.interp(grid, t, cand)


# --------------------------------------------------------------------------------- scores
