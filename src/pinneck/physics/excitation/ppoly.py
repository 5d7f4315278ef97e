"""Piecewise cubics of the excitation tables without ``scipy.interpolate`` (0.3-0.5 s to import).

The torso's tables are interpolated by PCHIP (accelerations) and a natural cubic spline
(angles), and the profiles use their exact derivatives and antiderivatives. This module makes
the same piecewise polynomials as ``scipy.interpolate`` (``PchipInterpolator``,
``CubicSpline(bc_type="natural")``, ``PPoly.derivative``/``antiderivative``) with the same
operations in the same order, so the coefficients are the same bits
(``tests/test_ppoly.py`` holds them together with SciPy's): the runs, and the shipped tissue
fits made with them, do not move. The natural spline's tridiagonal system is solved by the
elimination of LAPACK's ``dgtsv`` (which SciPy calls), row interchanges included.
"""

from __future__ import annotations

import numpy as np


class PPoly:
    """A piecewise polynomial: ``c[m, i]`` multiplies ``(t - x[i])**(k - m)`` on piece i.

    Attributes:
        c: Coefficients (k + 1, pieces), highest power first (SciPy's ``PPoly.c``).
        x: Breakpoints (pieces + 1,), increasing.
    """

    def __init__(self, c: np.ndarray, x: np.ndarray) -> None:
        self.c = np.ascontiguousarray(c, dtype=np.float64)
        self.x = np.ascontiguousarray(x, dtype=np.float64)

    def derivative(self, nu: int = 1) -> PPoly:
        """The ``nu``-th derivative (as ``scipy.interpolate.PPoly.derivative``)."""
        c2 = self.c.copy() if nu == 0 else self.c[:-nu, :].copy()
        if c2.shape[0] == 0:
            c2 = np.zeros((1,) + c2.shape[1:], dtype=c2.dtype)
        c2 *= _rising(np.arange(c2.shape[0], 0, -1), nu)[:, None]
        return PPoly(c2, self.x)

    def antiderivative(self, nu: int = 1) -> PPoly:
        """The ``nu``-th antiderivative, zero at ``x[0]`` (as SciPy's, continuous to nu - 1)."""
        c = np.zeros((self.c.shape[0] + nu, self.c.shape[1]), dtype=self.c.dtype)
        c[:-nu] = self.c
        c[:-nu] /= _rising(np.arange(self.c.shape[0], 0, -1), nu)[:, None]
        _fix_continuity(c, self.x, nu - 1)
        return PPoly(c, self.x)


def _rising(m: np.ndarray, nu: int) -> np.ndarray:
    """Rising factorials m (m + 1) ... (m + nu - 1) of small integers, exact as floats."""
    out = np.ones(len(m))
    for k in range(nu):
        out *= m + k
    return out


def _fix_continuity(c: np.ndarray, x: np.ndarray, order: int) -> None:
    """Set each piece's low coefficients so derivatives 0..order match the piece before.

    The loop of SciPy's ``_ppoly.fix_continuity``: at each inner breakpoint, from the
    highest derivative down, the value of the previous piece there (its ``dx``-th derivative,
    divided by ``dx!``) becomes this piece's coefficient of ``(t - x_i)**dx``.
    """
    k = c.shape[0]
    rows = c.tolist()
    for ip in range(1, len(x) - 1):
        s = float(x[ip] - x[ip - 1])
        for dx in range(order, -1, -1):
            res = _derivative_at(rows, ip - 1, s, dx)
            for kp in range(dx):
                res /= kp + 1
            rows[k - dx - 1][ip] = res
    c[:] = np.array(rows)


def _derivative_at(rows: list[list[float]], piece: int, s: float, dx: int) -> float:
    """The ``dx``-th derivative of a piece at offset s (SciPy's ``evaluate_poly1``, dx >= 0)."""
    k = len(rows)
    res, z = 0.0, 1.0
    for kp in range(k):
        if dx == 0:
            prefactor = 1.0
        elif kp < dx:
            continue
        else:
            prefactor = 1.0
            for j in range(kp, kp - dx, -1):
                prefactor *= j
        res = res + rows[k - kp - 1][piece] * z * prefactor
        if kp < k - 1 and kp >= dx:
            z *= s
    return res


def _hermite(x: np.ndarray, y: np.ndarray, dydx: np.ndarray) -> PPoly:
    """The cubic Hermite spline through (x, y) with slopes dydx (SciPy's coefficients)."""
    dx = np.diff(x)
    slope = np.diff(y, axis=0) / dx
    t = (dydx[:-1] + dydx[1:] - 2 * slope) / dx
    return PPoly(np.stack((t / dx, (slope - dydx[:-1]) / dx - t, dydx[:-1], y[:-1])), x)


def _edge(h0: float, h1: float, m0: float, m1: float) -> float:
    """PCHIP's end slope (the three-point formula, shape-preserving)."""
    d = ((2 * h0 + h1) * m0 - h0 * m1) / (h0 + h1)
    if np.sign(d) != np.sign(m0):
        return 0.0
    if np.sign(m0) != np.sign(m1) and abs(d) > 3.0 * abs(m0):
        return 3.0 * m0
    return float(d)


def pchip(x: np.ndarray, y: np.ndarray) -> PPoly:
    """PCHIP through (x, y): x increasing, both 1-D, at least 2 points."""
    x = np.asarray(x, dtype=np.float64)
    y = np.asarray(y, dtype=np.float64)
    hk = x[1:] - x[:-1]
    mk = (y[1:] - y[:-1]) / hk
    dk = np.zeros_like(y)
    if len(y) == 2:
        dk[0] = dk[1] = mk[0]
        return _hermite(x, y, dk)
    smk = np.sign(mk)
    condition = (smk[1:] != smk[:-1]) | (mk[1:] == 0) | (mk[:-1] == 0)
    w1 = 2 * hk[1:] + hk[:-1]
    w2 = hk[1:] + 2 * hk[:-1]
    with np.errstate(divide="ignore", invalid="ignore"):
        whmean = (w1 / mk[:-1] + w2 / mk[1:]) / (w1 + w2)
    inner = dk[1:-1]
    inner[condition] = 0.0
    inner[~condition] = 1.0 / whmean[~condition]
    dk[0] = _edge(hk[0], hk[1], mk[0], mk[1])
    dk[-1] = _edge(hk[-1], hk[-2], mk[-1], mk[-2])
    return _hermite(x, y, dk)


def natural_spline(x: np.ndarray, y: np.ndarray) -> PPoly:
    """The C2 cubic spline through (x, y) with zero second derivative at both ends.

    x increasing, both 1-D, at least 4 points (shorter tables are refused before).
    """
    x = np.asarray(x, dtype=np.float64)
    y = np.asarray(y, dtype=np.float64)
    n = len(x)
    dx = np.diff(x)
    slope = np.diff(y) / dx
    upper = np.zeros(n)  # SciPy's banded rows: A[0, 1:], A[1], A[2, :-1]
    diag = np.zeros(n)
    lower = np.zeros(n)
    diag[1:-1] = 2 * (dx[:-1] + dx[1:])
    upper[2:] = dx[:-1]
    lower[:-2] = dx[1:]
    b = np.empty(n)
    b[1:-1] = 3 * (dx[1:] * slope[:-1] + dx[:-1] * slope[1:])
    zero = np.zeros(())
    diag[0], upper[1] = 2 * dx[0], dx[0]
    b[0] = -0.5 * zero * dx[0] ** 2 + 3 * (y[1] - y[0])
    diag[-1], lower[-2] = 2 * dx[-1], dx[-1]
    b[-1] = 0.5 * zero * dx[-1] ** 2 + 3 * (y[-1] - y[-2])
    s = _tridiagonal(lower[:-1].tolist(), diag.tolist(), upper[1:].tolist(), b.tolist())
    return _hermite(x, y, np.array(s))


def _tridiagonal(dl: list[float], d: list[float], du: list[float],
                 b: list[float]) -> list[float]:
    """Solve a tridiagonal system as LAPACK's dgtsv does for one right-hand side.

    Gaussian elimination with partial pivoting (a row interchange where the sub-diagonal
    entry is the larger), then back substitution, in dgtsv's order of operations.

    Raises:
        ValueError: The matrix is singular.
    """
    n = len(d)
    for i in range(n - 1):
        last = i == n - 2
        if abs(d[i]) >= abs(dl[i]):
            if d[i] == 0.0:
                raise ValueError("singular tridiagonal system")
            fact = dl[i] / d[i]
            d[i + 1] = d[i + 1] - fact * du[i]
            b[i + 1] = b[i + 1] - fact * b[i]
            if not last:
                dl[i] = 0.0
        else:
            fact = d[i] / dl[i]
            d[i] = dl[i]
            temp = d[i + 1]
            d[i + 1] = du[i] - fact * temp
            if not last:
                dl[i] = du[i + 1]
                du[i + 1] = -fact * dl[i]
            du[i] = temp
            temp = b[i]
            b[i] = b[i + 1]
            b[i + 1] = temp - fact * b[i + 1]
    if d[n - 1] == 0.0:
        raise ValueError("singular tridiagonal system")
    b[n - 1] = b[n - 1] / d[n - 1]
    if n > 1:
        b[n - 2] = (b[n - 2] - du[n - 2] * b[n - 1]) / d[n - 2]
    for i in range(n - 3, -1, -1):
        b[i] = (b[i] - du[i] * b[i + 1] - dl[i] * b[i + 2]) / d[i]
    return b
