"""The seed's joint stop law (Eqs 11.1.1 to 11.1.4, Figure 11.1.2), vectorised.

For each coordinate x of a joint (a translation [m] or an orientation angle [rad]) with rate
x', the tissue gives the generalized force

    F = -(k x + c x')

where, with the free range xmin <= x <= xmax,

* inside the range:                   k = k0,                      c = c0;
* beyond xmax, moving out (x' >= 0):  k = k0 + k1 (x - xmax),      c = c0 + c1 (x - xmax);
* beyond xmin, moving out (x' <= 0):  k = k0 + k1 (xmin - x),      c = c0 + c1 (xmin - x);
* beyond a stop, moving back in:      depends on the unloading branch, :class:`Unloading`;
  on the ELASTIC branch c = c0 + c1b e, with c1b the growth damping while unloading
  (:attr:`StopLawArrays.c1_back`: by default c1 itself; a tissue set's
  ``unloading_damping`` scales it, :mod:`pinneck.physics.tissue.recoil`).

Note that the seed's k multiplies the whole displacement x, not only the excess over the stop.
At the stop itself (x = xmax) k and c are continuous (k = k0). A rate of exactly zero beyond a
stop counts as loading, so that a stop can hold a static load.
"""

from __future__ import annotations

import os
from collections.abc import Callable
from dataclasses import dataclass
from enum import StrEnum

import numpy as np


class Unloading(StrEnum):
    """What the stop does beyond its limit while the coordinate moves back toward the range.

    Attributes:
        ZERO: The seed's text read literally (Eqs 11.1.3-4 print 0): k = c = 0, so the tissue
            carries no load while unloading beyond a stop; strongly dissipative (hysteretic).
            Discontinuous in the rate: the integrators chatter on the switch and fail.
        SMOOTH_ZERO: ZERO regularised: beyond a stop, k and c are scaled by a factor that
            falls smoothly (C1, smoothstep) from 1 at rest to 0 at a rate of
            :data:`SMOOTH_ZERO_BAND` back toward the range, so that the law is continuous
            and can be integrated. It tends to ZERO as the band shrinks.
        ELASTIC: k keeps its loading value: the stop unloads along its loading curve (only the
            dampers dissipate); c = c0 + c1b e with c1b = :attr:`StopLawArrays.c1_back`
            (default c1: c keeps its loading value too).
    """

    ZERO = "zero"
    SMOOTH_ZERO = "smooth_zero"
    ELASTIC = "elastic"


#: Rate band of :attr:`Unloading.SMOOTH_ZERO` over which k and c fall to 0:
#: rotations [rad/s], translations [m/s]. Small enough that the NBDL ratings no longer depend
#: on it (subject 1635, rotation / angular acceleration / ax: 0.849 / 0.573 / 0.673 at
#: 0.05 rad/s and 1 mm/s, 0.849 / 0.574 / 0.670 at a tenth of that; 0.850 / 0.635 / 0.694 at
#: 5 rad/s and 0.1 m/s, which is a blend with ELASTIC); an NBDL run then takes about 3 s and
#: 20 000 right-hand sides.
SMOOTH_ZERO_BAND: dict[str, float] = {"rotation": 0.05, "translation": 0.001}


@dataclass(frozen=True)
class StopLawArrays:
    """Stop-law parameters of n coordinates, as arrays of shape (n,).

    Units per coordinate: translations k0 [N/m], k1 [N/m²], c0 [N·s/m], c1 [N·s/m²],
    xmin/xmax [m]; rotations k0 [N·m/rad], k1 [N·m/rad²], c0 [N·m·s/rad], c1 [N·m·s/rad²],
    xmin/xmax [rad].
    """

    k0: np.ndarray
    k1: np.ndarray
    c0: np.ndarray
    c1: np.ndarray
    xmin: np.ndarray
    xmax: np.ndarray
    #: Rate band of :attr:`Unloading.SMOOTH_ZERO` per coordinate [rad/s or m/s] (None: not
    #: set; :meth:`pinneck.physics.tissue.TissueSet.arrays_for` sets it from the component kinds).
    band: np.ndarray | None = None
    #: Viscoelastic arms (pinneck.physics.tissue.visco): relaxation strength g1 [-] and time
    #: tau1 [s] per coordinate (None: no coordinate has an arm, the seed law alone).
    g1: np.ndarray | None = None
    tau1: np.ndarray | None = None
    #: Growth damping beyond a stop while the coordinate moves back toward the range, on the
    #: ELASTIC branch, in the units of c1 (None: c1 itself, the seed law;
    #: pinneck.physics.tissue.recoil).
    c1_back: np.ndarray | None = None


def _smoothstep(s: np.ndarray) -> np.ndarray:
    """3s² − 2s³ on [0, 1], 0 below, 1 above (C1)."""
    s = np.clip(s, 0.0, 1.0)
    return s * s * (3.0 - 2.0 * s)


def _unloading_weight(x: np.ndarray, xdot: np.ndarray, p: StopLawArrays
                      ) -> tuple[np.ndarray, np.ndarray]:
    """SMOOTH_ZERO's factor w on k and c beyond a stop, and dw/dx' (1 and 0 elsewhere)."""
    if p.band is None:
        raise ValueError("Unloading.SMOOTH_ZERO needs StopLawArrays.band (rate band per "
                         "coordinate); TissueSet.arrays_for sets it")
    over = x > p.xmax
    under = x < p.xmin
    back = np.where(over, -xdot, np.where(under, xdot, 0.0))  # rate back toward the range
    s = back / p.band
    inside = (s > 0.0) & (s < 1.0) & (over | under)
    w = np.where(over | under, 1.0 - _smoothstep(s), 1.0)
    dw_ds = np.where(inside, -6.0 * s * (1.0 - s), 0.0)
    ds_dxdot = np.where(over, -1.0, np.where(under, 1.0, 0.0)) / p.band
    return w, dw_ds * ds_dxdot


def stop_coefficients(
    x: np.ndarray, xdot: np.ndarray, p: StopLawArrays, unloading: Unloading
) -> tuple[np.ndarray, np.ndarray]:
    """Return the stiffness k and damping c of the stop law at (x, x'), elementwise.

    Args:
        x: Coordinates, shape (n,) [m or rad].
        xdot: Their rates, shape (n,) [m/s or rad/s].
        p: Parameters, each of shape (n,).
        unloading: Branch used beyond a stop while moving back toward the range.

    Returns:
        (k, c), each of shape (n,), in the units of ``p.k0`` and ``p.c0``.
    """
    over = np.maximum(x - p.xmax, 0.0)
    under = np.maximum(p.xmin - x, 0.0)
    excess = over + under  # at most one of them is non-zero since xmin <= xmax
    k = p.k0 + p.k1 * excess
    c = p.c0 + p.c1 * excess
    if unloading is Unloading.ZERO:
        unloading_now = ((over > 0.0) & (xdot < 0.0)) | ((under > 0.0) & (xdot > 0.0))
        k = np.where(unloading_now, 0.0, k)
        c = np.where(unloading_now, 0.0, c)
    elif unloading is Unloading.SMOOTH_ZERO:
        w = _unloading_weight(x, xdot, p)[0]
        k, c = k * w, c * w
    elif p.c1_back is not None:  # ELASTIC with its own growth damping while unloading
        back = ((over > 0.0) & (xdot < 0.0)) | ((under > 0.0) & (xdot > 0.0))
        c = np.where(back, p.c0 + p.c1_back * excess, c)
    return k, c


def stop_force(
    x: np.ndarray, xdot: np.ndarray, p: StopLawArrays, unloading: Unloading
) -> np.ndarray:
    """Generalized tissue force F = -(k x + c x') of every coordinate, shape (n,).

    Arguments as :func:`stop_coefficients`.

    Returns:
        Forces [N] for translations and moments [N·m] for angles, shape (n,).
    """
    k, c = stop_coefficients(x, xdot, p, unloading)
    return -(k * x + c * xdot)


def stop_force_scalar(
    x: float, xdot: float, k0: float, k1: float, c0: float, c1: float, xmin: float, xmax: float,
    unloading: Unloading, band: float | None = None, c1_back: float | None = None,
) -> float:
    """The stop law for one coordinate, written case by case as in Eqs 11.1.3 and 11.1.4.

    This is the slow, obviously-correct twin of :func:`stop_force` that tests compare it with.
    ``band`` is the rate band of :attr:`Unloading.SMOOTH_ZERO` [rad/s or m/s]; ``c1_back``
    the growth damping while unloading on the ELASTIC branch (None: c1).
    """
    if xmin <= x <= xmax:
        return -(k0 * x + c0 * xdot)
    excess = x - xmax if x > xmax else xmin - x
    k, c = k0 + k1 * excess, c0 + c1 * excess
    back = -xdot if x > xmax else xdot  # rate back toward the range
    if back > 0.0 and unloading is Unloading.ZERO:
        k, c = 0.0, 0.0
    elif back > 0.0 and unloading is Unloading.SMOOTH_ZERO:
        if band is None:
            raise ValueError("Unloading.SMOOTH_ZERO needs the rate band")
        s = min(back / band, 1.0)
        weight = 1.0 - (3.0 * s * s - 2.0 * s * s * s)
        k, c = k * weight, c * weight
    elif back > 0.0 and unloading is Unloading.ELASTIC and c1_back is not None:
        c = c0 + c1_back * excess
    return -(k * x + c * xdot)


def stop_force_derivatives(
    x: np.ndarray, xdot: np.ndarray, p: StopLawArrays, unloading: Unloading
) -> tuple[np.ndarray, np.ndarray]:
    """Partial derivatives of :func:`stop_force`: (dF/dx, dF/dx'), each of shape (n,).

    Away from the branch switches, F = -(k x + c x') with k = k0 + k1 e and c = c0 + c1 e,
    e the excess over the stop, so dF/dx = -(k + (k1 x + c1 x') de/dx) and dF/dx' = -c, where
    de/dx is +1 beyond xmax, -1 beyond xmin and 0 inside. Used for the integrators' Jacobian.
    """
    slope = np.where(x > p.xmax, 1.0, 0.0) - np.where(x < p.xmin, 1.0, 0.0)
    c1 = p.c1
    if p.c1_back is not None and unloading is Unloading.ELASTIC:  # c1b while moving back
        c1 = np.where(slope * xdot < 0.0, p.c1_back, p.c1)
    grow = (p.k1 * x + c1 * xdot) * slope
    if unloading is Unloading.SMOOTH_ZERO:
        # F = -w (k_l x + c_l x') with (k_l, c_l) the loading values: the x' derivative
        # gains the term of dw/dx'.
        k_l, c_l = stop_coefficients(x, xdot, p, Unloading.ELASTIC)
        w, dw = _unloading_weight(x, xdot, p)
        return -(k_l + grow) * w, -(c_l * w + dw * (k_l * x + c_l * xdot))
    k, c = stop_coefficients(x, xdot, p, unloading)
    if unloading is Unloading.ZERO:
        grow = np.where(k == 0.0, 0.0, grow)
    return -(k + grow), -c


def _stop_kernel_py(y: np.ndarray, table: np.ndarray, zero: bool, out: np.ndarray) -> None:
    """Loop form of the stop law plus preload (compiled by numba when it is installed).

    ``table`` rows: k0, k1, c0, c1, xmin, xmax, preload (and c1b, unused here: the kernel
    serves the seed law, c1b = c1); ``y = [x; x']``.
    """
    n = out.shape[0]
    for i in range(n):
        x = y[i]
        xd = y[n + i]
        e = 0.0
        if x > table[5, i]:
            e = x - table[5, i]
            if zero and xd < 0.0:
                out[i] = table[6, i]
                continue
        elif x < table[4, i]:
            e = table[4, i] - x
            if zero and xd > 0.0:
                out[i] = table[6, i]
                continue
        out[i] = table[6, i] - ((table[0, i] + table[1, i] * e) * x
                                + (table[2, i] + table[3, i] * e) * xd)


#: Signature of the stop-law kernel: ``kernel(y, table, zero, out)`` writes into ``out``.
StopKernel = Callable[[np.ndarray, np.ndarray, bool, np.ndarray], None]

_KERNEL: list[StopKernel | None] = []  # the numba-compiled kernel (empty: not tried yet)


def jit_kernel() -> StopKernel | None:
    """The stop-law kernel compiled by numba (cached on disk), or None without numba.

    Importing numba and loading the compiled kernel costs some 0.5-1 s per process, more
    than the kernel saves in a typical run (about 8 µs per right-hand side with 48
    coordinates), so the compiled kernel is opt-in: ``StopLawEvaluator(..., jit=True)``
    or the environment variable ``PINNECK_NUMBA=1``.
    """
    if not _KERNEL:
        try:
            from numba import njit
        except ImportError:  # pragma: no cover - numba is optional
            _KERNEL.append(None)
        else:
            _KERNEL.append(njit(cache=True, nogil=True)(_stop_kernel_py))
    return _KERNEL[0]


class StopLawEvaluator:
    """The stop law plus a constant preload, evaluated into a preallocated buffer (hot path).

    Computes ``stop_force(x, x', p, unloading) + preload`` for a state ``y = [x; x']`` with
    eight NumPy operations on preallocated buffers, using F = preload - (k0 x + c0 x')
    - e (k1 x + c1 x') with e = max(x - xmax, xmin - x, 0) the excess over the stop (the
    four linear products in one matrix-vector product), or in one numba-compiled loop with
    ``jit``. :func:`stop_force` is its obviously-correct twin.

    Args:
        p: Parameters, each of shape (n,).
        unloading: Branch used beyond a stop while moving back toward the range.
        preload: Constant generalized force added to every evaluation, shape (n,) [N, N·m]
            (default zero).
        jit: Use the numba kernel (:func:`jit_kernel`; ignored without numba). Default:
            the environment variable ``PINNECK_NUMBA`` is set to ``1``.

    The array returned by :meth:`__call__` is a buffer overwritten by the next call.
    """

    def __init__(self, p: StopLawArrays, unloading: Unloading,
                 preload: np.ndarray | None = None, *, jit: bool | None = None) -> None:
        n = int(np.asarray(p.k0).size)
        self.n = n
        self.unloading = unloading
        self._zero = unloading is Unloading.ZERO
        self._smooth = unloading is Unloading.SMOOTH_ZERO
        self._p = p
        pre = np.zeros(n) if preload is None else np.array(preload, dtype=float).reshape(n)
        self._pre = pre
        self._back = p.c1_back is not None and unloading is Unloading.ELASTIC
        c1b = p.c1 if p.c1_back is None else p.c1_back
        #: Rows k0, k1, c0, c1, xmin, xmax, preload, c1b (the compiled core reads them all).
        self._table = np.ascontiguousarray(np.vstack([
            np.asarray(getattr(p, k), dtype=float).reshape(n)
            for k in ("k0", "k1", "c0", "c1", "xmin", "xmax")] + [pre]
            + [np.asarray(c1b, dtype=float).reshape(n)]))
        self._out = np.empty(n)
        if jit is None:
            jit = os.environ.get("PINNECK_NUMBA", "") == "1"
        self._kernel = jit_kernel() if jit and not (self._smooth or self._back) else None
        t = self._table
        idx = np.arange(n)
        mat = np.zeros((2 * n, 2 * n))  # [k0 x + c0 x'; k1 x + c1 x'] = mat @ [x; x']
        mat[idx, idx], mat[idx, n + idx] = t[0], t[2]
        mat[n + idx, idx], mat[n + idx, n + idx] = t[1], t[3]
        self._mat = mat
        self._lin = np.empty(2 * n)
        self._e = np.empty(n)
        self._e2 = np.empty(n)
        self._zeros = np.zeros(n)  # np.maximum with an array is faster than with 0.0

    def __call__(self, y: np.ndarray, out: np.ndarray | None = None) -> np.ndarray:
        """Tissue force of every coordinate at ``y = [x; x']`` (shape (2n,)), shape (n,).

        Args:
            y: State, shape (2n,) [m, rad; m/s, rad/s].
            out: Where to write the result, shape (n,), contiguous (default: an internal
                buffer overwritten by the next call).
        """
        if out is None:
            out = self._out
        if self._smooth or self._back:  # the plain vectorised law (not the seed's hot path)
            n = self.n
            np.add(stop_force(y[:n], y[n:], self._p, self.unloading), self._pre, out=out)
            return out
        if self._kernel is not None:
            self._kernel(y, self._table, self._zero, out)
            return out
        res = self._numpy(y)
        if out is not res:
            out[:] = res
        return out

    def _numpy(self, y: np.ndarray) -> np.ndarray:
        n = self.n
        x = y[:n]
        t = self._table
        lin, e, e2, out = self._lin, self._e, self._e2, self._out
        np.dot(self._mat, y, out=lin)  # one BLAS call for the four linear products
        np.subtract(x, t[5], out=e)
        np.subtract(t[4], x, out=e2)
        np.maximum(e, e2, out=e)
        np.maximum(e, self._zeros, out=e)
        np.multiply(e, lin[n:], out=e)
        np.add(e, lin[:n], out=e)
        np.subtract(t[6], e, out=out)
        if self._zero:  # beyond a stop and moving back in: k = c = 0, only the preload
            xd = y[n:]
            back = ((x > t[5]) & (xd < 0.0)) | ((x < t[4]) & (xd > 0.0))
            np.copyto(out, t[6], where=back)
        return out
