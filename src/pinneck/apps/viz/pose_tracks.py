"""Animation tracks of link poses for meshcat, with every frame's quaternion in one call.

meshcat's ``AnimationFrameVisualizer.set_transform`` turns each 4x4 pose into a quaternion
with its own eigen-decomposition (``quaternion_from_matrix``: about 50 µs), 3 300 times for
the main job's replay. :func:`quaternions` makes the same symmetric matrices and solves them
in one stacked ``numpy.linalg.eigh`` call (the same LAPACK routine on the same numbers), and
:func:`add_pose_track` fills the clip's position and quaternion tracks as ``set_transform``
frame by frame would.
"""

from __future__ import annotations

from typing import Any

import numpy as np


def quaternions(poses: np.ndarray) -> np.ndarray:
    """Quaternions (n, 4) as three.js orders them (x, y, z, w) of poses (n, 4, 4).

    The computation of meshcat's ``transformations.quaternion_from_matrix`` (the eigenvector
    of the largest eigenvalue of Bar-Itzhack's matrix K, w >= 0), for all poses at once.
    """
    m = np.asarray(poses, dtype=np.float64)[:, :4, :4]
    m00, m01, m02 = m[:, 0, 0], m[:, 0, 1], m[:, 0, 2]
    m10, m11, m12 = m[:, 1, 0], m[:, 1, 1], m[:, 1, 2]
    m20, m21, m22 = m[:, 2, 0], m[:, 2, 1], m[:, 2, 2]
    k = np.zeros((len(m), 4, 4))
    k[:, 0, 0] = m00 - m11 - m22
    k[:, 1, 0], k[:, 1, 1] = m01 + m10, m11 - m00 - m22
    k[:, 2, 0], k[:, 2, 1], k[:, 2, 2] = m02 + m20, m12 + m21, m22 - m00 - m11
    k[:, 3, 0], k[:, 3, 1], k[:, 3, 2], k[:, 3, 3] = m21 - m12, m02 - m20, m10 - m01, \
        m00 + m11 + m22
    k /= 3.0
    w, v = np.linalg.eigh(k)
    q = v[np.arange(len(m)), :, np.argmax(w, axis=1)][:, [3, 0, 1, 2]]  # (w, x, y, z)
    q[q[:, 0] < 0.0] *= -1.0
    return q[:, [1, 2, 3, 0]]


def add_pose_track(animation: Any, vis: Any, path: str, poses: np.ndarray) -> None:
    """Key frame i of ``path`` at ``poses[i]`` (4x4), as ``at[path].set_transform`` would.

    Args:
        animation: The :class:`meshcat.animation.Animation`.
        vis: The visualizer the paths are relative to.
        path: The object's path.
        poses: One pose per frame (n, 4, 4).
    """
    clip = animation.at_frame(vis, 0)[path].get_clip()
    quats = quaternions(poses)
    for i in range(len(poses)):
        clip.set_property(i, "position", "vector3", list(poses[i, :3, 3]))
        clip.set_property(i, "quaternion", "quaternion", list(quats[i]))
