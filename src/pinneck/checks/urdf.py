"""Checks of a URDF file before it is loaded: encoding, XML, every number and its range.

yourdfpy and Pinocchio accept NaN origins, a 1e9 m joint offset or a 1e6 kg head and fail
later, deep in the integration (or run for minutes). This pass reads the file once, names the
1-based line, the link or joint and the attribute of the first bad value, and applies the
bounds of :mod:`pinneck.checks.limits`.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from pinneck.checks import limits
from pinneck.checks.files import read_text
from pinneck.checks.urdf_tree import UrdfTree, urdf_tree
from pinneck.exceptions import ModelError

if TYPE_CHECKING:  # pragma: no cover
    import yourdfpy

#: Numeric attributes per element: attribute -> how many numbers.
_NUMERIC: dict[str, dict[str, int]] = {
    "origin": {"xyz": 3, "rpy": 3},
    "axis": {"xyz": 3},
    "mass": {"value": 1},
    "inertia": {k: 1 for k in ("ixx", "ixy", "ixz", "iyy", "iyz", "izz")},
    "limit": {"lower": 1, "upper": 1, "effort": 1, "velocity": 1},
    "dynamics": {"damping": 1, "friction": 1},
    "color": {"rgba": 4},
    "sphere": {"radius": 1},
    "cylinder": {"radius": 1, "length": 1},
    "box": {"size": 3},
    "mesh": {"scale": 3},
}
_DOCS = "docs/inputs.md"


def _owner(elem: object) -> str | None:
    node = elem
    while node is not None:
        tag = getattr(node, "tag", None)
        if tag in ("link", "joint"):
            return str(node.get("name"))  # type: ignore[attr-defined]
        node = node.getparent()  # type: ignore[attr-defined]
    return None


def _numbers(path: Path, elem: object, attr: str, count: int) -> list[float] | None:
    raw = elem.get(attr)  # type: ignore[attr-defined]
    if raw is None:
        return None
    where = f"<{elem.tag} {attr}>"  # type: ignore[attr-defined]
    owner = _owner(elem)
    line = elem.sourceline  # type: ignore[attr-defined]
    parts = raw.split()
    try:
        values = [float(p) for p in parts]
    except ValueError:
        values = []
    if len(values) != count or not all(math.isfinite(v) for v in values):
        raise ModelError(path, owner, f"{where}: found {raw!r}; allowed: {count} finite "
                         f"number{'s' if count > 1 else ''}", line=line)
    return values


def check_urdf_file(path: str | Path) -> None:
    """Check a URDF file's text, XML and numbers (see the module text).

    Raises:
        ModelError: (an InputError) naming the file, the line, the link or joint and the
            attribute, the value found and what is allowed.
    """
    _checked_root(path)


def read_urdf_tree(path: str | Path) -> UrdfTree:
    """Check a URDF file (:func:`check_urdf_file`) and read its tree without yourdfpy.

    The records of :mod:`pinneck.checks.urdf_tree` (what loading a model and drawing it use).

    Raises:
        ModelError: The file fails a check, or has a geometry pinneck cannot read.
    """
    return urdf_tree(Path(path), _checked_root(path))


def _checked_root(path: str | Path) -> Any:
    """The XML root of a checked URDF file (see :func:`check_urdf_file`)."""
    from lxml import etree

    p = Path(path)
    text = read_text(p)
    try:
        root = etree.fromstring(text.encode("utf-8"),
                                parser=etree.XMLParser(resolve_entities=False, no_network=True))
    except etree.XMLSyntaxError as exc:
        line = exc.position[0] if exc.position else None
        raise ModelError(p, None, f"not well-formed XML: {exc.msg}", line=line) from None
    if root.tag != "robot":
        raise ModelError(p, None, f"the root element is <{root.tag}>; allowed: <robot>",
                         line=root.sourceline)
    _check_names(p, root)
    for elem in root.iter():
        if not isinstance(elem.tag, str):  # comments, processing instructions
            continue
        for attr, count in _NUMERIC.get(elem.tag, {}).items():
            values = _numbers(p, elem, attr, count)
            if values is None:
                continue
            if elem.tag == "origin" and attr == "xyz" and (
                    float(np.linalg.norm(values)) > limits.MAX_OFFSET_M):
                raise ModelError(p, _owner(elem), f"<origin xyz>: found {elem.get(attr)!r}, "
                                 f"{np.linalg.norm(values):.3g} m from its parent; allowed: "
                                 f"at most {limits.MAX_OFFSET_M:g} m (human scale; {_DOCS})",
                                 line=elem.sourceline)
    for inertial in root.iter("inertial"):
        _check_inertial(p, inertial)
    return root


def read_urdf_file(path: str | Path, *, scene_graph: bool = False) -> yourdfpy.URDF:
    """Check a URDF file (:func:`check_urdf_file`) and read it with yourdfpy, meshes unloaded.

    Args:
        path: The URDF file.
        scene_graph: Build yourdfpy's scene graph of the visuals (for drawing them).

    Raises:
        ModelError: The file fails a check, or yourdfpy cannot read it (its message quoted).
    """
    import yourdfpy

    check_urdf_file(path)
    try:
        return yourdfpy.URDF.load(str(path), build_scene_graph=scene_graph, load_meshes=False,
                                  build_collision_scene_graph=False,
                                  load_collision_meshes=False)
    except Exception as exc:  # yourdfpy raises assorted XML and value errors
        raise ModelError(path, None, f"cannot be read as URDF: {exc}") from exc


#: Attributes an element must have: tag -> attributes.
_REQUIRED: dict[str, tuple[str, ...]] = {
    "link": ("name",), "joint": ("name", "type"), "parent": ("link",), "child": ("link",),
    "mesh": ("filename",), "material": ("name",),
}


def _check_names(path: Path, root: object) -> None:
    """Raise unless links and joints are named and every joint joins two existing links."""
    links = set()
    for elem in root.iter():  # type: ignore[attr-defined]
        if not isinstance(elem.tag, str):
            continue
        for attr in _REQUIRED.get(elem.tag, ()):
            if not (elem.get(attr) or "").strip():
                raise ModelError(path, _owner(elem), f"<{elem.tag}> has no {attr}=\"...\"; "
                                 f"allowed: a <{elem.tag}> with a {attr}", line=elem.sourceline)
        if elem.tag == "link" and elem.getparent() is root:
            links.add(elem.get("name"))
    for joint in root.iter("joint"):  # type: ignore[attr-defined]
        if joint.getparent() is not root:
            continue
        for end in ("parent", "child"):
            el = joint.find(end)
            if el is None:
                raise ModelError(path, joint.get("name"), f"the joint has no <{end}>; allowed: "
                                 f"a joint with <parent link=...> and <child link=...>",
                                 line=joint.sourceline)
            if el.get("link") not in links:
                raise ModelError(path, joint.get("name"), f"<{end} link>: found "
                                 f"{el.get('link')!r}; allowed: a link of the file",
                                 line=el.sourceline)


def _check_inertial(path: Path, inertial: object) -> None:
    mass_el = inertial.find("mass")  # type: ignore[attr-defined]
    owner = _owner(inertial)
    if mass_el is None or mass_el.get("value") is None:
        return
    mass = float(mass_el.get("value"))
    lo, hi = limits.MIN_BODY_MASS_KG, limits.MAX_BODY_MASS_KG
    if mass <= 0.0:  # not a body: pinneck.occupant.model_check says why
        return
    if not lo <= mass <= hi:
        raise ModelError(path, owner, f"<mass value>: found {mass!r} kg; allowed: {lo:g} to "
                         f"{hi:g} kg (one body of a human; {_DOCS})", line=mass_el.sourceline)
    inertia_el = inertial.find("inertia")  # type: ignore[attr-defined]
    if inertia_el is None:
        return
    get = {k: float(inertia_el.get(k, "0")) for k in _NUMERIC["inertia"]}
    matrix = np.array([[get["ixx"], get["ixy"], get["ixz"]],
                       [get["ixy"], get["iyy"], get["iyz"]],
                       [get["ixz"], get["iyz"], get["izz"]]])
    moments = np.linalg.eigvalsh(matrix)
    if moments[0] <= 0.0:  # not positive definite: pinneck.occupant.model_check says so
        return
    rmin, rmax = limits.MIN_GYRATION_RADIUS_M, limits.MAX_GYRATION_RADIUS_M
    low, high = mass * rmin**2, mass * rmax**2
    if moments[0] < low or moments[-1] > high:
        raise ModelError(path, owner, f"<inertia>: principal moments {moments.tolist()} kg·m² "
                         f"for {mass:g} kg; allowed: {low:.3g} to {high:.3g} kg·m² (radius of "
                         f"gyration {rmin:g} to {rmax:g} m; {_DOCS})",
                         line=inertia_el.sourceline)
