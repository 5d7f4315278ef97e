"""A seat that carries the torso: its kinematics and its equation (:mod:`.system`).

The torso rides on the seatback, which rotates rearward by θ about the recliner pivot; the
pivot moves with the sled (the excitation's translation). θ'' follows from the seat's
equation with the torso's articulated-body inertia (the derivation is in
:mod:`pinneck.physics.contact.system`).
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from pinneck.physics.contact.geometry import rot_y
from pinneck.physics.contact.setup import Seat
from pinneck.physics.excitation import TorsoMotion, TorsoState

#: Rearward rotation is about -Y (X forward, Z up: the top of the seatback moves to -X).
REARWARD = np.array([0.0, -1.0, 0.0])


def seated_torso(seat: Seat, motion: TorsoMotion, sled0: np.ndarray, torso0: np.ndarray,
                 t: float, theta: float, omega: float, theta_dd: float
                 ) -> tuple[TorsoState, np.ndarray]:
    """The torso's free-flyer state on a seat rotated by θ [rad] at rate ω [rad/s].

    Args:
        seat: The seat.
        motion: The excitation (its translation moves the sled; it must not rotate).
        sled0: The excitation's position at t = 0 [m].
        torso0: The torso reference point at t = 0, world frame [m].
        t: Time [s].
        theta: Rearward rotation θ [rad].
        omega: θ' [rad/s].
        theta_dd: θ'' [rad/s²].

    Returns:
        The state (q, v, a in Pinocchio's free-flyer convention: v and a in the torso frame)
        and S, shape (6,): da/dθ''.
    """
    avp = [p.avp(t) for p in motion.translation]
    acc = np.array([x[0] for x in avp])
    vel = np.array([x[1] for x in avp])
    disp = np.array([x[2] for x in avp]) - sled0
    pivot0 = np.asarray(seat.pivot, float)
    rot = rot_y(-theta)
    r = rot @ (torso0 - pivot0)  # pivot to the torso reference point, world frame
    w = REARWARD * omega
    v_o = vel + np.cross(w, r)
    a_p = acc + np.cross(w, np.cross(w, r))
    q = np.concatenate([disp + pivot0 + r, pin.Quaternion(rot).coeffs()])
    v_l, w_l = rot.T @ v_o, rot.T @ w
    a_l = rot.T @ a_p - np.cross(w_l, v_l)  # d/dt of the torso-frame velocity
    s_vec = np.concatenate([rot.T @ np.cross(REARWARD, r), rot.T @ REARWARD])
    a = np.concatenate([a_l, np.zeros(3)]) + s_vec * theta_dd
    return TorsoState(q, np.concatenate([v_l, w_l]), a), s_vec


def seat_moment(seat: Seat, theta: float, omega: float, theta_max: float) -> float:
    """Spring and damping moment on the seatback, rearward positive [N·m]."""
    return -seat.moment(theta, theta_max)[0] - seat.damping * omega


def head_on_seat(point: np.ndarray, force_on_head: np.ndarray, pivot: np.ndarray) -> float:
    """Rearward moment about the pivot of the head's push (-F at the contact point) [N·m]."""
    return float(np.cross(point - pivot, force_on_head)[1])


def seat_terms(model: pin.Model, data: pin.Data, seat: Seat, torso_p: TorsoState,
               s_vec: np.ndarray, qn: np.ndarray, vn: np.ndarray, tau: np.ndarray
               ) -> tuple[float, float]:
    """The seat equation's terms: θ'' = (Q - b) / d, b = S^T I^A (a_p - a_0), d = I_s + S^T I^A S.

    Args:
        model: The full model (free-flyer torso first).
        data: Its data (overwritten).
        seat: The seat (its inertia I_s).
        torso_p: The torso's state with θ'' = 0 (acceleration a_p).
        s_vec: S, shape (6,).
        qn: Neck coordinates, shape (n,).
        vn: Neck rates, shape (n,).
        tau: Generalized forces on the torso's free-flyer coordinates (external forces on
            the occupant other than the seat's: the contacts') and on the neck (tissue,
            muscles, contacts), shape (6 + n,).
    """
    a0 = pin.aba(model, data, np.concatenate([torso_p.q, qn]), np.concatenate([torso_p.v, vn]),
                 tau, pin.Convention.LOCAL)[:6].copy()
    inertia = data.Yaba[1]  # LOCAL convention: the torso's, in the torso frame
    return (float(s_vec @ inertia @ (torso_p.a - a0)),
            float(seat.inertia + s_vec @ inertia @ s_vec))
