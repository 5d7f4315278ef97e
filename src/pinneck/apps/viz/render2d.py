"""Offline drawing of the anatomical model with matplotlib: an orthographic, shaded projection.

The triangles facing the camera are projected onto the view plane, shaded with smooth vertex
normals (ambient plus diffuse light from above and in front) and painted far to near, as a
single artist that hands every triangle to the renderer in one call (Agg's Gouraud
triangles, each with one colour: flat shading, no seams between neighbours, four times faster
than a :class:`~matplotlib.collections.PolyCollection` of the same triangles with hairline
edges). This is what the pose-sequence figure and ``pinneck video`` draw: the replay's shapes
and view, without a browser.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from matplotlib.artist import Artist, allow_rasterization
from matplotlib.axes import Axes
from matplotlib.backend_bases import RendererBase
from matplotlib.transforms import TransformedPath

from pinneck.apps.viz.anatomy import Part


@dataclass(frozen=True)
class View:
    """An orthographic view direction.

    Attributes:
        name: ``"sagittal"`` (from the subject's right, facing right) or ``"frontal"``.
        right: World direction drawn to the right.
        up: World direction drawn up.
        toward: World direction toward the camera.
    """

    name: str
    right: tuple[float, float, float]
    up: tuple[float, float, float]
    toward: tuple[float, float, float]

    def project(self, points: np.ndarray) -> np.ndarray:
        """Screen coordinates (..., 2) [m] of world points (..., 3)."""
        return np.stack([points @ np.asarray(self.right), points @ np.asarray(self.up)], axis=-1)


SAGITTAL = View("sagittal", (1.0, 0.0, 0.0), (0.0, 0.0, 1.0), (0.0, -1.0, 0.0))
FRONTAL = View("frontal", (0.0, 1.0, 0.0), (0.0, 0.0, 1.0), (1.0, 0.0, 0.0))
VIEWS = {"sagittal": SAGITTAL, "frontal": FRONTAL}


@dataclass
class Drawable:
    """Parts ready to draw: vertex normals computed once, in the link frames."""

    parts: list[Part]

    def __post_init__(self) -> None:
        self.normals = [p.mesh.vertex_normals() for p in self.parts]

    def polygons(self, poses: dict[str, np.ndarray], view: View,
                 colors: Sequence[tuple[float, ...]] | None = None, alpha: float = 1.0,
                 ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Screen triangles (k, 3, 2) [m], their RGBA colours (k, 4) and depths (k,) [m]."""
        toward = np.asarray(view.toward)
        light = 0.55 * toward + np.asarray(view.up) * 0.6 - np.asarray(view.right) * 0.35
        light /= np.linalg.norm(light)
        tris, rgba, depth = [], [], []
        for k, part in enumerate(self.parts):
            pose = poses.get(part.link)
            if pose is None:
                continue
            v = part.mesh.vertices @ pose[:3, :3].T + pose[:3, 3]
            n = self.normals[k] @ pose[:3, :3].T
            faces = part.mesh.faces
            facing = part.mesh.face_normals(v) @ toward > 0.0
            faces = faces[facing]
            if not len(faces):
                continue
            shade = 0.42 + 0.58 * np.clip(n @ light, 0.0, 1.0)
            shade = shade[faces].mean(axis=1)
            base = np.asarray((colors[k] if colors is not None else part.rgba)[:3], float)
            col = np.clip(base[None, :] * shade[:, None], 0.0, 1.0)
            a = part.rgba[3] * alpha
            tris.append(view.project(v[faces]))
            rgba.append(np.column_stack([col, np.full(len(col), a)]))
            depth.append((v[faces] @ toward).mean(axis=1))
        if not tris:
            return np.zeros((0, 3, 2)), np.zeros((0, 4)), np.zeros(0)
        return np.concatenate(tris), np.concatenate(rgba), np.concatenate(depth)


class ShadedTriangles(Artist):
    """Flat-coloured triangles painted in the given order by one renderer call.

    Args:
        triangles: Vertices (k, 3, 2) in data units, far to near.
        rgba: Colour of each triangle (k, 4).
    """

    def __init__(self, triangles: np.ndarray, rgba: np.ndarray) -> None:
        super().__init__()
        self.triangles = np.ascontiguousarray(triangles, dtype=float)
        self.colors = np.ascontiguousarray(np.repeat(rgba[:, None, :], 3, axis=1), dtype=float)

    @allow_rasterization
    def draw(self, renderer: RendererBase) -> None:
        """Paint the triangles (clipped to the axes)."""
        if not self.get_visible() or not len(self.triangles):
            return
        renderer.open_group("shaded_triangles", gid=self.get_gid())
        gc = renderer.new_gc()
        if self.get_clip_on():
            gc.set_clip_rectangle(self.get_clip_box())
            clip = self.get_clip_path()  # the axes' patch, transformed
            gc.set_clip_path(clip if isinstance(clip, TransformedPath) else None)
        renderer.draw_gouraud_triangles(gc, self.triangles, self.colors, self.get_transform())
        gc.restore()
        renderer.close_group("shaded_triangles")
        self.stale = False


def draw(ax: Axes, layers: list[tuple[np.ndarray, np.ndarray, np.ndarray]],
         zorder: float = 2.0, scale: float = 1.0) -> ShadedTriangles:
    """Paint polygon layers (from :meth:`Drawable.polygons`) far to near as one artist.

    Args:
        ax: Axes to draw in (data units: metres times ``scale``).
        layers: (triangles, colours, depths) of each model drawn together (their triangles are
            interleaved by depth).
        zorder: Matplotlib z-order of the artist.
        scale: Multiplier of the screen coordinates (1000: millimetres).

    Returns:
        The artist (added to ``ax``).
    """
    tris = np.concatenate([t for t, _, _ in layers]) * scale
    rgba = np.concatenate([c for _, c, _ in layers])
    depth = np.concatenate([d for _, _, d in layers])
    order = np.argsort(depth)
    artist = ShadedTriangles(tris[order], rgba[order])
    artist.set_zorder(zorder)
    artist.set_transform(ax.transData)
    artist.set_clip_path(ax.patch)
    ax.add_artist(artist)
    return artist
