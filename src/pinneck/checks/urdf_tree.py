"""The URDF's tree as plain records, read with lxml alone (no yourdfpy, trimesh, networkx).

yourdfpy costs 0.6-0.9 s to import (trimesh, networkx and SciPy's spatial, linalg and special
come with it), a sixth of ``pinneck run``, to read some sixty elements. :func:`read_urdf_tree`
reads what pinneck uses (links and their inertials, visuals and collisions; joints; materials)
into records named as yourdfpy's (``robot.links``, ``link_map``, ``joint.origin``...), with the
same numbers: an ``<origin>`` becomes the 4x4 matrix yourdfpy makes (translation, then static
X-Y-Z angles, composed with the same products), so a model loaded either way is the same bits
(``tests/test_urdf_tree.py``). Writing URDFs (helmets) still goes through yourdfpy.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from pinneck.exceptions import ModelError


def origin_matrix(element: Any) -> np.ndarray | None:
    """The 4x4 pose of an ``<origin xyz rpy>`` element (None without one), as yourdfpy's."""
    if element is None:
        return None
    xyz = np.array([float(v) for v in element.get("xyz", "0 0 0").split()])
    rpy = np.array([float(v) for v in element.get("rpy", "0 0 0").split()])
    ai, aj, ak = rpy[0], rpy[1], rpy[2]  # static x, y, z angles (numpy scalars, np.sin)
    si, sj, sk = np.sin(ai), np.sin(aj), np.sin(ak)
    ci, cj, ck = np.cos(ai), np.cos(aj), np.cos(ak)
    cc, cs, sc, ss = ci * ck, ci * sk, si * ck, si * sk
    rot = np.eye(4)
    rot[0, 0], rot[0, 1], rot[0, 2] = cj * ck, sj * sc - cs, sj * cc + ss
    rot[1, 0], rot[1, 1], rot[1, 2] = cj * sk, sj * ss + cc, sj * cs - sc
    rot[2, 0], rot[2, 1], rot[2, 2] = -sj, cj * si, cj * ci
    shift = np.identity(4)
    shift[:3, 3] = xyz[:3]
    matrix = np.dot(np.dot(np.identity(4), shift), rot)  # the products yourdfpy makes
    matrix /= matrix[3, 3]
    return matrix


@dataclass
class Inertial:
    """``<inertial>``: pose of the mass centre frame, mass [kg], inertia (3x3) [kg·m²]."""

    origin: Any
    mass: Any
    inertia: Any


@dataclass
class Geometry:
    """``<geometry>``: one of mesh, box, sphere, cylinder (the others None)."""

    mesh: Any = None
    box: Any = None
    sphere: Any = None
    cylinder: Any = None


@dataclass
class Shape:
    """The attributes of a geometry element (``filename``, ``scale``, ``size``...)."""

    filename: str | None = None
    scale: Any = None
    size: np.ndarray | None = None
    radius: float | None = None
    length: float | None = None


@dataclass
class Color:
    """``<color rgba>``."""

    rgba: np.ndarray


@dataclass
class Material:
    """``<material name>`` with its colour, if any."""

    name: Any
    color: Any


@dataclass
class Visual:
    """``<visual>`` or ``<collision>``: name, pose in the link, geometry, material."""

    name: Any
    origin: Any
    geometry: Geometry
    material: Any = None


@dataclass
class Link:
    """``<link>``."""

    name: str
    inertial: Any
    visuals: list[Visual] = field(default_factory=list)
    collisions: list[Visual] = field(default_factory=list)


@dataclass
class Joint:
    """``<joint>``: type, parent and child links, pose in the parent, axis."""

    name: str
    type: Any
    parent: str
    child: str
    origin: Any
    axis: Any


@dataclass
class Robot:
    """``<robot>``."""

    name: str
    links: list[Link]
    joints: list[Joint]
    materials: list[Any]


class UrdfTree:
    """A read URDF: ``robot``, ``link_map``, ``joint_map``, ``base_link``, rest transforms."""

    def __init__(self, robot: Robot) -> None:
        self.robot = robot
        self.link_map = {link.name: link for link in robot.links}
        self.joint_map = {joint.name: joint for joint in robot.joints}
        children = {joint.child for joint in robot.joints}
        roots = [link.name for link in robot.links if link.name not in children]
        self.base_link: Any = roots[0] if roots else None
        self._parent_joint = {joint.child: joint for joint in robot.joints}

    def get_transform(self, frame_to: str, frame_from: str | None = None) -> np.ndarray:
        """Pose (4x4) of link ``frame_to`` in link ``frame_from`` (the root) at q = 0.

        Raises:
            ValueError: ``frame_to`` is not below ``frame_from`` in the tree.
        """
        base = self.base_link if frame_from is None else frame_from
        chain: list[np.ndarray] = []
        link, seen = frame_to, set()
        while link != base:
            joint = self._parent_joint.get(link)
            if joint is None or link in seen:
                raise ValueError(f"no path from {base!r} to {frame_to!r}")
            seen.add(link)
            chain.append(np.eye(4) if joint.origin is None else joint.origin)
            link = joint.parent
        out = np.eye(4)
        for matrix in reversed(chain):
            out = out @ matrix
        return out


def _numbers(text: str) -> np.ndarray:
    return np.array(text.replace(",", " ").split(), dtype=np.float64)


def _geometry(path: Path, owner: str, element: Any) -> Geometry:
    shapes = [] if element is None else [c for c in element if isinstance(c.tag, str)]
    if not shapes:
        raise ModelError(path, owner, "cannot be read as URDF: a <geometry> without a shape",
                         line=None if element is None else element.sourceline)
    shape = shapes[0]
    if shape.tag == "box":
        return Geometry(box=Shape(size=_numbers(shape.get("size", ""))))
    if shape.tag == "sphere":
        return Geometry(sphere=Shape(radius=float(shape.get("radius"))))
    if shape.tag == "cylinder":
        return Geometry(cylinder=Shape(radius=float(shape.get("radius")),
                                       length=float(shape.get("length"))))
    if shape.tag == "mesh":
        raw = shape.get("scale")
        scale: Any = None
        if raw is not None and raw.replace(",", " ").split():
            values = _numbers(raw)
            scale = float(values[0]) if len(values) == 1 else values
        return Geometry(mesh=Shape(filename=shape.get("filename"), scale=scale))
    raise ModelError(path, owner, f"cannot be read as URDF: Unknown tag: {shape.tag}",
                     line=shape.sourceline)


def _material(element: Any) -> Material | None:
    if element is None:
        return None
    color = element.find("color")
    rgba = None if color is None else Color(_numbers(color.get("rgba", "1 1 1 1")))
    return Material(element.get("name"), rgba)


def _shape_of(path: Path, owner: str, element: Any) -> Visual:
    return Visual(element.get("name"), origin_matrix(element.find("origin")),
                  _geometry(path, owner, element.find("geometry")),
                  _material(element.find("material")))


def _inertial(element: Any) -> Inertial | None:
    if element is None:
        return None
    mass = element.find("mass")
    inertia = element.find("inertia")
    matrix = None
    if inertia is not None:
        get = inertia.get
        matrix = np.array([[get("ixx", 1.0), get("ixy", 0.0), get("ixz", 0.0)],
                           [get("ixy", 0.0), get("iyy", 1.0), get("iyz", 0.0)],
                           [get("ixz", 0.0), get("iyz", 0.0), get("izz", 1.0)]],
                          dtype=np.float64)
    value = None if mass is None else mass.get("value", 0.0)
    return Inertial(origin_matrix(element.find("origin")),
                    None if value is None else float(value), matrix)


def urdf_tree(path: Path, root: Any) -> UrdfTree:
    """The records of a checked URDF's XML root (:func:`pinneck.checks.urdf.read_urdf_tree`)."""
    links = []
    for el in root.findall("link"):
        name = el.get("name")
        links.append(Link(name, _inertial(el.find("inertial")),
                          [_shape_of(path, name, v) for v in el.findall("visual")],
                          [_shape_of(path, name, c) for c in el.findall("collision")]))
    joints = []
    for el in root.findall("joint"):
        axis = el.find("axis")
        joints.append(Joint(el.get("name"), el.get("type"), el.find("parent").get("link"),
                            el.find("child").get("link"), origin_matrix(el.find("origin")),
                            np.array([1.0, 0, 0]) if axis is None
                            else np.array([float(v) for v in axis.get("xyz", "1 0 0").split()])))
    materials = [m for m in (_material(el) for el in root.findall("material")) if m]
    return UrdfTree(Robot(root.get("name", ""), links, joints, materials))
