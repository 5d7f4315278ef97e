"""Validation cases as files: a scenario TOML plus a ``[validation]`` table.

A case is an ordinary scenario (``pinneck run`` runs it) whose ``[validation]`` table says
what the run is compared with (``docs/validation.md``, "Validation cases", has the keys)::

    [validation]
    kind = "time_history"            # or "segments" (quasi-static moment-rotation)
    reference = "pinneck:kang2018/side.csv"
    format = "multiheader"           # or "columns" (one header row, a time column)
    header_rows = 3
    reference_kind = "mean"          # curve | mean | corridor
    specimens = ["1", "2"]
    window_ms = [0.0, 200.0]         # or window = "peak": 0 to peak_factor x time of peak
    [validation.thresholds]          # acceptance: minimum mean rating of a channel group
    kinematics = 0.75
    [[validation.channels]]
    label = "ax"
    model = "head.acc.x"             # a model channel (pinneck.analysis.validation.derived)
    column = "ax"                    # the reference's quantity / column
    axes = "head"
    frame = "sae_j211"
    unit = "g"
    group = "kinematics"

A case in another direction or with another pulse is the same file with its excitation
(direction or pulse file) changed: nothing here depends on which test it is.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from pinneck.analysis.validation.reference import FORMATS, KINDS
from pinneck.exceptions import InputError
from pinneck.io.tomlfile import read_toml

#: Case kinds.
CASE_KINDS: tuple[str, ...] = ("time_history", "segments")
_CASE_KEYS = {"kind", "reference", "format", "header_rows", "specimen_row", "time_column",
              "reference_kind", "specimens", "window_ms", "window", "peak_factor", "dt_ms",
              "thresholds", "channels", "description", "series", "quantity_row",
              "peak_channels", "inside_threshold"}
_CHANNEL_KEYS = {"label", "model", "column", "specimens", "axes", "point_m", "base_point_m",
                 "minus", "zero_start", "frame", "sign", "unit", "group", "threshold",
                 "reference_kind", "joints", "window_ms", "time_column"}


@dataclass(frozen=True)
class CaseChannel:
    """One rated channel: the model quantity and the reference column it is compared with.

    Attributes:
        label: Name in the ratings and figures.
        column: Reference quantity (multiheader) or column (columns).
        group: Channel group (acceptance thresholds apply to a group's mean rating).
        spec: The whole channel table (model quantity, frame, sign, unit...), for
            :func:`pinneck.analysis.validation.derived.model_signal`.
    """

    label: str
    column: str
    group: str
    spec: Mapping[str, Any]


@dataclass(frozen=True)
class ValidationCase:
    """A parsed case: its scenario file and the ``[validation]`` table.

    Attributes:
        name: Case name (the scenario's ``name``).
        path: The case file.
        kind: ``time_history`` or ``segments``.
        reference: The reference data file.
        table: The whole ``[validation]`` table.
        channels: The rated channels.
        thresholds: Group -> minimum mean overall rating (acceptance), may be empty.
    """

    name: str
    path: Path
    kind: str
    reference: Path
    table: Mapping[str, Any]
    channels: tuple[CaseChannel, ...]
    thresholds: Mapping[str, float] = field(default_factory=dict)

    @property
    def reference_kind(self) -> str:
        """``curve``, ``mean`` or ``corridor``."""
        return str(self.table.get("reference_kind", "curve"))


def _resolve(src: str, key: str, value: Any, base: Path) -> Path:
    from pinneck.physics.scenario import BUNDLED_PREFIX

    if not isinstance(value, str) or not value:
        raise InputError(src, key, value, "a file path (string)")
    if value.startswith(BUNDLED_PREFIX):
        from importlib.resources import files

        p = Path(str(files("pinneck") / "data" / value[len(BUNDLED_PREFIX):]))
    else:
        p = Path(value) if Path(value).is_absolute() else base / value
    if not p.is_file():
        raise InputError(src, key, value, f"an existing file (looked for {p})")
    return p


def case_from_dict(data: Mapping[str, Any], path: Path) -> ValidationCase:
    """Validate the ``[validation]`` table of a parsed case file.

    Raises:
        InputError: A missing or unknown key or a bad value, naming the file and the key.
    """
    src = str(path)
    table = data.get("validation")
    if not isinstance(table, Mapping):
        raise InputError(src, "validation", table, "a [validation] table (this is not a case)")
    for key in table:
        if key not in _CASE_KEYS:
            raise InputError(src, f"validation.{key}", key, "keys " + ", ".join(sorted(
                _CASE_KEYS)))
    kind = table.get("kind", "time_history")
    if kind not in CASE_KINDS:
        raise InputError(src, "validation.kind", kind, "one of " + ", ".join(CASE_KINDS))
    if table.get("format", "columns") not in FORMATS:
        raise InputError(src, "validation.format", table.get("format"),
                         "one of " + ", ".join(FORMATS))
    if table.get("reference_kind", "curve") not in KINDS:
        raise InputError(src, "validation.reference_kind", table.get("reference_kind"),
                         "one of " + ", ".join(KINDS))
    reference = _resolve(src, "validation.reference", table.get("reference"),
                         path.parent.resolve())
    window = table.get("window_ms")
    if window is not None and (not isinstance(window, list) or len(window) != 2 or not all(
            isinstance(v, int | float) and math.isfinite(v) for v in window)
            or window[1] <= window[0]):
        raise InputError(src, "validation.window_ms", window, "[start, end] in ms, end > start")
    if table.get("window", "fixed") not in ("fixed", "peak"):
        raise InputError(src, "validation.window", table.get("window"), "fixed or peak")
    raw = table.get("channels")
    if not isinstance(raw, list) or not raw:
        raise InputError(src, "validation.channels", raw, "a non-empty [[validation.channels]]"
                         " array")
    channels = []
    for i, ch in enumerate(raw):
        where = f"validation.channels[{i}]"
        if not isinstance(ch, Mapping):
            raise InputError(src, where, ch, "a table")
        for key in ch:
            if key not in _CHANNEL_KEYS:
                raise InputError(src, f"{where}.{key}", key, "keys " + ", ".join(sorted(
                    _CHANNEL_KEYS)))
        for key in ("model", "column") if kind == "time_history" else ("column", "joints"):
            if key not in ch:
                raise InputError(src, f"{where}.{key}", None, "present (missing)")
        label = str(ch.get("label", ch["column"]))
        channels.append(CaseChannel(label, str(ch["column"]), str(ch.get("group", "all")),
                                    {**ch, "label": label}))
    thresholds = table.get("thresholds", {})
    if not isinstance(thresholds, Mapping) or not all(
            isinstance(v, int | float) and 0 <= v <= 1 for v in thresholds.values()):
        raise InputError(src, "validation.thresholds", thresholds,
                         "a table of group = minimum rating in [0, 1]")
    name = str(data.get("name", path.stem))
    return ValidationCase(name, path, str(kind), reference, dict(table), tuple(channels),
                          {str(k): float(v) for k, v in thresholds.items()})


def load_case(path: str | Path) -> ValidationCase:
    """Read a case file (a scenario TOML with a ``[validation]`` table)."""
    p = Path(path)
    return case_from_dict(read_toml(p, source="case", key="file"), p)


def bundled_cases() -> list[Path]:
    """The shipped catalogue: every case in ``pinneck/data/cases``, sorted by name."""
    from importlib.resources import files

    folder = Path(str(files("pinneck") / "data" / "cases"))
    return sorted(folder.glob("*.toml"))
