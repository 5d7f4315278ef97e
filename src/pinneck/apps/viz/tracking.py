"""A view that follows the event: a fixed-size window whose centre moves as little as it must.

A fixed view that holds the whole model over the whole event (:func:`.framing.event_frame`) must
be as tall as the head's sweep: in the main job the head goes from upright (its top 294 mm above
T1) to full flexion (the chin 89 mm below T1), a 383 mm sweep, although the model at any one
instant (the head's top to 35 mm below T1) is at most 336 mm tall. :func:`event_track` fits
the window to the largest extent swept within a smoothing window around any instant instead
(340 mm with the margins), and moves its centre, per axis, only when that axis's sweep does
not fit the window: to the sweep's mid-point clipped into the range that holds the model over
the smoothing window around each frame (so the camera stands still while it can and dips with
the chin, 47 mm in the main job), then smoothed by a Gaussian of :data:`SMOOTH_S` truncated to
that window, so that every smoothed centre, an average of centres that each hold the frame,
holds it too. Every vertex of every part at every frame is inside the window, above the share
of its height kept free for the page's control bar (the torso: its top).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.ndimage import gaussian_filter1d, maximum_filter1d, minimum_filter1d

from pinneck.apps.viz.anatomy import Part
from pinneck.apps.viz.framing import screen_boxes
from pinneck.apps.viz.render2d import View

#: Standard deviation of the Gaussian that smooths the window's path [s] (at 0.05x playback a
#: 5 ms sigma is 0.1 s of wall time).
SMOOTH_S = 0.005
#: Part of the torso kept in the window below its top (T1) [m]: the shoulders' top.
TORSO_IN_VIEW = 0.035
#: The smoothing Gaussian is cut at this many standard deviations.
TRUNCATE = 3.0


@dataclass(frozen=True)
class Track:
    """A fixed-size window of the view plane whose centre moves over the frames.

    Attributes:
        times: Frame times [s] (n,).
        centres: World point at the window's centre at each frame (n, 3) [m] (on the plane
            through the model's mid-plane).
        width: Window width [m].
        height: Window height [m] (the bar's share included).
        reserve: Share of the height below the model kept free (the control bar).
        followed: The screen axes that move (``"x"``, ``"y"``), the others stand still.
    """

    times: np.ndarray
    centres: np.ndarray
    width: float
    height: float
    reserve: float
    followed: tuple[str, ...]

    def centre_at(self, t: float | np.ndarray) -> np.ndarray:
        """The window's centre at time(s) ``t`` [s] (linear between frames) [m]."""
        t = np.asarray(t, float)
        return np.stack([np.interp(t, self.times, self.centres[:, k]) for k in range(3)], -1)


def _window(sigma: float) -> int:
    """Half-width [frames] of the truncated Gaussian of ``sigma`` frames (as scipy truncates)."""
    return int(TRUNCATE * sigma + 0.5)


def local_sweep(lo: np.ndarray, hi: np.ndarray, sigma: float) -> float:
    """The largest extent [m] that the model sweeps along one axis within any smoothing window."""
    size = 2 * _window(sigma) + 1
    return float(np.max(maximum_filter1d(hi, size, mode="nearest")
                        - minimum_filter1d(lo, size, mode="nearest")))


def _follow(lo: np.ndarray, hi: np.ndarray, usable: float, sigma: float) -> np.ndarray:
    """Window centres along one axis that hold the extent [lo, hi] of every frame in ``usable``.

    The sweep's mid-point, clipped into the range that holds the model over the whole
    smoothing window around each frame, then smoothed by a Gaussian truncated to that window:
    each smoothed centre is an average of centres that all hold its frame, so it holds it too
    (``usable`` must be at least :func:`local_sweep`).
    """
    size = 2 * _window(sigma) + 1
    lower = maximum_filter1d(hi, size, mode="nearest") - usable / 2.0
    upper = minimum_filter1d(lo, size, mode="nearest") + usable / 2.0
    centre = np.clip(0.5 * (lo.min() + hi.max()), lower, upper)
    if sigma <= 0:
        return centre
    return gaussian_filter1d(centre, sigma, mode="nearest", truncate=TRUNCATE)


def event_track(parts: list[Part], poses: dict[str, np.ndarray], view: View,
                times: np.ndarray, *, aspect: float = 4.0 / 3.0, reserve: float = 0.0,
                margin: float = 0.002, smooth_s: float = SMOOTH_S,
                torso: float = TORSO_IN_VIEW) -> Track | None:
    """The smallest ``aspect`` window that holds the model at every frame (see the module).

    Args:
        parts: The anatomical parts.
        poses: Link -> poses over the frames (n, 4, 4) [m] (see :func:`.motion.link_poses`).
        view: The view.
        times: The frame times [s] (n,).
        aspect: Width / height of the picture.
        reserve: Share of the picture's height kept free below the model (0 to <1), e.g. for a
            control bar drawn over the picture's bottom.
        margin: Added on every side [m].
        smooth_s: Standard deviation of the smoothing of the window's path [s].
        torso: Part of the torso kept in the window below its top [m].

    Returns:
        The track, or ``None`` when no part has a pose.
    """
    lo, hi = screen_boxes(parts, poses, view, torso)
    if not len(lo) or not np.all(np.isfinite(lo)):
        return None
    lo, hi = lo - margin, hi + margin
    dt = float(np.median(np.diff(times))) if len(times) > 1 else 1.0
    sigma = smooth_s / dt
    right, up = np.asarray(view.right, float), np.asarray(view.up, float)
    sweep = hi.max(axis=0) - lo.min(axis=0)
    need = np.array([local_sweep(lo[:, k], hi[:, k], sigma) for k in range(2)])
    height = max(need[1] / (1.0 - reserve), need[0] / aspect)
    usable = np.array([aspect * height, height * (1.0 - reserve)])
    mids, followed = [], []
    for k, axis in enumerate("xy"):
        if sweep[k] <= usable[k]:  # stands still; spare width to the right (the legend)
            low = lo[:, k].min()
            still = low + usable[k] / 2.0 if k == 0 else low + sweep[k] / 2.0
            mids.append(np.full(len(lo), still))
        else:
            mids.append(_follow(lo[:, k], hi[:, k], float(usable[k]), sigma))
            followed.append(axis)
    mid = np.column_stack(mids)
    # the usable band sits above the bar: the picture's centre is reserve/2 of a height lower
    centres = (mid[:, :1] * right + (mid[:, 1:] - 0.5 * reserve * height) * up)
    return Track(np.asarray(times, float), centres, float(aspect * height), float(height),
                 float(reserve), tuple(followed))
