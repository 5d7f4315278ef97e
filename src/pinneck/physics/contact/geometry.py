"""Contact geometry: the head's spheres (from the URDF) against rounded boxes.

The head's contact shape is part of the model: the ``<collision>`` spheres of the head link
in its URDF (the bundled models carry one, the display sphere of radius 0.085 m at the head's
mass centre; ``pinneck scale`` scales it with the model). A surface is a rounded box: a core
box of half-extents a inflated by an edge radius r (a sphere is a rounded box with a = 0, a
flat plate one with r small). A sphere of radius R centred at p (box frame) penetrates it by

    δ = R + r - |p - clamp(p, -a, a)|

along the normal n = (p - clamp(p, -a, a)) / |...|, which points from the surface towards the
sphere's centre: the direction of the force on the head. (Inside the core box, deep beyond any
contact a crash could give, the normal is the nearest face's.) :class:`PairState` is one
evaluated (sphere, surface) pair, as :mod:`pinneck.physics.contact.system` uses it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from pinneck.exceptions import ModelError


@dataclass(frozen=True)
class Sphere:
    """A contact sphere on a body.

    Attributes:
        link: The URDF link (body) it belongs to.
        centre: Centre in the link frame [m].
        radius: Radius [m].
    """

    link: str
    centre: tuple[float, float, float]
    radius: float


def rot_y(angle: float) -> np.ndarray:
    """Rotation matrix of ``angle`` [rad] about +Y."""
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def head_spheres(urdf_path: str | Path, link: str = "head") -> tuple[Sphere, ...]:
    """The ``<collision>`` spheres of a link of a URDF (the head's contact shape).

    Raises:
        ModelError: The link has no collision sphere (contacts need one).
    """
    from pinneck.checks.urdf import read_urdf_tree

    urdf = read_urdf_tree(urdf_path)
    if link not in urdf.link_map:
        raise ModelError(urdf_path, link, "has no such link for the contact shape")
    out = []
    for col in urdf.link_map[link].collisions:
        if col.geometry is None or col.geometry.sphere is None:
            continue
        origin = np.eye(4) if col.origin is None else np.asarray(col.origin, float)
        x, y, z = (float(v) for v in origin[:3, 3])
        out.append(Sphere(link, (x, y, z), float(col.geometry.sphere.radius)))
    if not out:
        raise ModelError(urdf_path, link, "has no <collision><sphere> element: contacts need "
                         "the head's contact shape in the model (the bundled URDFs have one)")
    return tuple(out)


def rounded_box_penetration(p: np.ndarray, radius: float, half: np.ndarray,
                            rounding: float) -> tuple[float, np.ndarray]:
    """Penetration of a sphere into a rounded box, and the contact normal (box frame).

    Args:
        p: Sphere centre in the box frame, shape (3,) [m].
        radius: Sphere radius R [m].
        half: Core half-extents a (outer half-extents minus the rounding), shape (3,) [m].
        rounding: Edge radius r [m].

    Returns:
        δ [m] (negative: the gap) and the unit normal n, shape (3,), from the surface
        towards the sphere.
    """
    closest = np.clip(p, -half, half)
    d = p - closest
    dist = float(np.sqrt(d @ d))
    if dist > 1e-12:
        return radius + rounding - dist, d / dist
    depth = half - np.abs(p)  # inside the core box: leave by the nearest face
    k = int(np.argmin(depth))
    n = np.zeros(3)
    n[k] = 1.0 if p[k] >= 0 else -1.0
    return radius + rounding + float(depth[k]), n


def box_mesh(outer_half: np.ndarray, rounding: float, segments: int = 6
             ) -> tuple[np.ndarray, np.ndarray]:
    """Vertices (V, 3) and triangles (F, 3) of a rounded box's surface, for display.

    Built as the convex hull-like sweep of a sphere of radius ``rounding`` over the core box:
    points of the rounded surface sampled on a latitude-longitude grid, each pushed out from
    the core box's nearest point.
    """
    half = np.maximum(np.asarray(outer_half, float) - rounding, 0.0)
    n_lat, n_lon = 4 * segments, 8 * segments
    verts = []
    for i in range(n_lat + 1):
        phi = np.pi * i / n_lat
        for j in range(n_lon):
            th = 2 * np.pi * j / n_lon
            d = np.array([np.sin(phi) * np.cos(th), np.sin(phi) * np.sin(th), np.cos(phi)])
            verts.append(np.sign(d) * half * (np.abs(d) > 1e-9) + rounding * d)
    faces = []
    for i in range(n_lat):
        for j in range(n_lon):
            a, b = i * n_lon + j, i * n_lon + (j + 1) % n_lon
            c, e = a + n_lon, b + n_lon
            faces += [(a, c, b), (b, c, e)]
    return np.asarray(verts), np.asarray(faces, dtype=np.int64)


def skew(r: np.ndarray) -> np.ndarray:
    """The cross-product matrix [r]x of a 3-vector, shape (3, 3)."""
    return np.array([[0.0, -r[2], r[1]], [r[2], 0.0, -r[0]], [-r[1], r[0], 0.0]])


@dataclass
class PairState:
    """One (sphere, surface) pair evaluated at one state (all world frame).

    Attributes:
        depth: Penetration δ [m] (negative: gap).
        rate: δ' [m/s].
        normal: Unit normal n, from the surface to the head.
        point: Contact point on the head [m].
        force: Force on the head [N].
        fn: Normal force [N].
        kn: dF_n/dδ [N/m].
        cn: dF_n/dδ' [N·s/m].
        jac: Linear Jacobian of the point with respect to the neck rates, shape (3, n).
        jac_torso: The same with respect to the torso's free-flyer rates, shape (3, 6).
        centre: Surface centre [m].
        rotation: Surface rotation matrix.
    """

    depth: float
    rate: float
    normal: np.ndarray
    point: np.ndarray
    force: np.ndarray
    fn: float
    kn: float
    cn: float
    jac: np.ndarray
    jac_torso: np.ndarray
    centre: np.ndarray
    rotation: np.ndarray
