"""Poses of the drawn links over time, from a run's channels and its URDF.

A body's channels give its mass-centre position ``pos`` and the rotation vector ``rot`` of its
orientation relative to the initial one (world frame). With the initial orientation ``R0`` taken
from the URDF rest pose (identity in the upright bundled models), the body frame is
``R(t) = Exp(rot(t)) R0`` and its origin is ``pos(t) - R(t) com_local``. A drawn link without
channels (a helmet shell fixed to the head, say) follows its nearest ancestor with channels,
rigidly, as in the rest pose; a link with no such ancestor stays at its rest pose.
"""

from __future__ import annotations

import numpy as np

from pinneck.apps.viz.results import Run
from pinneck.apps.viz.urdf_visuals import ModelVisuals
from pinneck.exceptions import InputError


def frame_times(runs: list[Run], fps: float | None, max_frames: int = 20000) -> np.ndarray:
    """Animation frame times common to several runs.

    Args:
        runs: The runs shown together.
        fps: Frames per simulated second [1/s]; ``None`` keeps the finest sample spacing.
        max_frames: Upper bound on the number of frames (decimate beyond it).

    Returns:
        Increasing frame times [s], from the earliest start to the latest end.

    Raises:
        InputError: ``fps`` is not positive.
    """
    start = min(float(r.time[0]) for r in runs)
    end = max(float(r.time[-1]) for r in runs)
    if fps is None:
        dt = min(float(np.median(np.diff(r.time))) for r in runs)
    elif fps <= 0:
        raise InputError("--fps", None, fps, "a positive number of frames per simulated second")
    else:
        dt = 1.0 / fps
    dt = max(dt, (end - start) / max(max_frames - 1, 1))
    n = int(np.floor((end - start) / dt + 1e-9)) + 1
    return start + dt * np.arange(n)


def _interp(t: np.ndarray, times: np.ndarray, values: np.ndarray) -> np.ndarray:
    return np.column_stack([np.interp(t, times, values[:, k]) for k in range(values.shape[1])])


def _body_poses(run: Run, body: str, t: np.ndarray, com: np.ndarray, r0: np.ndarray) -> np.ndarray:
    pos = _interp(t, run.time, run.vector(body, "pos"))  # type: ignore[arg-type]
    rotvec = _interp(t, run.time, run.vector(body, "rot"))  # type: ignore[arg-type]
    from scipy.spatial.transform import Rotation  # (SciPy's spatial: 0.2 s, on first use)

    rot = Rotation.from_rotvec(rotvec).as_matrix() @ r0
    poses = np.tile(np.eye(4), (len(t), 1, 1))
    poses[:, :3, :3] = rot
    poses[:, :3, 3] = pos - rot @ com
    return poses


def link_poses(run: Run, model: ModelVisuals, t: np.ndarray, follow: str = "none"
               ) -> dict[str, np.ndarray]:
    """World poses of every drawn link at the frame times.

    Args:
        run: The run.
        model: Its URDF visuals (from ``run.urdf_path``).
        t: Frame times [s] (clamped to the run's time range).
        follow: Remove the translation of ``"t1"`` or ``"torso"`` (see :func:`follow_shift`),
            or ``"none"``.

    Returns:
        Link name -> poses, shape (len(t), 4, 4) [m].
    """
    shift = follow_shift(run, follow, t)
    bodies = set(run.bodies)
    cache: dict[str, np.ndarray] = {}

    def pose(link: str) -> np.ndarray:
        if link in cache:
            return cache[link]
        rest = model.rest.get(link, np.eye(4))
        if link in bodies:
            com = model.com_local.get(link, np.zeros(3))
            cache[link] = _body_poses(run, link, t, com, rest[:3, :3])
            return cache[link]
        ancestor = model.parents.get(link)
        while ancestor is not None and ancestor not in bodies:
            ancestor = model.parents.get(ancestor)
        if ancestor is None:
            cache[link] = np.tile(rest, (len(t), 1, 1))
        else:
            offset = np.linalg.inv(model.rest[ancestor]) @ rest
            cache[link] = pose(ancestor) @ offset
        return cache[link]

    out = {link: pose(link).copy() for link in model.links}
    for poses in out.values():
        poses[:, :3, 3] -= shift
    return out


#: What the view can follow (its translation is removed from every pose).
FOLLOW = ("t1", "torso", "none")


def follow_shift(run: Run, follow: str, t: np.ndarray | None = None) -> np.ndarray:
    """Translation to remove so the view follows a point: ``ref(t) - ref(t0)`` [m], (n, 3).

    Args:
        run: The run.
        follow: ``"t1"`` (the T1 point; the torso mass centre when T1 has no channels),
            ``"torso"`` (torso mass centre) or ``"none"`` (world frame: zeros).
        t: Times [s] (all samples when ``None``).

    Returns:
        The shift at each time; zeros when the reference has no channels.

    Raises:
        InputError: ``follow`` is not one of :data:`FOLLOW`.
    """
    if follow not in FOLLOW:
        raise InputError("--follow", None, follow, ", ".join(FOLLOW))
    times = run.time if t is None else t
    ref = None
    if follow == "t1":
        ref = run.vector("t1", "pos")
    if follow in ("t1", "torso") and ref is None:
        ref = run.vector("torso", "pos")
    if ref is None:
        return np.zeros((len(times), 3))
    ref = ref - ref[0]
    return ref if t is None else _interp(t, run.time, ref)


def head_path(run: Run, t: np.ndarray | None = None, follow: str = "none") -> np.ndarray | None:
    """Head mass-centre positions (n, 3) [m] at ``t`` (all samples when ``None``), or ``None``.

    ``follow`` removes a reference translation as in :func:`follow_shift`.
    """
    pos = run.vector("head", "pos")
    if pos is None:
        return None
    pos = pos - follow_shift(run, follow)
    return pos if t is None else _interp(t, run.time, pos)
