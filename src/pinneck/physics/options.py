"""Integration options: the seed's "integration parameters" (end time, error allowances).

Also the methods :func:`pinneck.physics.simulate.simulate` offers and the output time grids.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from pinneck.checks.run import check_options
from pinneck.exceptions import InputError
from pinneck.physics import core, cvode

#: Integration methods: solve_ivp's, SUNDIALS CVODE (optional, :mod:`pinneck.physics.cvode`) and the
#: compiled core (:mod:`pinneck.physics.core`; scipy's BDF on the Python twin where it cannot run).
METHODS: tuple[str, ...] = ("RK45", "RK23", "DOP853", "Radau", "BDF", "LSODA", cvode.NAME,
                            core.NAME)
#: Methods given the analytic Jacobian (:meth:`NeckSystem.jacobian`).
IMPLICIT: frozenset[str] = frozenset({"Radau", "BDF", "LSODA", cvode.NAME, core.NAME})


@dataclass(frozen=True)
class IntegrationOptions:
    """The seed's "integration parameters": end time and error allowances.

    Attributes:
        t_end: End time [s].
        rtol: Relative tolerance of solve_ivp.
        atol: Absolute tolerance of solve_ivp [m, rad, m/s, rad/s].
        method: solve_ivp method name, ``"CVODE"`` (needs scikit-sundae) or ``"CORE"`` (the
            compiled core, :mod:`pinneck.physics.core`); see ``METHODS``.
        dt_out: Output sampling interval [s].
        dt_high_rate: Sampling interval of the channels the injury criteria filter at
            CFC 1000 and CFC 600 (head acceleration, joint loads) [s], from the integrator's
            dense output: 1e-4 s (10 kHz) meets SAE J211/1's 10 x CFC 1000; 0 (or a value
            not below ``dt_out``) writes none.
        max_step: Largest step the integrator may take [s].
        translation_limit: A joint translation beyond this [m] means divergence.
        rotation_limit: A joint angle beyond this [rad] means divergence (the ZYX angles are
            singular at ry = ±π/2).
        max_t_end: Largest ``t_end`` accepted [s] (docs/inputs.md: run budgets).
        max_samples: Most output samples (``t_end / dt_out + 1``) accepted.
        max_steps: Most integrator steps before the run stops with a BudgetError.
        time_budget_s: Most wall-clock time [s] before the run stops with a BudgetError.
    """

    t_end: float = 0.3
    rtol: float = 1e-6
    atol: float = 1e-8
    method: str = "BDF"
    dt_out: float = 1e-3
    dt_high_rate: float = 1e-4
    max_step: float = math.inf
    translation_limit: float = 0.05
    rotation_limit: float = 1.4
    max_t_end: float = 2.0
    max_samples: int = 20_000
    max_steps: int = 100_000
    time_budget_s: float = 600.0

    def __post_init__(self) -> None:
        src = "integration"
        for key in ("t_end", "rtol", "atol", "dt_out", "max_step", "translation_limit",
                    "rotation_limit"):
            value = getattr(self, key)
            if isinstance(value, bool) or not isinstance(value, int | float) or not (
                    value > 0) or (math.isnan(value)):
                raise InputError(src, key, value, "a positive number")
        value = self.dt_high_rate
        if isinstance(value, bool) or not isinstance(value, int | float) or not (
                math.isfinite(value) and value >= 0):
            raise InputError(src, "dt_high_rate", value, "a time step [s] >= 0 (0: none)")
        if not math.isfinite(self.t_end):
            raise InputError(src, "t_end", self.t_end, "a finite time [s]")
        if self.method not in METHODS:
            raise InputError(src, "method", self.method, "one of " + ", ".join(METHODS))
        if self.method == cvode.NAME:
            cvode.require(src)
        if self.dt_out > self.t_end:
            raise InputError(src, "dt_out", self.dt_out, f"at most t_end = {self.t_end} s")
        if self.rtol < 1e-13:
            raise InputError(src, "rtol", self.rtol, "at least 1e-13")
        check_options(self, src)


def output_times(t_end: float, dt: float) -> np.ndarray:
    """Output times 0, dt, 2 dt, ... up to ``t_end`` [s]."""
    t = np.arange(0.0, t_end + 0.5 * dt, dt)
    return np.minimum(t[t <= t_end * (1 + 1e-12)], t_end)  # never past t_end by rounding
