"""The replay's moving window (pinneck.apps.viz.tracking) on the main job: it holds the whole model
at every frame, it is smaller than the fixed box of the whole sweep, and it moves smoothly.

No browser: the window is checked against every vertex of every part (not only the hull the
window is built from) at every frame; tests/test_viz_browser.py checks the page in Chromium.
"""

from __future__ import annotations

import numpy as np
import pytest

from pinneck.apps.viz.anatomy import anatomy
from pinneck.apps.viz.framing import choose_view, event_frame, screen_boxes
from pinneck.apps.viz.motion import frame_times, link_poses
from pinneck.apps.viz.results import load_run
from pinneck.apps.viz.tracking import TORSO_IN_VIEW, event_track
from pinneck.apps.viz.urdf_visuals import load_visuals

ASPECT, BAR = 4.0 / 3.0, 0.06


@pytest.fixture(scope="module")
def setup(main_job):
    run = load_run(main_job.folder)
    model = load_visuals(run.urdf_path)
    parts, _ = anatomy(model)
    times = frame_times([run], None)
    poses = link_poses(run, model, times, "t1")
    view = choose_view([run])
    track = event_track(parts, poses, view, times, aspect=ASPECT, reserve=BAR)
    assert track is not None
    return parts, poses, view, times, track


def test_window_holds_every_vertex_at_every_frame(setup):
    parts, poses, view, times, track = setup
    assert track.width == pytest.approx(ASPECT * track.height)
    centre = view.project(track.centres)  # (n, 2)
    left, right = centre[:, 0] - track.width / 2, centre[:, 0] + track.width / 2
    bottom = centre[:, 1] - track.height / 2 + BAR * track.height  # above the control bar
    top = centre[:, 1] + track.height / 2
    for part in parts:
        pose = poses[part.link]
        v = part.mesh.vertices
        if part.link == "torso":  # only its top is framed
            continue
        world = np.einsum("fij,vj->fvi", pose[:, :3, :3], v) + pose[:, None, :3, 3]
        s = view.project(world)
        assert np.all(s[..., 0] >= left[:, None] - 1e-9), part.name
        assert np.all(s[..., 0] <= right[:, None] + 1e-9), part.name
        assert np.all(s[..., 1] >= bottom[:, None] - 1e-9), part.name
        assert np.all(s[..., 1] <= top[:, None] + 1e-9), part.name


def test_window_is_the_largest_instant_not_the_sweep(setup):
    """The window is as tall as the model at its tallest instant (upright: head top to 35 mm
    below T1, 336 mm in the main job), not the head's whole sweep (383 mm relative to T1)."""
    parts, poses, view, times, track = setup
    fixed = event_frame(parts, poses, view)  # the fixed box of the whole sweep, 50 mm of torso
    usable = track.height * (1.0 - BAR)
    lo, hi = screen_boxes(parts, poses, view, TORSO_IN_VIEW)
    tallest = float(np.max(hi[:, 1] - lo[:, 1])) + 2 * 0.002  # with the 2 mm margins
    # no smaller than the tallest instant; larger only by what the head sweeps within the
    # smoothing window (+-15 ms) around it
    assert tallest <= usable + 1e-9
    assert usable < tallest + 0.005
    assert usable < fixed.height - 0.03
    print(f"window {track.width * 1e3:.0f} x {track.height * 1e3:.0f} mm; the fixed box of the "
          f"sweep {fixed.width * 1e3:.0f} x {fixed.height * 1e3:.0f} mm")


def test_window_moves_smoothly_and_only_vertically(setup):
    parts, poses, view, times, track = setup
    assert track.followed == ("y",)  # the sweep's width fits; its height does not
    y = view.project(track.centres)[:, 1]
    x = view.project(track.centres)[:, 0]
    assert np.ptp(x) == 0.0
    assert 0.02 < np.ptp(y) < 0.06  # it dips with the chin (47 mm in the main job)
    dt = float(times[1] - times[0])
    speed = np.abs(np.diff(y)) / dt
    # the head's own vertical speed relative to T1 reaches ~2 m/s; the window moves slower
    assert speed.max() < 1.5, speed.max()
    jumps = np.abs(np.diff(y, 2)) / dt**2
    assert jumps.max() < 200.0, jumps.max()  # [m/s²]: no kink of the clipped path left
