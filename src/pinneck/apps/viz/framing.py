"""Which way to look at an event and how much of it to show.

The view is sagittal (from the subject's right, the face to the right) for a frontal or rear
pulse and frontal for a side pulse: the one that sees the head's largest excursion, chosen from
the torso's peak acceleration along X and Y. The frame is the box, in that view, swept by the
head (and jaw, helmet) and the neck over the whole event, every vertex at every frame (a
subsample let the chin at maximum flexion out of the view), with the top of the torso below it:
the fixed frame of the pose sequence (every panel at one scale and place relative to T1). The
replay and the video use a window as large as the model's largest instant that moves with the
event (:mod:`pinneck.apps.viz.tracking`), built on the same per-frame boxes (:func:`screen_boxes`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from pinneck.apps.viz.anatomy import Part
from pinneck.apps.viz.render2d import FRONTAL, SAGITTAL, VIEWS, View
from pinneck.apps.viz.results import Run
from pinneck.exceptions import InputError

VIEW_CHOICES = ("auto", *VIEWS)
#: Part of the torso kept in the frame below T1 [m].
TORSO_IN_FRAME = 0.05


def choose_view(runs: list[Run], view: str = "auto") -> View:
    """The view of ``view`` (``"sagittal"``, ``"frontal"``), or the one the pulse calls for.

    Raises:
        InputError: ``view`` is not one of :data:`VIEW_CHOICES`.
    """
    if view not in VIEW_CHOICES:
        raise InputError("--view", None, view, ", ".join(VIEW_CHOICES))
    if view != "auto":
        return VIEWS[view]
    peak = np.zeros(3)
    for run in runs:
        acc = run.vector("t1", "acc")
        acc = run.vector("torso", "acc") if acc is None else acc
        if acc is not None:
            peak = np.maximum(peak, np.max(np.abs(acc), axis=0))
    return FRONTAL if peak[1] > peak[0] else SAGITTAL


@dataclass(frozen=True)
class Frame:
    """A rectangle of the view plane.

    Attributes:
        centre: World point at its centre (on the model's mid-plane) [m].
        width: Width [m].
        height: Height [m].
    """

    centre: np.ndarray
    width: float
    height: float

    def fit(self, aspect: float, reserve: float = 0.0) -> tuple[float, float]:
        """Width and height [m] of the smallest ``aspect`` (width/height) box holding it.

        Args:
            aspect: Width / height of the box.
            reserve: Share of the box's height kept free below the frame (0 to <1), e.g. for
                a control bar drawn over the picture's bottom.
        """
        height = max(self.height / (1.0 - reserve), self.width / aspect)
        return aspect * height, height


def _hull(vertices: np.ndarray) -> np.ndarray:
    """The vertices on the convex hull (the only ones that can bound a projection) [m]."""
    from scipy.spatial import ConvexHull, QhullError  # (0.2 s to import, on first use)

    try:
        return vertices[ConvexHull(vertices).vertices]
    except (QhullError, ValueError):  # flat or too few points: keep them all
        return vertices


def screen_boxes(parts: list[Part], poses: dict[str, np.ndarray], view: View,
                 torso: float = TORSO_IN_FRAME) -> tuple[np.ndarray, np.ndarray]:
    """Per-frame screen box (lo, hi), each (n, 2) [m], of the drawn model.

    The head, jaw, helmet, neck at every frame (every vertex of each part's convex hull: a
    subsample cut off the chin) and the top ``torso`` [m] of the torso at its first pose (the
    view follows T1, so the torso's top barely moves).
    """
    n = max((len(p) for p in poses.values()), default=0)
    lo = np.full((n, 2), np.inf)
    hi = np.full((n, 2), -np.inf)
    for part in parts:
        pose = poses.get(part.link)
        if pose is None:
            continue
        v = part.mesh.vertices
        if part.link == "torso":
            top = v[:, 2].max()
            v = v[v[:, 2] > top - torso]
            pose = np.repeat(pose[:1], n, axis=0)
        v = _hull(v)
        # screen (f, 2, v) = (P R_f) v^T + P t_f, P the view's (right, up) rows: two small
        # matrix products per frame instead of every vertex in the world
        axes = np.array([view.right, view.up], dtype=float)
        screen = np.matmul(axes @ pose[:, :3, :3], v.T) + (pose[:, :3, 3] @ axes.T)[:, :, None]
        lo = np.minimum(lo, screen.min(axis=2))
        hi = np.maximum(hi, screen.max(axis=2))
    return lo, hi


def event_frame(parts: list[Part], poses: dict[str, np.ndarray], view: View,
                margin: float = 0.002) -> Frame:
    """The box swept by the head and neck over all frames, plus the torso's top.

    Args:
        parts: The anatomical parts.
        poses: Link -> poses over the frames (n, 4, 4) [m] (see :func:`.motion.link_poses`).
        view: The view (orthographic).
        margin: Added on every side [m].
    """
    lo, hi = screen_boxes(parts, poses, view)
    if not len(lo) or not np.all(np.isfinite(lo)):
        return Frame(np.zeros(3), 0.6, 0.6)
    lo, hi = lo.min(axis=0) - margin, hi.max(axis=0) + margin
    mid = 0.5 * (lo + hi)
    centre = mid[0] * np.asarray(view.right, float) + mid[1] * np.asarray(view.up, float)
    return Frame(centre, float(hi[0] - lo[0]), float(hi[1] - lo[1]))
