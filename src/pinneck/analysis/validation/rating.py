"""The rating of one validation case: ``rating.json`` of a ``pinneck validate`` case folder.

:class:`CaseRating` is the file's typed, frozen record, with the schema of the results
folder's other files (:data:`pinneck.io.records.SCHEMA`; a file without ``schema`` was written
before schemas existed and is read as schema 1, the same keys; a newer one is refused).
:func:`write_case_rating` and :func:`read_case_rating` are its only writer and reader, through
:mod:`pinneck.io.results` (atomic write, the line of a JSON syntax error named).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from types import MappingProxyType
from typing import Any

from pinneck._version import __version__
from pinneck.exceptions import InputError
from pinneck.io.fileio import jsonable
from pinneck.io.records import SCHEMA, check_schema, freeze
from pinneck.io.results import RATING_FILE, read_json, write_json

_EMPTY: Mapping[str, Any] = MappingProxyType({})
_WHAT = "a case rating written by `pinneck validate`"


@dataclass(frozen=True)
class CaseRating:
    """Every channel's rating of one validation case against its reference.

    Attributes:
        case: Case name.
        file: The case file.
        kind: Case kind (``"time_history"`` or ``"segments"``).
        reference: The reference data file.
        reference_kind: How the reference is read (``"mean"``, ``"corridor"``...).
        description: The case's description.
        tissue: Tissue set name.
        muscles: Whether postural muscles acted.
        channels: Channel label -> its row: ``group``, ISO/TS 18571 ``overall``, ``corridor``,
            ``phase``, ``magnitude``, ``slope``, ``window_ms``, ``unit``, ``peak_model``,
            ``peak_reference``, ``inside_band`` (segment cases: the fraction of loaded
            moments inside the bounds as ``overall``).
        groups: Group -> ``mean_overall``, ``threshold``, ``met`` (and ``inside_band_min``,
            ``inside_threshold``, ``met_inside`` when the case asks for them).
        figure: The figure's file name, in the case folder.
        score: What ``overall`` means when it is not the ISO/TS 18571 rating.
        wall_time_s: How long the case took [s].
        pinneck_version: Version that rated it.
        extra: Any other key, kept as read.
        schema: Schema of the file it was read from (:data:`SCHEMA` when new).
    """

    case: str
    file: str
    kind: str
    reference: str
    reference_kind: str
    description: str
    tissue: str | None
    muscles: bool | None
    channels: Mapping[str, Mapping[str, Any]]
    groups: Mapping[str, Mapping[str, Any]]
    figure: str
    score: str | None = None
    wall_time_s: float | None = None
    pinneck_version: str = __version__
    extra: Mapping[str, Any] = field(default_factory=lambda: _EMPTY)
    schema: int = SCHEMA

    def __post_init__(self) -> None:
        for f in ("channels", "groups", "extra"):
            object.__setattr__(self, f, freeze(getattr(self, f)))

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready ``rating.json`` contents (``schema`` first, no unset ``score``)."""
        out: dict[str, Any] = {"schema": SCHEMA}
        for f in dataclasses.fields(self):
            value = getattr(self, f.name)
            if f.name not in ("schema", "extra") and not (f.name == "score" and value is None):
                out[f.name] = value
        return jsonable({**out, **self.extra})

    @classmethod
    def from_dict(cls, data: Any, source: str | Path = RATING_FILE) -> CaseRating:
        """Read parsed ``rating.json`` contents (schema 1 or 2).

        Raises:
            InputError: Not a JSON object, a newer schema, a required key missing, or
                ``channels`` / ``groups`` not objects (the file and the key named).
        """
        version = check_schema(data, source, "validation case rating (rating.json)")
        fields = {f.name for f in dataclasses.fields(cls)} - {"extra", "schema"}
        required = [f.name for f in dataclasses.fields(cls)
                    if f.default is dataclasses.MISSING and f.name in fields]
        for key in required:
            if key not in data:
                raise InputError(source, key, "missing", _WHAT)
        for key in ("channels", "groups"):
            if not isinstance(data[key], Mapping) or not all(
                    isinstance(v, Mapping) for v in data[key].values()):
                raise InputError(source, key, data[key], "an object of objects")
        return cls(**{k: v for k, v in data.items() if k in fields}, schema=version,
                   extra={k: v for k, v in data.items() if k not in fields | {"schema"}})

    def replace(self, **changes: Any) -> CaseRating:
        """A copy with some fields changed."""
        return dataclasses.replace(self, **changes)


def write_case_rating(rating: CaseRating, folder: str | Path) -> Path:
    """Write ``folder/rating.json`` atomically."""
    return write_json(Path(folder) / RATING_FILE, rating.to_dict())


def read_case_rating(folder: str | Path) -> CaseRating:
    """Read ``rating.json`` of a case folder (or the file itself).

    Raises:
        InputError: The file is not a case rating, or of a newer schema.
    """
    p = Path(folder)
    return read_json(p / RATING_FILE if p.is_dir() else p, CaseRating.from_dict)
