"""Build the meshcat scene of one or more runs (imports meshcat: load through :mod:`.replay`).

Geometry is sent once per visual (``set_object``); the motion is one meshcat animation whose
frames carry only the link transforms, so a file grows with frames x links x 7 numbers only.
"""

from __future__ import annotations

from dataclasses import dataclass

import meshcat
import meshcat.geometry as g
import numpy as np
from meshcat.animation import Animation

from pinneck.apps.viz.contacts import contact_surfaces
from pinneck.apps.viz.motion import head_path, link_poses
from pinneck.apps.viz.pose_tracks import add_pose_track
from pinneck.apps.viz.results import Run
from pinneck.apps.viz.urdf_visuals import ModelVisuals, Visual

#: Colour of each run's head mass-centre path (0xRRGGBB).
PATH_COLORS: tuple[int, ...] = (0xD62728, 0x1F77B4, 0x2CA02C, 0x9467BD)
ROOT = "pinneck"


class ObjGeometry(g.MeshGeometry):
    """An OBJ mesh sent as ``_meshfile_geometry`` (``from_file`` sends a deprecated type)."""

    def lower(self, object_data: object) -> dict:
        """Lower to the meshcat wire format."""
        data = super().lower(object_data)
        data["type"] = "_meshfile_geometry"
        return data


@dataclass
class SceneRun:
    """A run as placed in the scene.

    Attributes:
        run: The loaded run.
        model: Its URDF visuals.
        offset: Translation of the whole run in the world [m].
        opacity: Multiplier of the URDF opacities (0 to 1).
        follow: Point whose translation is removed (``"t1"``, ``"torso"``, ``"none"``), so that
            a run whose torso travels metres (inertial world frame) stays in view.
    """

    run: Run
    model: ModelVisuals
    offset: tuple[float, float, float] = (0.0, 0.0, 0.0)
    opacity: float = 1.0
    follow: str = "t1"


def node_name(index: int, run: Run) -> str:
    """Scene-tree name of a run: ``"0_run_a"`` (meshcat paths split on ``/``)."""
    safe = "".join(c if c.isalnum() or c in "-_." else "_" for c in run.label)
    return f"{index}_{safe}"


def _translation(xyz: tuple[float, float, float] | np.ndarray) -> np.ndarray:
    out = np.eye(4)
    out[:3, 3] = xyz
    return out


def _geometry(visual: Visual) -> tuple[g.Geometry, np.ndarray]:
    """Meshcat geometry and its extra transform in the visual frame."""
    extra = np.eye(4)
    if visual.kind == "mesh":
        assert visual.mesh is not None
        suffix = visual.mesh.suffix.lower()
        if suffix == ".stl":
            geometry = g.StlMeshGeometry.from_file(str(visual.mesh))
        elif suffix == ".dae":
            geometry = g.DaeMeshGeometry.from_file(str(visual.mesh))
        else:
            geometry = ObjGeometry(visual.mesh.read_text(encoding="utf-8"), "obj")
        extra = np.diag([*visual.scale, 1.0])
    elif visual.kind == "box":
        geometry = g.Box(list(visual.size))
    elif visual.kind == "sphere":
        geometry = g.Sphere(visual.size[0])
    else:  # cylinder: URDF along z, three.js along y
        geometry = g.Cylinder(visual.size[1], visual.size[0])
        extra = np.array([[1.0, 0, 0, 0], [0, 0, -1, 0], [0, 1, 0, 0], [0, 0, 0, 1]])
    return geometry, extra


def _material(rgba: tuple[float, ...], opacity: float) -> g.MeshPhongMaterial:
    r, gr, b = (int(round(255 * max(0.0, min(1.0, c)))) for c in rgba[:3])
    alpha = float(rgba[3]) * opacity
    return g.MeshPhongMaterial(color=(r << 16) | (gr << 8) | b, opacity=alpha,
                               transparent=alpha < 1.0, depthWrite=alpha >= 1.0)


def frame_view(vis: meshcat.Visualizer, centre: np.ndarray, distance: float,
               direction: tuple[float, float, float] = (0.55, -1.0, 0.25),
               fov_deg: float | None = None,
               ortho: tuple[float, float] | None = None) -> None:
    """Centre the view on ``centre`` [m]; put the camera ``distance`` [m] away along ``direction``.

    meshcat's orbit controls always look at the world origin, so the runs are shifted by
    ``-centre`` (the axes with them) rather than the camera aimed elsewhere; the grid is hidden
    (meshcat's "Grid" checkbox shows it again). ``fov_deg`` sets the vertical field of view;
    ``ortho`` = (width, height) [m] makes the camera orthographic with that view (true lengths,
    as in the pose-sequence figure; a wider window shows more to the right).
    """
    vis[ROOT].set_transform(_translation(-centre))
    vis["/Axes"].set_transform(_translation(-centre))
    vis["/Grid"].set_property("visible", False)  # at z = 0 it would cut through the neck
    # The camera node is in three.js axes (y up): world (x, y, z) -> three (x, z, -y).
    eye = distance * np.asarray(direction) / np.linalg.norm(direction)
    camera = vis["/Cameras/default/rotated/<object>"]
    if ortho is not None:
        w, h = ortho
        camera.set_object(g.OrthographicCamera(-w / 2, w / 2, h / 2, -h / 2, 0.01, 100.0))
    camera.set_property("position", [float(eye[0]), float(eye[2]), float(-eye[1])])
    if fov_deg is not None:
        camera.set_property("fov", float(fov_deg))


#: Aspect ratio (width / height) the default frame is fitted to.
ASPECT = 4.0 / 3.0
#: Share of the default view's height under the page's control bar (36 px of 600 px).
BAR_SHARE = 0.06
GHOST_RGBA = (0.55, 0.6, 0.68, 1.0)
REFERENCE_COLOR = 0x333333


@dataclass
class SceneInfo:
    """What :func:`build_scene` drew, for the page's controls.

    Attributes:
        animation: The animation sent.
        times: Frame times [s].
        coloured: (scene path, series key) of each part coloured by a load.
        series: Series key -> values at the frame times (ratios [-] or head acceleration [g]).
        loads: The main run's loads (``None`` without anatomy).
        head_scale_g: Top of the head colour scale [g].
        view: The view name.
        necks: Per solid run: the neck's rings (scene path of the link, radius, x, z [m]) and
            colour, lofted by the page's script.
        track: The view's window over the frames (:class:`pinneck.apps.viz.tracking.Track`), or
            ``None`` without shapes.
    """

    animation: Animation
    times: np.ndarray
    coloured: list[tuple[str, str]]
    series: dict[str, np.ndarray]
    loads: object | None
    head_scale_g: float
    view: str
    necks: list[dict] | None = None
    track: object | None = None


def _line_material(color: int) -> g.LineBasicMaterial:
    """A line drawn over the bodies (no depth test), so paths inside the head stay visible."""
    return g.LineBasicMaterial(color=color, linewidth=2, transparent=True, opacity=0.95,
                               depthTest=False)


def _reference_head(vis: meshcat.Visualizer, base: str, placed: SceneRun, parts: list,
                    poses: dict[str, np.ndarray], times: np.ndarray) -> np.ndarray | None:
    """Send the head axes of the model and of the reference subject; return the subject's poses.

    Each is a line along the head's X axis through its mass centre (from 90 mm behind to 130 mm
    in front): the model's moves with its head, the subject's is at the model's head mass
    centre turned by the subject's head rotation (:func:`pinneck.apps.viz.poses.reference_poses`).
    Returns ``None`` when the run has no reference subject.
    """
    from pinneck.apps.viz.poses import reference_poses
    from pinneck.apps.viz.subject import load_subject

    skull = next((p for p in parts if p.name == "skull"), None)
    if skull is None or "head" not in poses:
        return None
    com = placed.model.com_local.get("head", np.zeros(3))
    centres = np.einsum("nij,j->ni", poses["head"], np.r_[com, 1.0])[:, :3]
    ref = reference_poses(load_subject(placed.run), times, centres)
    if ref is None:
        return None
    axis = np.array([[-0.09, 0.0, 0.0], [0.13, 0.0, 0.0]])
    line = g.Line(g.PointsGeometry((axis + com).T.astype(np.float32)), _line_material(0xD62728))
    vis[f"{base}/head/axis"].set_object(line)
    line = g.Line(g.PointsGeometry(axis.T.astype(np.float32)), _line_material(REFERENCE_COLOR))
    vis[f"{base}/reference_head/axis"].set_object(line)
    vis[f"{base}/reference_head"].set_transform(ref[0])
    return ref


def _send_parts(vis: meshcat.Visualizer, base: str, parts: list, ghost: bool, opacity: float,
                index: int, coloured: list[tuple[str, str]]) -> None:
    for k, part in enumerate(parts):
        rgba = GHOST_RGBA if ghost else part.rgba
        node = f"{base}/{part.link}/part_{k}"
        vis[node].set_object(g.TriangularMeshGeometry(part.mesh.vertices, part.mesh.faces),
                             _material(rgba, opacity))
        if not ghost and part.joint:
            coloured.append((f"{ROOT}/{node[len(ROOT) + 1:]}", f"{index}:{part.joint}"))
        elif not ghost and part.head:
            coloured.append((f"{ROOT}/{node[len(ROOT) + 1:]}", f"{index}:head"))


def build_scene(
    vis: meshcat.Visualizer,
    runs: list[SceneRun],
    times: np.ndarray,
    speed: float = 1.0,
    repetitions: int = 1,
    play: bool = True,
    anatomy: bool = True,
    view: str = "auto",
    colour_tracks: bool = False,
) -> SceneInfo:
    """Send the runs' geometry once, their motion as one animation, and the head paths.

    Args:
        vis: A visualizer (live server or :class:`pinneck.apps.viz.static.StaticWindow`).
        runs: The runs and where to put them; runs drawn translucent are ghosts (grey).
        times: Frame times [s] (see :func:`pinneck.apps.viz.motion.frame_times`).
        speed: Playback speed relative to real time (0.1: ten times slower).
        repetitions: How many times the animation plays.
        play: Start playing when the page loads.
        anatomy: Draw the anatomical shapes (:mod:`pinneck.apps.viz.anatomy`) instead of the URDF
            visuals of the links they know.
        view: ``"auto"``, ``"sagittal"`` or ``"frontal"`` (see :mod:`pinneck.apps.viz.framing`).
        colour_tracks: Also put the load colours in the animation (:mod:`.colour_tracks`), for
            a viewer without the replay page's script.

    Returns:
        What was drawn (for the page's controls and colours).
    """
    from pinneck.apps.viz.anatomy import anatomy as make_anatomy
    from pinneck.apps.viz.framing import choose_view
    from pinneck.apps.viz.loads import head_scale_g, run_loads
    from pinneck.apps.viz.tracking import event_track

    vis[ROOT].delete()
    dt = float(times[1] - times[0]) if len(times) > 1 else 1.0
    animation = Animation(default_framerate=speed / dt)
    chosen = choose_view([p.run for p in runs], view)
    coloured: list[tuple[str, str]] = []
    necks: list[dict] = []
    series: dict[str, np.ndarray] = {}
    track = None
    main_loads = None
    for index, placed in enumerate(runs):
        base = f"{ROOT}/{node_name(index, placed.run)}"
        vis[base].set_transform(_translation(placed.offset))
        ghost = placed.opacity < 1.0
        parts, drawn = make_anatomy(placed.model) if anatomy else ([], set())
        _send_parts(vis, base, parts, ghost, placed.opacity, index, coloured)
        if parts and not ghost:
            from pinneck.apps.viz.anatomy import NECK, neck_rings

            rings = [[f"{base}/{link}", r, x, z] for link, r, x, z in neck_rings(placed.model)]
            necks.append({"rings": rings, "rgba": list(NECK)})
        for k, visual in enumerate(placed.model.visuals):
            if visual.link in drawn:
                continue
            geometry, extra = _geometry(visual)
            node = vis[f"{base}/{visual.link}/visual_{k}"]
            node.set_object(geometry, _material(visual.rgba, placed.opacity))
            node.set_transform(visual.origin @ extra)
        poses = link_poses(placed.run, placed.model, times, placed.follow)
        poses.update(contact_surfaces(vis, base, placed.run, times, placed.follow,
                                      placed.opacity))  # head restraint, airbag (contacts)
        if parts and not ghost:
            loads = run_loads(placed.run)
            main_loads = loads if main_loads is None else main_loads
            for joint, ratio in loads.ratios.items():
                series[f"{index}:{joint}"] = np.interp(times, loads.time, ratio)
            if loads.head_g is not None:
                series[f"{index}:head"] = np.interp(times, loads.time, loads.head_g)
        moving = track is None and bool(parts)
        if moving:  # the first run with shapes sets the window; it moves with the event
            track = event_track(parts, poses, chosen, times, aspect=ASPECT, reserve=BAR_SHARE)
        for link, link_pose in poses.items():
            vis[f"{base}/{link}"].set_transform(link_pose[0])
        path = head_path(placed.run, follow=placed.follow)
        if path is not None:
            color = PATH_COLORS[index % len(PATH_COLORS)]
            line = g.Line(g.PointsGeometry(path.T.astype(np.float32)), _line_material(color))
            vis[f"{base}/head_path"].set_object(line)
        reference = None
        if index == 0 and parts:
            reference = _reference_head(vis, base, placed, parts, poses, times)
        n = len(times)  # frame i of each object at its pose at times[i]
        for link, link_pose in poses.items():
            add_pose_track(animation, vis, f"{base}/{link}", link_pose[:n])
        if reference is not None:
            add_pose_track(animation, vis, f"{base}/reference_head", reference[:n])
        if moving and track is not None and track.followed:
            add_pose_track(animation, vis, ROOT,
                           np.array([_translation(-c) for c in track.centres[:n]]))
    scale = head_scale_g([main_loads]) if main_loads is not None else 10.0
    if track is not None:
        # Spare width goes to the right, where the page's legend is; the window sits above the
        # control bar (the head at its lowest is not under it) and follows the event.
        frame_view(vis, track.centres[0], 2.0, direction=chosen.toward,
                   ortho=(track.width, track.height))
    else:
        centre = np.array([0.0, 0.0, 0.3])
        spread = max(float(np.linalg.norm(p.offset)) for p in runs)
        frame_view(vis, centre, distance=1.1 + 0.8 * spread,
                   direction=(1.0, -0.8, 0.3) if spread > 0 else (0.55, -1.0, 0.25))
    vis["/Background"].set_property("top_color", [1.0, 1.0, 1.0])
    vis["/Background"].set_property("bottom_color", [0.86, 0.88, 0.91])
    vis["/Axes"].set_property("visible", False)
    if colour_tracks:  # a viewer without the page's script: the colours in the animation
        from pinneck.apps.viz.colour_tracks import add_colour_tracks

        add_colour_tracks(animation, vis, coloured, series, scale)
    vis.set_animation(animation, play=play, repetitions=repetitions)
    return SceneInfo(animation, times, coloured, series, main_loads, scale, chosen.name, necks,
                     track)
