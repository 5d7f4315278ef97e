"""Scenario files (TOML): the seed's four input groups, plus simulation switches.

The groups are model, tissue, torso excitation and integration; see ``docs/scenario.md`` and
``examples/*.toml``.

Every value is checked; a bad one raises :class:`~pinneck.exceptions.InputError` naming the
file, the key, the value and what is allowed. Relative paths are relative to the scenario file.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, replace
from importlib.resources import files
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from pinneck.checks.files import path_of
from pinneck.checks.limits import MAX_TORSO_ACC_M_S2, MAX_TORSO_ANGLE_RAD
from pinneck.checks.scenario import check_document, check_has_excitation
from pinneck.checks.tables import (
    check_magnitude,
    check_time_column,
    numeric_column,
    read_csv_frame,
)
from pinneck.checks.values import string
from pinneck.exceptions import InputError, ModelError, NotFoundError
from pinneck.io.loadcache import cached_model, cached_tissue
from pinneck.io.results import Result
from pinneck.io.tomlfile import read_toml
from pinneck.occupant.model import NeckModel
from pinneck.occupant.posture import Posture, posture_from_table
from pinneck.occupant.seed_tables import STANDARD_GRAVITY
from pinneck.physics.excitation import (
    AngleProfile,
    HalfSine,
    Profile,
    TorsoMotion,
    ZeroProfile,
    acceleration_table,
    delta_v_pulse,
    trapezoid,
)
from pinneck.physics.simulate import IntegrationOptions, simulate
from pinneck.physics.tissue import DEFAULT_TISSUE, TissueSet, Unloading

if TYPE_CHECKING:  # pragma: no cover
    from pinneck.physics.contact import ContactSetup

_SECTIONS = {"name", "description", "model", "tissue", "excitation", "integration",
             "simulation", "contacts", "posture", "validation"}
_PULSE_KEYS = {
    "none": set(),
    "half_sine": {"peak", "peak_g", "duration", "start"},
    "trapezoid": {"peak", "peak_g", "rise", "plateau", "fall", "start"},
    "delta_v": {"delta_v", "duration", "start"},
    "table": {"file", "time_column", "column", "time_unit", "unit", "cfc", "scale"},
}
_TIME_UNITS = {"s": 1.0, "ms": 1e-3}
#: A file path starting with this names data bundled with pinneck (``pinneck:nbdl/...``).
BUNDLED_PREFIX = "pinneck:"
_ACC_UNITS = {"m/s2": 1.0, "m/s^2": 1.0, "g": STANDARD_GRAVITY}
_ANGLE_UNITS = {"rad": 1.0, "deg": math.pi / 180.0}


@dataclass(frozen=True)
class Scenario:
    """A parsed scenario: everything needed for one run.

    Attributes:
        name: Scenario name.
        source: File it came from.
        model: Loaded model.
        tissue: Tissue set (with any unloading override applied).
        motion: Torso motion.
        options: Integration options.
        gravity: Gravity on or off.
        raw: The parsed TOML, stored in the results' meta.json.
        contacts: Head restraint, seat and airbag surfaces (``[contacts]``), or None.
        posture: Start posture (``[posture]``, :mod:`pinneck.occupant.posture`); None: upright.
    """

    name: str
    source: str
    model: NeckModel
    tissue: TissueSet
    motion: TorsoMotion
    options: IntegrationOptions
    gravity: bool
    raw: Mapping[str, Any]
    contacts: ContactSetup | None = None
    posture: Posture | None = None

    def run(self, *, progress: bool = False) -> Result:
        """Simulate this scenario."""
        meta: dict[str, Any] = {"scenario": {"name": self.name, "source": self.source,
                                             "input": dict(self.raw)}}
        subject = _subject_file(self.raw)
        if subject is not None:
            meta["subject_file"] = subject
        return simulate(self.model, self.tissue, self.motion, options=self.options,
                        gravity=self.gravity, progress=progress, contacts=self.contacts,
                        posture=self.posture, meta=meta)


def _subject_file(raw: Mapping[str, Any]) -> str | None:
    """The bundled NBDL subject file an excitation table reads (``pinneck:nbdl/...``), if any."""
    exc = raw.get("excitation")
    for table in (exc.values() if isinstance(exc, Mapping) else ()):
        name = table.get("file") if isinstance(table, Mapping) else None
        if isinstance(name, str) and name.startswith(BUNDLED_PREFIX + "nbdl/"):
            return str(files("pinneck") / "data" / name[len(BUNDLED_PREFIX):])
    return None


def _check_keys(src: str, prefix: str, table: Mapping[str, Any], allowed: set[str]) -> None:
    for key in table:
        if key not in allowed:
            raise InputError(src, f"{prefix}.{key}" if prefix else key, key,
                             "keys " + ", ".join(sorted(allowed)))


def _number(src: str, key: str, value: Any) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
        raise InputError(src, key, value, "a finite number")
    return float(value)


def _table(src: str, key: str, value: Any) -> Mapping[str, Any]:
    if not isinstance(value, Mapping):
        raise InputError(src, key, value, "a table")
    return value


def _path(src: str, key: str, value: Any, base: Path) -> Path:
    if not isinstance(value, str) or not value:
        raise InputError(src, key, value, "a file path (string)")
    if value.startswith(BUNDLED_PREFIX):  # data shipped inside the package
        p = Path(str(files("pinneck") / "data" / value[len(BUNDLED_PREFIX):]))
    else:
        p = path_of(src, key, value)
        p = p if p.is_absolute() else base / p
    try:
        found = p.is_file()
    except OSError:
        found = False
    if not found:
        raise InputError(src, key, value, f"an existing file (looked for {p})")
    return p


def read_column_table(src: str, key: str, table: Mapping[str, Any], base: Path,
                      units: Mapping[str, float], default_unit: str) -> tuple[np.ndarray,
                                                                              np.ndarray]:
    """Read (time [s], values [SI]) from the CSV a ``kind = "table"`` entry names."""
    path = _path(src, f"{key}.file", table.get("file"), base)
    frame = read_csv_frame(path)
    tcol = table.get("time_column", "time_s")
    col = table.get("column")
    for k, c in ((f"{key}.time_column", tcol), (f"{key}.column", col)):
        if not isinstance(c, str) or c not in frame.columns:
            raise InputError(src, k, c, f"a column of {path.name}: " + ", ".join(
                map(str, frame.columns)))
    tcol, col = str(tcol), str(col)
    tunit = table.get("time_unit", "s")
    unit = table.get("unit", default_unit)
    if not isinstance(tunit, str) or tunit not in _TIME_UNITS:
        raise InputError(src, f"{key}.time_unit", tunit, "one of " + ", ".join(_TIME_UNITS))
    if not isinstance(unit, str) or unit not in units:
        raise InputError(src, f"{key}.unit", unit, "one of " + ", ".join(units))
    lines = frame.lines
    t_file = numeric_column(path, tcol, list(frame[tcol]))
    t = check_time_column(path, tcol, t_file, tunit, lines, min_samples=4)
    y = numeric_column(path, col, list(frame[col])) * units[unit]
    bound, what = ((MAX_TORSO_ANGLE_RAD, "half a turn") if units is _ANGLE_UNITS
                   else (MAX_TORSO_ACC_M_S2, "200 g at the torso"))
    check_magnitude(path, col, y / units[unit], bound / units[unit], unit, lines, what)
    return t, y


def _profile(src: str, key: str, table: Mapping[str, Any], base: Path) -> Profile:
    kind = table.get("kind", "none")
    if not isinstance(kind, str) or kind not in _PULSE_KEYS:
        raise InputError(src, f"{key}.kind", kind, "one of " + ", ".join(_PULSE_KEYS))
    _check_keys(src, key, table, _PULSE_KEYS[kind] | {"kind"})
    try:
        if kind == "none":
            return ZeroProfile()
        if kind == "table":
            t, a = read_column_table(src, key, table, base, _ACC_UNITS, "m/s2")
            cfc = table.get("cfc")
            if cfc is not None:  # phaseless SAE J211/1 low-pass of the table (as pinneck nbdl)
                cfc = _number(src, f"{key}.cfc", cfc)
            # scale: the direction cosine of a pulse file given as a magnitude (-1, 0.7071...)
            a = a * _number(src, f"{key}.scale", table.get("scale", 1.0))
            return acceleration_table(t, a, source=src, key=key, cfc=cfc)
        if kind == "delta_v":
            return delta_v_pulse(_number(src, f"{key}.delta_v", table.get("delta_v")),
                                 duration=_number(src, f"{key}.duration",
                                                  table.get("duration")),
                                 start=_number(src, f"{key}.start", table.get("start", 0.0)))
        if ("peak" in table) == ("peak_g" in table):
            raise InputError(src, f"{key}.peak", None, "exactly one of peak [m/s²] or peak_g [g]")
        peak = (_number(src, f"{key}.peak", table["peak"]) if "peak" in table else
                _number(src, f"{key}.peak_g", table["peak_g"]) * STANDARD_GRAVITY)
        start = _number(src, f"{key}.start", table.get("start", 0.0))
        if kind == "half_sine":
            return HalfSine(peak, _number(src, f"{key}.duration", table.get("duration")), start)
        return trapezoid(peak, rise=_number(src, f"{key}.rise", table.get("rise")),
                         plateau=_number(src, f"{key}.plateau", table.get("plateau", 0.0)),
                         fall=_number(src, f"{key}.fall", table.get("fall")), start=start)
    except InputError as exc:
        if exc.source in ("pulse", "table"):  # re-anchor messages on the scenario file
            raise InputError(src, f"{key}.{exc.key}", exc.value, exc.allowed) from None
        raise


def _vector(src: str, key: str, value: Any) -> tuple[float, float, float]:
    if not isinstance(value, list) or len(value) != 3:
        raise InputError(src, key, value, "a list of 3 numbers")
    x, y, z = (_number(src, key, v) for v in value)
    return (x, y, z)


def motion_from_table(src: str, table: Mapping[str, Any], base: Path,
                      model: NeckModel) -> TorsoMotion:
    """Build the torso motion from a scenario's ``[excitation]`` table."""
    _check_keys(src, "excitation", table, {"x", "y", "z", "rotation", "driven_point"})
    profiles = tuple(_profile(src, f"excitation.{ax}", _table(src, f"excitation.{ax}",
                                                              table.get(ax, {})), base)
                     for ax in "xyz")
    point_raw = table.get("driven_point", "reference")
    if point_raw == "reference":
        point = (0.0, 0.0, 0.0)
    elif point_raw == "t1":
        if "t1" not in model.points:
            raise InputError(src, "excitation.driven_point", point_raw,
                             "'reference' or a 3-vector: this model has no torso_c7 joint")
        placement = model.model.frames[model.points["t1"]].placement
        px, py, pz = (float(v) for v in placement.translation)
        point = (px, py, pz)
    else:
        point = _vector(src, "excitation.driven_point", point_raw)
    rot = _table(src, "excitation.rotation", table.get("rotation", {}))
    _check_keys(src, "excitation.rotation", rot,
                {"kind", "axis", "file", "time_column", "column", "time_unit", "unit"})
    rkind = rot.get("kind", "none")
    if not isinstance(rkind, str) or rkind not in ("none", "table"):
        raise InputError(src, "excitation.rotation.kind", rkind, "none or table")
    angle = AngleProfile()
    if rkind == "table":
        t, th = read_column_table(src, "excitation.rotation", rot, base, _ANGLE_UNITS, "rad")
        angle = AngleProfile(t, th, source=src, key="excitation.rotation")
    axis = _vector(src, "excitation.rotation.axis", rot.get("axis", [0.0, 1.0, 0.0]))
    try:
        return TorsoMotion(profiles, angle, axis, point)  # type: ignore[arg-type]
    except InputError as exc:
        raise InputError(src, f"excitation.{exc.key}", exc.value, exc.allowed) from None


def scenario_from_dict(data: Mapping[str, Any], *, source: str = "<dict>",
                       base: Path | None = None) -> Scenario:
    """Validate a parsed scenario and load everything it names."""
    src = source
    base = base or Path.cwd()
    check_document(src, data)
    _check_keys(src, "", data, _SECTIONS)
    mtab = _table(src, "model", data.get("model", {}))
    _check_keys(src, "model", mtab, {"urdf", "lock", "helmet"})
    urdf = string(src, "model.urdf", mtab.get("urdf", "head_neck"),
                  "a bundled model name or a .urdf path (string)")
    if urdf.endswith(".urdf") or "/" in urdf:
        urdf = str(_path(src, "model.urdf", urdf, base))
    try:
        if "helmet" in mtab:  # [model.helmet]: a helmeted copy of the model, cached
            from pinneck.occupant.helmet import helmet_from_table

            urdf = str(helmet_from_table(src, mtab["helmet"], urdf))
        model = cached_model(urdf, lock=mtab.get("lock"))  # once per file in a sweep
    except NotFoundError as exc:
        names = ", ".join(exc.available)
        raise InputError(src, "model.urdf", exc.name,
                         f"a bundled model ({names}) or a .urdf path") from None
    except ModelError:
        raise  # names the URDF file itself
    except InputError as exc:
        if exc.source not in ("model", "lock"):  # names its own file (the URDF, a helmet)
            raise
        raise exc.anchored(src, f"model.{exc.key}") from None
    ttab = _table(src, "tissue", data.get("tissue", {}))
    _check_keys(src, "tissue", ttab, {"file", "unloading", "muscles"})
    tfile = string(src, "tissue.file", ttab.get("file", DEFAULT_TISSUE),
                   "a bundled tissue set name or a .toml path (string)")
    if tfile.endswith(".toml") or "/" in tfile:
        tfile = str(_path(src, "tissue.file", tfile, base))
    try:
        tissue = cached_tissue(tfile)
    except NotFoundError as exc:
        names = ", ".join(exc.available)
        raise InputError(src, "tissue.file", exc.name,
                         f"a bundled tissue set ({names}) or a .toml path") from None
    if "unloading" in ttab:
        try:
            unloading = Unloading(ttab["unloading"])
        except ValueError:
            raise InputError(src, "tissue.unloading", ttab["unloading"],
                             "one of " + ", ".join(u.value for u in Unloading)) from None
        tissue = replace(tissue, unloading=unloading)
    muscles = ttab.get("muscles", True)
    if not isinstance(muscles, bool):
        raise InputError(src, "tissue.muscles", muscles,
                         "true (the tissue set's [muscles] act, if it has them) or false")
    if not muscles:
        tissue = replace(tissue, muscles=None)
    motion = motion_from_table(src, _table(src, "excitation", data.get("excitation", {})),
                               base, model)
    posture = posture_from_table(src, data.get("posture"), model, tissue)
    if posture is not None:
        motion = posture.torso_motion(motion, source=src)
    itab = dict(_table(src, "integration", data.get("integration", {})))
    allowed = set(IntegrationOptions.__dataclass_fields__)
    _check_keys(src, "integration", itab, allowed)
    try:
        options = IntegrationOptions(**itab)
    except InputError as exc:
        raise exc.anchored(src, f"integration.{exc.key}") from None
    stab = _table(src, "simulation", data.get("simulation", {}))
    _check_keys(src, "simulation", stab, {"gravity"})
    gravity = stab.get("gravity", True)
    if not isinstance(gravity, bool):
        raise InputError(src, "simulation.gravity", gravity, "true or false")
    check_has_excitation(src, data)
    name = data.get("name", Path(source).stem)
    contacts = None
    if "contacts" in data:  # [contacts]: head restraint, seat, airbag (pinneck.physics.contact)
        from pinneck.physics.contact.config import contacts_from_table

        contacts = contacts_from_table(src, data["contacts"])
    return Scenario(str(name), src, model, tissue, motion, options, gravity, data, contacts,
                    posture)


def load_scenario(path: str | Path) -> Scenario:
    """Read and validate a scenario TOML file."""
    p = path_of("scenario", "file", path, "a scenario TOML file")
    data = read_toml(p, source="scenario", key="file")
    return scenario_from_dict(data, source=str(p), base=p.parent.resolve())
