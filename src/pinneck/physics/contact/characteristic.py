"""Contact characteristics: force against penetration, with loading/unloading hysteresis.

The form is that of the crash codes' contact characteristics (MADYMO's "characteristics" of
its contact models, MADYMO Theory Manual, TASS International: a loading function, an
unloading function, a hysteresis model and a damping coefficient; LS-DYNA's
``*MAT_SPRING_GENERAL_NONLINEAR`` is of the same family). What pinneck implements:

* **loading function** F_L(δ) [N] of the penetration δ [m]: a power law ``k δ^n`` (n >= 1;
  n = 1.5 is Hertz's sphere on a flat) or a table of (δ, F) points, linear in between and
  extrapolated with the last segment's slope;
* **unloading** from the largest penetration reached, δ_max, along

      F_U(δ) = F_L(δ_max) ((δ - δ_p) / (δ_max - δ_p))^m     for δ_p < δ < δ_max, else 0,

  with the permanent set δ_p = h δ_max (h = ``permanent_set``, 0 <= h < 1) and m the
  ``unloading_exponent``, and never above the loading function (F = min(F_U, F_L), so that a
  loop can only dissipate). Reloading below δ_max runs back up the same curve (no new loss),
  and beyond δ_max the loading function takes over again: the hysteresis model of a
  characteristic whose unloading curve is scaled to pass through the point of largest
  penetration. The area of one loading-unloading loop is W_L(δ_max) minus the area under the
  unloading curve (:meth:`Characteristic.loop_area`); for a power law with m = n it is exactly
  h W_L: h is then the fraction of the work done on the surface that it keeps; with h = 0 and
  m = n (power) or m = 1 (a table that stiffens) the characteristic is elastic;
* **damping** c δ' [N], faded in over the first ``damping_ramp`` of penetration (so that the
  force does not jump when contact begins, as in Hunt and Crossley's model), and the normal
  force is never negative (a surface pushes, it does not pull);
* **friction**, regularised Coulomb: F_t = -μ F_n v_t / sqrt(|v_t|² + v_ε²), Coulomb's law
  above the friction velocity v_ε, viscous below it (smooth for the implicit integrator).

δ_max is an integrated state (:mod:`pinneck.physics.contact.system`), not a history variable.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from pinneck.exceptions import InputError


@dataclass(frozen=True)
class Characteristic:
    """A force-penetration characteristic (module docstring).

    Attributes:
        stiffness: Power-law coefficient k [N/m^n] (unused with a table).
        exponent: Power-law exponent n [-] (>= 1).
        table_penetration: Table penetrations [m], increasing from 0 (empty: power law).
        table_force: Table forces [N], non-decreasing from 0.
        permanent_set: h, the fraction of δ_max left as permanent set on unloading [-].
        unloading_exponent: m [-] (default: n for a power law, 2 for a table).
        damping: c [N·s/m].
        damping_ramp: Penetration over which the damping fades in [m].
        friction: Coulomb coefficient μ [-].
        friction_velocity: v_ε, the regularisation speed [m/s].
    """

    stiffness: float = 0.0
    exponent: float = 1.0
    table_penetration: tuple[float, ...] = field(default=())
    table_force: tuple[float, ...] = field(default=())
    permanent_set: float = 0.0
    unloading_exponent: float | None = None
    damping: float = 0.0
    damping_ramp: float = 1e-3
    friction: float = 0.0
    friction_velocity: float = 0.01

    def __post_init__(self) -> None:
        src = "characteristic"
        if self.table_penetration:
            d = np.asarray(self.table_penetration, float)
            f = np.asarray(self.table_force, float)
            if d.shape != f.shape or d.size < 2:
                raise InputError(src, "loading.force", list(self.table_force),
                                 f"as many forces as penetrations ({d.size}), at least 2")
            if d[0] != 0.0 or f[0] != 0.0 or np.any(np.diff(d) <= 0) or np.any(np.diff(f) < 0):
                raise InputError(src, "loading.penetration", list(self.table_penetration),
                                 "penetrations increasing from 0 [m] with forces "
                                 "non-decreasing from 0 [N]")
            if f[-1] <= 0.0:
                raise InputError(src, "loading.force", list(self.table_force),
                                 "some positive force [N]")
        else:
            if not self.stiffness > 0:
                raise InputError(src, "loading.stiffness", self.stiffness, "a positive number")
            if not self.exponent >= 1.0:
                raise InputError(src, "loading.exponent", self.exponent, "at least 1")
        checks = (("permanent_set", 0.0 <= self.permanent_set < 1.0, "0 <= h < 1"),
                  ("damping", self.damping >= 0.0, "a non-negative number [N·s/m]"),
                  ("damping_ramp", self.damping_ramp > 0.0, "a positive length [m]"),
                  ("friction", self.friction >= 0.0, "a non-negative number"),
                  ("friction_velocity", self.friction_velocity > 0.0, "a positive speed [m/s]"))
        for key, ok, allowed in checks:
            value = getattr(self, key)
            if not (ok and math.isfinite(value)):
                raise InputError(src, key, value, allowed)
        m = self.unloading_exponent
        if m is not None and not (m >= 1.0 and math.isfinite(m)):
            raise InputError(src, "unloading_exponent", m, "at least 1")

    @property
    def m(self) -> float:
        """The unloading exponent in use."""
        if self.unloading_exponent is not None:
            return self.unloading_exponent
        return 2.0 if self.table_penetration else self.exponent

    def loading(self, d: float) -> tuple[float, float]:
        """F_L(δ) [N] and its slope dF_L/dδ [N/m] (zero for δ <= 0)."""
        if d <= 0.0:
            return 0.0, 0.0
        if not self.table_penetration:
            n = self.exponent
            return self.stiffness * d**n, n * self.stiffness * d ** (n - 1.0)
        pen, force = self.table_penetration, self.table_force
        i = min(int(np.searchsorted(pen, d, side="right")) - 1, len(pen) - 2)
        slope = (force[i + 1] - force[i]) / (pen[i + 1] - pen[i])
        return force[i] + slope * (d - pen[i]), slope

    def loading_work(self, d: float) -> float:
        """W_L(δ) = ∫_0^δ F_L [J]."""
        if d <= 0.0:
            return 0.0
        if not self.table_penetration:
            return self.stiffness * d ** (self.exponent + 1.0) / (self.exponent + 1.0)
        pts = [p for p in self.table_penetration if p < d] + [d]
        forces = [self.loading(p)[0] for p in pts]
        return float(np.trapezoid(forces, pts))

    def elastic(self, d: float, dmax: float) -> tuple[float, float, float]:
        """The hysteretic elastic force at δ with memory δ_max.

        Returns:
            (F [N], dF/dδ [N/m], dF/dδ_max [N/m]).
        """
        if d <= 0.0:
            return 0.0, 0.0, 0.0
        if d >= dmax:
            f, s = self.loading(d)
            return f, s, 0.0
        h, m = self.permanent_set, self.m
        dp = h * dmax
        if d <= dp:
            return 0.0, 0.0, 0.0
        fm, sm = self.loading(dmax)
        span = dmax - dp
        u = (d - dp) / span
        f = fm * u**m
        fl, sl = self.loading(d)
        if fl < f:  # the unloading curve never rises above the loading curve
            return fl, sl, 0.0
        df_dd = m * fm * u ** (m - 1.0) / span
        # d/dδ_max of fm (u)^m with u = (δ - h δm) / ((1 - h) δm)
        du = (-h * span - (d - dp) * (1.0 - h)) / span**2
        return f, df_dd, sm * u**m + m * fm * u ** (m - 1.0) * du

    def loop_area(self, dmax: float, samples: int = 20001) -> float:
        """Energy dissipated by one loading to δ_max and unloading to zero force [J].

        The loading work in closed form; the unloading work by the trapezoid rule on
        ``samples`` points (relative error below 1e-6 for the characteristics in use).
        """
        if dmax <= 0.0:
            return 0.0
        d = np.linspace(self.permanent_set * dmax, dmax, samples)
        unload = [self.elastic(float(x), dmax)[0] for x in d]
        return self.loading_work(dmax) - float(np.trapezoid(unload, d))

    def normal(self, d: float, rate: float, dmax: float) -> tuple[float, float, float, float]:
        """Normal force with damping, clipped at zero.

        Args:
            d: Penetration δ [m].
            rate: Its rate δ' [m/s].
            dmax: Largest penetration so far [m].

        Returns:
            (F_n [N], dF_n/dδ [N/m], dF_n/dδ' [N·s/m], dF_n/dδ_max [N/m]).
        """
        if d <= 0.0:
            return 0.0, 0.0, 0.0, 0.0
        f, fd, fm = self.elastic(d, dmax)
        ramp = min(d / self.damping_ramp, 1.0)
        fdamp = self.damping * ramp * rate
        total = f + fdamp
        if total <= 0.0:
            return 0.0, 0.0, 0.0, 0.0
        dramp = self.damping * rate / self.damping_ramp if d < self.damping_ramp else 0.0
        return total, fd + dramp, self.damping * ramp, fm

    def friction_force(self, fn: float, v_t: np.ndarray) -> np.ndarray:
        """Regularised Coulomb friction on the moving body, shape (3,) [N]."""
        if self.friction == 0.0 or fn == 0.0:
            return np.zeros(3)
        speed2 = float(v_t @ v_t)
        return -self.friction * fn * v_t / math.sqrt(speed2 + self.friction_velocity**2)

    def describe(self) -> dict:
        """JSON-able description (meta.json)."""
        load: dict = ({"kind": "table", "penetration": list(self.table_penetration),
                       "force": list(self.table_force)} if self.table_penetration else
                      {"kind": "power", "stiffness": self.stiffness, "exponent": self.exponent})
        return {"loading": load, "permanent_set": self.permanent_set,
                "unloading_exponent": self.m, "damping": self.damping,
                "damping_ramp": self.damping_ramp, "friction": self.friction,
                "friction_velocity": self.friction_velocity}
