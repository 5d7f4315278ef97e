"""The drawable parts of a URDF: link visuals (meshes, primitives), colours, mass-centre offsets.

Only links with a ``<visual>`` are drawn; the massless links of the 6-DOF chains (``c1_head__x``)
have none. Mesh file names are resolved relative to the URDF file (``meshes/head.obj``), with a
tolerant fallback for ``package://`` and ``file://`` names.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from pinneck.checks.urdf import read_urdf_tree
from pinneck.exceptions import ModelError, NotFoundError

#: Colour of visuals without a material (RGBA, 0 to 1).
DEFAULT_RGBA: tuple[float, float, float, float] = (0.7, 0.7, 0.7, 1.0)


@dataclass(frozen=True)
class Visual:
    """One ``<visual>`` of a link.

    Attributes:
        link: Link name.
        kind: ``"mesh"``, ``"box"``, ``"sphere"`` or ``"cylinder"``.
        origin: Pose of the visual in the link frame (4x4, m).
        rgba: Colour (0 to 1).
        mesh: Resolved mesh file (``kind == "mesh"``).
        scale: Mesh scale factors along x, y, z.
        size: Box edge lengths [m]; sphere ``(radius,)``; cylinder ``(radius, length)`` [m].
        name: The ``<visual name>`` (``"helmet"`` for the helmet shell), or ``""``.
    """

    link: str
    kind: str
    origin: np.ndarray
    rgba: tuple[float, float, float, float]
    mesh: Path | None = None
    scale: tuple[float, float, float] = (1.0, 1.0, 1.0)
    size: tuple[float, ...] = ()
    name: str = ""


@dataclass(frozen=True)
class ModelVisuals:
    """What :func:`load_visuals` found in a URDF.

    Attributes:
        name: Robot name.
        root: Root link.
        visuals: Every visual, in URDF link order.
        com_local: Mass-centre position in each link frame [m] (links with ``<inertial>``).
        rest: Pose of every link in the root frame at zero joint coordinates (4x4, m).
        parents: Parent link of every non-root link.
        inertia: Mass [kg] and central inertia matrix (3x3) [kg·m²] of each link with
            ``<inertial>``, in the link frame.
    """

    name: str
    root: str
    visuals: tuple[Visual, ...]
    com_local: dict[str, np.ndarray]
    rest: dict[str, np.ndarray]
    parents: dict[str, str]
    inertia: dict[str, tuple[float, np.ndarray]] = field(default_factory=dict)

    @property
    def links(self) -> list[str]:
        """Links with at least one visual, in URDF order, each once."""
        return list(dict.fromkeys(v.link for v in self.visuals))


def resolve_mesh(urdf_path: Path, filename: str) -> Path:
    """Find a mesh file named in a URDF.

    Args:
        urdf_path: The URDF file.
        filename: The ``<mesh filename>`` attribute.

    Returns:
        An existing file.

    Raises:
        NotFoundError: No candidate file exists.
    """
    base = urdf_path.parent
    candidates: list[Path] = []
    if filename.startswith("file://"):
        candidates.append(Path(filename[len("file://"):]))
    elif filename.startswith("package://"):
        rest = Path(filename[len("package://"):])
        candidates += [base / Path(*rest.parts[1:]), base / rest, base / "meshes" / rest.name]
    else:
        candidates.append(base / filename)
        candidates.append(base / "meshes" / Path(filename).name)
    for candidate in candidates:
        if candidate.is_file():
            return candidate
    folder = base / "meshes"
    available = [p.name for p in folder.iterdir()] if folder.is_dir() else []
    raise NotFoundError(f"mesh file (URDF {urdf_path})", filename, available)


def _rgba(material: object, named: dict[str, tuple]) -> tuple[float, float, float, float]:
    if material is None:
        return DEFAULT_RGBA
    color = getattr(material, "color", None)
    if color is not None and getattr(color, "rgba", None) is not None:
        return tuple(float(c) for c in color.rgba)  # type: ignore[return-value]
    return named.get(getattr(material, "name", None) or "", DEFAULT_RGBA)


def _visual(urdf_path: Path, link: str, vis: object, named: dict[str, tuple]) -> Visual:
    origin = getattr(vis, "origin", None)
    origin = np.eye(4) if origin is None else np.asarray(origin, dtype=float)
    rgba = _rgba(getattr(vis, "material", None), named)
    name = str(getattr(vis, "name", None) or "")
    geom = vis.geometry  # type: ignore[attr-defined]
    if geom.mesh is not None:
        scale = geom.mesh.scale
        if scale is None:
            scale3 = (1.0, 1.0, 1.0)
        else:
            s = np.broadcast_to(np.asarray(scale, dtype=float), (3,))
            scale3 = (float(s[0]), float(s[1]), float(s[2]))
        mesh = resolve_mesh(urdf_path, geom.mesh.filename)
        return Visual(link, "mesh", origin, rgba, mesh=mesh, scale=scale3, name=name)
    if geom.box is not None:
        return Visual(link, "box", origin, rgba, size=tuple(float(x) for x in geom.box.size),
                      name=name)
    if geom.sphere is not None:
        return Visual(link, "sphere", origin, rgba, size=(float(geom.sphere.radius),), name=name)
    if geom.cylinder is not None:
        cyl = geom.cylinder
        return Visual(link, "cylinder", origin, rgba, size=(float(cyl.radius), float(cyl.length)),
                      name=name)
    raise ModelError(urdf_path, link, "visual has no mesh, box, sphere or cylinder geometry")


def load_visuals(urdf_path: str | Path) -> ModelVisuals:
    """Read the visuals, mass-centre offsets and rest poses of a URDF.

    Args:
        urdf_path: The URDF file (meshes resolved relative to it).

    Returns:
        The model's drawable parts.

    Raises:
        NotFoundError: The URDF or a mesh file does not exist.
        ModelError: The URDF cannot be parsed.
    """
    path = Path(urdf_path)
    if not path.is_file():
        folder = path.parent
        available = [p.name for p in folder.iterdir()] if folder.is_dir() else []
        raise NotFoundError(f"file in {folder}", path.name, available)
    urdf = read_urdf_tree(path)
    named = {m.name: tuple(float(c) for c in m.color.rgba)
             for m in (urdf.robot.materials or []) if m.color is not None}
    visuals: list[Visual] = []
    com: dict[str, np.ndarray] = {}
    rest: dict[str, np.ndarray] = {}
    inertia: dict[str, tuple[float, np.ndarray]] = {}
    for link in urdf.robot.links:
        for vis in link.visuals or []:
            visuals.append(_visual(path, link.name, vis, named))
        if link.inertial is not None:
            origin = link.inertial.origin
            com[link.name] = np.zeros(3) if origin is None else np.asarray(origin)[:3, 3].copy()
            rot = np.eye(3) if origin is None else np.asarray(origin)[:3, :3]
            matrix = np.asarray(link.inertial.inertia, dtype=float)
            inertia[link.name] = (float(link.inertial.mass), rot @ matrix @ rot.T)
        try:
            rest[link.name] = np.asarray(urdf.get_transform(link.name, urdf.base_link), float)
        except (ValueError, KeyError) as exc:  # no path between the frames
            raise ModelError(path, link.name, f"not joined to the root link {urdf.base_link!r} "
                             f"({exc})") from None
    parents = {j.child: j.parent for j in urdf.robot.joints}
    return ModelVisuals(urdf.robot.name, urdf.base_link, tuple(visuals), com, rest, parents,
                        inertia)
