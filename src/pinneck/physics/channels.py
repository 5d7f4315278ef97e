"""Every output channel of a run, evaluated from the integrated state.

Channel names are ``<name>.<quantity>.<axis>``, all in SI units (m, s, rad, N, N·m):

* bodies (``torso``, ``c7`` ... ``head``, ``jaw``, helmets): ``pos``, ``vel``, ``acc`` of the
  mass centre in the inertial frame (kinematic acceleration, gravity not included), ``rot``
  (rotation vector from the initial orientation, inertial frame: in plane motion
  ``head.rot.y`` is the head's flexion angle), ``angvel`` and ``angacc`` (inertial frame);
  axes ``x, y, z``;
* points ``t1`` (torso at the torso-C7 joint), ``oc`` (head at the C1-head joint: occipital
  condyle), ``tmj`` (head at the jaw hinge): ``pos``, ``vel``, ``acc``;
* joints: ``q`` and ``qd`` with axes ``x, y, z, rx, ry, rz`` (locked components read 0), and
  ``force`` [N], ``moment`` [N·m] with axes ``x, y, z``: the load the lower body exerts on the
  upper body, at the joint (the upper body's reference point), in the lower body's joint frame.
  At rest ``c1_head.force.z`` is +weight of the head (the neck pushes it up), so compression
  reads positive; SAE J211 load-cell signs (tension and flexion positive) are the opposite,
  and :mod:`pinneck.analysis.injury` converts;
* ``head_rel_torso.rot``: head rotation vector relative to the torso, torso frame.

:func:`criteria_channels` evaluates the few channels the injury criteria filter at CFC 1000
and CFC 600 (head acceleration, joint loads) at the high rate SAE J211 asks for.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
import pinocchio as pin

from pinneck.occupant.model import COMPONENTS

if TYPE_CHECKING:  # pragma: no cover
    from pinneck.physics.excitation import TorsoState
    from pinneck.physics.simulate import NeckSystem

_LWA = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
_XYZ = ("x", "y", "z")


class _Groups:
    """One (count, len(axes)) array per channel group, filled row by row, split at the end."""

    def __init__(self, count: int) -> None:
        self.count = count
        self.groups: dict[str, tuple[tuple[str, ...], np.ndarray]] = {}

    def put(self, name: str, i: int, vec: np.ndarray, axes: tuple[str, ...] = _XYZ) -> None:
        group = self.groups.get(name)
        if group is None:
            group = self.groups[name] = (axes, np.zeros((self.count, len(axes))))
        group[1][i] = vec

    def channels(self) -> dict[str, np.ndarray]:
        """Every channel in the groups' first-use order (the columns' order)."""
        return {f"{name}.{ax}": values[:, k].copy()
                for name, (axes, values) in self.groups.items() for k, ax in enumerate(axes)}


def _state(system: NeckSystem, t: float, y: np.ndarray
           ) -> tuple[TorsoState, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Torso state, neck accelerations and the full (q, v, a) at one output time.

    ``y`` is the whole state: [q_n; v_n], then the contacts' memories if any.
    """
    n = system.n
    qn, vn = y[:n], y[n:2 * n]
    torso = system.torso_state(t, y)  # a seat may carry the torso (pinneck.physics.contact)
    an = system.accelerations(t, qn, vn, y[2 * n:])
    return (torso, an, np.concatenate([torso.q, qn]), np.concatenate([torso.v, vn]),
            np.concatenate([torso.a, an]))


def _loads(system: NeckSystem, out: _Groups, i: int, t: float, y: np.ndarray,
           torso: TorsoState, an: np.ndarray) -> None:
    n = system.n
    contacts = system.contacts  # external forces the joints do not carry
    fext = None if contacts is None else contacts.fext(contacts.sample(t, y)[1])
    loads = system.dynamics.joint_loads(torso, y[:n], y[n:2 * n], an, fext=fext)
    for c, load in zip(system.neck.connections, loads, strict=True):
        out.put(f"{c.name}.force", i, load[:3])
        out.put(f"{c.name}.moment", i, load[3:])


def compute_channels(system: NeckSystem, t: np.ndarray, y: np.ndarray) -> dict[str, np.ndarray]:
    """Evaluate every channel at the output times from the integrated state.

    Args:
        system: The right-hand side used for the run (gives accelerations and the model).
        t: Output times, shape (N,) [s].
        y: States [q_n; v_n] (then the contacts' memories, if any) at those times, shape
            (2n [+ m], N).
    """
    dyn = system.dynamics
    model, data, neck = dyn.model, dyn.data, system.neck
    n = system.n
    count = t.size
    if count == 0:
        return {}
    out = _Groups(count)
    put = out.put
    r0: dict[str, np.ndarray] = {}
    rel0 = None
    for i in range(count):
        ti, yi = float(t[i]), y[:, i]
        qn, vn = yi[:n], yi[n:2 * n]
        torso, an, q, v, a = _state(system, ti, yi)
        pin.forwardKinematics(model, data, q, v, a)
        pin.updateFramePlacements(model, data)
        for b in neck.bodies:
            put(f"{b.name}.pos", i, data.oMf[b.com_frame_id].translation)
            put(f"{b.name}.vel", i, pin.getFrameVelocity(model, data, b.com_frame_id,
                                                         _LWA).linear)
            put(f"{b.name}.acc", i, pin.getFrameClassicalAcceleration(
                model, data, b.com_frame_id, _LWA).linear)
            rot = data.oMf[b.frame_id].rotation
            if i == 0:
                r0[b.name] = rot.copy()
            put(f"{b.name}.rot", i, pin.log3(rot @ r0[b.name].T))
            put(f"{b.name}.angvel", i, pin.getFrameVelocity(model, data, b.frame_id,
                                                            _LWA).angular)
            put(f"{b.name}.angacc", i, pin.getFrameAcceleration(model, data, b.frame_id,
                                                                _LWA).angular)
        for label, fid in neck.points.items():
            put(f"{label}.pos", i, data.oMf[fid].translation)
            put(f"{label}.vel", i, pin.getFrameVelocity(model, data, fid, _LWA).linear)
            put(f"{label}.acc", i, pin.getFrameClassicalAcceleration(model, data, fid,
                                                                     _LWA).linear)
        rel = (data.oMf[neck.body("torso").frame_id].rotation.T
               @ data.oMf[neck.body("head").frame_id].rotation)
        if rel0 is None:
            rel0 = rel.copy()
        put("head_rel_torso.rot", i, pin.log3(rel @ rel0.T))
        if system.muscles is not None:
            put("muscles.moment", i, system.muscles.moment(torso.q, torso.v, qn, vn)
                * (1.0 if system.activation is None else system.activation(ti)))
        if i == 0:  # registered here for the column order; filled after the loop
            for c in neck.connections:
                put(f"{c.name}.q", i, np.zeros(6), COMPONENTS)
                put(f"{c.name}.qd", i, np.zeros(6), COMPONENTS)
                put(f"{c.name}.force", i, np.zeros(3))
                put(f"{c.name}.moment", i, np.zeros(3))
        _loads(system, out, i, ti, yi, torso, an)
    # Joint coordinates and rates straight from the state: each connection's free
    # components in COMPONENTS order, zeros for the locked ones.
    for c in neck.connections:
        cols = [COMPONENTS.index(comp) for comp in c.components]
        out.groups[f"{c.name}.q"][1][:, cols] = y[:n][c.v_slice].T
        out.groups[f"{c.name}.qd"][1][:, cols] = y[n:][c.v_slice].T
    channels = out.channels()
    if system.contacts is not None:  # head restraint, seat, airbag (pinneck.physics.contact)
        channels.update(system.contacts.channels(t, y))
    return channels


def criteria_channels(system: NeckSystem, t: np.ndarray, y: np.ndarray
                      ) -> dict[str, np.ndarray]:
    """The channels filtered at CFC 1000 and CFC 600: ``head.acc`` and every joint load.

    The same values as :func:`compute_channels` gives for those channels, at other times
    (the high-rate output, from the integrator's dense output).

    Args:
        system: The right-hand side used for the run.
        t: Output times, shape (N,) [s].
        y: States [q_n; v_n] at those times, shape (2n, N).
    """
    dyn = system.dynamics
    model, data = dyn.model, dyn.data
    head = system.neck.body("head").com_frame_id
    out = _Groups(t.size)
    for i in range(t.size):
        ti, yi = float(t[i]), y[:, i]
        torso, an, q, v, a = _state(system, ti, yi)
        pin.forwardKinematics(model, data, q, v, a)
        pin.updateFramePlacement(model, data, head)
        out.put("head.acc", i, pin.getFrameClassicalAcceleration(model, data, head,
                                                                 _LWA).linear)
        _loads(system, out, i, ti, yi, torso, an)
    return out.channels()
