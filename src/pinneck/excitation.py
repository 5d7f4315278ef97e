"""Prescribed torso motion: the seed's "input acceleration of B1" (section 11.1.1, input 3).

The torso (B1) follows a given motion; the neck and head respond. A motion has

* a **translation** of a driven point of the torso (by default its reference point; for NBDL
  runs T1): its acceleration in the inertial frame, one :class:`Profile` per world axis
  [m/s²], integrated exactly (the profiles carry their own first and second integrals) to
  velocity [m/s] and position [m]; the torso starts at rest at the origin (the inertial frame
  moves with the sled's speed before the pulse, which Galilean invariance allows);
* a **rotation** about a fixed axis (a unit vector, world frame at t = 0) by an angle
  :class:`AngleProfile` [rad] with its first and second derivatives.

Tables are interpolated as follows: an acceleration table with a shape-preserving cubic
(PCHIP: C1, no overshoot between samples, so the integrator sees a continuous right-hand side
and no ringing from noisy samples), zero outside the table; an angle table with a C2 cubic
spline (so that its second derivative, the angular acceleration, is continuous).
"""

from __future__ import annotations

import math
from abc import ABC, abstractmethod
from bisect import bisect_right
from dataclasses import dataclass, field

import numpy as np
from scipy.interpolate import CubicSpline, PchipInterpolator, PPoly

from pinneck.exceptions import InputError
from pinneck.signals import first_backward_step


class FastPoly:
    """Scalar evaluation of a scipy ``PPoly`` in plain Python (about 20x faster per call).

    scipy's vectorised evaluation costs some 10 µs per call, which dominates a right-hand
    side evaluated one time at a time; this keeps the same piecewise polynomial.
    """

    def __init__(self, poly: PPoly) -> None:
        self._x = [float(v) for v in poly.x]
        self._c = [tuple(float(v) for v in col) for col in np.asarray(poly.c).T]
        self._last = len(self._c) - 1
        self._hint = 0

    def __call__(self, t: float) -> float:
        """Value at t [s]; the end pieces extrapolate, as ``PPoly`` does."""
        i = min(max(bisect_right(self._x, t) - 1, 0), self._last)
        dt = t - self._x[i]
        acc = 0.0
        for coef in self._c[i]:
            acc = acc * dt + coef
        return acc

    def piece(self, t: float) -> tuple[int, float]:
        """Index of the piece that holds t [s] and the offset t - x_i [s] into it."""
        x = self._x
        i = self._hint  # integrators move forward in small steps: try the last piece first
        if i < self._last and x[i] <= t < x[i + 1]:
            return i, t - x[i]
        i = min(max(bisect_right(x, t) - 1, 0), self._last)
        self._hint = i
        return i, t - x[i]

    def at_piece(self, i: int, dt: float) -> float:
        """Value in piece ``i`` at offset ``dt`` [s].

        ``(i, dt)`` may come from :meth:`piece` of a twin with the same breakpoints (a
        derivative or an antiderivative of the same polynomial).
        """
        acc = 0.0
        for coef in self._c[i]:
            acc = acc * dt + coef
        return acc


class Profile(ABC):
    """A scalar acceleration a(t) with its exact integrals v(t) = ∫a and x(t) = ∫∫a."""

    @abstractmethod
    def acc(self, t: float) -> float:
        """Acceleration at time t [m/s²]."""

    @abstractmethod
    def vel(self, t: float) -> float:
        """Velocity change since t = 0 [m/s]."""

    @abstractmethod
    def pos(self, t: float) -> float:
        """Displacement since t = 0 [m]."""

    def avp(self, t: float) -> tuple[float, float, float]:
        """(acceleration [m/s²], velocity [m/s], displacement [m]) at t [s] in one call.

        Subclasses override it when the three share work (the hot path calls this).
        """
        return self.acc(t), self.vel(t), self.pos(t)

    def describe(self) -> dict:
        """JSON-able description for the results' meta.json."""
        return {"kind": type(self).__name__}


class ZeroProfile(Profile):
    """No motion along this axis."""

    def acc(self, t: float) -> float:  # noqa: D102
        return 0.0

    def vel(self, t: float) -> float:  # noqa: D102
        return 0.0

    def pos(self, t: float) -> float:  # noqa: D102
        return 0.0

    def avp(self, t: float) -> tuple[float, float, float]:  # noqa: D102
        return 0.0, 0.0, 0.0


@dataclass(frozen=True)
class HalfSine(Profile):
    """a(t) = peak·sin(π (t - start)/duration) on [start, start + duration], zero elsewhere.

    Attributes:
        peak: Peak acceleration [m/s²] (negative for a frontal-crash deceleration).
        duration: Pulse duration [s].
        start: Pulse onset [s].
    """

    peak: float
    duration: float
    start: float = 0.0

    def __post_init__(self) -> None:
        _positive("pulse", "duration", self.duration)
        _finite("pulse", "peak", self.peak)
        _finite("pulse", "start", self.start)

    def _tau(self, t: float) -> float:
        return min(max(t - self.start, 0.0), self.duration)

    def acc(self, t: float) -> float:  # noqa: D102
        tau = t - self.start
        if tau <= 0.0 or tau >= self.duration:
            return 0.0
        return self.peak * math.sin(math.pi * tau / self.duration)

    def vel(self, t: float) -> float:  # noqa: D102
        w = math.pi / self.duration
        return self.peak / w * (1.0 - math.cos(w * self._tau(t)))

    def pos(self, t: float) -> float:  # noqa: D102
        w = math.pi / self.duration
        tau = self._tau(t)
        x = self.peak / w * (tau - math.sin(w * tau) / w)
        return x + self.vel(t) * max(t - self.start - self.duration, 0.0)

    def avp(self, t: float) -> tuple[float, float, float]:  # noqa: D102
        tau = t - self.start
        if tau <= 0.0:
            return 0.0, 0.0, 0.0
        w = math.pi / self.duration
        amp = self.peak / w
        if tau >= self.duration:
            v = 2.0 * amp
            return 0.0, v, amp * self.duration + v * (tau - self.duration)
        s, c = math.sin(w * tau), math.cos(w * tau)
        return self.peak * s, amp * (1.0 - c), amp * (tau - s / w)

    def describe(self) -> dict:  # noqa: D102
        return {"kind": "half_sine", "peak_m_s2": self.peak, "duration_s": self.duration,
                "start_s": self.start}


class SplineProfile(Profile):
    """Acceleration given by a piecewise polynomial, zero outside its breakpoints."""

    def __init__(self, poly: PPoly, description: dict) -> None:
        self._a = FastPoly(poly)
        self._v = FastPoly(poly.antiderivative(1))
        self._x = FastPoly(poly.antiderivative(2))
        self._t0 = float(poly.x[0])
        self._t1 = float(poly.x[-1])
        self._v1 = self._v(self._t1)
        self._x1 = self._x(self._t1)
        self._description = description

    def acc(self, t: float) -> float:  # noqa: D102
        if t <= self._t0 or t >= self._t1:
            return 0.0
        return self._a(t)

    def vel(self, t: float) -> float:  # noqa: D102
        if t <= self._t0:
            return 0.0
        if t >= self._t1:
            return self._v1
        return self._v(t)

    def pos(self, t: float) -> float:  # noqa: D102
        if t <= self._t0:
            return 0.0
        if t >= self._t1:
            return self._x1 + self._v1 * (t - self._t1)
        return self._x(t)

    def avp(self, t: float) -> tuple[float, float, float]:  # noqa: D102
        if t <= self._t0:
            return 0.0, 0.0, 0.0
        if t >= self._t1:
            return 0.0, self._v1, self._x1 + self._v1 * (t - self._t1)
        i, dt = self._a.piece(t)  # the antiderivatives share the breakpoints
        return self._a.at_piece(i, dt), self._v.at_piece(i, dt), self._x.at_piece(i, dt)

    def describe(self) -> dict:  # noqa: D102
        return dict(self._description)


def _finite(source: str, key: str, value: float) -> None:
    if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
        raise InputError(source, key, value, "a finite number")


def _positive(source: str, key: str, value: float) -> None:
    _finite(source, key, value)
    if value <= 0:
        raise InputError(source, key, value, "a positive number")


def check_table(time_s: np.ndarray, values: np.ndarray, *, source: str,
                key: str) -> tuple[np.ndarray, np.ndarray]:
    """Validate a time table: 1-D, same length >= 4, finite, strictly increasing, t >= 0."""
    t = np.asarray(time_s, dtype=float)
    y = np.asarray(values, dtype=float)
    if t.ndim != 1 or y.ndim != 1 or t.shape != y.shape:
        raise InputError(source, key, f"time shape {t.shape}, values shape {y.shape}",
                         "two 1-D arrays of the same length")
    if t.size < 4:
        raise InputError(source, key, f"{t.size} samples", "at least 4 samples")
    if not (np.all(np.isfinite(t)) and np.all(np.isfinite(y))):
        bad = int(np.flatnonzero(~(np.isfinite(t) & np.isfinite(y)))[0])
        raise InputError(source, key, f"non-finite value at row {bad}", "finite numbers")
    back = first_backward_step(t)
    if back is not None:
        raise InputError(source, key, f"time {t[back]} at row {back} after {t[back - 1]}",
                         "strictly increasing times")
    if t[0] < 0:
        raise InputError(source, key, f"first time {t[0]}", "times >= 0 s")
    return t, y


def acceleration_table(time_s: np.ndarray, acc_m_s2: np.ndarray, *, source: str = "table",
                       key: str = "acceleration") -> SplineProfile:
    """Profile from a sampled acceleration [m/s²] (PCHIP, zero outside the table)."""
    t, a = check_table(time_s, acc_m_s2, source=source, key=key)
    poly = PchipInterpolator(t, a)  # a PPoly: exact antiderivatives
    return SplineProfile(poly, {"kind": "table", "samples": int(t.size), "t_first_s": t[0],
                                "t_last_s": t[-1], "interpolation": "pchip",
                                "peak_abs_m_s2": float(np.abs(a).max())})


def trapezoid(peak: float, *, rise: float, plateau: float, fall: float,
              start: float = 0.0) -> SplineProfile:
    """Trapezoidal pulse: linear rise [s] to ``peak`` [m/s²], plateau [s], linear fall [s]."""
    for key, value in (("rise", rise), ("fall", fall)):
        _positive("pulse", key, value)
    _finite("pulse", "plateau", plateau)
    if plateau < 0:
        raise InputError("pulse", "plateau", plateau, "a number >= 0 s")
    _finite("pulse", "peak", peak)
    knots = [start, start + rise]
    vals = [0.0, peak]
    if plateau > 0:
        knots.append(start + rise + plateau)
        vals.append(peak)
    knots.append(knots[-1] + fall)
    vals.append(0.0)
    k = np.array(knots)
    v = np.array(vals)
    slopes = np.diff(v) / np.diff(k)
    coeffs = np.vstack([slopes, v[:-1]])
    poly = PPoly(coeffs, k)
    return SplineProfile(poly, {"kind": "trapezoid", "peak_m_s2": peak, "rise_s": rise,
                                "plateau_s": plateau, "fall_s": fall, "start_s": start})


def delta_v_pulse(delta_v: float, *, duration: float, start: float = 0.0) -> HalfSine:
    """Half-sine acceleration whose integral is ``delta_v`` [m/s] over ``duration`` [s].

    The peak is π·ΔV/(2T), since ∫ sin(πt/T) dt over [0, T] is 2T/π.
    """
    _finite("pulse", "delta_v", delta_v)
    _positive("pulse", "duration", duration)
    return HalfSine(peak=math.pi * delta_v / (2.0 * duration), duration=duration, start=start)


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
        spline = CubicSpline(t, th, bc_type="natural")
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
        axis = np.asarray(self.axis, dtype=float)
        if axis.shape != (3,) or not np.all(np.isfinite(axis)) or np.linalg.norm(axis) < 1e-12:
            raise InputError("excitation", "rotation.axis", self.axis,
                             "a non-zero, finite 3-vector")
        object.__setattr__(self, "axis", tuple(float(x) for x in axis / np.linalg.norm(axis)))
        point = np.asarray(self.driven_point, dtype=float)
        if point.shape != (3,) or not np.all(np.isfinite(point)):
            raise InputError("excitation", "driven_point", self.driven_point,
                             "a finite 3-vector [m]")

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
