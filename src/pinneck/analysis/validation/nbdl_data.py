"""Loader of the NBDL volunteer sled tests bundled with pinneck, in SI units.

The data live in the package (``pinneck/data/nbdl``, read through
:mod:`importlib.resources`, so they are found in any kind of install): NBDL 15 g frontal
volunteer sled tests, one CSV file a subject (``subject-<id>.csv``). :func:`load_nbdl`
reads one, :func:`bundled_nbdl_subjects` lists the bundled subjects
(:func:`pinneck.analysis.validation.nbdl_corridor` gives mean, standard deviation and envelope
across subjects).

Frames and signs. Our frame: X forward, Y left, Z up. NBDL: the same axes; flexion is a
positive rotation about +Y. Assumptions, which the data do not record (see
``data/nbdl/README.md``): the T1 and head accelerations are taken as given, in the
laboratory frame, not in a frame turning with T1 or the head; the point where the head
acceleration was measured is not known. Time 0 is not sled onset, and subjects are not
aligned in time by anything here.
"""

from __future__ import annotations

import csv
import io
import os
import re
from collections.abc import Mapping
from dataclasses import dataclass
from importlib.resources import files
from importlib.resources.abc import Traversable
from pathlib import Path
from types import MappingProxyType

import numpy as np
from numpy.typing import ArrayLike, NDArray

from pinneck.analysis.signals import require_uniform_steps
from pinneck.analysis.validation._common import _DEG, _frozen, _number, _read_path
from pinneck.checks.tables import check_nbdl_columns
from pinneck.exceptions import InputError, NotFoundError
from pinneck.occupant.seed_tables import STANDARD_GRAVITY

__all__ = [
    "NBDL_CHANNELS",
    "NBDL_COLUMNS",
    "NBDL_TIME_COLUMN",
    "NbdlChannel",
    "NbdlTest",
    "bundled_nbdl_subjects",
    "load_nbdl",
]


@dataclass(frozen=True)
class NbdlChannel:
    """One measured channel of the NBDL files.

    Attributes:
        name: Our name of the channel, the attribute of :class:`NbdlTest` holding it.
        column: Column name in the CSV files.
        file_unit: Unit in the files.
        si_unit: SI unit of :class:`NbdlTest`.
        factor: SI value = ``factor`` x file value.
        description: What the channel is.
    """

    name: str
    column: str
    file_unit: str
    si_unit: str
    factor: float
    description: str


#: Name of the time column of the NBDL files (milliseconds).
NBDL_TIME_COLUMN: str = "time_ms"

#: The measured channels of the NBDL files, in file order (data/nbdl/README.md).
NBDL_CHANNELS: tuple[NbdlChannel, ...] = (
    NbdlChannel("t1_acc_x", "t1_ax_g", "g", "m/s²", STANDARD_GRAVITY, "T1 linear acceleration, X"),
    NbdlChannel("t1_acc_z", "t1_az_g", "g", "m/s²", STANDARD_GRAVITY, "T1 linear acceleration, Z"),
    NbdlChannel("t1_disp_x", "t1_x_mm", "mm", "m", 1e-3, "T1 displacement from the sled, X"),
    NbdlChannel("t1_disp_z", "t1_z_mm", "mm", "m", 1e-3, "T1 displacement from the sled, Z"),
    NbdlChannel("t1_rot_y", "t1_roty_deg", "deg", "rad", _DEG, "T1 rotation about Y"),
    NbdlChannel("head_acc_x", "head_ax_g", "g", "m/s²", STANDARD_GRAVITY,
                "head linear acceleration, X"),
    NbdlChannel("head_acc_z", "head_az_g", "g", "m/s²", STANDARD_GRAVITY,
                "head linear acceleration, Z"),
    NbdlChannel("head_disp_x", "head_x_mm", "mm", "m", 1e-3, "head displacement from the sled, X"),
    NbdlChannel("head_disp_z", "head_z_mm", "mm", "m", 1e-3, "head displacement from the sled, Z"),
    NbdlChannel("head_rot_y", "head_roty_deg", "deg", "rad", _DEG, "head rotation about Y"),
    NbdlChannel(
        "head_alpha_y",
        "head_alphay_rad_s2",
        "rad/s^2",
        "rad/s²",
        1.0,
        "head angular acceleration about Y",
    ),
)

#: Every column of an NBDL file, in file order.
NBDL_COLUMNS: tuple[str, ...] = (NBDL_TIME_COLUMN, *(c.column for c in NBDL_CHANNELS))

_NBDL_BY_NAME: Mapping[str, NbdlChannel] = MappingProxyType({c.name: c for c in NBDL_CHANNELS})
_NBDL_FILE = re.compile(r"^subject-(?P<id>.+)\.csv$")


#: A channel's samples, one a time step (read-only).
Samples = NDArray[np.float64]


@dataclass(frozen=True, eq=False, repr=False)
class NbdlTest:
    """One NBDL sled test, in SI units.

    Arrays are read-only. Each channel attribute is named as in :data:`NBDL_CHANNELS`;
    :meth:`to_file_units` and :meth:`file_columns` give values back in the file's units.

    Attributes:
        subject: Subject id (``"1635"``), from the file name ``subject-<id>.csv``.
        source: File the test was read from.
        time_s: Time [s] (t = 0 is not sled onset).
        t1_acc_x: T1 linear acceleration, X [m/s²].
        t1_acc_z: T1 linear acceleration, Z [m/s²].
        t1_disp_x: T1 displacement from the sled, X [m].
        t1_disp_z: T1 displacement from the sled, Z [m].
        t1_rot_y: T1 rotation about Y, flexion positive [rad].
        head_acc_x: Head linear acceleration, X [m/s²].
        head_acc_z: Head linear acceleration, Z [m/s²].
        head_disp_x: Head displacement from the sled, X [m].
        head_disp_z: Head displacement from the sled, Z [m].
        head_rot_y: Head rotation about Y in the laboratory frame, flexion positive [rad].
        head_alpha_y: Head angular acceleration about Y [rad/s²].
    """

    subject: str
    source: str
    time_s: Samples
    t1_acc_x: Samples
    t1_acc_z: Samples
    t1_disp_x: Samples
    t1_disp_z: Samples
    t1_rot_y: Samples
    head_acc_x: Samples
    head_acc_z: Samples
    head_disp_x: Samples
    head_disp_z: Samples
    head_rot_y: Samples
    head_alpha_y: Samples

    def __repr__(self) -> str:
        """The test without its arrays: ``NbdlTest(subject='1635', source=...)``."""
        return f"NbdlTest(subject={self.subject!r}, source={self.source!r})"

    @property
    def dt_s(self) -> float:
        """Time step [s]."""
        return float(self.time_s[1] - self.time_s[0])

    def channel(self, name: str) -> NDArray[np.float64]:
        """Return a channel in SI units by our name (``"head_rot_y"``) [SI unit].

        Raises:
            NotFoundError: No channel has that name.
        """
        return getattr(self, _nbdl_channel(name).name)

    def to_file_units(self, name: str, values: ArrayLike | None = None) -> NDArray[np.float64]:
        """Convert SI values of a channel to the unit of the NBDL files.

        Args:
            name: Our channel name (``"head_rot_y"``), or ``"time_s"``.
            values: Values in SI units (a simulated response, say) [SI unit]; ``None``:
                this test's own channel.

        Returns:
            The values in the file's unit (g, mm, deg, ms or rad/s^2).

        Raises:
            NotFoundError: No channel has that name.
        """
        if name == "time_s":
            si = self.time_s if values is None else np.asarray(values, dtype=np.float64)
            return si / 1e-3
        channel = _nbdl_channel(name)
        si = self.channel(name) if values is None else np.asarray(values, dtype=np.float64)
        return si / channel.factor

    def file_columns(self) -> dict[str, NDArray[np.float64]]:
        """Return the whole test in the file's units, keyed by CSV column, in file order."""
        columns = {NBDL_TIME_COLUMN: self.to_file_units("time_s")}
        for channel in NBDL_CHANNELS:
            columns[channel.column] = self.to_file_units(channel.name)
        return columns


def _nbdl_channel(name: str) -> NbdlChannel:
    """Look a channel up by our name."""
    try:
        return _NBDL_BY_NAME[name]
    except (KeyError, TypeError):
        raise NotFoundError("NBDL channel", str(name), _NBDL_BY_NAME) from None


def _nbdl_dir() -> Traversable:
    """Folder of the bundled NBDL files."""
    return files("pinneck").joinpath("data", "nbdl")


def bundled_nbdl_subjects() -> list[str]:
    """Return the ids of the bundled NBDL subjects, found from the file names, sorted."""
    subjects = []
    for entry in _nbdl_dir().iterdir():
        match = _NBDL_FILE.match(entry.name)
        if match and entry.is_file():
            subjects.append(match.group("id"))
    return sorted(subjects, key=_natural_key)


def _natural_key(text: str) -> tuple[int, int, str]:
    """Sort numeric ids by value, before other ids."""
    return (0, int(text), text) if text.isdigit() else (1, 0, text)


def load_nbdl(path_or_subject: str | int | os.PathLike[str]) -> NbdlTest:
    """Load one NBDL sled test, converted to SI units.

    Args:
        path_or_subject: A bundled subject id (``"1635"``, see
            :func:`bundled_nbdl_subjects`) or the path of a CSV file in the same format:
            comma-separated, a header with exactly the columns of :data:`NBDL_COLUMNS`
            (any order), one row a time, times in ms strictly increasing in uniform steps.

    Returns:
        The test; its subject id is the ``<id>`` of a file name ``subject-<id>.csv``, else
        the file name without its suffix.

    Raises:
        NotFoundError: ``path_or_subject`` names no bundled subject and is no path.
        InputError: The file does not exist, a column is missing, unknown or repeated, a
            value is not a finite number, a row has the wrong number of fields, there are
            fewer than 2 rows, or the times do not increase in uniform steps.
    """
    source: str
    if not isinstance(path_or_subject, str | int | os.PathLike) or isinstance(
            path_or_subject, bool):
        raise InputError("load_nbdl", "path_or_subject", path_or_subject,
                         "a bundled subject id or the path of an NBDL CSV file")
    if isinstance(path_or_subject, os.PathLike):
        path = Path(path_or_subject)
        text, source = _read_path(path), str(path)
    else:
        key = str(path_or_subject)
        bundled = bundled_nbdl_subjects()
        if key in bundled:
            resource = _nbdl_dir().joinpath(f"subject-{key}.csv")
            text, source = resource.read_text(encoding="utf-8-sig"), str(resource)
            path = Path(resource.name)
        elif Path(key).suffix or os.sep in key or "/" in key:
            path = Path(key)
            text, source = _read_path(path), str(path)
        else:
            raise NotFoundError("bundled NBDL subject", key, bundled)
    match = _NBDL_FILE.match(path.name)
    subject = match.group("id") if match else path.stem
    columns, lines = _parse_nbdl(text, source)
    time_ms = columns[NBDL_TIME_COLUMN]
    require_uniform_steps(time_ms, source=source, unit="ms",
                          sample=lambda k: f"{NBDL_TIME_COLUMN}, line {lines[k]}")
    check_nbdl_columns(source, columns, lines, {c.column: c.file_unit for c in NBDL_CHANNELS},
                       NBDL_TIME_COLUMN)
    arrays = {c.name: _frozen(columns[c.column] * c.factor) for c in NBDL_CHANNELS}
    return NbdlTest(subject=subject, source=source, time_s=_frozen(time_ms * 1e-3), **arrays)


def _parse_nbdl(text: str, source: str) -> tuple[dict[str, NDArray[np.float64]], list[int]]:
    """Parse the text of an NBDL file: one float array per column, each row's line number."""
    rows = [(n, row) for n, row in enumerate(csv.reader(io.StringIO(text)), start=1) if row]
    expected = ", ".join(NBDL_COLUMNS)
    if not rows:
        raise InputError(source, None, "an empty file", f"a header with the columns {expected}")
    header = [name.strip() for name in rows[0][1]]
    for name in header:
        if header.count(name) > 1:
            raise InputError(source, name, "a repeated column", f"each column once: {expected}")
        if name not in NBDL_COLUMNS:
            raise InputError(source, name, "an unknown column", f"only the columns {expected}")
    for name in NBDL_COLUMNS:
        if name not in header:
            raise InputError(source, name, "missing", f"the columns {expected}")
    data = rows[1:]
    if len(data) < 2:
        raise InputError(source, "rows", len(data), "at least 2 data rows")
    values = np.empty((len(data), len(header)))
    for k, (line, row) in enumerate(data):
        if len(row) != len(header):
            raise InputError(
                source, f"line {line}", f"{len(row)} fields", f"{len(header)} fields, one a column"
            )
        for c, cell in enumerate(row):
            values[k, c] = _number(cell, source, f"{header[c]}, line {line}")
    columns = {name: values[:, c].copy() for c, name in enumerate(header)}
    return columns, [line for line, _ in data]
