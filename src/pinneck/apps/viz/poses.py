"""The pose-sequence figure: the head and neck drawn every 20 or 25 ms, as in film analyses.

Each panel is the replay's view (sagittal for frontal and rear pulses, frontal for side pulses;
the view follows T1) of the anatomical model at one time, shaded as in the browser. Where the
run has an NBDL subject, the subject's head is drawn over the model as a dashed outline: the
model's head shape at the model's head mass centre, turned by the subject's head rotation (see
:func:`reference_poses`).
"""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure

from pinneck.apps.viz.anatomy import Part, anatomy
from pinneck.apps.viz.framing import choose_view, event_frame
from pinneck.apps.viz.motion import link_poses
from pinneck.apps.viz.render2d import Drawable, View, draw
from pinneck.apps.viz.results import Run
from pinneck.apps.viz.subject import Subject
from pinneck.apps.viz.urdf_visuals import load_visuals

#: Tessellation of the figure's shapes (coarser than the replay's: a small panel needs less).
DETAIL = 5
MAX_PANELS = 14


def motion_start(run: Run, threshold_g: float = 1.5, lead_s: float = 0.015) -> float:
    """When the head starts to move [s]: ``lead_s`` before its acceleration passes ``threshold_g``.

    Returns the run's start when the head has no acceleration channels or never passes it.
    """
    from pinneck.apps.viz.loads import run_loads

    loads = run_loads(run)
    t0 = float(run.time[0])
    if loads.head_g is None:
        return t0
    moving = np.flatnonzero(loads.head_g > threshold_g)
    return max(t0, float(loads.time[moving[0]]) - lead_s) if len(moving) else t0


def panel_times(run: Run) -> np.ndarray:
    """Times of the panels [s]: every 20 ms (25 ms for longer events) from the motion's start."""
    start, end = motion_start(run), float(run.time[-1])
    step = 0.020 if end - start <= 0.24 + 1e-9 else 0.025
    n = min(MAX_PANELS, int(np.floor((end - start) / step + 1e-9)) + 1)
    return start + step * np.arange(n)


def reference_poses(subject: Subject | None, times: np.ndarray,
                    head_centres: np.ndarray) -> np.ndarray | None:
    """Poses (n, 4, 4) of the reference head at ``times``, or ``None`` without the channel.

    The subject's head rotation (``head_roty_deg``, laboratory frame, flexion positive) turns
    the model's head shape about its mass centre, placed where the model's head mass centre is
    (``head_centres``, (n, 3) [m]): the outline compares orientations, the quantity the NBDL
    films measure best. (The recorded head and T1 displacements do not combine into a
    believable head position relative to T1: late in the event their difference exceeds the
    neck's length.)
    """
    if subject is None:
        return None
    ry = subject.get("head_roty_deg")
    if ry is None:
        return None
    angle = np.radians(np.interp(times, subject.time, ry))
    poses = np.tile(np.eye(4), (len(times), 1, 1))
    from scipy.spatial.transform import Rotation  # (0.2 s to import, on first use)

    poses[:, :3, :3] = Rotation.from_rotvec(np.outer(angle, [0.0, 1.0, 0.0])).as_matrix()
    poses[:, :3, 3] = head_centres
    return poses


def _outline(part: Part, com: np.ndarray, pose: np.ndarray, view: View) -> np.ndarray:
    """Closed outline (k, 2) [m] of a part turned about ``com`` and put at ``pose``."""
    v = (part.mesh.vertices - com) @ pose[:3, :3].T + pose[:3, 3]
    screen = view.project(v)
    from scipy.spatial import ConvexHull

    hull = ConvexHull(screen)
    return screen[np.r_[hull.vertices, hull.vertices[0]]]


def pose_sequence(run: Run, subject: Subject | None, view: str = "auto") -> Figure | None:
    """The pose-sequence figure of a run, or ``None`` when it has no drawable model.

    Args:
        run: The run (its ``model.urdf`` gives the shapes).
        subject: The NBDL subject drawn as the reference, if any.
        view: ``"auto"``, ``"sagittal"`` or ``"frontal"`` (see :mod:`pinneck.apps.viz.framing`).
    """
    if not run.urdf_path.is_file() or run.vector("head", "pos") is None:
        return None
    model = load_visuals(run.urdf_path)
    parts, _ = anatomy(model, detail=DETAIL)
    if not parts:
        return None
    chosen = choose_view([run], view)
    times = panel_times(run)
    poses = link_poses(run, model, times, "t1")
    frame = event_frame(parts, poses, chosen, margin=0.015)
    drawable = Drawable(parts)
    skull = next((p for p in parts if p.name == "skull"), None)
    com = model.com_local.get("head", np.zeros(3))
    centres = np.einsum("nij,j->ni", poses["head"], np.r_[com, 1.0])[:, :3]
    ref = reference_poses(subject, times, centres)
    cols = min(7, len(times))
    rows = int(np.ceil(len(times) / cols))
    aspect = frame.width / frame.height
    panel_h = 2.3
    fig = Figure(figsize=(cols * panel_h * aspect + 0.3, rows * panel_h + 0.75))
    fig.subplots_adjust(left=0.01, right=0.99, bottom=0.02, top=1.0 - 0.6 / fig.get_figheight(),
                        wspace=0.04, hspace=0.1)
    mid = np.array([frame.centre @ np.asarray(chosen.right), frame.centre @ np.asarray(chosen.up)])
    for k, t in enumerate(times):
        ax = fig.add_subplot(rows, cols, k + 1)
        at = {link: p[k] for link, p in poses.items()}
        shaded = draw(ax, [drawable.polygons(at, chosen)], scale=1e3)
        shaded.set_rasterized(True)  # SVG: vectors for text and outlines only
        if ref is not None and skull is not None:
            line = _outline(skull, com, ref[k], chosen) * 1e3
            ax.plot(line[:, 0], line[:, 1], color="0.15", linestyle=(0, (3, 2)), linewidth=1.0,
                    zorder=4)
        ax.set_xlim((mid[0] - frame.width / 2) * 1e3, (mid[0] + frame.width / 2) * 1e3)
        ax.set_ylim((mid[1] - frame.height / 2) * 1e3, (mid[1] + frame.height / 2) * 1e3)
        ax.set_aspect("equal")
        ax.set_xticks([])
        ax.set_yticks([])
        for spine in ax.spines.values():
            spine.set_color("0.8")
        ax.text(0.04, 0.96, f"{t * 1e3:.0f} ms", transform=ax.transAxes, va="top", fontsize=9)
        if k == 0:  # 100 mm scale bar
            x0 = (mid[0] - frame.width / 2) * 1e3 + 0.06 * frame.width * 1e3
            y0 = (mid[1] - frame.height / 2) * 1e3 + 0.05 * frame.height * 1e3
            ax.plot([x0, x0 + 100.0], [y0, y0], color="k", linewidth=2, zorder=5)
            ax.text(x0 + 50.0, y0 + 6.0, "100 mm", ha="center", va="bottom", fontsize=7)
    step = (times[1] - times[0]) * 1e3 if len(times) > 1 else 0.0
    what = f"{chosen.name} view, following T1, every {step:.0f} ms"
    if ref is not None:
        label = subject.label  # type: ignore[union-attr]
        what += f"; dashed: {label} head rotation"
    fig.suptitle(f"{run.title}: pose sequence ({what})", fontsize=10)
    return fig
