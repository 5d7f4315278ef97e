"""The stops' viscoelastic arms in a system's state (the part of NeckSystem they need).

The arms (:mod:`pinneck.physics.tissue.visco`) add one state each, their relaxed stop moment
w, after the neck's coordinates and rates: y = [q_n; v_n; w]. :class:`ArmStates` is the mixin
that gives :class:`pinneck.physics.simulate.NeckSystem` the arms of its current stop-law
arrays, their forces and rates at a state, their start state and the rows and columns they
add to the Jacobian.
"""

from __future__ import annotations

import numpy as np

from pinneck.physics.tissue.law import StopLawArrays
from pinneck.physics.tissue.visco import ViscoArrays, stop_moment, visco_arrays


class ArmStates:
    """Mixin: the viscoelastic arms of ``self.params`` (a system with n coordinates)."""

    params: StopLawArrays
    q0: np.ndarray | None
    n: int
    _visco: tuple[int, ViscoArrays | None] = (0, None)

    @property
    def visco(self) -> ViscoArrays | None:
        """The stops' viscoelastic arms, None: none (rebuilt when ``params`` is replaced)."""
        key = id(self.params)
        if self._visco[0] != key:
            p = self.params
            self._visco = (key, visco_arrays(p.k1, p.xmin, p.xmax, p.g1, p.tau1))
        return self._visco[1]

    @property
    def m(self) -> int:
        """Number of viscoelastic arm states after [q_n; v_n] (0 without arms)."""
        va = self.visco
        return 0 if va is None else va.m

    def _arm(self, qn: np.ndarray, w: np.ndarray | None
             ) -> tuple[ViscoArrays, np.ndarray, np.ndarray, np.ndarray] | None:
        """The arms' (arrays, P - w, dP/dx, force) at qn (w None: relaxed, w = P)."""
        va = self.visco
        if va is None:
            return None
        x = qn[va.index] if self.q0 is None else qn[va.index] - self.q0[va.index]
        p, dp = stop_moment(x, va)
        lag = np.zeros(va.m) if w is None else p - w[:va.m]
        return va, lag, dp, -va.g1 * lag

    def arm_start(self, qn: np.ndarray) -> np.ndarray:
        """The arms' start state, relaxed at the start coordinates: w(0) = P(x(0)), (m,)."""
        arm = self._arm(qn, None)
        if arm is None:
            return np.zeros(0)
        x = qn[arm[0].index] - (0.0 if self.q0 is None else self.q0[arm[0].index])
        return stop_moment(x, arm[0])[0]

    def _assemble(self, daq: np.ndarray, dav: np.ndarray, daw: np.ndarray | None = None,
                  dp: np.ndarray | None = None) -> np.ndarray:
        """The Jacobian from the acceleration blocks, with the arms' rows and columns.

        Args:
            daq: d a / d q, shape (n, n).
            dav: d a / d v, shape (n, n).
            daw: d a / d w, shape (n, m) (None: no arms).
            dp: The arms' dP/dx, shape (m,).
        """
        n = self.n
        va = self.visco if daw is not None else None
        m = 0 if va is None else va.m
        jac = np.zeros((2 * n + m, 2 * n + m))
        jac[:n, n:2 * n] = np.eye(n)
        jac[n:2 * n, :n] = daq
        jac[n:2 * n, n:2 * n] = dav
        if va is not None and daw is not None and dp is not None:
            k = np.arange(m)
            jac[n:2 * n, 2 * n:] = daw
            jac[2 * n + k, va.index] = dp / va.tau1  # d(dw/dt)/dx = P'/tau1
            jac[2 * n + k, 2 * n + k] = -1.0 / va.tau1
        return jac
