"""Helmets: a rigid body fixed to the head, or the seed's head with mass and inertia adjusted.

Two ways to put a helmet on a pinneck model, both writing a new URDF with yourdfpy:

* :func:`add_helmet` adds a link ``helmet`` with its own mass, mass centre and inertia, fixed
  to the head by the joint ``head_helmet``. :func:`pinneck.load_model` merges it into the head's
  rigid body (same dynamics) and reports it as its own body channels (``helmet.acc.x`` ...).
* :func:`adjust_head` is the seed's variant (sections 11.1.2 and 11.3.2: "the helmets were
  modeled by adjusting the head mass and inertia"): the helmet is merged into the ``head``
  link itself, whose mass, mass centre and inertia become those of head plus helmet (parallel
  axis theorem), so ``head.acc`` is the mass centre of head and helmet together.

Default shell model (the seed gives no helmet geometry): the helmet's mass lies on a sphere
centred on the head's mass centre. A thin spherical shell of radius R has the central moment
I = 2/3 m R² about every axis; a thick shell of inner radius r and outer radius R has
I = 2/5 m (R⁵ - r⁵)/(R³ - r³), which tends to 2/3 m R² as r -> R (standard results, e.g.
Meriam & Kraige, *Engineering Mechanics: Dynamics*, Appendix B). The default radius,
``DEFAULT_RADIUS`` = 0.125 m, is a typical outer half-width of a full-face helmet (the head
itself is drawn as a sphere of 0.085 m); pass ``inertia`` to use measured values instead.

Relative mesh paths keep working: meshes that the input URDF names relative to its folder are
copied next to the output URDF (same relative paths).
"""

from __future__ import annotations

import hashlib
import json
import os
import shutil
import tempfile
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np
import pinocchio as pin
import yourdfpy

from pinneck.checks.physical import check_helmet
from pinneck.checks.urdf import read_urdf_file
from pinneck.exceptions import InputError, ModelError, NotFoundError
from pinneck.occupant.model import resolve_urdf
from pinneck.occupant.model_check import check_inertia

#: Default shell radius [m] (typical outer half-width of a full-face helmet; see module text).
DEFAULT_RADIUS = 0.125
#: Display colour of the helmet sphere (translucent, so the head stays visible).
HELMET_RGBA = (0.15, 0.2, 0.3, 0.55)


def shell_inertia(mass: float, radius: float = DEFAULT_RADIUS,
                  inner_radius: float | None = None) -> float:
    """Central moment of inertia [kg·m²] of a spherical shell (the same about every axis).

    Args:
        mass: Shell mass [kg].
        radius: Outer radius [m] (the radius of a thin shell).
        inner_radius: Inner radius [m] of a thick shell; ``None`` for a thin shell.
    """
    _positive("helmet", "mass", mass)
    _positive("helmet", "radius", radius)
    if inner_radius is None:
        return 2.0 / 3.0 * mass * radius**2
    _positive("helmet", "inner_radius", inner_radius)
    if inner_radius >= radius:
        raise InputError("helmet", "inner_radius", inner_radius, f"less than radius = {radius} m")
    r, big = inner_radius, radius
    return 0.4 * mass * (big**5 - r**5) / (big**3 - r**3)


def _positive(source: str, key: str, value: object) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float) or not np.isfinite(
            value) or value <= 0:
        raise InputError(source, key, value, "a positive finite number")
    return float(value)


def _inertia_matrix(mass: float, inertia: object, radius: float,
                    inner_radius: float | None) -> np.ndarray:
    if inertia is None:
        return np.eye(3) * shell_inertia(mass, radius, inner_radius)
    arr = np.asarray(inertia, dtype=float)
    if arr.shape == (3,):
        arr = np.diag(arr)
    if arr.shape != (3, 3):
        raise InputError("helmet", "inertia", inertia,
                         "3 principal moments [kg·m²] or a 3x3 matrix (helmet frame)")
    return arr


def read_urdf(path: str | Path) -> yourdfpy.URDF:
    """Read a URDF (bundled name or path) without loading meshes."""
    return read_urdf_file(resolve_urdf(path))


def write_urdf(urdf: yourdfpy.URDF, out: str | Path, src_dir: Path) -> Path:
    """Write ``urdf`` to ``out``, copying the meshes it names relative to ``src_dir``.

    Args:
        urdf: The model to write.
        out: Output URDF path (its folder is created).
        src_dir: Folder of the URDF the model was read from.

    Returns:
        The output path.
    """
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    for link in urdf.robot.links:
        for part in [*link.visuals, *link.collisions]:
            mesh = part.geometry.mesh if part.geometry is not None else None
            if mesh is None or "://" in mesh.filename or Path(mesh.filename).is_absolute():
                continue
            src = (src_dir / mesh.filename).resolve()
            dst = (out.parent / mesh.filename).resolve()
            if src != dst and src.is_file():
                dst.parent.mkdir(parents=True, exist_ok=True)
                shutil.copyfile(src, dst)
    writer = yourdfpy.URDF(robot=urdf.robot, build_scene_graph=False, load_meshes=False,
                           filename_handler=yourdfpy.filename_handler_null)  # keep paths as is
    writer.write_xml_file(str(out))
    return out


def _head_link(urdf: yourdfpy.URDF, head_link: str) -> yourdfpy.Link:
    if head_link not in urdf.link_map:
        raise NotFoundError("link", head_link, list(urdf.link_map))
    link = urdf.link_map[head_link]
    if link.inertial is None or not link.inertial.mass:
        raise ModelError("helmet", head_link, "the head link has no mass")
    return link


def _com_of(link: yourdfpy.Link) -> np.ndarray:
    origin = link.inertial.origin
    return np.zeros(3) if origin is None else np.asarray(origin, float)[:3, 3].copy()


def _helmet_parts(urdf: yourdfpy.URDF, head_link: str, mass: float, com_offset: object,
                  inertia: object, radius: float, inner_radius: float | None
                  ) -> tuple[np.ndarray, np.ndarray, yourdfpy.Visual]:
    check_helmet(mass, com_offset, inertia, radius, inner_radius)
    mass = _positive("helmet", "mass", mass)
    radius = _positive("helmet", "radius", radius)
    head = _head_link(urdf, head_link)
    com = _com_of(head) if com_offset is None else np.asarray(com_offset, dtype=float)
    if com.shape != (3,) or not np.all(np.isfinite(com)):
        raise InputError("helmet", "com_offset", com_offset, "a finite 3-vector [m] (head frame)")
    inertia_m = _inertia_matrix(mass, inertia, radius, inner_radius)
    check_inertia("helmet", "inertia", mass, inertia_m)
    origin = np.eye(4)
    origin[:3, 3] = com
    visual = yourdfpy.Visual(name="helmet", origin=origin, geometry=yourdfpy.Geometry(
        sphere=yourdfpy.Sphere(radius)), material=yourdfpy.Material(
            name="helmet", color=yourdfpy.Color(np.array(HELMET_RGBA))))
    return com, inertia_m, visual


def add_helmet(urdf_in: str | Path, urdf_out: str | Path, *, mass: float,
               com_offset: tuple[float, float, float] | None = None,
               inertia: object = None, radius: float = DEFAULT_RADIUS,
               inner_radius: float | None = None, head_link: str = "head") -> Path:
    """Write a copy of a model with a helmet link fixed to the head.

    Args:
        urdf_in: Input URDF (bundled name or path).
        urdf_out: Output URDF path; meshes are copied next to it.
        mass: Helmet mass [kg].
        com_offset: Helmet mass centre in the head frame [m]; default the head's mass centre.
        inertia: Central inertia [kg·m²] (3 principal moments or a 3x3 matrix, head-parallel
            axes); default the spherical shell of :func:`shell_inertia`.
        radius: Shell (outer) radius [m]; also the radius of the helmet's display sphere.
        inner_radius: Inner radius [m] of a thick shell; ``None`` for a thin shell.
        head_link: Name of the head link.

    Returns:
        The output path.
    """
    src = resolve_urdf(urdf_in)
    urdf = read_urdf(src)
    if "helmet" in urdf.link_map:
        raise ModelError(src, "helmet", "the model already has a helmet link")
    com, inertia_m, visual = _helmet_parts(urdf, head_link, mass, com_offset, inertia, radius,
                                           inner_radius)
    origin = np.eye(4)
    origin[:3, 3] = com
    urdf.robot.links.append(yourdfpy.Link(
        name="helmet", inertial=yourdfpy.Inertial(origin=origin, mass=float(mass),
                                                  inertia=inertia_m), visuals=[visual]))
    urdf.robot.joints.append(yourdfpy.Joint(name="head_helmet", type="fixed", parent=head_link,
                                            child="helmet", origin=np.eye(4)))
    return write_urdf(urdf, urdf_out, src.parent)


def adjust_head(urdf_in: str | Path, urdf_out: str | Path, *, added_mass: float,
                com_offset: tuple[float, float, float] | None = None,
                inertia: object = None, radius: float = DEFAULT_RADIUS,
                inner_radius: float | None = None, head_link: str = "head") -> Path:
    """Write a copy of a model whose head link carries the helmet (the seed's variant).

    The head's new mass is the sum, its mass centre the mass-weighted mean and its inertia the
    sum of both about that point (parallel axis theorem). Arguments as :func:`add_helmet`
    (``added_mass`` [kg] is the helmet's mass); the helmet sphere is added as a head visual.

    Returns:
        The output path.
    """
    src = resolve_urdf(urdf_in)
    urdf = read_urdf(src)
    com, inertia_m, visual = _helmet_parts(urdf, head_link, added_mass, com_offset, inertia,
                                           radius, inner_radius)
    head = _head_link(urdf, head_link)
    origin = np.eye(4) if head.inertial.origin is None else np.asarray(head.inertial.origin,
                                                                       float)
    rot = origin[:3, :3]
    own = pin.Inertia(float(head.inertial.mass), origin[:3, 3].copy(),
                      rot @ np.asarray(head.inertial.inertia, float) @ rot.T)
    total = own + pin.Inertia(float(added_mass), com, inertia_m)
    new_origin = np.eye(4)
    new_origin[:3, 3] = total.lever
    head.inertial = yourdfpy.Inertial(origin=new_origin, mass=float(total.mass),
                                      inertia=np.asarray(total.inertia).copy())
    head.visuals.append(visual)
    return write_urdf(urdf, urdf_out, src.parent)


#: Keys of a scenario's ``[model.helmet]`` table.
SCENARIO_KEYS = ("mass", "com_offset", "inertia", "radius", "inner_radius", "merge")


def cached_helmet_urdf(urdf_in: str | Path, *, merge: bool = False, **helmet: Any) -> Path:
    """Helmeted copy of a model in a cache folder (reused while its inputs are unchanged).

    Args:
        urdf_in: Input URDF (bundled name or path).
        merge: Use :func:`adjust_head` (the seed's variant) instead of :func:`add_helmet`.
        **helmet: Arguments of :func:`add_helmet` (``mass`` ...); with ``merge`` the mass is
            passed as ``added_mass``.

    Returns:
        Path of the helmeted URDF under ``<tmp>/pinneck-helmet/<hash>/``.
    """
    src = resolve_urdf(urdf_in)
    key = json.dumps({"urdf": src.read_text(), "src": str(src), "merge": merge,
                      "helmet": helmet}, sort_keys=True, default=str)
    digest = hashlib.sha1(key.encode()).hexdigest()[:16]
    folder = Path(tempfile.gettempdir()) / "pinneck-helmet" / digest
    out = folder / f"{src.stem}_helmet.urdf"
    if out.is_file():
        return out
    folder.parent.mkdir(parents=True, exist_ok=True)
    work = Path(tempfile.mkdtemp(dir=folder.parent, prefix=".build-"))
    if merge:
        mass = helmet.pop("mass")
        adjust_head(src, work / out.name, added_mass=mass, **helmet)
    else:
        add_helmet(src, work / out.name, **helmet)
    try:
        os.replace(work, folder)  # atomic: concurrent runs see a complete folder or none
    except OSError:  # another process made it first
        shutil.rmtree(work, ignore_errors=True)
    return out


def helmet_from_table(source: str, table: Mapping[str, Any], urdf_in: str | Path) -> Path:
    """Validate a scenario's ``[model.helmet]`` table and return the helmeted URDF.

    Keys: ``mass`` [kg] (required), ``com_offset`` [m, head frame], ``inertia`` (3 principal
    moments or a 3x3 matrix [kg·m²]), ``radius`` and ``inner_radius`` [m] (shell model),
    ``merge`` (true: the seed's adjusted head, :func:`adjust_head`).
    """
    if not isinstance(table, Mapping):
        raise InputError(source, "model.helmet", table, "a table with at least mass [kg]")
    for k in table:
        if k not in SCENARIO_KEYS:
            raise InputError(source, f"model.helmet.{k}", k, "keys " + ", ".join(SCENARIO_KEYS))
    if "mass" not in table:
        raise InputError(source, "model.helmet.mass", None, "the helmet mass [kg]")
    args = {k: table[k] for k in SCENARIO_KEYS if k in table and k != "merge"}
    merge = table.get("merge", False)
    if not isinstance(merge, bool):
        raise InputError(source, "model.helmet.merge", merge, "true or false")
    try:
        return cached_helmet_urdf(urdf_in, merge=merge, **args)
    except InputError as exc:
        if exc.source != "helmet":  # an error of the URDF file itself
            raise
        raise exc.anchored(source, f"model.helmet.{exc.key}") from None


__all__ = ["DEFAULT_RADIUS", "SCENARIO_KEYS", "add_helmet", "adjust_head", "cached_helmet_urdf",
           "helmet_from_table", "read_urdf", "shell_inertia", "write_urdf"]
