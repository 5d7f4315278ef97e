"""The channels of a run computed by the compiled core (twin of :mod:`pinneck.physics.channels`).

:func:`channel_rows` makes the one call into C++ (the kinematics of every frame, the inverse
dynamics of the joint loads and the muscle moment, sample by sample, the GIL released); the
samples flagged "light" (the high-rate grid's, where the criteria read only the head
acceleration and the joint loads) get only those. :func:`channels_from_rows` names the
columns as :func:`~pinneck.physics.channels.compute_channels` does,
:func:`criteria_from_rows` as :func:`~pinneck.physics.channels.criteria_channels` does, and
:func:`channels` is the two in one (``tests/test_core.py`` holds it to compute_channels).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from pinneck.occupant.model import COMPONENTS
from pinneck.physics import core

if TYPE_CHECKING:  # pragma: no cover
    from pinneck.physics.simulate import NeckSystem

_XYZ = ("x", "y", "z")


@dataclass(frozen=True)
class Layout:
    """Where each frame's 18 numbers start in a row of :func:`channel_rows` (frame index)."""

    frames: dict[str, int]  # "<body>:com", "<body>:body" or a point label -> frame index
    joints: np.ndarray  # frame's parent joint, (F,)
    placements: np.ndarray  # frame placement in its joint, (4F, 4)
    loads: np.ndarray  # the connections' joint ids, (C,)

    @property
    def base(self) -> int:
        """Column of the head's rotation relative to the torso (then muscles, loads)."""
        return 18 * len(self.frames)


def layout(system: NeckSystem) -> Layout:
    """The frames of the channels, in compute_channels' order."""
    neck, model = system.neck, system.dynamics.model
    frames: list[tuple[str, int]] = []
    for b in neck.bodies:
        frames += [(b.name + ":com", b.com_frame_id), (b.name + ":body", b.frame_id)]
    frames += list(neck.points.items())
    return Layout({name: k for k, (name, _) in enumerate(frames)},
                  np.array([model.frames[fid].parentJoint for _, fid in frames], dtype=np.int32),
                  np.vstack([model.frames[fid].placement.homogeneous for _, fid in frames]),
                  np.array([c.joint_id for c in neck.connections], dtype=np.int32))


def channel_rows(system: NeckSystem, t: np.ndarray, y: np.ndarray, *,
                 light: np.ndarray | None = None) -> tuple[Layout, np.ndarray]:
    """The core's rows of numbers at ``t`` (one per sample) and their layout.

    Args:
        system: A system :func:`pinneck.physics.core.unsupported` accepts.
        t: Output times, shape (N,) [s].
        y: States [q_n; v_n] at those times, shape (2n, N).
        light: Boolean flags, shape (N,): the samples at which only the head (mass centre)
            kinematics and the joint loads are computed (the others' columns stay 0; the
            first sample is always computed in full). None: every sample in full.
    """
    lay = layout(system)
    t_end = float(np.max(t))
    built = core.BUILT.get(system)
    # solve()'s core covers its run's end (its activation table, build's t_end); a call by
    # hand, or past that end, builds its own
    compiled = built[1] if built is not None and built[0] >= t_end else core.build(
        system, t_end=t_end)
    flags = (np.zeros(0, dtype=np.int32) if light is None
             else np.asarray(light, dtype=np.int32).reshape(-1))
    rows = compiled.channels(np.asarray(t, dtype=float), np.asarray(y, dtype=float),
                             lay.joints, lay.placements, lay.frames["torso:body"],
                             lay.frames["head:body"], lay.loads, flags,
                             np.array([lay.frames["head:com"]], dtype=np.int32))
    return lay, np.asarray(rows)


def channels_from_rows(system: NeckSystem, lay: Layout, rows: np.ndarray, y: np.ndarray
                       ) -> dict[str, np.ndarray]:
    """Every channel (compute_channels' names and order) from rows computed in full.

    Args:
        system: The system of the rows.
        lay: Their layout (:func:`channel_rows`).
        rows: Rows of samples computed in full, shape (N, columns).
        y: The states of those samples, shape (2n, N).
    """
    neck, n = system.neck, system.n
    out: dict[str, np.ndarray] = {}

    def put(name: str, block: np.ndarray, axes: tuple[str, ...] = _XYZ) -> None:
        for k, ax in enumerate(axes):
            out[f"{name}.{ax}"] = block[:, k].copy()

    index = lay.frames
    for b in neck.bodies:
        m, r = 18 * index[b.name + ":com"], 18 * index[b.name + ":body"]
        put(f"{b.name}.pos", rows[:, m:m + 3])
        put(f"{b.name}.vel", rows[:, m + 3:m + 6])
        put(f"{b.name}.acc", rows[:, m + 6:m + 9])
        put(f"{b.name}.rot", rows[:, r + 9:r + 12])
        put(f"{b.name}.angvel", rows[:, r + 12:r + 15])
        put(f"{b.name}.angacc", rows[:, r + 15:r + 18])
    for label in neck.points:
        p = 18 * index[label]
        put(f"{label}.pos", rows[:, p:p + 3])
        put(f"{label}.vel", rows[:, p + 3:p + 6])
        put(f"{label}.acc", rows[:, p + 6:p + 9])
    base = lay.base
    put("head_rel_torso.rot", rows[:, base:base + 3])
    if system.muscles is not None:
        put("muscles.moment", rows[:, base + 3:base + 6])
    count = rows.shape[0]
    for k, c in enumerate(neck.connections):
        cols = [COMPONENTS.index(comp) for comp in c.components]
        q = np.zeros((count, 6))
        qd = np.zeros((count, 6))
        q[:, cols] = y[:n][c.v_slice].T
        qd[:, cols] = y[n:][c.v_slice].T
        put(f"{c.name}.q", q, COMPONENTS)
        put(f"{c.name}.qd", qd, COMPONENTS)
        put(f"{c.name}.force", rows[:, base + 6 + 6 * k:base + 9 + 6 * k])
        put(f"{c.name}.moment", rows[:, base + 9 + 6 * k:base + 12 + 6 * k])
    return out


def criteria_from_rows(system: NeckSystem, lay: Layout, rows: np.ndarray
                       ) -> dict[str, np.ndarray]:
    """criteria_channels' channels (``head.acc``, then every joint's force and moment).

    Args:
        system: The system of the rows.
        lay: Their layout (:func:`channel_rows`).
        rows: Rows, full or light, shape (N, columns).
    """
    m = 18 * lay.frames["head:com"] + 6
    out = {f"head.acc.{ax}": rows[:, m + k].copy() for k, ax in enumerate(_XYZ)}
    base = lay.base + 6
    for k, c in enumerate(system.neck.connections):
        for q, off in (("force", 0), ("moment", 3)):
            for i, ax in enumerate(_XYZ):
                out[f"{c.name}.{q}.{ax}"] = rows[:, base + 6 * k + off + i].copy()
    return out


def channels(system: NeckSystem, t: np.ndarray, y: np.ndarray) -> dict[str, np.ndarray]:
    """Every channel at the output times, computed by the core (twin of compute_channels).

    The same names, order, units and frames as :func:`pinneck.physics.channels.compute_channels`
    (tests hold the two together).

    Args:
        system: A system :func:`pinneck.physics.core.unsupported` accepts.
        t: Output times, shape (N,) [s].
        y: States [q_n; v_n] at those times, shape (2n, N).
    """
    if t.size == 0:
        return {}
    lay, rows = channel_rows(system, t, y)
    return channels_from_rows(system, lay, rows, y)
