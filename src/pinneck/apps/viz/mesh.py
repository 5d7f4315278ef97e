"""Triangle meshes made in code: closed parametric surfaces, swept tubes, smooth normals.

Every mesh is closed and outward-facing (checked by its signed volume), with vertices shared
between neighbouring triangles, so that the area-weighted vertex normals of
:meth:`Mesh.vertex_normals` (and three.js's ``computeVertexNormals`` in the browser) are smooth.
Lengths are in metres.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Mesh:
    """A triangle mesh.

    Attributes:
        vertices: Vertex positions (n, 3) [m].
        faces: Vertex indices of each triangle (m, 3), counter-clockwise seen from outside.
    """

    vertices: np.ndarray
    faces: np.ndarray

    def transformed(self, pose: np.ndarray) -> Mesh:
        """The mesh moved by a 4x4 pose (rotation and translation [m])."""
        return Mesh(self.vertices @ pose[:3, :3].T + pose[:3, 3], self.faces)

    def __add__(self, other: Mesh) -> Mesh:
        """Both meshes in one (vertices concatenated, no welding)."""
        return Mesh(np.vstack([self.vertices, other.vertices]),
                    np.vstack([self.faces, other.faces + len(self.vertices)]))

    def face_normals(self, vertices: np.ndarray | None = None) -> np.ndarray:
        """Unnormalised face normals (length: twice the triangle area) (m, 3) [m²]."""
        v = self.vertices if vertices is None else vertices
        a, b, c = (v[self.faces[:, k]] for k in range(3))
        return np.cross(b - a, c - a)

    def vertex_normals(self, vertices: np.ndarray | None = None) -> np.ndarray:
        """Unit, area-weighted vertex normals (n, 3) (smooth shading)."""
        v = self.vertices if vertices is None else vertices
        fn = self.face_normals(v)
        out = np.zeros_like(v)
        for k in range(3):
            np.add.at(out, self.faces[:, k], fn)
        return out / np.maximum(np.linalg.norm(out, axis=1, keepdims=True), 1e-300)

    def volume(self) -> float:
        """Signed enclosed volume [m³] (positive: outward-facing triangles)."""
        a, b, c = (self.vertices[self.faces[:, k]] for k in range(3))
        return float(np.einsum("ij,ij->i", a, np.cross(b, c)).sum() / 6.0)


def _outward(mesh: Mesh) -> Mesh:
    return mesh if mesh.volume() >= 0 else Mesh(mesh.vertices, mesh.faces[:, ::-1].copy())


def parametric(point: Callable[[np.ndarray, np.ndarray], np.ndarray], nu: int = 48,
               nv: int = 24) -> Mesh:
    """A closed surface of sphere topology from ``point(u, v)``.

    Args:
        point: Maps arrays ``u`` (around, periodic in [0, 2π)) and ``v`` (0: south pole to π:
            north pole) to points (..., 3) [m]; the poles are ``point(0, 0)`` and
            ``point(0, π)``.
        nu: Vertices around.
        nv: Bands from pole to pole.

    Returns:
        The mesh, oriented outward.
    """
    u = 2.0 * np.pi * np.arange(nu) / nu
    v = np.pi * np.arange(1, nv) / nv
    uu, vv = np.meshgrid(u, v)
    rings = point(uu, vv).reshape(-1, 3)
    south = point(np.zeros(1), np.zeros(1)).reshape(3)
    north = point(np.zeros(1), np.full(1, np.pi)).reshape(3)
    vertices = np.vstack([south, rings, north])
    faces = []
    k = np.arange(nu)
    k1 = (k + 1) % nu
    faces.append(np.column_stack([np.zeros(nu, int), 1 + k1, 1 + k]))
    for j in range(nv - 2):
        a, b = 1 + j * nu, 1 + (j + 1) * nu
        faces.append(np.column_stack([a + k, a + k1, b + k1]))
        faces.append(np.column_stack([a + k, b + k1, b + k]))
    top = 1 + (nv - 2) * nu
    faces.append(np.column_stack([np.full(nu, len(vertices) - 1), top + k, top + k1]))
    return _outward(Mesh(vertices, np.vstack(faces)))


def ellipsoid(centre: tuple[float, float, float] | np.ndarray,
              semi_axes: tuple[float, float, float] | np.ndarray, nu: int = 24,
              nv: int = 12) -> Mesh:
    """An ellipsoid of the given centre and semi-axes along x, y, z [m]."""
    c, s = np.asarray(centre, float), np.asarray(semi_axes, float)

    def point(u: np.ndarray, v: np.ndarray) -> np.ndarray:
        d = np.stack([np.sin(v) * np.cos(u), np.sin(v) * np.sin(u), -np.cos(v)], axis=-1)
        return c + s * d

    return parametric(point, nu, nv)


def smooth_path(points: np.ndarray, n: int) -> np.ndarray:
    """``n`` points along a Catmull-Rom spline through ``points`` (k, 3), ends included."""
    p = np.vstack([2 * points[0] - points[1], points, 2 * points[-1] - points[-2]])
    s = np.linspace(0.0, len(points) - 1.0, n)
    i = np.minimum(s.astype(int), len(points) - 2)
    t = (s - i)[:, None]
    p0, p1, p2, p3 = p[i], p[i + 1], p[i + 2], p[i + 3]
    return 0.5 * (2 * p1 + (p2 - p0) * t + (2 * p0 - 5 * p1 + 4 * p2 - p3) * t**2
                  + (3 * p1 - p0 - 3 * p2 + p3) * t**3)


def tube(path: np.ndarray, semi_axes: np.ndarray, up: tuple[float, float, float] = (0, 0, 1),
         ns: int = 12, closed: bool = False) -> Mesh:
    """A tube of elliptic section swept along a path, capped at its ends (unless ``closed``).

    Args:
        path: Centre-line points (n, 3) [m].
        semi_axes: Section semi-axes at each point (n, 2) [m]: the first across the path in the
            plane of ``up``, the second along ``up`` projected off the tangent.
        up: Direction that fixes the section's orientation (not parallel to the path).
        ns: Vertices around the section.
        closed: The path is a loop (last point joins the first); no caps.

    Returns:
        The mesh, oriented outward.
    """
    n = len(path)
    ahead = np.roll(path, -1, axis=0) if closed else np.vstack([path[1:], 2 * path[-1] - path[-2]])
    behind = np.roll(path, 1, axis=0) if closed else np.vstack([2 * path[0] - path[1], path[:-1]])
    tangent = ahead - behind
    tangent /= np.linalg.norm(tangent, axis=1, keepdims=True)
    upv = np.asarray(up, float) - np.outer(tangent @ np.asarray(up, float), np.ones(3)) * tangent
    along = np.linalg.norm(upv, axis=1) < 1e-6  # up along the path: use x (or y) instead
    if along.any():
        other = np.where(np.abs(tangent[along, :1]) < 0.9, [[1.0, 0, 0]], [[0, 1.0, 0]])
        upv[along] = other - np.sum(other * tangent[along], axis=1)[:, None] * tangent[along]
    upv /= np.linalg.norm(upv, axis=1, keepdims=True)
    side = np.cross(upv, tangent)
    ang = 2.0 * np.pi * np.arange(ns) / ns
    across = semi_axes[:, 0, None, None] * side[:, None, :]
    along = semi_axes[:, 1, None, None] * upv[:, None, :]
    ring = (path[:, None, :] + np.cos(ang)[None, :, None] * across
            + np.sin(ang)[None, :, None] * along)
    vertices = ring.reshape(-1, 3)
    k = np.arange(ns)
    k1 = (k + 1) % ns
    faces = []
    for j in range(n if closed else n - 1):
        a, b = j * ns, ((j + 1) % n) * ns
        faces.append(np.column_stack([a + k, a + k1, b + k1]))
        faces.append(np.column_stack([a + k, b + k1, b + k]))
    if not closed:
        start, end = len(vertices), len(vertices) + 1
        vertices = np.vstack([vertices, path[0], path[-1]])
        faces.append(np.column_stack([np.full(ns, start), k1, k]))
        last = (n - 1) * ns
        faces.append(np.column_stack([np.full(ns, end), last + k, last + k1]))
    return _outward(Mesh(vertices, np.vstack(faces)))


def smoothstep(x: np.ndarray, lo: float, hi: float) -> np.ndarray:
    """0 below ``lo``, 1 above ``hi``, a smooth cubic between."""
    t = np.clip((x - lo) / (hi - lo), 0.0, 1.0)
    return t * t * (3.0 - 2.0 * t)
