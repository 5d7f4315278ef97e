"""Joint-load tolerance tables (TOML) and the margins of a run's peak loads against them.

File format (version 1)::

    version = 1                      # optional; 1 is the only version

    [c1_head.force_z]                # [<joint name>.<component>]
    tension = 4170.0                 # limit on the positive peak [N]
    compression = 4000.0             # limit on the magnitude of the negative peak [N]
    source = "49 CFR 571.208 S6.6(b)-(c)"   # required citation
    note = "Hybrid III 50th male"    # optional

Joint names are those of the results folder (``torso_c7`` ... ``c1_head``, ``head_jaw``).
Components are ``force_x``, ``force_y``, ``force_z`` [N] and ``moment_x``, ``moment_y``,
``moment_z`` [N·m], in the lower body's joint frame and in the SAE J211/1 load-cell sign
convention: the load the upper body exerts on the lower one, which is the *negative* of the
simulator's joint-load channels (load on the upper body). So ``force_z > 0`` is tension
(``c1_head.force.z < 0``) and ``moment_y > 0`` is flexion. Limits are positive magnitudes:
``positive`` and ``negative`` for any component, or the names ``tension``/``compression``
(``force_z``), ``anterior``/``posterior`` (``force_x``) and ``flexion``/``extension``
(``moment_y``). At least one limit per entry; a missing one is not checked. Every error names
the file, the dotted key, the value found and what is allowed.
"""

from __future__ import annotations

import functools
import re
import tomllib
from collections.abc import Mapping
from dataclasses import dataclass, replace
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from pinneck.analysis.signals import check_signal, check_time
from pinneck.exceptions import InputError

#: Load components a table may name, with their units.
COMPONENTS: dict[str, str] = {
    "force_x": "N", "force_y": "N", "force_z": "N",
    "moment_x": "N·m", "moment_y": "N·m", "moment_z": "N·m",
}
#: Names that may stand for ``positive`` / ``negative``, by component.
ALIASES: dict[str, tuple[str, str]] = {
    "force_z": ("tension", "compression"),
    "force_x": ("anterior", "posterior"),
    "moment_y": ("flexion", "extension"),
}
_JOINT_NAME = re.compile(r"^[a-z][a-z0-9]*_[a-z0-9_]+$")
DEFAULT_TOLERANCES = "data/tolerances/default.toml"


@dataclass(frozen=True)
class Tolerance:
    """Limits on one load component of one joint.

    Attributes:
        joint: Joint name.
        component: Load component (a key of :data:`COMPONENTS`).
        positive: Limit on the positive peak [N or N·m], or ``None``.
        negative: Limit on the magnitude of the negative peak [N or N·m], or ``None``.
        source: Citation.
        note: Optional remark.
    """

    joint: str
    component: str
    positive: float | None
    negative: float | None
    source: str
    note: str | None = None

    def labels(self) -> tuple[str, str]:
        """Names of the positive and negative directions (e.g. tension, compression)."""
        return ALIASES.get(self.component, ("positive", "negative"))


@dataclass(frozen=True)
class LoadMargin:
    """Peak of one load component in one direction compared with its tolerance.

    Attributes:
        joint: Joint name.
        component: Load component.
        direction: Direction name (``tension``, ``negative``...).
        tolerance: Limit [N or N·m].
        unit: ``"N"`` or ``"N·m"``.
        source: Citation of the limit.
        peak: Peak load in that direction (magnitude) [N or N·m], ``None`` if not computed.
        time_s: Time of the peak [s], ``None`` if not computed.
        margin: ``peak / tolerance`` [-] (above 1: tolerance exceeded), ``None`` if not computed.
        status: ``"computed"`` or ``"not computed: <reason>"``.
    """

    joint: str
    component: str
    direction: str
    tolerance: float
    unit: str
    source: str
    peak: float | None = None
    time_s: float | None = None
    margin: float | None = None
    status: str = "computed"


@dataclass(frozen=True)
class ToleranceTable:
    """A validated tolerance table.

    Attributes:
        entries: One entry per (joint, component).
        source: File the table was read from.
    """

    entries: tuple[Tolerance, ...]
    source: str


def load_tolerances(path: str | Path | None = None) -> ToleranceTable:
    """Read and validate a tolerance table; ``None`` reads the bundled default table.

    Raises:
        InputError: If the file is missing, not TOML, or breaks the format.
    """
    if path is None:
        ref = resources.files("pinneck").joinpath(DEFAULT_TOLERANCES)
        text, source = ref.read_text(encoding="utf-8"), f"pinneck/{DEFAULT_TOLERANCES}"
    else:
        source = str(path)
        try:
            text = Path(path).read_text(encoding="utf-8")
        except OSError as exc:
            raise InputError(source, None, exc.strerror or str(exc),
                             "a readable TOML tolerance file") from None
    return _parsed(text, source)


@functools.lru_cache(maxsize=8)
def _parsed(text: str, source: str) -> ToleranceTable:
    """The table of a file's text, parsed once.

    Frozen, so shared by every call with the same text (a sweep evaluates the same table
    for every run). Errors are not cached.
    """
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise InputError(source, None, str(exc), "valid TOML") from None
    return parse_tolerances(data, source=source)


def parse_tolerances(data: Mapping[str, Any], *, source: str = "<tolerances>") -> ToleranceTable:
    """Validate a tolerance table already parsed from TOML (see the module docstring).

    Raises:
        InputError: On any departure from the format.
    """
    version = data.get("version", 1)
    if version != 1 or isinstance(version, bool):
        raise InputError(source, "version", version, "1")
    entries: list[Tolerance] = []
    for joint, components in data.items():
        if joint == "version":
            continue
        if not isinstance(components, Mapping):
            raise InputError(source, joint, components,
                             "a table of load components such as [c1_head.force_z]")
        if not _JOINT_NAME.match(joint):
            raise InputError(source, joint, joint,
                             "a joint name <lower>_<upper> such as c1_head or torso_c7")
        if not components:
            raise InputError(source, joint, {}, f"at least one of {', '.join(COMPONENTS)}")
        for component, entry in components.items():
            entries.append(_parse_entry(source, joint, component, entry))
    if not entries:
        raise InputError(source, None, "no entries", "at least one [joint.component] table")
    return ToleranceTable(entries=tuple(entries), source=source)


def joint_load_margins(
    time_s: ArrayLike,
    loads: Mapping[str, Mapping[str, ArrayLike]],
    table: ToleranceTable,
) -> list[LoadMargin]:
    """Compare the peak of each tabulated load with its tolerance.

    Args:
        time_s: Sample times [s].
        loads: Samples by joint name, then component (``loads["c1_head"]["force_z"]``) [N or
            N·m], in the J211 convention of the table (the negated simulator channels). A
            missing joint or component gives ``status = "not computed: ..."``.
        table: Tolerances (see :func:`load_tolerances`).

    Returns:
        One :class:`LoadMargin` per limit (two for an entry with both limits).

    Raises:
        InputError: On a bad time vector or load signal.
    """
    t = check_time(time_s, uniform=False)
    out: list[LoadMargin] = []
    for tol in table.entries:
        samples = loads.get(tol.joint, {}).get(tol.component)
        x = None if samples is None else check_signal(
            samples, t.size, name=f"loads[{tol.joint!r}][{tol.component!r}]")
        for sign, limit, label in ((1.0, tol.positive, tol.labels()[0]),
                                   (-1.0, tol.negative, tol.labels()[1])):
            if limit is None:
                continue
            base = LoadMargin(joint=tol.joint, component=tol.component, direction=label,
                              tolerance=limit, unit=COMPONENTS[tol.component], source=tol.source)
            if x is None:
                out.append(replace(base, status=f"not computed: missing channel "
                                    f"{tol.joint}.{tol.component.replace('_', '.')}"))
                continue
            signed = sign * x
            k = int(np.argmax(signed))
            peak = max(float(signed[k]), 0.0)
            out.append(replace(base, peak=peak, time_s=float(t[k]), margin=peak / limit))
    return out


def _parse_entry(source: str, joint: str, component: str, entry: object) -> Tolerance:
    key = f"{joint}.{component}"
    if component not in COMPONENTS:
        raise InputError(source, key, component, f"a component: {', '.join(COMPONENTS)}")
    if not isinstance(entry, Mapping):
        raise InputError(source, key, entry, "a table with limits and a source")
    pos_alias, neg_alias = ALIASES.get(component, ("positive", "negative"))
    names = {"positive": "positive", "negative": "negative", pos_alias: "positive",
             neg_alias: "negative"}
    allowed = sorted({*names, "source", "note"})
    limits: dict[str, float] = {}
    for name, value in entry.items():
        if name not in allowed:
            raise InputError(source, f"{key}.{name}", name, f"one of {', '.join(allowed)}")
        if name in ("source", "note"):
            continue
        unit = COMPONENTS[component]
        if isinstance(value, bool) or not isinstance(value, int | float) or not (
                np.isfinite(value) and value > 0):
            raise InputError(source, f"{key}.{name}", value, f"a positive number [{unit}]")
        if names[name] in limits:
            raise InputError(source, f"{key}.{name}", value,
                             f"one limit per direction ({name} repeats {names[name]})")
        limits[names[name]] = float(value)
    if not limits:
        raise InputError(source, key, dict(entry), f"at least one of {pos_alias}, {neg_alias}")
    cite = entry.get("source")
    if not isinstance(cite, str) or not cite.strip():
        raise InputError(source, f"{key}.source", cite, "a non-empty citation string")
    note = entry.get("note")
    if note is not None and not isinstance(note, str):
        raise InputError(source, f"{key}.note", note, "a string")
    return Tolerance(joint=joint, component=component, positive=limits.get("positive"),
                     negative=limits.get("negative"), source=cite.strip(), note=note)
