"""The replay's contact surfaces: head restraint, seat, airbag (:mod:`pinneck.physics.contact`).

One small function for :func:`pinneck.apps.viz.scene.build_scene`: it sends each surface's
rounded box once (from ``meta.json``'s ``contacts``) and returns its poses at the frame times
(from the run's ``<surface>.surface_pos`` and ``.surface_rot`` channels), which the scene
animates with the links'. A run without contacts draws nothing.
"""

from __future__ import annotations

import meshcat
import meshcat.geometry as g
import numpy as np
from scipy.spatial.transform import Rotation

from pinneck.apps.viz.motion import follow_shift
from pinneck.apps.viz.results import Run
from pinneck.physics.contact.geometry import box_mesh

#: Surface colour (0xRRGGBB) and opacity.
COLOR = 0x8C8C8C
OPACITY = 0.45


def contact_surfaces(vis: meshcat.Visualizer, base: str, run: Run, times: np.ndarray,
                     follow: str = "none", opacity: float = 1.0) -> dict[str, np.ndarray]:
    """Send the run's contact surfaces under ``base``; return their poses (T, 4, 4) by node.

    Args:
        vis: The visualizer.
        base: The run's scene path.
        run: The run (its metadata's ``contacts`` and the surface channels).
        times: Frame times [s].
        follow: As :func:`pinneck.apps.viz.motion.link_poses` (the same shift is removed).
        opacity: Multiplier of :data:`OPACITY`.
    """
    contacts = run.meta.contacts if run.meta is not None else None
    surfaces = (contacts or {}).get("surfaces") or []
    out: dict[str, np.ndarray] = {}
    shift = follow_shift(run, follow, times)
    for s in surfaces:
        name = s["name"]
        pos = run.vector(name, "surface_pos")
        rot = run.vector(name, "surface_rot")
        if pos is None or rot is None:
            continue
        verts, faces = box_mesh(0.5 * np.asarray(s["size"], float), float(s["rounding"]))
        node = f"contact_{name}"
        vis[f"{base}/{node}/surface"].set_object(
            g.TriangularMeshGeometry(verts.astype(np.float32), faces.astype(np.uint32)),
            g.MeshLambertMaterial(color=COLOR, opacity=OPACITY * opacity, transparent=True))
        pose = np.tile(np.eye(4), (len(times), 1, 1))
        rotvec = np.column_stack([np.interp(times, run.time, rot[:, k]) for k in range(3)])
        pose[:, :3, :3] = Rotation.from_rotvec(rotvec).as_matrix()
        pose[:, :3, 3] = np.column_stack([np.interp(times, run.time, pos[:, k])
                                          for k in range(3)]) - shift
        out[node] = pose
    return out
