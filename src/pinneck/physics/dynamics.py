"""Hybrid forward dynamics: the torso's motion is prescribed, the neck's is not.

The seed (section 11.1) notes that prescribing some coordinates turns their equations into
algebraic ones for the forces that drive them. Here the torso's six free-flyer coordinates are
prescribed and the neck's are integrated. The fast path uses two passes of Pinocchio's
articulated-body algorithm (ABA):

1. ABA with zero torso wrench gives the torso acceleration a0 the system would have if the
   torso were free, and leaves the torso's articulated-body inertia IA in ``data``;
2. the torso wrench that produces the prescribed acceleration is f = IA (a_torso - a0), since
   the root of an articulated body obeys f = IA a + p (Featherstone, *Rigid Body Dynamics
   Algorithms*, 2008, §7.2); ABA with that wrench gives the neck's accelerations.

This is exact for a translating *and* rotating torso (no gravity trick). The slow,
obviously-correct twin :meth:`HybridDynamics.reference_accelerations` partitions the joint-space
mass matrix instead (CRBA + RNEA); tests check that the two agree.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from pinneck.occupant.model import NeckModel, chain_equivalent
from pinneck.occupant.seed_tables import STANDARD_GRAVITY
from pinneck.physics.excitation import TorsoState

_LOCAL = pin.Convention.LOCAL


def prescribed_base_aba(model: pin.Model, data: pin.Data, q: np.ndarray, v: np.ndarray,
                        tau: np.ndarray, base_acceleration: np.ndarray) -> np.ndarray:
    """Forward dynamics of a free-flyer tree whose base acceleration is prescribed.

    Two ABA passes (module docstring). Works for any Pinocchio model whose joint 1 is a free
    flyer, e.g. the example-robot-data robots the tests check it on.

    Args:
        model: Pinocchio model, joint 1 a free flyer.
        data: Its data (overwritten).
        q: Configuration, shape (nq,).
        v: Velocity, shape (nv,); v[:6] is the base's spatial velocity in its own frame.
        tau: Joint forces, shape (nv,); tau[:6] is overwritten with the base wrench found.
        base_acceleration: Prescribed base acceleration (d v[:6]/dt), shape (6,).

    Returns:
        The joint-space acceleration, shape (nv,), with ``[:6] == base_acceleration``; it is
        ``data.ddq`` (copy it before the next call).
    """
    tau[:6] = 0.0
    a0 = pin.aba(model, data, q, v, tau, _LOCAL)
    # In the LOCAL convention data.Yaba[1] is the base's articulated-body inertia in the base
    # frame, the frame of the free flyer's velocity and wrench.
    tau[:6] = data.Yaba[1] @ (base_acceleration - a0[:6])
    return pin.aba(model, data, q, v, tau, _LOCAL)


def fixed_base_equivalent(model: pin.Model) -> pin.Model:
    """The tree without its free-flyer base: joint 1's body becomes the universe.

    The children of joint 1 hang from the universe with the same placements; the q and v
    layouts are those of the full model without the base's first 7 and 6 entries. Used for
    the fast path of a torso that does not rotate (:meth:`HybridDynamics.accelerations`).

    Args:
        model: Pinocchio model whose joint 1 is a free flyer.

    Returns:
        A new model (its gravity is overwritten per call by the fast path).
    """
    out = pin.Model()
    out.name = model.name + "_fixed_base"
    new_id = {1: 0}
    for jid in range(2, model.njoints):
        parent = new_id[model.parents[jid]]
        cur = out.addJoint(parent, model.joints[jid], model.jointPlacements[jid],
                           model.names[jid])
        out.appendBodyToJoint(cur, model.inertias[jid], pin.SE3.Identity())
        new_id[jid] = cur
    out.gravity = model.gravity
    return out


class HybridDynamics:
    """Neck accelerations for a prescribed torso motion.

    Args:
        neck: The loaded model (its Pinocchio model is copied, not modified).
        gravity: Whether gravity (-Z, 9.80665 m/s²) acts.

    Pinocchio reuses ``data`` between calls: every array this class returns is a copy.
    """

    def __init__(self, neck: NeckModel, *, gravity: bool = True) -> None:
        self.neck = neck
        self.model = pin.Model(neck.model)
        self.model.gravity = pin.Motion(np.array([0.0, 0.0, -STANDARD_GRAVITY if gravity
                                                  else 0.0, 0.0, 0.0, 0.0]))
        self.data = self.model.createData()
        self.chain_model = chain_equivalent(neck)
        self.chain_model.gravity = self.model.gravity
        self.chain_data = self.chain_model.createData()
        self.n = self.model.nv - 6
        self._q = pin.neutral(self.model)
        self._v = np.zeros(self.model.nv)
        self._tau = np.zeros(self.model.nv)
        # Fast path for a torso that does not rotate (see _accelerations_of).
        self.fixed_model = fixed_base_equivalent(self.model)
        self.fixed_data = self.fixed_model.createData()
        self._g_world = tuple(float(x) for x in self.model.gravity.linear)
        self._fixed_gravity = self.fixed_model.gravity  # a reference into the model
        self._fixed_gravity_np = self._fixed_gravity.np  # its 6 numbers, as a view
        # Hot-path buffers: the torso state (q 7, v 6, a 6) and views into Pinocchio's data
        # (stable for the data's lifetime), so that the right-hand side copies nothing twice.
        self._torso = np.zeros(19)
        self._tq, self._tv, self._ta = self._torso[:7], self._torso[7:13], self._torso[13:]
        self._rotating = False
        self._torso_token: object = None
        self._tau_neck = self._tau[6:]
        self._tau_base = self._tau[:6]
        self._yaba1 = self.data.Yaba[1]
        self._ddq = self.data.ddq
        self._da = np.zeros(6)

    def _load(self, torso: TorsoState, qn: np.ndarray, vn: np.ndarray) -> None:
        self._q[:7] = torso.q
        self._q[7:] = qn
        self._v[:6] = torso.v
        self._v[6:] = vn

    def accelerations(self, torso: TorsoState, qn: np.ndarray, vn: np.ndarray,
                      tau_n: np.ndarray) -> np.ndarray:
        """Neck accelerations, shape (n,), by two ABA passes (the fast path).

        Args:
            torso: Prescribed torso state at this time.
            qn: Neck coordinates, shape (n,) [m, rad].
            vn: Neck rates, shape (n,) [m/s, rad/s].
            tau_n: Generalized forces on the neck coordinates, shape (n,) [N, N·m].
        """
        return self._accelerations_of(torso.q, torso.v, torso.a, qn, vn, tau_n)

    def _accelerations_of(self, tq: np.ndarray, tv: np.ndarray, ta: np.ndarray,
                          qn: np.ndarray, vn: np.ndarray, tau_n: np.ndarray) -> np.ndarray:
        """:meth:`accelerations` from the torso's (q, v, a) arrays; a new array (n,)."""
        self._torso[:7] = tq
        self._torso[7:13] = tv
        self._torso[13:] = ta
        self._torso_loaded(None)
        self._tau_neck[:] = tau_n
        return self._neck_accelerations(qn, vn)

    def fast_accelerations(self, torso_values: tuple[float, ...], qn: np.ndarray,
                           vn: np.ndarray, tau_n: np.ndarray) -> np.ndarray:
        """Neck accelerations, shape (n,): the integrator's hot path.

        The same values as :meth:`accelerations`, with the torso state passed as plain floats.

        Args:
            torso_values: The torso state as 19 floats, q (7), v (6), a (6), as
                :meth:`TorsoMotion.state_values` gives them. It is loaded only when another
                tuple object is passed than the last time: pass the same tuple again for the
                same time.
            qn: Neck coordinates, shape (n,) [m, rad].
            vn: Neck rates, shape (n,) [m/s, rad/s].
            tau_n: Generalized forces on the neck coordinates, shape (n,) [N, N·m].

        Returns:
            A new array.
        """
        if torso_values is not self._torso_token:
            self._set_torso(torso_values)
        self._tau_neck[:] = tau_n
        return self._neck_accelerations(qn, vn)

    def _set_torso(self, values: tuple[float, ...]) -> None:
        """Load the torso state (19 floats: q, v, a, see TorsoMotion.state_values)."""
        self._torso[:] = values
        self._torso_loaded(values)

    def _torso_loaded(self, token: object) -> None:
        self._torso_token = token
        tq, tv, ta = self._tq, self._tv, self._ta
        self._rotating = not (tv[3] == 0.0 and tv[4] == 0.0 and tv[5] == 0.0)
        if self._rotating:
            self._q[:7] = tq
            self._v[:6] = tv
            return
        # A torso that does not rotate at this instant (angular velocity exactly zero) is an
        # accelerating frame without Coriolis or centrifugal terms: the neck moves as on a
        # fixed base under the apparent gravity g - a_torso (the torso's angular acceleration
        # is the angular part of the base acceleration). One ABA on the fixed-base twin
        # (fixed_base_equivalent) then gives exactly the two-pass result.
        qx, qy, qz, qw = tq[3], tq[4], tq[5], tq[6]
        gx, gy, gz = self._g_world
        if qx == 0.0 and qy == 0.0 and qz == 0.0:
            lx, ly, lz = gx, gy, gz
        else:  # R^T g with R the torso's rotation (unit quaternion)
            xx, yy, zz = qx * qx, qy * qy, qz * qz
            xy, xz, yz = qx * qy, qx * qz, qy * qz
            wx, wy, wz = qw * qx, qw * qy, qw * qz
            lx = (1 - 2 * (yy + zz)) * gx + 2 * (xy + wz) * gy + 2 * (xz - wy) * gz
            ly = 2 * (xy - wz) * gx + (1 - 2 * (xx + zz)) * gy + 2 * (yz + wx) * gz
            lz = 2 * (xz + wy) * gx + 2 * (yz - wx) * gy + (1 - 2 * (xx + yy)) * gz
        # model.gravity is minus the base's spatial acceleration (Pinocchio's convention)
        self._fixed_gravity_np[:] = (lx - ta[0], ly - ta[1], lz - ta[2], -ta[3], -ta[4],
                                     -ta[5])

    def _neck_accelerations(self, qn: np.ndarray, vn: np.ndarray) -> np.ndarray:
        """The hot path: neck accelerations for the loaded torso and ``tau_neck``.

        A non-rotating torso takes one ABA on the fixed-base twin; a rotating one the two ABA
        passes of :func:`prescribed_base_aba`, written here with preallocated buffers.

        Returns:
            A new array of shape (n,).
        """
        if not self._rotating:
            return pin.aba(self.fixed_model, self.fixed_data, qn, vn, self._tau_neck, _LOCAL)
        q, v, tau = self._q, self._v, self._tau
        q[7:] = qn
        v[6:] = vn
        self._tau_base[:] = 0.0
        pin.aba(self.model, self.data, q, v, tau, _LOCAL)
        # In the LOCAL convention data.Yaba[1] is the torso's articulated-body inertia in the
        # torso frame, the frame of the free flyer's velocity and wrench.
        np.subtract(self._ta, self._ddq[:6], out=self._da)
        np.dot(self._yaba1, self._da, out=self._tau_base)
        return pin.aba(self.model, self.data, q, v, tau, _LOCAL)[6:]

    def reference_accelerations(self, torso: TorsoState, qn: np.ndarray, vn: np.ndarray,
                                tau_n: np.ndarray) -> np.ndarray:
        """Neck accelerations by partitioning the mass matrix (slow, independent twin).

        Solves M_nn a_n = tau_n - b_n with b = RNEA(q, v, [a_torso, 0]).
        """
        self._load(torso, qn, vn)
        acc = np.zeros(self.model.nv)
        acc[:6] = torso.a
        b = pin.rnea(self.model, self.data, self._q, self._v, acc).copy()
        mass = pin.crba(self.model, self.data, self._q)
        mass = np.triu(mass) + np.triu(mass, 1).T
        return np.linalg.solve(mass[6:, 6:], tau_n - b[6:])

    def acceleration_jacobians(self, torso: TorsoState, qn: np.ndarray, vn: np.ndarray,
                               an: np.ndarray, dtau_dq: np.ndarray,
                               dtau_dv: np.ndarray, *, extra: np.ndarray | None = None
                               ) -> tuple[np.ndarray, ...]:
        """Partial derivatives of the neck accelerations, each of shape (n, n).

        With the torso's acceleration prescribed, RNEA(q, v, a) = tau gives
        M_nn da_n = dtau - dRNEA_n, so da_n/dq_n = M_nn^-1 (dtau/dq_n - dRNEA_n/dq_n) and
        likewise for v_n (Carpentier and Mansard, RSS 2018, for the RNEA derivatives).

        Args:
            torso: Prescribed torso state.
            qn: Neck coordinates, shape (n,).
            vn: Neck rates, shape (n,).
            an: Neck accelerations at (qn, vn), shape (n,).
            dtau_dq: d(tissue force)/dq_n, shape (n,) (diagonal) or (n, n).
            dtau_dv: d(tissue force)/dv_n, shape (n,) (diagonal) or (n, n).
            extra: d(generalized force)/d(other states), shape (n, m): then a third block,
                M_nn^-1 extra, is returned (the viscoelastic arms' states).
        """
        self._load(torso, qn, vn)
        acc = np.concatenate([torso.a, an])
        data = self.chain_data  # exact derivatives need 1-DOF joints: see chain_equivalent
        pin.computeRNEADerivatives(self.chain_model, data, self._q, self._v, acc)
        mass = data.M[6:, 6:]
        mass = np.triu(mass) + np.triu(mass, 1).T
        dq = -data.dtau_dq[6:, 6:]
        dv = -data.dtau_dv[6:, 6:]
        dq = dq + (np.diag(dtau_dq) if np.ndim(dtau_dq) == 1 else dtau_dq)
        dv = dv + (np.diag(dtau_dv) if np.ndim(dtau_dv) == 1 else dtau_dv)
        blocks = [dq, dv] if extra is None else [dq, dv, extra]
        sol = np.linalg.solve(mass, np.hstack(blocks))
        if extra is None:
            return sol[:, : self.n], sol[:, self.n:]
        return sol[:, : self.n], sol[:, self.n:2 * self.n], sol[:, 2 * self.n:]

    def static_load(self, qn: np.ndarray | None = None,
                    torso_q: np.ndarray | None = None) -> np.ndarray:
        """Generalized forces that hold the neck still, torso at rest, shape (n,).

        This is the tissue preload of the start posture: with it, t = 0 is an equilibrium.

        Args:
            qn: Neck coordinates of the posture, shape (n,); default upright (zeros).
            torso_q: Torso configuration, shape (7,); default the neutral (upright) one.
        """
        q = pin.neutral(self.model)
        if torso_q is not None:
            q[:7] = torso_q
        if qn is not None:
            q[7:] = qn
        zero = np.zeros(self.model.nv)
        return pin.rnea(self.model, self.data, q, zero, zero)[6:].copy()

    def torso_wrench(self, torso: TorsoState, qn: np.ndarray, vn: np.ndarray,
                     an: np.ndarray) -> np.ndarray:
        """Wrench on the torso that drives the prescribed motion, torso frame, shape (6,)."""
        self._load(torso, qn, vn)
        acc = np.concatenate([torso.a, an])
        return pin.rnea(self.model, self.data, self._q, self._v, acc)[:6].copy()

    def joint_loads(self, torso: TorsoState, qn: np.ndarray, vn: np.ndarray,
                    an: np.ndarray, fext: pin.StdVec_Force | None = None) -> np.ndarray:
        """Load on the upper body of each connection, lower body's frame, at the joint.

        Returns:
            Array (n_connections, 6): force [N] then moment [N·m] (about the upper body's
            reference point), in the axes of the joint frame on the lower body. It is the
            whole wrench the lower body exerts through the joint: the tissue load, plus
            reactions along any locked component. ``fext``: external forces on the bodies
            (contacts, joint-local frames, as Pinocchio's), which the joints do not carry.
        """
        self._load(torso, qn, vn)
        acc = np.concatenate([torso.a, an])
        if fext is None:
            pin.rnea(self.model, self.data, self._q, self._v, acc)
        else:
            pin.rnea(self.model, self.data, self._q, self._v, acc, fext)
        out = np.empty((len(self.neck.connections), 6))
        for i, c in enumerate(self.neck.connections):
            f = self.data.f[c.joint_id]
            # Axes of the joint's frame on the lower body (its URDF <origin>): the lower
            # body's own axes whenever that origin has no rotation, as in the bundled models.
            rot = self.model.jointPlacements[c.joint_id].rotation.T @ self.data.liMi[
                c.joint_id].rotation
            out[i, :3] = rot @ f.linear
            out[i, 3:] = rot @ f.angular
        return out
