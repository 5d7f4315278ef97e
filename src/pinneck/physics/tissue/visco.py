"""The stops' viscoelastic arm: quasi-linear viscoelasticity with one relaxation time.

Ligaments and discs stiffen with the loading rate and relax under a held stretch; their
standard law is Fung's quasi-linear viscoelasticity (QLV: Fung 1981, *Biomechanics: Mechanical
Properties of Living Tissues*, ch. 7; Woo et al. 1981, J Biomech Eng 103:293-298 for
ligaments; for the cervical ligaments, rate stiffening: Yoganandan et al. 1989, Spine
14(10):1102-1110; QLV and its limits: Lucas et al. 2008, Troyer and Puttlitz 2011, Acta
Biomater 7:700-709). The force is the elastic response convolved with a reduced relaxation
function G(t). With one exponential term, normalised at equilibrium so that the quasi-static
curve (the Panjabi fit) is kept:

    G(t) = 1 + g1 exp(-t / tau1)

For one coordinate x of a stop with the seed's elastic stop moment P(x) = k1 e x (e the excess
beyond the free range, so P = 0 inside; the part of k x that the stop adds to k0 x), the arm
adds to the seed law's force

    F_arm = -g1 (P(x) - w),        tau1 dw/dt = P(x) - w,       w(0) = P(x(0))

with w [N·m or N] the arm's relaxed stop moment, an internal state per coordinate. Held still,
F_arm decays as exp(-t / tau1) (relaxation); loaded fast (t << tau1), the stop is (1 + g1)
times stiffer than quasi-statically, never more (a stiffness ceiling); loaded slowly, F_arm
vanishes, so quasi-static tests (Panjabi, Nightingale) see the seed law. Linearised about a
point beyond the stop with stiffness K = dP/dx, the arm is a spring g1 K in series with a
dashpot g1 K tau1 (a Maxwell element; with the stop's elastic branch, a standard linear
solid): at frequency f its damping is g1 K tau1 / (1 + (2 pi f tau1)^2), its dissipation per
cycle is non-negative. A seed-law dashpot c1 e x' instead grows without bound with the rate.

Units: ``g1`` [-] (instantaneous over equilibrium stop stiffness minus 1; 0: no arm),
``tau1`` [s]. The arm acts on the loading curve P whatever the unloading branch.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class ViscoArrays:
    """The viscoelastic arms of a system's coordinates, for the m coordinates that have one.

    Attributes:
        index: Coordinate of each arm in the neck's velocity vector, shape (m,), int.
        g1: Relaxation strength [-], shape (m,), > 0.
        tau1: Relaxation time [s], shape (m,), > 0.
        k1: The coordinates' stop stiffening [N·m/rad² or N/m²], shape (m,).
        xmin: Their free range's lower end [rad or m], shape (m,).
        xmax: Its upper end [rad or m], shape (m,).
    """

    index: np.ndarray
    g1: np.ndarray
    tau1: np.ndarray
    k1: np.ndarray
    xmin: np.ndarray
    xmax: np.ndarray

    @property
    def m(self) -> int:
        """Number of arms (the state's extra size)."""
        return int(self.index.size)


def visco_arrays(k1: np.ndarray, xmin: np.ndarray, xmax: np.ndarray,
                 g1: np.ndarray | None, tau1: np.ndarray | None) -> ViscoArrays | None:
    """The arms of the coordinates with g1 > 0 (None when there is none).

    Args:
        k1: Every coordinate's stop stiffening [N·m/rad² or N/m²], shape (n,).
        xmin: Every coordinate's free range's lower end [rad or m], shape (n,).
        xmax: Its upper end [rad or m], shape (n,).
        g1: Every coordinate's relaxation strength [-], shape (n,), or None (no arms).
        tau1: Every coordinate's relaxation time [s], shape (n,), or None.

    Raises:
        ValueError: An arm (g1 > 0) without a positive tau1.
    """
    if g1 is None or tau1 is None:
        return None
    g = np.asarray(g1, dtype=float)
    idx = np.flatnonzero(g > 0.0)
    if idx.size == 0:
        return None
    tau = np.asarray(tau1, dtype=float)[idx]
    if not np.all(tau > 0.0):
        raise ValueError("a viscoelastic arm (g1 > 0) needs tau1 > 0 [s]")
    return ViscoArrays(idx.astype(np.int64), g[idx], tau, np.asarray(k1, dtype=float)[idx],
                       np.asarray(xmin, dtype=float)[idx], np.asarray(xmax, dtype=float)[idx])


def stop_moment(x: np.ndarray, va: ViscoArrays) -> tuple[np.ndarray, np.ndarray]:
    """The stop's elastic moment P = k1 e x of the arms' coordinates and dP/dx, shape (m,).

    Args:
        x: The arms' coordinates (relative to the neutral posture) [rad or m], shape (m,).
        va: The arms.
    """
    over = x > va.xmax
    under = x < va.xmin
    e = np.where(over, x - va.xmax, np.where(under, va.xmin - x, 0.0))
    slope = np.where(over, 1.0, 0.0) - np.where(under, 1.0, 0.0)  # de/dx
    p = va.k1 * e * x
    dp = va.k1 * (e + slope * x)
    return p, dp


def arm_force(x: np.ndarray, w: np.ndarray, va: ViscoArrays) -> np.ndarray:
    """The arms' generalized forces -g1 (P(x) - w), shape (m,) [N·m or N]."""
    return -va.g1 * (stop_moment(x, va)[0] - w)


def arm_rate(x: np.ndarray, w: np.ndarray, va: ViscoArrays) -> np.ndarray:
    """dw/dt = (P(x) - w) / tau1, shape (m,) [N·m/s or N/s]."""
    return (stop_moment(x, va)[0] - w) / va.tau1


def arm_scalar(x: float, w: float, k1: float, xmin: float, xmax: float, g1: float,
               tau1: float) -> tuple[float, float]:
    """One arm written case by case (the obviously-correct twin): (F_arm, dw/dt)."""
    if x > xmax:
        p = k1 * (x - xmax) * x
    elif x < xmin:
        p = k1 * (xmin - x) * x
    else:
        p = 0.0
    return -g1 * (p - w), (p - w) / tau1


def relaxation(x_held: float, t: np.ndarray, k1: float, xmin: float, xmax: float, g1: float,
               tau1: float) -> np.ndarray:
    """Closed form: the arm's force after a step to ``x_held`` at t = 0 from rest (w = 0).

    F_arm(t) = -g1 P(x_held) exp(-t / tau1): the stop's moment relaxes from (1 + g1) P to P.
    """
    p = arm_scalar(x_held, 0.0, k1, xmin, xmax, 1.0, 1.0)[0] * -1.0
    return -g1 * p * np.exp(-np.asarray(t, dtype=float) / tau1)
