"""The four sub-scores of ISO/TS 18571 on curves already on the 10 kHz grid.

Corridor, phase (with the shift search), magnitude (EEARTH on a banded dynamic time warping)
and slope, each as :mod:`pinneck.analysis.validation.iso18571` describes them (its docstring gives
the method and the parameters the standard fixes); :func:`pinneck.analysis.validation.rate` checks
the input, resamples and weights these scores into the overall rating.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from pinneck.analysis.validation.dtw import banded_dtw_path

#: Time step the ratings are computed on [s] (10 kHz).
DT = 1.0e-4
#: Inner corridor half-width, as a fraction of the largest absolute reference value [-].
A0 = 0.05
#: Outer corridor half-width, as a fraction of the largest absolute reference value [-].
B0 = 0.5
#: Exponent of the corridor score between the corridors [-].
KZ = 2
#: Largest time shift searched, as a fraction of the number of samples [-].
EPS_P = 0.2
#: Exponent of the phase score [-].
KP = 1
#: Magnitude error at which the magnitude score reaches 0 [-].
EPS_MAG = 0.5
#: Exponent of the magnitude score [-].
KM = 1
#: Slope error at which the slope score reaches 0 [-].
EPS_SLOPE = 2.0
#: Exponent of the slope score [-].
KS = 1
#: Half-width of the Sakoe-Chiba band of the magnitude DTW, as a fraction of the samples [-].
DTW_BAND = 0.1
#: Correlations closer than this to the best one are ties [-].
_RHO_TIE = 1.0e-12
#: A segment whose standard deviation is below this fraction of the curve's largest
#: deviation from its mean is constant; its correlation is taken as 0.
_FLAT_RTOL = 1.0e-6



def _corridor_score(ref: NDArray[np.float64], cand: NDArray[np.float64]) -> float:
    """Corridor score Z of the unshifted curves [-]."""
    t_norm = float(np.max(np.abs(ref)))
    inner, outer = A0 * t_norm, B0 * t_norm
    deviation = np.abs(cand - ref)
    score = ((outer - np.clip(deviation, inner, outer)) / (outer - inner)) ** KZ
    return float(np.mean(score))


def _phase_shift(
    ref: NDArray[np.float64], cand: NDArray[np.float64]
) -> tuple[int, NDArray[np.float64], NDArray[np.float64]]:
    """Find the shift of best correlation; return it and the overlapping parts.

    The shift is positive when the candidate lags (is moved left to match): the overlap
    then pairs ``ref[i]`` with ``cand[i + shift]``.
    """
    n = ref.size
    max_shift = int(math.floor(n * EPS_P))
    x = ref - ref.mean()
    y = cand - cand.mean()
    # Shifts in the order the standard prefers on a tie: 0, +1, -1, +2, -2, ...
    magnitude = np.repeat(np.arange(1, max_shift + 1), 2)
    signed = np.concatenate(([0], magnitude * np.tile([1, -1], max_shift)))
    m = np.abs(signed)
    length = n - m
    # Overlap sums from prefix sums: a left shift (signed > 0) pairs x[:n-m] with y[m:].
    px = np.concatenate(([0.0], np.cumsum(x)))
    pxx = np.concatenate(([0.0], np.cumsum(x * x)))
    py = np.concatenate(([0.0], np.cumsum(y)))
    pyy = np.concatenate(([0.0], np.cumsum(y * y)))
    left = signed >= 0
    x_lo = np.where(left, 0, m)
    y_lo = np.where(left, m, 0)
    sx = px[x_lo + length] - px[x_lo]
    sxx = pxx[x_lo + length] - pxx[x_lo]
    sy = py[y_lo + length] - py[y_lo]
    syy = pyy[y_lo + length] - pyy[y_lo]
    # full[n - 1 + k] = sum_i y[i + k] x[i], for lags k from -(n - 1) to n - 1.
    full = np.correlate(y, x, mode="full")
    sxy = full[n - 1 + signed]
    var_x = np.maximum(sxx - sx * sx / length, 0.0)
    var_y = np.maximum(syy - sy * sy / length, 0.0)
    cov = sxy - sx * sy / length
    flat_x = var_x <= length * (_FLAT_RTOL * float(np.max(np.abs(x)))) ** 2
    flat_y = var_y <= length * (_FLAT_RTOL * float(np.max(np.abs(y)))) ** 2
    defined = ~(flat_x | flat_y)
    rho = np.zeros(signed.size)
    rho[defined] = cov[defined] / np.sqrt(var_x[defined] * var_y[defined])
    best = int(np.flatnonzero(rho >= rho.max() - _RHO_TIE)[0])
    shift = int(signed[best])
    k = abs(shift)
    if shift >= 0:
        return shift, ref[: n - k], cand[k:]
    return shift, ref[k:], cand[: n - k]


def _phase_score(shift: int, n: int) -> float:
    """Phase score E_P for a shift of ``shift`` samples out of ``n`` [-]."""
    allowed = EPS_P * n
    k = abs(shift)
    if k == 0:
        return 1.0
    if k >= allowed:
        return 0.0
    return float(((allowed - k) / allowed) ** KP)


def _magnitude_score(ref: NDArray[np.float64], cand: NDArray[np.float64]) -> float:
    """Magnitude score E_M of the shifted curves, by EEARTH (DTW-warped L1 error) [-]."""
    path_i, path_j = _dtw_path(cand, ref)
    return _error_score(cand[path_i], ref[path_j], EPS_MAG, KM, zero_at_limit=False)


def _dtw_path(
    x: NDArray[np.float64], y: NDArray[np.float64]
) -> tuple[NDArray[np.intp], NDArray[np.intp]]:
    """Banded DTW path between ``x`` (index i) and ``y`` (index j), of equal length.

    The accumulated cost ``D(i, j) = (x_i - y_j)² + min(D(i-1, j), D(i, j-1), D(i-1, j-1))``
    is computed one anti-diagonal ``d = i + j`` at a time over the cells ``|i - j| < r``,
    ``r = min(n, max(1, ceil(0.1 n)))``, and the path followed back from (n-1, n-1) to
    (0, 0), stepping to the first of equal costs among (i-1, j), (i, j-1), (i-1, j-1)
    (:func:`pinneck.analysis.validation.dtw.banded_dtw_path`).

    Returns:
        The path's indices into ``x`` and into ``y``, from (0, 0) to (n-1, n-1).
    """
    n = x.size
    return banded_dtw_path(x, y, min(n, max(1, math.ceil(DTW_BAND * n))))


def _smoothed_derivative(values: NDArray[np.float64]) -> NDArray[np.float64]:
    """Central-difference derivative [unit/s], 9-sample centred moving average.

    At the ends the window narrows to 7, 5, 3 and 1 samples, staying centred.
    """
    derivative = np.gradient(values, DT)
    n = derivative.size
    smoothed = np.empty(n)
    smoothed[4 : n - 4] = np.convolve(derivative, np.ones(9) / 9, mode="valid")
    for k, width in enumerate((1, 3, 5, 7)):
        smoothed[k] = np.sum(derivative[:width]) / width
        smoothed[n - 1 - k] = np.sum(derivative[n - width :]) / width
    return smoothed


def _slope_score(ref: NDArray[np.float64], cand: NDArray[np.float64]) -> float:
    """Slope score E_S of the shifted curves [-]."""
    return _error_score(_smoothed_derivative(cand), _smoothed_derivative(ref), EPS_SLOPE, KS,
                        zero_at_limit=True)


def _error_score(cand: NDArray[np.float64], ref: NDArray[np.float64], limit: float,
                 exponent: int, *, zero_at_limit: bool) -> float:
    """((limit - e) / limit) ** exponent of the relative L1 error e = Σ|C - T| / Σ|T| [-].

    0 from e > limit (magnitude), or from e >= limit (slope, ``zero_at_limit``); 1 for
    identical curves, 0 for a zero reference against a non-zero candidate.
    """
    numerator = float(np.sum(np.abs(cand - ref)))
    denominator = float(np.sum(np.abs(ref)))
    if numerator == 0.0:
        return 1.0
    if denominator == 0.0:
        return 0.0
    error = numerator / denominator
    if error > limit or (zero_at_limit and error == limit):
        return 0.0
    return float(((limit - error) / limit) ** exponent)
