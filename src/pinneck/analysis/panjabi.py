"""Virtual Panjabi (2001) test: one level, lower body held, a slow pure moment on the upper one.

Two ways are offered:

* :func:`quasi_static_rotation` (used for fitting and acceptance): the static equilibrium of the
  stop law. For one joint loaded by a pure moment about one of its axes, with only the tissue
  acting, the generalized force on that angle equals the applied moment (ZYX angles with the
  other two at zero rotate about the joint frame's own X, Y or Z axis), so M = k(x) x with
  k = k0 inside [xmin, xmax] and k0 + k1·excess beyond. Loading from 0 outward is always the
  loading branch, so the result does not depend on the unloading option.
* :func:`dynamic_rotation`: the same joint as a 2-body, 1-DOF system (upper body inertia about
  the axis, gravity off, other components locked) integrated under a slowly ramped moment; it
  checks the quasi-static answer (inertia and damping vanish when the ramp is slow).

The lateral-bending and axial-rotation data do not say which side is positive
(:attr:`pinneck.analysis.validation.PanjabiPlane.sign_known`); the model's ``xmax`` side is compared
with the data's positive side.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from functools import cache

import numpy as np
from scipy.integrate import solve_ivp

from pinneck.analysis.validation import (
    NEUTRAL_ZONE_MOMENT,
    PANJABI_PLANES,
    PanjabiLevel,
    load_panjabi,
)
from pinneck.physics.tissue import ComponentParams, TissueSet, Unloading
from pinneck.physics.tissue.law import stop_force_scalar

#: Acceptance tolerance of the rotation at ±1 N·m (issue 3) [-].
TOLERANCE = 0.25
PANJABI_SOURCE = ("Panjabi et al. 2001, Spine 26(24):2692-2700 (SAFER HBM digitisation): "
                  "k1, xmin, xmax fitted quasi-statically to the {plane} curve of {level}")
#: Neutral-zone stiffness of every rotation [N·m/rad] (the lax zone crossed at ~0 moment).
K0_ROT = 0.05


def quasi_static_rotation(p: ComponentParams, moment: float) -> float:
    """Rotation [rad] at which the stop law balances a pure ``moment`` [N·m], loading from 0.

    Solves k(x)·x = M on the side of the moment's sign: inside the range x = M / k0; beyond
    ``xmax`` (or ``xmin``), k1 x² + (k0 − k1 xmax) x − M = 0 (mirrored for the negative side).
    """
    if moment == 0.0:
        return 0.0
    sign = 1.0 if moment > 0 else -1.0
    m = abs(moment)
    stop = p.xmax if sign > 0 else -p.xmin  # distance to the stop on that side [rad] (>= 0)
    stop = max(stop, 0.0)
    if p.k0 > 0 and m <= p.k0 * stop:
        return sign * m / p.k0
    if p.k1 <= 0:
        return sign * (m / p.k0 if p.k0 > 0 else math.inf)
    b = p.k0 - p.k1 * stop
    x = (-b + math.sqrt(b * b + 4.0 * p.k1 * m)) / (2.0 * p.k1)
    return sign * x


def fit_level(level: PanjabiLevel, *, k0: float = 0.05, k1_floor: float = 0.0
              ) -> dict[str, float]:
    """Fit k1, xmin, xmax of one level and plane to its loaded points (k0 fixed).

    Least squares on relative rotation errors at every loaded moment, the ±1 N·m points weighted
    twice. ``k1_floor`` [N·m/rad²] forces a stiffer stop (a larger k1 moves the stops out to
    keep the ±1 N·m rotations), which a dynamic fit may ask for.

    Returns:
        ``{"k0", "k1", "xmin", "xmax"}`` in N·m/rad, N·m/rad², rad, rad.
    """
    from scipy.optimize import least_squares

    m, r = loaded_points(level)
    scale = np.maximum(np.abs(r), math.radians(0.5))
    weight = np.where(np.abs(np.abs(m) - np.abs(m).max()) < 0.1, 2.0, 1.0)

    def unpack(z: np.ndarray) -> ComponentParams:
        return ComponentParams(k0, k1_floor + math.exp(z[0]), 0.0, 0.0, -math.exp(z[1]),
                               math.exp(z[2]))

    def residuals(z: np.ndarray) -> np.ndarray:
        p = unpack(z)
        return weight * (np.array([quasi_static_rotation(p, float(x)) for x in m]) - r) / scale

    lo, hi = level.neutral_zone_rad
    z0 = np.array([math.log(50.0), math.log(max(-lo, 1e-3)), math.log(max(hi, 1e-3))])
    sol = least_squares(residuals, z0, method="trf", x_scale=1.0, max_nfev=400)
    p = unpack(sol.x)
    return {"k0": p.k0, "k1": p.k1, "xmin": p.xmin, "xmax": p.xmax}


def dynamic_rotation(p: ComponentParams, moment: float, *, inertia: float = 0.01,
                     ramp_s: float = 5.0, unloading: Unloading = Unloading.ELASTIC) -> float:
    """Rotation [rad] of a 1-DOF, 2-body joint under a slowly ramped moment.

    The moment rises linearly over ``ramp_s`` [s] to ``moment`` [N·m];
    I x'' = M(t) + F_tissue(x, x') is integrated to the end of the ramp.

    Args:
        p: Stop-law constants of the component.
        moment: Final moment [N·m].
        inertia: Upper body's moment of inertia about the axis [kg·m²].
        ramp_s: Ramp duration [s] (slow compared with the joint's period).
        unloading: Unloading branch (the ramp only loads, so it should not matter).
    """
    c_min = 2.0 * math.sqrt(max(p.k0, 1e-3) * inertia)  # keep it near critically damped

    def rhs(t: float, y: np.ndarray) -> list[float]:
        f = stop_force_scalar(y[0], y[1], p.k0, p.k1, p.c0, p.c1, p.xmin, p.xmax, unloading)
        return [y[1], (moment * min(t / ramp_s, 1.0) + f - c_min * y[1]) / inertia]

    sol = solve_ivp(rhs, (0.0, ramp_s), [0.0, 0.0], method="LSODA", rtol=1e-8, atol=1e-10)
    return float(sol.y[0, -1])


@dataclass(frozen=True)
class LevelComparison:
    """Virtual test of one level in one plane against the data.

    Attributes:
        plane: Panjabi plane.
        level: Level (``"C0C1"``).
        joint: Our joint.
        component: ``"ry"``, ``"rx"`` or ``"rz"``.
        moment_nm: Data moments, neutral-zone rows left out [N·m].
        data_rad: Measured rotations at those moments [rad].
        model_rad: Model rotations at those moments [rad].
        params: The model's stop-law constants of that component.
    """

    plane: str
    level: str
    joint: str
    component: str
    moment_nm: np.ndarray
    data_rad: np.ndarray
    model_rad: np.ndarray
    params: ComponentParams

    def error_at(self, sign: float) -> float:
        """Relative rotation error at the data's extreme moment of a sign (±1 N·m) [-]."""
        side = np.flatnonzero(np.sign(self.moment_nm) == sign)
        i = side[np.argmax(np.abs(self.moment_nm[side]))]
        return float((self.model_rad[i] - self.data_rad[i]) / self.data_rad[i])


def loaded_points(level: PanjabiLevel) -> tuple[np.ndarray, np.ndarray]:
    """(moments [N·m], rotations [rad]) of a level without the neutral-zone rows."""
    keep = np.abs(level.moment_nm) > NEUTRAL_ZONE_MOMENT
    return np.asarray(level.moment_nm)[keep], np.asarray(level.rotation_rad)[keep]


def virtual_test(tissue: TissueSet, planes: tuple[str, ...] = PANJABI_PLANES
                 ) -> list[LevelComparison]:
    """Quasi-static virtual Panjabi test of every level and plane the data cover."""
    out = []
    for plane in planes:
        data = load_panjabi(plane)
        for level in data.levels.values():
            m, r = loaded_points(level)
            p = tissue.params(level.joint, data.component)
            model = np.array([quasi_static_rotation(p, float(x)) for x in m])
            out.append(LevelComparison(plane, level.level, level.joint, data.component, m, r,
                                       model, p))
    return out


@cache
def panjabi_fits() -> dict[tuple[str, str], tuple[dict[str, float], str]]:
    """Quasi-static fits of every measured (joint, component): ({k0,k1,xmin,xmax}, source)."""
    out = {}
    for plane in PANJABI_PLANES:
        data = load_panjabi(plane)
        for level in data.levels.values():
            fit = fit_level(level, k0=K0_ROT)
            out[(level.joint, data.component)] = (
                fit, PANJABI_SOURCE.format(plane=plane, level=level.level))
    return out


def stop_for_rotation(fit: Mapping[str, float], sign: float, rotation: float) -> float:
    """The stop (xmin or xmax) at which the fit's law rotates ``rotation`` at ``sign`` N·m.

    Beyond the stop s, k0 θ + k1 (θ − s) θ = 1 ⇒ s = θ − (1 − k0 θ)/(k1 θ), kept on its side
    of the origin (:func:`stiffen` places both stops with it).

    Args:
        fit: ``{"k0", "k1", "xmin", "xmax"}`` [N·m/rad, N·m/rad², rad].
        sign: +1 (flexion, xmax) or -1 (extension, xmin).
        rotation: The rotation's magnitude at 1 N·m [rad] (> 0).

    Returns:
        The stop [rad], signed as its side (xmax >= 0, xmin <= 0).
    """
    th = rotation
    return sign * max(th - (1.0 - fit["k0"] * th) / (fit["k1"] * th), 0.0)


def stiffen(fit: Mapping[str, float], factor: float, k0: float | None = None
            ) -> dict[str, float]:
    """Multiply k1 by ``factor``, set k0, and move both stops to keep the ±1 N·m rotations.

    With k(x) x = M beyond the stop: k0 θ + k1' (θ − s') θ = 1 ⇒ s' = θ − (1 − k0 θ)/(k1' θ),
    θ the rotation at 1 N·m on that side (mirrored for xmin). k0 [N·m/rad] is capped at
    0.8 / θ (of the stiffer side) so that both stops stay beyond the origin.
    """
    p = ComponentParams(fit["k0"], fit["k1"], 0.0, 0.0, fit["xmin"], fit["xmax"])
    theta = {sign: abs(quasi_static_rotation(p, sign)) for sign in (1.0, -1.0)}
    k0_new = min(fit["k0"] if k0 is None else k0, 0.8 / min(theta.values()))
    k1 = fit["k1"] * factor
    out = dict(fit, k0=k0_new, k1=k1)
    for key, sign in (("xmax", 1.0), ("xmin", -1.0)):
        out[key] = stop_for_rotation(out, sign, theta[sign])
    return out


def tolerance_shortfalls(tissue: TissueSet) -> list[float]:
    """How far each level's rotation at ±1 N·m is beyond :data:`TOLERANCE`, every plane [-].

    One entry per level, plane and sign: max(|relative error| − TOLERANCE, 0), so all are 0
    when the acceptance "within 25 % at ±1 N·m" is met (the fit's penalty of it).
    """
    return [max(abs(row.error_at(sign)) - TOLERANCE, 0.0)
            for row in virtual_test(tissue) for sign in (1.0, -1.0)]


def panjabi_residuals(tissue: TissueSet, weight: float = 0.2) -> list[float]:
    """Weighted relative rotation errors of the ry levels at every loaded Panjabi moment."""
    out: list[float] = []
    for row in virtual_test(tissue, ("flexion-extension",)):
        out += list(weight * (row.model_rad - row.data_rad) / row.data_rad)
    return out
