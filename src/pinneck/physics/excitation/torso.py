"""The torso's prescribed motion: translation of a driven point and rotation about an axis.

:class:`AngleProfile` gives the rotation angle [rad] and its derivatives; :class:`TorsoMotion`
combines it with the three acceleration profiles of :mod:`pinneck.physics.excitation.profiles` into
the torso's configuration, velocity and acceleration at any time (:class:`TorsoState`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from pinneck.checks.limits import MAX_TORSO_ANGLE_RAD
from pinneck.checks.physical import check_driven_point, check_table_magnitude, table_arrays
from pinneck.exceptions import InputError
from pinneck.physics.excitation.ppoly import natural_spline
from pinneck.physics.excitation.profiles import FastPoly, Profile, ZeroProfile, check_table


class AngleProfile:
    """A rotation angle θ(t) [rad] with θ' [rad/s] and θ'' [rad/s²]."""

    def __init__(self, time_s: np.ndarray | None = None, angle_rad: np.ndarray | None = None,
                 *, source: str = "rotation", key: str = "angle") -> None:
        if time_s is None:
            self._spline = None
            self._range = (0.0, math.inf)
            self.description: dict = {"kind": "none"}
            return
        if angle_rad is None:
            raise InputError(source, key, None, "angles (angle_rad) for the given times")
        t, th = check_table(time_s, angle_rad, source=source, key=key)
        check_table_magnitude(source, key, th, MAX_TORSO_ANGLE_RAD, "rad", "half a turn")
        spline = natural_spline(t, th)  # scipy.interpolate.CubicSpline(bc_type="natural")
        self._spline = FastPoly(spline)
        self._d1 = FastPoly(spline.derivative(1))
        self._d2 = FastPoly(spline.derivative(2))
        self._range = (float(t[0]), float(t[-1]))
        self.description = {"kind": "table", "samples": int(t.size), "interpolation":
                            "cubic spline (C2, natural ends)", "t_first_s": t[0],
                            "t_last_s": t[-1], "peak_abs_rad": float(np.abs(th).max())}

    @property
    def time_range(self) -> tuple[float, float]:
        """Times [s] where the angle is defined."""
        return self._range

    def __call__(self, t: float) -> tuple[float, float, float]:
        """Return (θ [rad], θ' [rad/s], θ'' [rad/s²]) at time t [s]."""
        if self._spline is None:
            return 0.0, 0.0, 0.0
        tc = min(max(t, self._range[0]), self._range[1])
        if tc != t:  # outside the table: hold the end value
            return self._spline(tc), 0.0, 0.0
        i, dt = self._spline.piece(t)  # the derivatives share the breakpoints
        return (self._spline.at_piece(i, dt), self._d1.at_piece(i, dt),
                self._d2.at_piece(i, dt))


_EYE3 = np.eye(3)


def _cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Cross product of two 3-vectors (``np.cross`` costs ~20 µs per call; this ~1 µs)."""
    return np.array([a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2],
                     a[0] * b[1] - a[1] * b[0]])


@dataclass(frozen=True)
class TorsoState:
    """The torso's free-flyer state at one time (Pinocchio conventions).

    Attributes:
        q: Free-flyer configuration [x, y, z, qx, qy, qz, qw] of the torso reference point.
        v: Spatial velocity in the torso frame [linear m/s, angular rad/s], shape (6,).
        a: Its time derivative (Pinocchio's free-flyer acceleration), shape (6,).
    """

    q: np.ndarray
    v: np.ndarray
    a: np.ndarray


def check_motion_parts(translation: object, rotation: object) -> None:
    """Raise unless ``translation`` is 3 profiles and ``rotation`` an AngleProfile."""
    if not isinstance(translation, tuple | list) or len(translation) != 3 or not all(
            isinstance(p, Profile) for p in translation):
        raise InputError("excitation", "translation", translation,
                         "3 acceleration profiles (x, y, z; pinneck.physics.excitation)")
    if not isinstance(rotation, AngleProfile):
        raise InputError("excitation", "rotation", rotation, "an AngleProfile")


@dataclass(frozen=True)
class TorsoMotion:
    """A prescribed torso motion.

    Attributes:
        translation: Acceleration profiles of the driven point along world X, Y, Z [m/s²].
        rotation: Rotation angle about ``axis`` [rad].
        axis: Unit rotation axis in the world (= initial torso) frame.
        driven_point: Point of the torso whose translation is prescribed, in the torso frame
            [m] (default: the torso's reference point).
    """

    translation: tuple[Profile, Profile, Profile] = (ZeroProfile(), ZeroProfile(),
                                                     ZeroProfile())
    rotation: AngleProfile = field(default_factory=AngleProfile)
    axis: tuple[float, float, float] = (0.0, 1.0, 0.0)
    driven_point: tuple[float, float, float] = (0.0, 0.0, 0.0)

    def __post_init__(self) -> None:
        check_motion_parts(self.translation, self.rotation)
        axis = table_arrays(None, self.axis, source="excitation", key="rotation.axis")[1]
        if axis.shape != (3,) or not np.all(np.isfinite(axis)) or np.linalg.norm(axis) < 1e-12:
            raise InputError("excitation", "rotation.axis", self.axis,
                             "a non-zero, finite 3-vector")
        object.__setattr__(self, "axis", tuple(float(x) for x in axis / np.linalg.norm(axis)))
        point = table_arrays(None, self.driven_point, source="excitation",
                             key="driven_point")[1]
        if point.shape != (3,) or not np.all(np.isfinite(point)):
            raise InputError("excitation", "driven_point", self.driven_point,
                             "a finite 3-vector [m]")
        check_driven_point(point)

    def state(self, t: float) -> TorsoState:
        """Torso configuration, velocity and acceleration at time t [s].

        The last few states are cached: implicit integrators ask for the same t repeatedly.
        """
        cache = self._cache()
        hit = cache.get(t)
        if hit is not None:
            return hit
        st = self._state(t)
        if len(cache) > 8:
            cache.clear()
        cache[t] = st
        return st

    def _cache(self) -> dict[float, TorsoState]:
        try:
            return self.__dict__["_state_cache"]
        except KeyError:
            cache: dict[float, TorsoState] = {}
            object.__setattr__(self, "_state_cache", cache)
            return cache

    def _state(self, t: float) -> TorsoState:
        q = np.zeros(7)
        v = np.zeros(6)
        a = np.zeros(6)
        self.fill_state(t, q, v, a)
        return TorsoState(q, v, a)

    def fill_state(self, t: float, q: np.ndarray, v: np.ndarray, a: np.ndarray) -> bool:
        """Write the torso state at time t [s] into preallocated arrays.

        Same values as :meth:`state` (``q`` shape (7,), ``v`` and ``a`` shape (6,)), without
        caching (see :meth:`state_values`).

        Returns:
            Whether the torso's angular velocity is non-zero at t (it rotates).
        """
        values = self.state_values(t)
        q[:] = values[:7]
        v[:] = values[7:13]
        a[:] = values[13:]
        return values[10] != 0.0 or values[11] != 0.0 or values[12] != 0.0

    def state_values(self, t: float) -> tuple[float, ...]:
        """The torso state at time t [s] as 19 floats: q (7), v (6), a (6) (the hot path).

        Same values as :meth:`state`, computed with Python floats (Rodrigues' formula about
        the fixed axis) rather than small NumPy arrays, so that a caller can write them into
        one buffer with a single assignment.
        """
        tx, ty, tz = self.translation
        ax_, vx, px = tx.avp(t)
        ay_, vy, py = ty.avp(t)
        az_, vz, pz = tz.avp(t)
        theta, dtheta, ddtheta = self.rotation(t)
        dx, dy, dz = self.driven_point
        if theta == 0.0 and dtheta == 0.0 and ddtheta == 0.0:  # pure translation
            return (px - dx, py - dy, pz - dz, 0.0, 0.0, 0.0, 1.0, vx, vy, vz, 0.0, 0.0, 0.0,
                    ax_, ay_, az_, 0.0, 0.0, 0.0)
        ux, uy, uz = self.axis
        c, s = math.cos(theta), math.sin(theta)
        k = 1.0 - c
        # rotation matrix R = c I + s [u]x + (1 - c) u u^T
        r00, r01, r02 = c + ux * ux * k, ux * uy * k - uz * s, ux * uz * k + uy * s
        r10, r11, r12 = uy * ux * k + uz * s, c + uy * uy * k, uy * uz * k - ux * s
        r20, r21, r22 = uz * ux * k - uy * s, uz * uy * k + ux * s, c + uz * uz * k
        # r = R d: the driven point relative to the reference point, world axes
        rx = r00 * dx + r01 * dy + r02 * dz
        ry = r10 * dx + r11 * dy + r12 * dz
        rz = r20 * dx + r21 * dy + r22 * dz
        wx, wy, wz = ux * dtheta, uy * dtheta, uz * dtheta
        alx, aly, alz = ux * ddtheta, uy * ddtheta, uz * ddtheta
        # omega x r, alpha x r, omega x (omega x r)
        wrx, wry, wrz = wy * rz - wz * ry, wz * rx - wx * rz, wx * ry - wy * rx
        arx, ary, arz = aly * rz - alz * ry, alz * rx - alx * rz, alx * ry - aly * rx
        wwx, wwy, wwz = wy * wrz - wz * wry, wz * wrx - wx * wrz, wx * wry - wy * wrx
        vox, voy, voz = vx - wrx, vy - wry, vz - wrz
        aox, aoy, aoz = ax_ - arx - wwx, ay_ - ary - wwy, az_ - arz - wwz
        half = 0.5 * theta
        sh = math.sin(half)
        # torso-frame velocity R^T v_o and acceleration R^T a_o - omega x v (the axis is
        # fixed in the torso too: R^T u = u)
        lvx = r00 * vox + r10 * voy + r20 * voz
        lvy = r01 * vox + r11 * voy + r21 * voz
        lvz = r02 * vox + r12 * voy + r22 * voz
        lax = r00 * aox + r10 * aoy + r20 * aoz - (wy * lvz - wz * lvy)
        lay = r01 * aox + r11 * aoy + r21 * aoz - (wz * lvx - wx * lvz)
        laz = r02 * aox + r12 * aoy + r22 * aoz - (wx * lvy - wy * lvx)
        return (px - rx, py - ry, pz - rz, ux * sh, uy * sh, uz * sh, math.cos(half),
                lvx, lvy, lvz, wx, wy, wz, lax, lay, laz, alx, aly, alz)

    def describe(self) -> dict:
        """JSON-able description for meta.json."""
        return {"translation": {ax: p.describe() for ax, p in zip("xyz", self.translation,
                                                                    strict=True)},
                "rotation": {**self.rotation.description, "axis": list(self.axis)},
                "driven_point_m": list(self.driven_point)}
