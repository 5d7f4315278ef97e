"""Tissue parameter files: the stop-law constants of every joint component, in TOML.

Format (units are fixed per component kind; see ``docs/tissue.md``)::

    [tissue]
    name = "placeholder"
    status = "placeholder"        # placeholder | literature | calibrated
    unloading = "elastic"         # elastic | zero | smooth_zero
    (pinneck.physics.tissue.law.Unloading)
    unloading_damping = 1.0       # optional, elastic only: fraction of c1 kept while a stop
    (pinneck.physics.tissue.recoil) unloads (1: the seed law, the default)

    [defaults.ry]                 # used by every joint that has an ``ry`` component
    k0 = 20.0                     # N·m/rad   (translations: N/m)
    k1 = 2000.0                   # N·m/rad²  (translations: N/m²)
    c0 = 0.5                      # N·m·s/rad (translations: N·s/m)
    c1 = 20.0                     # N·m·s/rad² (translations: N·s/m²)
    xmin = -0.1                   # rad       (translations: m)
    xmax = 0.1                    # rad       (translations: m)
    source = "where these numbers come from"

    [joints.c1_head.ry]           # a joint's own values; missing keys come from [defaults]
    k0 = 30.0

    [muscles]                     # optional: head-in-space postural muscles
    (pinneck.physics.muscles) kp = 500.0                    # N·m/rad
    kd = 20.0                     # N·m·s/rad
    max_moment = 30.0             # N·m
    axes = ["y"]

Joints are named as in the URDF (``torso_c7`` ... ``c1_head``, ``head_jaw``); components are
``x, y, z`` (translations) and ``rx, ry, rz`` (ZYX angles about X, Y, Z).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from importlib.resources import files
from pathlib import Path
from typing import Any

import numpy as np

from pinneck.checks.files import existing_file, path_of
from pinneck.checks.physical import check_tissue_document, check_tissue_value
from pinneck.exceptions import InputError, NotFoundError
from pinneck.io.tomlfile import read_toml
from pinneck.occupant.model import COMPONENTS, NeckModel
from pinneck.occupant.seed_tables import SEGMENTS, connection_name
from pinneck.physics.muscles import MuscleParams, muscles_from_dict
from pinneck.physics.tissue.law import SMOOTH_ZERO_BAND, StopLawArrays, Unloading
from pinneck.physics.tissue.recoil import KEY as UNLOADING_DAMPING
from pinneck.physics.tissue.recoil import unloading_damping_from, with_unloading_damping

PARAMETERS: tuple[str, ...] = ("k0", "k1", "c0", "c1", "xmin", "xmax")
#: Optional keys of a component: its stop's viscoelastic arm (pinneck.physics.tissue.visco),
#: g1 [-] (0: none, the default) and tau1 [s].
VISCO_PARAMETERS: tuple[str, ...] = ("g1", "tau1")
#: Joints of the bundled models; a tissue file may name these even if a model lacks them.
STANDARD_JOINTS: frozenset[str] = frozenset(
    [connection_name(a.name, b.name) for a, b in zip(SEGMENTS, SEGMENTS[1:], strict=False)]
    + [connection_name("head", "jaw")])
STATUSES: tuple[str, ...] = ("placeholder", "literature", "calibrated")
#: Name of the bundled tissue set used when a scenario names none.
DEFAULT_TISSUE = "nbdl_calibrated"

_UNITS_T = {"k0": "N/m", "k1": "N/m²", "c0": "N·s/m", "c1": "N·s/m²", "xmin": "m", "xmax": "m",
            "g1": "-", "tau1": "s"}
_UNITS_R = {"k0": "N·m/rad", "k1": "N·m/rad²", "c0": "N·m·s/rad", "c1": "N·m·s/rad²",
            "xmin": "rad", "xmax": "rad", "g1": "-", "tau1": "s"}
#: Largest relaxation strength g1 [-] and time tau1 [s] of a viscoelastic arm (ligaments'
#: instantaneous to equilibrium stiffness ratios are of order 1.5-5, their relaxation times
#: 0.01-100 s; beyond these a value is a typo).
MAX_VISCO = {"g1": 100.0, "tau1": 1000.0}


def units_of(component: str, parameter: str) -> str:
    """SI unit of a parameter of a component (``units_of("ry", "k0") == "N·m/rad"``)."""
    return (_UNITS_R if component.startswith("r") else _UNITS_T)[parameter]


@dataclass(frozen=True)
class ComponentParams:
    """Stop-law constants of one component of one joint (units: :func:`units_of`)."""

    k0: float
    k1: float
    c0: float
    c1: float
    xmin: float
    xmax: float
    source: str = ""
    #: Viscoelastic arm (pinneck.physics.tissue.visco): relaxation strength [-], 0 = none.
    g1: float = 0.0
    #: Its relaxation time [s] (> 0 when g1 > 0).
    tau1: float = 0.0


@dataclass(frozen=True)
class TissueSet:
    """A complete tissue description, as read from a file.

    Attributes:
        name: Set name.
        status: ``placeholder``, ``literature`` or ``calibrated``.
        unloading: Unloading branch of every stop.
        defaults: Per-component defaults.
        joints: Per-joint, per-component values (complete after merging the defaults).
        source: File it came from, or ``"<dict>"``.
        provenance: Free-form metadata table (``[provenance]``), e.g. from a calibration.
        muscles: Lumped postural muscles (``[muscles]``), or None for passive tissue only.
        unloading_damping: Fraction of every stop's growth damping c1 kept while it unloads
            on the ELASTIC branch [-] (1: the seed law; :mod:`pinneck.physics.tissue.recoil`).
    """

    name: str
    status: str
    unloading: Unloading
    defaults: Mapping[str, ComponentParams]
    joints: Mapping[str, Mapping[str, ComponentParams]]
    source: str
    provenance: Mapping[str, Any] = field(default_factory=dict)
    muscles: MuscleParams | None = None
    unloading_damping: float = 1.0

    def params(self, joint: str, component: str) -> ComponentParams:
        """Parameters of ``joint.component``, from the joint's table or the defaults."""
        own = self.joints.get(joint, {})
        if component in own:
            return own[component]
        if component in self.defaults:
            return self.defaults[component]
        raise InputError(self.source, f"joints.{joint}.{component}", None,
                         f"parameters {', '.join(PARAMETERS)} for this component, in "
                         f"[joints.{joint}.{component}] or [defaults.{component}]")

    def arrays_for(self, model: NeckModel) -> StopLawArrays:
        """Parameter arrays aligned with the model's neck velocity vector, shape (nv_neck,)."""
        known = {c.name for c in model.connections}
        for j in self.joints:
            if j not in known and j not in STANDARD_JOINTS:
                # Joints of other bundled models (the jaw) are fine; anything else is a typo.
                raise NotFoundError("joint", j, known, source=self.source, key=f"joints.{j}")
        rows = [self.params(c.name, k) for c in model.connections for k in c.components]
        band = np.array([SMOOTH_ZERO_BAND["rotation" if k.startswith("r") else "translation"]
                         for c in model.connections for k in c.components], dtype=float)
        cols = {p: np.array([getattr(r, p) for r in rows], dtype=float) for p in PARAMETERS}
        g1 = np.array([r.g1 for r in rows], dtype=float)
        tau1 = np.array([r.tau1 for r in rows], dtype=float)
        if not np.any(g1 > 0.0):  # no arm: the seed law alone
            arrays = StopLawArrays(**cols, band=band)
        else:
            arrays = StopLawArrays(**cols, band=band, g1=g1, tau1=tau1)
        return with_unloading_damping(arrays, self.unloading_damping)

    def to_toml(self) -> str:
        """Serialise back to the TOML format (merged joints; defaults kept)."""
        lines = ["[tissue]", f'name = "{self.name}"', f'status = "{self.status}"',
                 f'unloading = "{self.unloading.value}"',
                 *([f"{UNLOADING_DAMPING} = {self.unloading_damping!r}"]
                   if self.unloading_damping != 1.0 else []), ""]
        if self.provenance:
            lines += ["[provenance]"] + [f"{k} = {_toml_value(v)}"
                                         for k, v in self.provenance.items()] + [""]
        if self.muscles is not None:
            lines += self.muscles.to_toml()
        for comp, p in self.defaults.items():
            lines += _table(f"defaults.{comp}", comp, p)
        for joint, comps in self.joints.items():
            for comp, p in comps.items():
                lines += _table(f"joints.{joint}.{comp}", comp, p)
        return "\n".join(lines)


def _toml_value(v: Any) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int | float):
        return repr(float(v)) if isinstance(v, float) else str(v)
    if isinstance(v, list | tuple):
        return "[" + ", ".join(_toml_value(x) for x in v) + "]"
    if isinstance(v, Mapping):
        return "{ " + ", ".join(f'"{k}" = {_toml_value(x)}' for k, x in v.items()) + " }"
    return '"' + str(v).replace("\\", "\\\\").replace('"', '\\"') + '"'


def _table(header: str, comp: str, p: ComponentParams) -> list[str]:
    out = [f"[{header}]"]
    for name in PARAMETERS:
        out.append(f"{name} = {getattr(p, name)!r}  # {units_of(comp, name)}")
    if p.g1 > 0.0:  # the viscoelastic arm, written only when there is one
        for name in VISCO_PARAMETERS:
            out.append(f"{name} = {getattr(p, name)!r}  # {units_of(comp, name)}")
    if p.source:
        out.append(f"source = {_toml_value(p.source)}")
    return out + [""]


def _component(source: str, key: str, comp: str, table: Any,
               base: ComponentParams | None) -> ComponentParams:
    if comp not in COMPONENTS:
        raise InputError(source, key, comp, "a component among " + ", ".join(COMPONENTS))
    if not isinstance(table, Mapping):
        raise InputError(source, key, table, "a table of " + ", ".join(PARAMETERS))
    values: dict[str, Any] = {}
    for name, value in table.items():
        if name == "source":
            if not isinstance(value, str):
                raise InputError(source, f"{key}.source", value, "a string")
            continue
        if name not in PARAMETERS and name not in VISCO_PARAMETERS:
            raise InputError(source, f"{key}.{name}", name,
                             "keys " + ", ".join(PARAMETERS + VISCO_PARAMETERS) + " and source")
        if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(
                value):
            raise InputError(source, f"{key}.{name}", value,
                             f"a finite number in {units_of(comp, name)}")
        if name in ("k0", "k1", "c0", "c1", "g1", "tau1") and value < 0:
            raise InputError(source, f"{key}.{name}", value,
                             f"a non-negative number in {units_of(comp, name)}")
        values[name] = float(value)
    for name in PARAMETERS:
        if name not in values:
            if base is None:
                raise InputError(source, f"{key}.{name}", None,
                                 f"a number in {units_of(comp, name)} (missing, and no "
                                 f"[defaults.{comp}].{name})")
            values[name] = getattr(base, name)
    for name in VISCO_PARAMETERS:  # optional: from the defaults, else no arm
        if name not in values:
            values[name] = getattr(base, name) if base is not None else 0.0
    src = table.get("source", base.source if base else "")
    p = ComponentParams(source=src, **values)
    if p.xmin > p.xmax:
        raise InputError(source, f"{key}.xmin", p.xmin, f"xmin <= xmax (xmax = {p.xmax})")
    for name in VISCO_PARAMETERS:
        if getattr(p, name) > MAX_VISCO[name]:
            raise InputError(source, f"{key}.{name}", getattr(p, name),
                             f"a number in [0, {MAX_VISCO[name]:g}] {units_of(comp, name)}")
    if p.g1 > 0.0 and not p.tau1 > 0.0:
        raise InputError(source, f"{key}.tau1", p.tau1,
                         f"a relaxation time > 0 s when g1 > 0 (g1 = {p.g1})")
    for name in PARAMETERS:
        check_tissue_value(source, f"{key}.{name}", comp, name, getattr(p, name),
                           units_of(comp, name))
    return p


def tissue_from_dict(data: Mapping[str, Any], *, source: str = "<dict>") -> TissueSet:
    """Validate and build a :class:`TissueSet` from parsed TOML data."""
    allowed = {"tissue", "defaults", "joints", "provenance", "muscles"}
    check_tissue_document(source, data)
    for key in data:
        if key not in allowed:
            raise InputError(source, key, key, "top-level tables " + ", ".join(sorted(allowed)))
    head = data.get("tissue", {})
    status = head.get("status", "placeholder")
    if status not in STATUSES:
        raise InputError(source, "tissue.status", status, "one of " + ", ".join(STATUSES))
    unloading_raw = head.get("unloading", Unloading.ELASTIC.value)
    try:
        unloading = Unloading(unloading_raw)
    except ValueError:
        raise InputError(source, "tissue.unloading", unloading_raw,
                         "one of " + ", ".join(u.value for u in Unloading)) from None
    beta = unloading_damping_from(head, source)
    defaults = {comp: _component(source, f"defaults.{comp}", comp, t, None)
                for comp, t in data.get("defaults", {}).items()}
    joints: dict[str, dict[str, ComponentParams]] = {}
    for joint, comps in data.get("joints", {}).items():
        if not isinstance(comps, Mapping):
            raise InputError(source, f"joints.{joint}", comps, "a table of components")
        joints[joint] = {comp: _component(source, f"joints.{joint}.{comp}", comp, t,
                                          defaults.get(comp))
                         for comp, t in comps.items()}
    muscles = muscles_from_dict(data["muscles"], source) if "muscles" in data else None
    return TissueSet(str(head.get("name", Path(source).stem)), status, unloading, defaults,
                     joints, source, dict(data.get("provenance", {})), muscles, beta)


def bundled_tissues() -> list[str]:
    """Names of the tissue sets shipped with pinneck."""
    root = files("pinneck") / "data" / "tissue"
    return sorted(p.name[:-5] for p in root.iterdir() if p.name.endswith(".toml"))


def load_tissue(name_or_path: str | Path = DEFAULT_TISSUE) -> TissueSet:
    """Read a tissue file (a path, or the name of a bundled set).

    Raises:
        InputError: A bad value; the message names the file, the key, the value and what is
            allowed.
        NotFoundError: An unknown bundled name.
    """
    p = path_of("tissue", "file", name_or_path, "a bundled tissue set name or a .toml path")
    if p.suffix not in ("", ".toml") or len(p.parts) > 1:
        existing_file("tissue", "file", p, "an existing tissue TOML file or a bundled name ("
                      + ", ".join(bundled_tissues()) + ")")
    if p.suffix != ".toml" and not p.exists():
        p = Path(str(files("pinneck") / "data" / "tissue" / f"{name_or_path}.toml"))
        if not p.is_file():
            raise NotFoundError("bundled tissue set", str(name_or_path), bundled_tissues())
    return tissue_from_dict(read_toml(p, source="tissue", key="file"), source=str(p))
