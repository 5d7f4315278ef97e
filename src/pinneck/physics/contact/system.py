"""Contact forces in the equations of motion: the state, right-hand side and Jacobian.

With contacts the integrated state is y = [q_n, v_n, z]: z holds, per (head sphere, surface)
pair, the largest penetration reached δ_max (the hysteresis memory of
:mod:`pinneck.physics.contact.characteristic`), then, with a rotating seat, its rearward rotation θ,
rate ω and largest rotation θ_max. The memories are integrated states:

    δ_max' = max(δ - δ_max, 0) / τ        (τ = :data:`TRACK_TIME`)

a fast first-order follower of δ from below, continuous in the state (a rate such as
max(δ', 0) would jump at the onset of contact, which an implicit method can only cross with
vanishing steps). While loading, δ_max lags δ by about τ δ' (0.1 mm at 1 m/s), which does not
matter: δ >= δ_max selects the loading function. Near the turnaround δ' -> 0 and δ_max
catches up; from there on δ < δ_max, the rate is zero and the unloading curve applies. A
lag at the turnaround would not change the energy balance either: the stretch between the
stored δ_max and the true peak is run on the loading curve both ways. The memories are states
the integrator's error control sees, and a rejected step rewinds them with everything else
(a history variable updated at accepted steps would not be rewound). Their rates are zero
away from loading, and the -1/τ they add to the Jacobian is what implicit methods are for
(explicit ones must resolve τ).

A contact force F on the head at the contact point p (the head sphere's point nearest the
surface) enters the neck's equations as the generalized force J_p^T F (J_p: p's linear
Jacobian with respect to the neck coordinates; the torso's motion is prescribed, so its
share does nothing), added to the stop law and muscles like them; the joint loads (RNEA)
take it as an external force on the head (``fext``), so the upper neck load cell sees the
neck's share only.

A rotating seat carries the torso: the torso rides on the seatback, rotating with it about
the recliner pivot, which moves with the sled (the excitation's translation; the excitation
may then not rotate the torso). The seat's rotation θ is then one more degree of freedom of
the multibody system, solved exactly with the articulated-body inertia at the torso: with
a_p the torso's spatial acceleration for θ'' = 0 and S its rate of change with θ'' (both in
the torso frame, Pinocchio's free-flyer convention), one ABA pass with no torso wrench gives
the torso's free acceleration a_0 and its articulated-body inertia I^A (the whole occupant
seen from the torso: Featherstone 2008, §7.2, as in :mod:`pinneck.physics.dynamics`), the wrench the
seat must give the torso is I^A (a_p + S θ'' - a_0), and the seat's equation
I_s θ'' = Q - S^T I^A (a_p + S θ'' - a_0) gives

    θ'' = (Q - S^T I^A (a_p - a_0)) / (I_s + S^T I^A S),

with Q the spring, damping and head-restraint moments about the pivot (rearward positive)
and a constant preload, the moment that holds the seated occupant still at t = 0 under
gravity (as the tissue preload holds the neck: the run starts in equilibrium).
The neck's accelerations then follow for that torso motion as without a seat.

Jacobian for the implicit methods: the tissue's and muscles' terms as without contacts;
the contact forces' d(J_p^T F)/dq_n and d/dv_n by forward differences of the contact forces
alone, while in contact (J_p^T dF/dx J_p is not enough: the geometric term J_p'^T F is some
4 % of it); the memories' rows analytically; the columns of z by finite differences of the
rates. With a seat, θ'''s dependence on q_n and v_n (and the torso acceleration's through it)
is dropped. Against finite differences of the whole rates the neck block agrees to 2e-5
without a seat (the muscles' own first-order d/dq, :mod:`pinneck.physics.muscles`) and 6e-4 with one
(``tests/test_contact_model.py``); an approximate Jacobian only slows Newton's iteration, the
error control does not depend on it.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
import pinocchio as pin

from pinneck.exceptions import InputError
from pinneck.physics.contact.geometry import (
    PairState,
    Sphere,
    head_spheres,
    rot_y,
    rounded_box_penetration,
    skew,
)
from pinneck.physics.contact.seated import head_on_seat, seat_moment, seat_terms, seated_torso
from pinneck.physics.contact.setup import ContactSetup, Surface
from pinneck.physics.excitation import TorsoState
from pinneck.physics.tissue import stop_force_derivatives

if TYPE_CHECKING:  # pragma: no cover
    from pinneck.physics.simulate import NeckSystem

#: τ of the memory states' follower [s].
TRACK_TIME = 1e-4
_LWA = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED


class ContactModel:
    """The contacts of one :class:`~pinneck.physics.simulate.NeckSystem` (see the module docstring).

    Args:
        system: The neck system (its model, motion, tissue); ``system.contacts`` is set.
        setup: The surfaces and the seat.
    """

    def __init__(self, system: NeckSystem, setup: ContactSetup) -> None:
        self.system = system
        self.setup = setup
        neck = system.neck
        self.model = system.dynamics.model
        self.data = self.model.createData()
        self.n = system.n
        body = neck.body(setup.head_link)
        frame = self.model.frames[body.frame_id]
        self.joint = frame.parentJoint
        self.spheres: tuple[Sphere, ...] = head_spheres(neck.urdf_path, setup.head_link)
        self._centres = [frame.placement.act(np.asarray(s.centre, float)) for s in self.spheres]
        self.pairs = [(k, s) for s in setup.surfaces for k in range(len(self.spheres))]
        self.seat = setup.seat
        self.m = len(self.pairs) + (3 if self.seat is not None else 0)
        # Where everything is at t = 0: the head spheres, and from them the surfaces.
        torso0 = system.motion.state(0.0)
        q0 = np.concatenate([torso0.q, np.zeros(self.n)])
        pin.framesForwardKinematics(self.model, self.data, q0)
        omi = self.data.oMi[self.joint]
        c0 = omi.act(self._centres[0])
        r0 = self.spheres[0].radius
        self.centre0 = {s.name: s.centre_at_start(c0, r0) for s in setup.surfaces}
        self._sled0 = np.array([p.avp(0.0)[2] for p in system.motion.translation])
        self._torso0 = torso0.q[:3].copy()
        if self.seat is not None and system.motion.rotation.description.get("kind") != "none":
            raise InputError("contacts", "seat", "an excitation rotation",
                             "no [excitation.rotation] with a [contacts.seat]: the torso "
                             "rides on the seat, which gives its rotation")
        system.contacts = self
        # The seat's preload: the constant moment that holds the seated occupant still at
        # t = 0 (at rest, gravity only), as the tissue preload holds the neck upright.
        self._seat_preload = 0.0
        if self.seat is not None:
            rest = self.torso(0.0, np.zeros(self.m))
            still = TorsoState(rest[0].q, np.zeros(6), np.zeros(6))
            zero = np.zeros(self.n)
            self._seat_preload = seat_terms(
                self.model, self.data, self.seat, still, rest[1], zero, zero,
                np.concatenate([np.zeros(6), self._passive(still, zero, zero, 0.0)]))[0]

    # -- kinematics ---------------------------------------------------------------------
    def _sled(self, t: float) -> tuple[np.ndarray, np.ndarray]:
        """Sled displacement from t = 0 and velocity, world frame."""
        avp = [p.avp(t) for p in self.system.motion.translation]
        return (np.array([x[2] for x in avp]) - self._sled0, np.array([x[1] for x in avp]))

    def surface_pose(self, surface: Surface, t: float, z: np.ndarray
                     ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Centre, rotation, pivot (or sled origin) and angular velocity of a surface."""
        disp, vel = self._sled(t)
        c0 = self.centre0[surface.name]
        if surface.attached == "seat" and self.seat is not None:
            theta, omega = float(z[len(self.pairs)]), float(z[len(self.pairs) + 1])
            pivot = np.asarray(self.seat.pivot, float) + disp
            rot = rot_y(-theta)
            centre = pivot + rot @ (c0 - np.asarray(self.seat.pivot, float))
            return centre, rot @ rot_y(surface.pitch), pivot, np.array([0.0, -omega, 0.0])
        return c0 + disp, rot_y(surface.pitch), disp, np.zeros(3)

    def evaluate(self, t: float, torso: TorsoState, qn: np.ndarray, vn: np.ndarray,
                 z: np.ndarray) -> tuple[np.ndarray, list[PairState]]:
        """Generalized contact forces on the neck, shape (n,), and every pair's state."""
        q = np.concatenate([torso.q, qn])
        v = np.concatenate([torso.v, vn])
        model, data = self.model, self.data
        pin.computeJointJacobians(model, data, q)
        jac6 = pin.getJointJacobian(model, data, self.joint, _LWA)
        omi = data.oMi[self.joint]
        origin = omi.translation
        vel6 = jac6 @ v
        _, sled_v = self._sled(t)
        tau = np.zeros(self.n)
        states = []
        for i, (k, surface) in enumerate(self.pairs):
            sphere = self.spheres[k]
            centre_w = omi.act(self._centres[k])
            box_c, box_r, pivot, omega = self.surface_pose(surface, t, z)
            half = 0.5 * np.asarray(surface.size) - surface.rounding
            depth, n_local = rounded_box_penetration(box_r.T @ (centre_w - box_c),
                                                     sphere.radius, half, surface.rounding)
            normal = box_r @ n_local
            point = centre_w - sphere.radius * normal
            arm = point - origin
            jac = jac6[:3] - skew(arm) @ jac6[3:]
            v_head = vel6[:3] + np.cross(vel6[3:], arm)
            v_surf = sled_v + np.cross(omega, point - pivot)
            v_rel = v_head - v_surf
            rate = -float(normal @ v_rel)
            ch = surface.characteristic
            fn, kn, cn, _ = ch.normal(depth, rate, float(z[i]))
            v_t = v_rel + rate * normal
            friction = ch.friction_force(fn, v_t)
            force = fn * normal + friction
            jn = jac[:, 6:]
            if fn > 0.0:
                tau += jn.T @ force
            states.append(PairState(depth, rate, normal, point, force, fn, kn, cn, jn,
                                    jac[:, :6], box_c, box_r))
        return tau, states

    def fext(self, states: list[PairState]) -> pin.StdVec_Force:
        """The contact forces as Pinocchio external forces (joint-local frames)."""
        out = pin.StdVec_Force()
        for _ in range(self.model.njoints):
            out.append(pin.Force.Zero())
        omi = self.data.oMi[self.joint]
        f = np.zeros(3)
        moment = np.zeros(3)
        for st in states:
            f += st.force
            moment += np.cross(st.point - omi.translation, st.force)
        rt = omi.rotation.T
        out[self.joint] = pin.Force(rt @ f, rt @ moment)
        return out

    # -- the state's rates ----------------------------------------------------------------
    def initial_state(self) -> np.ndarray:
        """The contact state at t = 0 (no memory, seat at rest), shape (m,)."""
        return np.zeros(self.m)

    def torso(self, t: float, z: np.ndarray, theta_dd: float = 0.0
              ) -> tuple[TorsoState, np.ndarray]:
        """The torso's state for the seat's (θ, ω) in z and θ'', and S (:mod:`.seated`)."""
        if self.seat is None:
            return self.system.motion.state(t), np.zeros(6)
        j = len(self.pairs)
        return seated_torso(self.seat, self.system.motion, self._sled0, self._torso0, t,
                            float(z[j]), float(z[j + 1]), theta_dd)

    def _seat_acceleration(self, torso_p: TorsoState, s_vec: np.ndarray, qn: np.ndarray,
                           vn: np.ndarray, tau: np.ndarray, z: np.ndarray,
                           states: list[PairState], t: float) -> float:
        """θ'' of the seat carrying the torso (module docstring)."""
        seat = self.seat
        assert seat is not None
        j = len(self.pairs)
        pivot = np.asarray(seat.pivot, float) + self._sled(t)[0]
        moment = seat_moment(seat, float(z[j]), float(z[j + 1]), float(z[j + 2]))
        for (_, surface), st in zip(self.pairs, states, strict=True):
            if surface.attached == "seat" and st.fn > 0.0:
                moment += head_on_seat(st.point, st.force, pivot)
        # The contact force is external to the occupant: its share on the torso's free-flyer
        # coordinates joins the neck's (a prescribed torso would absorb it; a seated one not).
        base = sum((st.jac_torso.T @ st.force for st in states if st.fn > 0.0), np.zeros(6))
        b, d = seat_terms(self.model, self.data, seat, torso_p, s_vec, qn, vn,
                          np.concatenate([base, tau]))
        return (moment + self._seat_preload - b) / d

    def rates(self, t: float, y: np.ndarray) -> np.ndarray:
        """dy/dt for the full state [q_n, v_n, z]."""
        n = self.n
        sys = self.system
        qn, vn, z = y[:n], y[n:2 * n], y[2 * n:]
        torso, s_vec = self.torso(t, z)
        tau = self._passive(torso, qn, vn, t)
        tau_c, states = self.evaluate(t, torso, qn, vn, z)
        dz = np.zeros(self.m)
        for i, st in enumerate(states):
            if st.depth > z[i]:
                dz[i] = (st.depth - z[i]) / TRACK_TIME
        if self.seat is not None:
            j = len(self.pairs)
            theta_dd = self._seat_acceleration(torso, s_vec, qn, vn, tau + tau_c, z, states, t)
            torso = TorsoState(torso.q, torso.v, torso.a + s_vec * theta_dd)
            dz[j:j + 3] = (z[j + 1], theta_dd, max(z[j] - z[j + 2], 0.0) / TRACK_TIME)
        an = sys.dynamics.accelerations(torso, qn, vn, tau + tau_c)
        return np.concatenate([vn, an, dz])

    def _passive(self, torso: TorsoState, qn: np.ndarray, vn: np.ndarray,
                 t: float) -> np.ndarray:
        """Tissue, preload and muscle forces for this torso state at t [s], shape (n,)."""
        sys = self.system
        tau = sys.tissue_forces(qn, vn)
        if sys.muscles is not None:
            act = 1.0 if sys.activation is None else sys.activation(t)
            tau = tau + act * sys.muscles.forces(torso.q, torso.v, qn, vn)
        return tau

    def torso_state(self, t: float, y: np.ndarray) -> TorsoState:
        """The torso's state at an output sample (with the seat's θ'' when seated)."""
        z = y[2 * self.n:]
        if self.seat is None:
            return self.system.motion.state(t)
        j = len(self.pairs)
        return self.torso(t, z, float(self.rates(t, y)[2 * self.n + j + 1]))[0]

    def accelerations(self, t: float, qn: np.ndarray, vn: np.ndarray,
                      z: np.ndarray) -> np.ndarray:
        """Neck accelerations with the contact forces, shape (n,)."""
        return self.rates(t, np.concatenate([qn, vn, z]))[self.n:2 * self.n]

    def jacobian(self, t: float, y: np.ndarray) -> np.ndarray:
        """D f / D y, shape (2n + m, 2n + m) (see the module docstring)."""
        n, m = self.n, self.m
        sys = self.system
        qn, vn, z = y[:n], y[n:2 * n], y[2 * n:]
        torso = self.torso_state(t, y)
        dfq_d, dfv_d = stop_force_derivatives(qn, vn, sys.params, sys.unloading)
        dfq, dfv = np.diag(dfq_d), np.diag(dfv_d)
        tau = sys.tissue_forces(qn, vn)
        if sys.muscles is not None:
            tm, dmq, dmv = sys.muscles.derivatives(torso.q, torso.v, qn, vn)
            act = 1.0 if sys.activation is None else sys.activation(t)
            tau, dfq, dfv = tau + act * tm, dfq + act * dmq, dfv + act * dmv
        tau_c, states = self.evaluate(t, torso, qn, vn, z)
        if any(st.fn > 0.0 for st in states):
            cq, cv = self._contact_derivatives(t, torso, qn, vn, z, tau_c)
            dfq, dfv = dfq + cq, dfv + cv
        an = sys.dynamics.accelerations(torso, qn, vn, tau + tau_c)
        daq, dav = sys.dynamics.acceleration_jacobians(torso, qn, vn, an, dfq, dfv)
        jac = np.zeros((2 * n + m, 2 * n + m))
        jac[:n, n:2 * n] = np.eye(n)
        jac[n:2 * n, :n] = daq
        jac[n:2 * n, n:2 * n] = dav
        for i, st in enumerate(states):
            if st.depth > z[i]:
                jac[2 * n + i, :n] = -(st.normal @ st.jac) / TRACK_TIME  # dδ/dq_n = -n^T J
        if m:
            f0 = self.rates(t, y)
            for k in range(m):
                step = 1e-7 * max(1.0, abs(float(z[k])))
                yk = y.copy()
                yk[2 * n + k] += step
                jac[:, 2 * n + k] = (self.rates(t, yk) - f0) / step
        return jac

    def _contact_derivatives(self, t: float, torso: TorsoState, qn: np.ndarray,
                             vn: np.ndarray, z: np.ndarray, tau_c: np.ndarray
                             ) -> tuple[np.ndarray, np.ndarray]:
        """d(J_p^T F)/dq_n and d/dv_n, each (n, n), by forward differences.

        Differences of :meth:`evaluate`'s forces only (one evaluation per coordinate), so the
        change of J_p and of the normal with q (the geometric stiffness J_p'^T F) is in.
        """
        n = self.n
        out = np.zeros((n, 2 * n))
        x = np.concatenate([qn, vn])
        for k in range(2 * n):
            step = 1e-7 * max(1.0, abs(float(x[k])))
            xk = x.copy()
            xk[k] += step
            out[:, k] = (self.evaluate(t, torso, xk[:n], xk[n:], z)[0] - tau_c) / step
        return out[:, :n], out[:, n:]

    # -- output -----------------------------------------------------------------------------
    def sample(self, t: float, y: np.ndarray) -> tuple[np.ndarray, list[PairState]]:
        """Accelerations (n,) and pair states at one output sample."""
        n = self.n
        torso = self.torso_state(t, y)
        an = self.rates(t, y)[n:2 * n]
        _, states = self.evaluate(t, torso, y[:n], y[n:2 * n], y[2 * n:])
        return an, states

    def channels(self, t: np.ndarray, y: np.ndarray) -> dict[str, np.ndarray]:
        """Contact channels at the output times (``docs/scenario.md``, contacts)."""
        count = t.size
        out: dict[str, np.ndarray] = {}
        by_surface: dict[str, list[int]] = {}
        for i, (_, s) in enumerate(self.pairs):
            by_surface.setdefault(s.name, []).append(i)
        cols = {name: np.zeros((count, 14)) for name in by_surface}
        for j in range(count):
            _, states = self.sample(float(t[j]), y[:, j])
            for name, idx in by_surface.items():
                deepest = max(idx, key=lambda i: states[i].depth)
                st = states[deepest]
                force = sum((states[i].force for i in idx), np.zeros(3))
                rotvec = pin.log3(st.rotation)
                cols[name][j] = [*force, *st.point, float(np.linalg.norm(force)),
                                 st.depth, float(y[2 * self.n + deepest, j]), *st.centre,
                                 rotvec[1], sum(states[i].fn for i in idx)]
        keys = ("contact_force.x", "contact_force.y", "contact_force.z", "contact_point.x",
                "contact_point.y", "contact_point.z", "contact_force.magnitude", "penetration.n",
                "penetration.max", "surface_pos.x", "surface_pos.y", "surface_pos.z",
                "surface_rot.y", "contact_force.n")
        for name, values in cols.items():
            for c, key in enumerate(keys):
                out[f"{name}.{key}"] = values[:, c].copy()
        if self.seat is not None:
            j = 2 * self.n + len(self.pairs)
            out["seat.rotation.y"] = -y[j].copy()
            out["seat.spring_moment.y"] = np.array([self.seat.moment(float(a), float(b))[0]
                                             for a, b in zip(y[j], y[j + 2], strict=True)])
        return out
