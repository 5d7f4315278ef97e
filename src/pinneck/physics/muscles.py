"""Lumped neck muscles: a head-in-space postural moment on the head, reacted on the torso.

The seed's joints lump ligaments, discs and muscles into passive spring-dampers between
adjacent bodies. Such elements cannot hold the head level while the neck under it flexes: in
that posture the upper joints are in relative extension, so their restoring moment pulls the
head into flexion. The NBDL volunteers' heads stay level (within 2 deg) for 30-40 ms after the
T1 starts to rotate (``docs/validation.md``), which needs an extension moment on the head that
no passive element of the chain gives. The muscles that span torso to skull (semispinalis and
splenius capitis, trapezius, sternocleidomastoid) give it.

Model (the form of the head-in-space postural loops of active head-neck models, e.g. Happee
et al. 2017, J Biomech 58:203-211; here instantaneous, without their neural delay, and lumped
into one moment): with ``e`` the head's rotation vector from its upright start, in the world
frame [rad], and ``w`` its angular velocity in the world frame [rad/s], the muscles apply to
the head the moment (world frame, about each active axis ``i``)

    M_i = -M_max tanh((K_p e_i + K_d w_i) / M_max)       [N·m]

and the opposite moment to the torso (the muscles' other end). M_max is the muscles'
strength: beyond it the head is carried by the passive tissue alone. The moment is a couple,
so it crosses every joint between torso and head: its generalized force on the neck
coordinates is J_w^T M, with J_w the head's angular Jacobian with respect to them (the
torso's motion is prescribed, so the torso's share does nothing). Joint loads from inverse
dynamics include it, as a load cell's section force includes the muscles it cuts.

The muscles also damp every joint they cross: ``joint_damping`` [N·m·s/rad] is added to the
c0 of the components of their axes (``ry`` for ``"y"``) of every joint between torso and head
while they act (:mod:`pinneck.physics.muscle_damping`). The tissue's own c0 is then the
passive tissue's, what a post-mortem specimen (muscles off) keeps.

With a ``[muscles.activation]`` table the moment is multiplied by an activation a(t) that
rises after a reflex delay with the pulse (:mod:`pinneck.physics.activation`; the run's
:class:`pinneck.physics.simulate.NeckSystem` applies it, as ``NeckSystem.activation``).

The muscles are part of a tissue set (``[muscles]`` in its TOML file, see ``docs/tissue.md``);
isolated-segment tests (Panjabi) have none.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
import pinocchio as pin

from pinneck.checks import values as values_check
from pinneck.checks.limits import MAX_MUSCLE
from pinneck.checks.physical import check_muscle_value
from pinneck.exceptions import InputError
from pinneck.physics.activation import ActivationParams, activation_from_dict

#: World axes a muscle set may act about.
AXES: tuple[str, ...] = ("x", "y", "z")
#: Keys of a ``[muscles]`` table.
KEYS: tuple[str, ...] = ("kp", "kd", "max_moment", "axes", "source", "activation",
                         "joint_damping", "shear_damping", "axial_damping",
                         "joint_damping_growth")
_UNITS = {"kp": "N·m/rad", "kd": "N·m·s/rad", "max_moment": "N·m"}
#: Optional keys: the damping the tensed muscles add to every joint's translations [N·s/m].
_DAMPING = {"shear_damping": "x", "axial_damping": "z"}


@dataclass(frozen=True)
class MuscleParams:
    """Head-in-space postural muscles (see the module docstring).

    Attributes:
        kp: Gain on the head's rotation from upright [N·m/rad].
        kd: Gain on the head's angular velocity [N·m·s/rad].
        max_moment: Strength: the largest moment the muscles give [N·m] (> 0).
        axes: World axes they act about (``"y"``: flexion-extension).
        source: Where the numbers come from.
        activation: Reflex activation (:mod:`pinneck.physics.activation`): the moment is multiplied
            by a(t); None: always fully active (a = 1).
        joint_damping: Damping the muscles add to every joint they cross, about their axes
            [N·m·s/rad] (>= 0; 0: none; :mod:`pinneck.physics.muscle_damping`).
        shear_damping: Damping the muscles add to every joint's x (antero-posterior shear)
            translation [N·s/m] (>= 0; 0: none; :mod:`pinneck.physics.muscle_damping`).
        axial_damping: The same for every joint's z (axial) translation [N·s/m].
        joint_damping_growth: Growth damping the muscles add beyond every stop of the joints
            they cross, about their axes: added to the stop law's c1 [N·m·s/rad²] (>= 0; 0:
            none; :mod:`pinneck.physics.muscle_damping`).
    """

    kp: float
    kd: float
    max_moment: float
    axes: tuple[str, ...] = ("y",)
    source: str = ""
    activation: ActivationParams | None = None
    joint_damping: float = 0.0
    shear_damping: float = 0.0
    axial_damping: float = 0.0
    joint_damping_growth: float = 0.0

    def to_toml(self) -> list[str]:
        """Lines of the ``[muscles]`` table."""
        axes = ", ".join(f'"{a}"' for a in self.axes)
        src = self.source.replace("\\", "\\\\").replace('"', '\\"')
        return ["[muscles]", f"kp = {self.kp!r}  # N·m/rad", f"kd = {self.kd!r}  # N·m·s/rad",
                f"max_moment = {self.max_moment!r}  # N·m", f"axes = [{axes}]",
                *([f"joint_damping = {self.joint_damping!r}  # N·m·s/rad"]
                  if self.joint_damping else []),
                *(f"{k} = {getattr(self, k)!r}  # N·s/m" for k in _DAMPING if getattr(self, k)),
                *([f"joint_damping_growth = {self.joint_damping_growth!r}  # N·m·s/rad²"]
                  if self.joint_damping_growth else []),
                f'source = "{src}"', "",
                *(self.activation.to_toml() if self.activation is not None else [])]


def muscles_from_dict(table: Any, source: str) -> MuscleParams:
    """Validate a ``[muscles]`` table (keys :data:`KEYS`).

    Raises:
        InputError: A missing, unknown or bad key; the message names file, key and value.
    """
    table = values_check.table(source, "muscles", table, KEYS)
    values: dict[str, float] = {}
    for key, unit in _UNITS.items():
        if key not in table:
            raise InputError(source, f"muscles.{key}", None, f"a number in {unit} (missing)")
        v = table[key]
        if isinstance(v, bool) or not isinstance(v, int | float) or not math.isfinite(v):
            raise InputError(source, f"muscles.{key}", v, f"a finite number in {unit}")
        if v < 0 or (key == "max_moment" and v == 0):
            allowed = "a positive" if key == "max_moment" else "a non-negative"
            raise InputError(source, f"muscles.{key}", v, f"{allowed} number in {unit}")
        check_muscle_value(source, f"muscles.{key}", key, v, unit)
        values[key] = float(v)
    axes = table.get("axes", ["y"])
    if (not isinstance(axes, list | tuple) or not axes
            or any(a not in AXES for a in axes) or len(set(axes)) != len(axes)):
        raise InputError(source, "muscles.axes", axes,
                         "a non-empty list of distinct axes among " + ", ".join(AXES))
    src = values_check.optional_text(source, "muscles", table, "source")
    act = (activation_from_dict(table["activation"], source) if "activation" in table
           else None)
    damping = values_check.number(source, "muscles.joint_damping",
                                  table.get("joint_damping", 0.0), lo=0.0,
                                  hi=MAX_MUSCLE["joint_damping"], unit="N·m·s/rad",
                                  why="0: none; see docs/tissue.md")
    translations = {key: float(values_check.number(
        source, f"muscles.{key}", table.get(key, 0.0), lo=0.0, hi=MAX_MUSCLE[key],
        unit="N·s/m", why="0: none; see docs/tissue.md")) for key in _DAMPING}
    growth = values_check.number(source, "muscles.joint_damping_growth",
                                 table.get("joint_damping_growth", 0.0), lo=0.0,
                                 hi=MAX_MUSCLE["joint_damping_growth"], unit="N·m·s/rad²",
                                 why="0: none; see docs/tissue.md")
    return MuscleParams(values["kp"], values["kd"], values["max_moment"], tuple(axes), src,
                        act, float(damping), **translations, joint_damping_growth=float(growth))


class MuscleForces:
    """Evaluates the muscles' generalized forces on the neck coordinates.

    Args:
        model: The full Pinocchio model (free-flyer torso first); a private ``data`` is used.
        head_frame: Frame id of the head's reference point.
        torso_q0: Torso configuration at t = 0, shape (7,): the head's upright reference is
            its orientation with this torso and every neck coordinate at zero.
        params: The muscle parameters.
        neck_q0: Neck coordinates of the start posture, shape (n,) (default: upright, zeros);
            the head's reference orientation is the one of that posture.
    """

    def __init__(self, model: pin.Model, head_frame: int, torso_q0: np.ndarray,
                 params: MuscleParams, *, neck_q0: np.ndarray | None = None) -> None:
        self.model = model
        self.data = model.createData()
        self.frame = head_frame
        self.params = params
        self.n = model.nv - 6
        self._axes = tuple(AXES.index(a) for a in params.axes)
        # The head's angular Jacobian is its joint's (a couple does not care about the point):
        # data.J's angular rows on the columns of the joints that support the head, zero on
        # the others (the jaw's, or any branch off the torso).
        self._joint = model.frames[head_frame].parentJoint
        support = {i for j in model.supports[self._joint] if j > 0
                   for i in range(model.idx_vs[j], model.idx_vs[j] + model.nvs[j])}
        self._off = np.array([i for i in range(model.nv) if i not in support], dtype=int)
        q = pin.neutral(model)
        q[:7] = torso_q0
        if neck_q0 is not None:
            q[7:] = neck_q0
        pin.forwardKinematics(model, self.data, q)
        self._r0_t = self.data.oMi[self._joint].rotation.T.copy()
        self._q = q.copy()
        self._v = np.zeros(model.nv)

    def _state(self, torso_q: np.ndarray, torso_v: np.ndarray, qn: np.ndarray,
               vn: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The head's rotation e from upright [rad], its world angular Jacobian, and v.

        Returns:
            e, shape (3,) (world frame); the world angular Jacobian with respect to all
            coordinates, shape (3, 6 + n) (a view of ``data.J`` when every joint supports
            the head); and the full velocity vector v, shape (6 + n,), so that the head's
            angular velocity about axis i is ``jac[i] @ v`` [rad/s].
        """
        q, v = self._q, self._v
        q[:7] = torso_q
        q[7:] = qn
        v[:6] = torso_v
        v[6:] = vn
        data = self.data
        pin.computeJointJacobians(self.model, data, q)
        jac = data.J[3:]  # WORLD convention: the angular rows are the world angular Jacobian
        if self._off.size:
            jac = jac.copy()
            jac[:, self._off] = 0.0
        return pin.log3(data.oMi[self._joint].rotation @ self._r0_t), jac, v

    def _drive(self, e: np.ndarray, jac: np.ndarray, v: np.ndarray
               ) -> list[tuple[int, float, float]]:
        """Per active axis: (axis, moment M_i [N·m], tanh slope 1 - tanh² [-])."""
        p = self.params
        out = []
        for i in self._axes:
            u = p.kp * float(e[i]) + p.kd * float(jac[i] @ v)
            th = math.tanh(u / p.max_moment)
            out.append((int(i), -p.max_moment * th, 1.0 - th * th))
        return out

    def moment(self, torso_q: np.ndarray, torso_v: np.ndarray, qn: np.ndarray,
               vn: np.ndarray) -> np.ndarray:
        """Muscle moment on the head, world frame, shape (3,) [N·m]."""
        e, jac, v = self._state(torso_q, torso_v, qn, vn)
        out = np.zeros(3)
        for i, m, _ in self._drive(e, jac, v):
            out[i] = m
        return out

    def forces(self, torso_q: np.ndarray, torso_v: np.ndarray, qn: np.ndarray,
               vn: np.ndarray) -> np.ndarray:
        """Generalized forces J_w^T M on the neck coordinates, shape (n,) [N, N·m]."""
        e, jac, v = self._state(torso_q, torso_v, qn, vn)
        drive = self._drive(e, jac, v)
        i, m, _ = drive[0]
        out = m * jac[i, 6:]
        for i, m, _ in drive[1:]:
            out += m * jac[i, 6:]
        return out

    def derivatives(self, torso_q: np.ndarray, torso_v: np.ndarray, qn: np.ndarray,
                    vn: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Forces (n,) and their derivatives d/dq_n, d/dv_n, each (n, n).

        d/dv_n is exact (J_w does not depend on v). d/dq_n takes de/dq_n = J_w, exact at the
        upright reference and first order away from it, and drops the change of J_w with q:
        it feeds the implicit integrator's Newton iteration, whose error control does not
        depend on it.
        """
        e, jac, v = self._state(torso_q, torso_v, qn, vn)
        n = self.n
        tau, gram = np.zeros(n), np.zeros((n, n))
        for i, m, slope in self._drive(e, jac, v):
            row = jac[i, 6:]
            tau += m * row
            gram += slope * np.outer(row, row)
        return tau, -self.params.kp * gram, -self.params.kd * gram
