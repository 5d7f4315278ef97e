"""The typed, frozen records of a results folder: run metadata, injury report, NBDL rating.

Each JSON file of a results folder (``meta.json``, ``injury.json``, ``rating.json``) carries
``"schema": SCHEMA``. A file without the key was written before schemas existed (schema 1,
pinneck 0.1.0 before the results contract) and is read, its keys mapped to today's; a file of a
newer schema is refused with a message that says so. ``channels.csv`` (and the high-rate
``channels_high_rate.csv``) have no room for a version: their layout is the one of the
``meta.json`` schema beside them. Reading and writing the files is :mod:`pinneck.io.results`'s
job; this module only turns records into JSON-ready dicts and back.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from types import MappingProxyType
from typing import TYPE_CHECKING, Any

from pinneck._version import __version__
from pinneck.exceptions import InputError
from pinneck.io.fileio import jsonable

if TYPE_CHECKING:  # pragma: no cover
    from pinneck.occupant.model import NeckModel
    from pinneck.physics.excitation import TorsoMotion
    from pinneck.physics.tissue import TissueSet

#: Schema of the results folder's JSON files written by this version.
SCHEMA = 2
#: Units of each channel quantity (SI).
UNITS: Mapping[str, str] = MappingProxyType({
    "pos": "m", "vel": "m/s", "acc": "m/s²", "rot": "rad", "angvel": "rad/s",
    "angacc": "rad/s²", "force": "N", "moment": "N·m", "q": "m or rad", "qd": "m/s or rad/s",
    # head contacts (pinneck.physics.contact, docs/scenario.md)
    "contact_force": "N", "contact_point": "m", "penetration": "m", "surface_pos": "m",
    "surface_rot": "rad", "rotation": "rad", "spring_moment": "N·m"})
_EMPTY: Mapping[str, Any] = MappingProxyType({})


def freeze(obj: Any) -> Any:
    """A read-only copy: mappings become ``MappingProxyType``, lists tuples (recursively)."""
    if isinstance(obj, Mapping):
        return MappingProxyType({str(k): freeze(v) for k, v in obj.items()})
    if isinstance(obj, list | tuple):
        return tuple(freeze(v) for v in obj)
    return obj


def check_schema(data: Any, source: str | Path, what: str) -> int:
    """The schema of a parsed JSON file (1 when absent); refuse a newer or a broken one.

    Raises:
        InputError: ``data`` is not an object, or its ``schema`` is not 1 to :data:`SCHEMA`.
    """
    if not isinstance(data, Mapping):
        raise InputError(source, None, type(data).__name__, f"a JSON object ({what})")
    version = data.get("schema", 1)
    if isinstance(version, bool) or not isinstance(version, int) or not 1 <= version <= SCHEMA:
        raise InputError(source, "schema", version,
                         f"a {what} of schema 1 to {SCHEMA}: this pinneck ({__version__}) "
                         "reads no newer one; a newer pinneck wrote it, upgrade to read it")
    return version


def _mapping(value: Any, source: str | Path, key: str) -> Mapping[str, Any]:
    """``value`` if it is a JSON object, else an :class:`InputError` naming ``key``."""
    if not isinstance(value, Mapping):
        raise InputError(source, key, value, "a JSON object")
    return value


def _frozen_fields(obj: Any) -> None:
    """Freeze the mapping and list fields of a frozen dataclass instance in place."""
    for f in dataclasses.fields(obj):
        value = getattr(obj, f.name)
        if isinstance(value, Mapping | list):
            object.__setattr__(obj, f.name, freeze(value))


@dataclass(frozen=True)
class RunMeta:
    """What a run was: ``meta.json``.

    Attributes:
        pinneck_version: Version that ran it.
        model: Model name, URDF, bodies, joints and their components, points, locks, sizes.
        tissue: Tissue set name, status, source and unloading branch.
        excitation: The torso motion's description (:meth:`TorsoMotion.describe`).
        integration: Integration options and counters (``nfev``, ``wall_time_s``...).
        gravity: Whether gravity acted (``None``: not recorded).
        preload: Whether the upright posture was held by a tissue preload.
        muscles: Whether postural muscles acted.
        units: Unit of each channel quantity.
        scenario: The scenario (name, source file, parsed input), for scenario runs.
        nbdl: The NBDL test (subject, source, filter, frame reading), for ``pinneck nbdl`` runs.
        contacts: The head contacts (head restraint, seat, airbag surfaces), when any acted.
        subject_file: The NBDL subject file whose curves the run can be compared with: the one
            ``pinneck nbdl`` ran, or the bundled one a scenario's tables read.
        synthetic: A made-up folder (:mod:`pinneck.apps.viz.demo`), not a dynamics result.
        extra: Any other key (older files, user additions), kept as read.
        schema: Schema of the file it was read from (:data:`SCHEMA` when new).
    """

    pinneck_version: str = __version__
    model: Mapping[str, Any] = field(default_factory=lambda: _EMPTY)
    tissue: Mapping[str, Any] = field(default_factory=lambda: _EMPTY)
    excitation: Mapping[str, Any] = field(default_factory=lambda: _EMPTY)
    integration: Mapping[str, Any] = field(default_factory=lambda: _EMPTY)
    gravity: bool | None = None
    preload: bool | None = None
    muscles: bool | None = None
    units: Mapping[str, str] = field(default_factory=lambda: UNITS)
    scenario: Mapping[str, Any] | None = None
    nbdl: Mapping[str, Any] | None = None
    contacts: Mapping[str, Any] | None = None
    subject_file: str | None = None
    synthetic: bool = False
    extra: Mapping[str, Any] = field(default_factory=lambda: _EMPTY)
    schema: int = SCHEMA

    def __post_init__(self) -> None:
        _frozen_fields(self)

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready ``meta.json`` contents (``schema`` first; unset fields left out)."""
        out: dict[str, Any] = {"schema": SCHEMA}
        for f in dataclasses.fields(self):
            value = getattr(self, f.name)
            if f.name in ("schema", "extra") or value is None or (
                    f.name == "synthetic" and not value):
                continue
            out[f.name] = value
        out.update(self.extra)
        return jsonable(out)

    @classmethod
    def from_dict(cls, data: Any, source: str | Path = "meta.json") -> RunMeta:
        """Read parsed ``meta.json`` contents (schema 1 or 2)."""
        version = check_schema(data, source, "run metadata (meta.json)")
        rest = {k: v for k, v in data.items() if k not in ("schema", "files")}
        if version == 1:  # the two spellings of the subject file before schema 2
            subject = rest.pop("excitation_subject_file", None)
            exc = rest.get("excitation")
            if subject is None and isinstance(exc, Mapping):
                subject = exc.get("subject_file")
            if subject is not None:
                rest["subject_file"] = str(subject)
        names = {f.name for f in dataclasses.fields(cls)} - {"extra", "schema"}
        known = {k: v for k, v in rest.items() if k in names}
        for key in ("model", "tissue", "excitation", "integration", "units"):
            if key in known and not isinstance(known[key], Mapping):
                raise InputError(source, key, known[key], "a JSON object")
        extra = {k: v for k, v in rest.items() if k not in names}
        return cls(**known, extra=extra, schema=version)

    def __getitem__(self, key: str) -> Any:
        """``meta["integration"]``: a field (or an ``extra`` key) by its ``meta.json`` name."""
        if key in self.extra:
            return self.extra[key]
        names = {f.name for f in dataclasses.fields(self)} - {"extra"}
        if key in names and getattr(self, key) is not None:
            return getattr(self, key)
        raise KeyError(key)

    def get(self, key: str, default: Any = None) -> Any:
        """``meta.get("scenario")``: :meth:`__getitem__`, or ``default`` when unset."""
        try:
            return self[key]
        except KeyError:
            return default

    def replace(self, **changes: Any) -> RunMeta:
        """A copy with some fields changed."""
        return dataclasses.replace(self, **changes)


@dataclass(frozen=True)
class Criterion:
    """One injury criterion of a run.

    Attributes:
        status: ``"computed"``, or ``"not computed: <why>"``.
        value: The criterion's value (``None`` when not computed).
        unit: Unit of value and threshold (``"-"``: none).
        threshold: Limit or critical value (``None``: none).
        time_s: When the value is reached [s] (a HIC window's start).
        window_s: The HIC window [s], for HIC.
        mode: The loading mode of the peak, for Nij and Nkm (``"NTF"``...).
        filter: Filter applied to its channels.
        sample_rate_hz: Sample rate of its channels [Hz].
        validation: ``"computed only"``: not validated for the pinneck model.
        citation: Where the criterion is defined.
        domain: The pulse directions the criterion was defined for
            (:data:`pinneck.analysis.injury.domains.DOMAINS`).
        in_domain: Whether the run's pulse lies inside that domain (``None``: not checked). A
            value outside its domain is not compared with the threshold.
        details: Everything else (channels, threshold source, modes, intercepts...).
    """

    status: str
    value: float | None = None
    unit: str = "-"
    threshold: float | None = None
    time_s: float | None = None
    window_s: tuple[float, float] | None = None
    mode: str | None = None
    filter: str | None = None
    sample_rate_hz: float | None = None
    validation: str = "computed only"
    citation: str = ""
    domain: tuple[str, ...] | None = None
    in_domain: bool | None = None
    details: Mapping[str, Any] = field(default_factory=lambda: _EMPTY)

    def __post_init__(self) -> None:
        _frozen_fields(self)
        if self.window_s is not None:
            object.__setattr__(self, "window_s", tuple(self.window_s))

    @property
    def computed(self) -> bool:
        """Whether the criterion has a value."""
        return self.status == "computed"

    @property
    def exceeds(self) -> bool:
        """Whether the value reaches the threshold of a criterion inside its domain."""
        return (self.value is not None and bool(self.threshold) and self.in_domain is not False
                and abs(self.value) >= abs(self.threshold or 0.0))

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready entry: the fields (unset ones left out) and the details, flat."""
        out = {f.name: getattr(self, f.name) for f in dataclasses.fields(self)
               if f.name != "details" and getattr(self, f.name) is not None}
        return jsonable({**out, **self.details})

    @classmethod
    def from_dict(cls, data: Any, source: str | Path) -> Criterion:
        """Read one entry of ``injury.json``'s ``criteria``."""
        if not isinstance(data, Mapping) or "status" not in data:
            raise InputError(source, None, data, "a criterion object with a status")
        names = {f.name for f in dataclasses.fields(cls)} - {"details"}
        return cls(**{k: v for k, v in data.items() if k in names},
                   details={k: v for k, v in data.items() if k not in names})


@dataclass(frozen=True)
class InjuryReport:
    """Every injury criterion of a run: ``injury.json``.

    Attributes:
        run: The run's label (its results folder, when it has one).
        sample_rate_hz: Sample rate of the run's main channels [Hz].
        duration_s: Length of the run [s].
        size: Occupant size of the Nij intercepts and the HIC15 limit.
        filtering: ``"enabled"`` or ``"disabled"``.
        tolerances_file: The joint-load tolerance table used.
        criteria: Criterion name -> :class:`Criterion`, in report order.
        joint_load_margins: One row a tolerance (joint, component, direction, peak, margin...).
        warnings: What the caller should be told (skipped filters, unread files).
        pulse: The run's pulse direction (``direction``, ``delta_v_m_s``, ``source``;
            :class:`pinneck.analysis.injury.domains.Pulse`), empty when not recorded.
        pinneck_version: Version that computed it.
        schema: Schema of the file it was read from.
    """

    run: str
    sample_rate_hz: float
    duration_s: float
    size: str
    filtering: str
    tolerances_file: str
    criteria: Mapping[str, Criterion]
    joint_load_margins: tuple[Mapping[str, Any], ...] = ()
    warnings: tuple[str, ...] = ()
    pulse: Mapping[str, Any] = field(default_factory=lambda: _EMPTY)
    pinneck_version: str = __version__
    schema: int = SCHEMA

    def __post_init__(self) -> None:
        object.__setattr__(self, "criteria", MappingProxyType(dict(self.criteria)))
        object.__setattr__(self, "pulse", freeze(self.pulse))
        object.__setattr__(self, "joint_load_margins", freeze(list(self.joint_load_margins)))
        object.__setattr__(self, "warnings", tuple(self.warnings))

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready ``injury.json`` contents."""
        out = {"schema": SCHEMA, "pinneck_version": self.pinneck_version, "run": self.run,
               "sample_rate_hz": self.sample_rate_hz, "duration_s": self.duration_s,
               "size": self.size, "filtering": self.filtering,
               "tolerances_file": self.tolerances_file, "pulse": self.pulse,
               "criteria": {k: c.to_dict() for k, c in self.criteria.items()},
               "joint_load_margins": self.joint_load_margins, "warnings": self.warnings}
        return jsonable(out)

    @classmethod
    def from_dict(cls, data: Any, source: str | Path = "injury.json") -> InjuryReport:
        """Read parsed ``injury.json`` contents (schema 1 or 2)."""
        version = check_schema(data, source, "injury report (injury.json)")
        try:
            criteria = data["criteria"]
            if not isinstance(criteria, Mapping):
                raise InputError(source, "criteria", criteria, "an object of criteria")
            return cls(
                run=str(data.get("run", data.get("results_dir", ""))),  # schema 1: results_dir
                sample_rate_hz=float(data["sample_rate_hz"]),
                duration_s=float(data["duration_s"]), size=str(data["size"]),
                filtering=str(data["filtering"]), tolerances_file=str(data["tolerances_file"]),
                criteria={str(k): Criterion.from_dict(v, f"{source}: criteria.{k}")
                          for k, v in criteria.items()},
                joint_load_margins=tuple(data.get("joint_load_margins", ())),
                warnings=tuple(str(w) for w in data.get("warnings", ())),
                pulse=_mapping(data.get("pulse", {}), source, "pulse"),
                pinneck_version=str(data.get("pinneck_version", "unknown")), schema=version)
        except KeyError as exc:
            raise InputError(source, str(exc.args[0]), "missing",
                             "an injury report written by `pinneck injury`") from None
        except (TypeError, ValueError) as exc:
            raise InputError(source, None, str(exc),
                             "an injury report written by `pinneck injury`") from None


@dataclass(frozen=True)
class RatingReport:
    """ISO/TS 18571 ratings of an NBDL run against its volunteer: ``rating.json``.

    Attributes:
        subject: NBDL subject id.
        source: The subject file.
        tissue: Tissue set name.
        unloading: Its unloading branch.
        muscles: Whether postural muscles acted.
        t1_frame: Reading of the T1 accelerations' frame (``"lab"`` or ``"t1"``).
        head_point: The model point compared with the head channels.
        peak_head_roty_deg: ``{"model": ..., "subject": ...}`` peak head flexion [deg].
        ratings: Channel -> ISO/TS 18571 scores (overall, corridor, phase, magnitude, slope).
        schema: Schema of the file it was read from.
    """

    subject: str
    source: str
    tissue: str
    unloading: str
    muscles: bool
    t1_frame: str
    head_point: str
    peak_head_roty_deg: Mapping[str, float]
    ratings: Mapping[str, Mapping[str, float]]
    schema: int = SCHEMA
    extra: Mapping[str, Any] = field(default_factory=lambda: _EMPTY)

    def __post_init__(self) -> None:
        _frozen_fields(self)

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready ``rating.json`` contents."""
        out = {f.name: getattr(self, f.name) for f in dataclasses.fields(self)
               if f.name not in ("schema", "extra")}
        return jsonable({"schema": SCHEMA, **out, **self.extra})

    @classmethod
    def from_dict(cls, data: Any, source: str | Path = "rating.json") -> RatingReport:
        """Read parsed ``rating.json`` contents (schema 1 or 2)."""
        version = check_schema(data, source, "NBDL rating (rating.json)")
        names = {f.name for f in dataclasses.fields(cls)} - {"schema", "extra"}
        missing = sorted(names - set(data))
        if missing:
            raise InputError(source, missing[0], "missing",
                             "a rating written by `pinneck nbdl`")
        return cls(**{k: data[k] for k in names}, schema=version,
                   extra={k: v for k, v in data.items() if k not in names | {"schema"}})


def run_metadata(neck: NeckModel, tissue: TissueSet, motion: TorsoMotion, *,
                 integration: dict[str, Any], gravity: bool, preload: bool, muscles: bool,
                 **extra: Any) -> RunMeta:
    """The metadata of a run (:class:`RunMeta`).

    ``extra`` keys that are fields of :class:`RunMeta` (``scenario``, ``nbdl``,
    ``subject_file``, ``contacts``) fill them; any other key goes to its ``extra``.
    """
    fields = {k: extra.pop(k) for k in ("scenario", "nbdl", "subject_file", "contacts")
              if k in extra}
    return RunMeta(
        model={"name": neck.name, "urdf": str(neck.urdf_path),
               "bodies": [b.name for b in neck.bodies],
               "joints": {c.name: list(c.components) for c in neck.connections},
               "points": sorted(neck.points), "locked": sorted(neck.locked),
               "nq": neck.model.nq, "nv": neck.model.nv, "nv_neck": neck.nv_neck},
        tissue={"name": tissue.name, "status": tissue.status, "source": tissue.source,
                "unloading": tissue.unloading.value},
        excitation=motion.describe(), integration=integration, gravity=gravity,
        preload=preload, muscles=muscles, **fields, extra=extra)
