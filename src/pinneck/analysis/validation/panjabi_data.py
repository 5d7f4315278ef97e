"""Loader of the Panjabi (2001) moment-rotation curves bundled with pinneck, in SI units.

The data live in the package (``pinneck/data/panjabi``, read through
:mod:`importlib.resources`, so they are found in any kind of install): Panjabi et al.
(2001) moment-rotation curves of each cervical level, one ';'-separated file a plane.
:func:`load_panjabi` reads one.

Frames and signs. Our frame: X forward, Y left, Z up. Panjabi: flexion-extension is a
rotation about Y (component ``"ry"``, flexion positive); lateral bending about X
(``"rx"``); axial rotation about Z (``"rz"``). For the last two, the data say only that
positive is one side, not which: their sign is unknown (:attr:`PanjabiPlane.sign_known` is
``False``), so compare them with a model by magnitude or with both signs.
"""

from __future__ import annotations

import csv
import io
import os
from collections.abc import Mapping
from dataclasses import dataclass, field
from importlib.resources import files
from pathlib import Path
from types import MappingProxyType

import numpy as np
from numpy.typing import NDArray

from pinneck.analysis.validation._common import _DEG, _frozen, _number, _read_path
from pinneck.exceptions import InputError, NotFoundError

__all__ = [
    "NEUTRAL_ZONE_MOMENT",
    "PANJABI_LEVELS",
    "PANJABI_LEVEL_JOINTS",
    "PANJABI_PLANES",
    "PANJABI_PLANE_COMPONENTS",
    "PanjabiLevel",
    "PanjabiPlane",
    "load_panjabi",
]

#: The planes of the Panjabi files (file name without ``.csv``).
PANJABI_PLANES: tuple[str, ...] = ("flexion-extension", "lateral_bending", "axial_rotation")

#: The levels of the Panjabi files, head to C7.
PANJABI_LEVELS: tuple[str, ...] = ("C0C1", "C1C2", "C2C3", "C3C4", "C4C5", "C5C6", "C6C7")

#: Our joint for each Panjabi level (C0 is the head; C7-T1 is not measured).
PANJABI_LEVEL_JOINTS: Mapping[str, str] = MappingProxyType(
    {
        "C0C1": "c1_head",
        "C1C2": "c2_c1",
        "C2C3": "c3_c2",
        "C3C4": "c4_c3",
        "C4C5": "c5_c4",
        "C5C6": "c6_c5",
        "C6C7": "c7_c6",
    }
)

#: Rotation component of our joints that each plane exercises (X forward, Y left, Z up).
PANJABI_PLANE_COMPONENTS: Mapping[str, str] = MappingProxyType(
    {"flexion-extension": "ry", "lateral_bending": "rx", "axial_rotation": "rz"}
)

#: Whether the data fix the sign: flexion is positive about +Y; lateral bending and axial
#: rotation are positive to one side, which the data do not say.
_PANJABI_SIGN_KNOWN: Mapping[str, bool] = MappingProxyType(
    {"flexion-extension": True, "lateral_bending": False, "axial_rotation": False}
)

#: Rows whose moment is at most this far from 0 belong to the neutral zone [N·m]: the
#: nearest load step, 0.33 N·m, is 6 times farther.
NEUTRAL_ZONE_MOMENT: float = 0.05


@dataclass(frozen=True, eq=False)
class PanjabiLevel:
    """Moment-rotation curve of one level, one plane; arrays are read-only.

    Attributes:
        level: Level as in the file (``"C0C1"``).
        joint: Our joint (``"c1_head"``, see :data:`PANJABI_LEVEL_JOINTS`).
        moment_nm: Applied moment, in file order (from +1 to -1 N·m) [N·m].
        rotation_rad: Rotation at each moment [rad].
        neutral_zone_rad: Ends of the neutral zone, lower and upper [rad]: the least and
            greatest rotation among the rows whose moment is within
            :data:`NEUTRAL_ZONE_MOMENT` of 0 (in every bundled file these are the two rows
            nearest M = 0).
        neutral_zone_rows: Indices of those two rows in the arrays (lower end, upper end).
    """

    level: str
    joint: str
    moment_nm: NDArray[np.float64] = field(repr=False)
    rotation_rad: NDArray[np.float64] = field(repr=False)
    neutral_zone_rad: tuple[float, float]
    neutral_zone_rows: tuple[int, int]


@dataclass(frozen=True, eq=False)
class PanjabiPlane:
    """Panjabi (2001) moment-rotation curves of every level in one plane.

    Attributes:
        plane: ``"flexion-extension"``, ``"lateral_bending"`` or ``"axial_rotation"``.
        component: Our rotation component it exercises: ``"ry"``, ``"rx"`` or ``"rz"``.
        sign_known: Whether positive values have a known direction (flexion-extension:
            flexion, positive about +Y); for the other planes it is one side, unknown.
        source: File the curves were read from.
        levels: Curves by level (``"C0C1"`` ...), head first.
    """

    plane: str
    component: str
    sign_known: bool
    source: str
    levels: Mapping[str, PanjabiLevel] = field(repr=False)

    def joint(self, joint: str) -> PanjabiLevel:
        """Return the curve of one of our joints (``"c2_c1"``).

        Raises:
            NotFoundError: No level of this plane maps to that joint.
        """
        for level in self.levels.values():
            if level.joint == joint:
                return level
        raise NotFoundError(
            f"joint measured in {self.plane}", joint, (lv.joint for lv in self.levels.values())
        )


def load_panjabi(plane: str, *, path: str | os.PathLike[str] | None = None) -> PanjabiPlane:
    """Load the Panjabi (2001) moment-rotation curves of one plane, in SI units.

    Args:
        plane: ``"flexion-extension"``, ``"lateral_bending"`` or ``"axial_rotation"``.
        path: A file in the same format to read instead of the bundled one: ';'-separated,
            row 1 the level of each column (two columns a level), row 2 ``M`` (moment
            [N·m]) then ``R`` (rotation [deg]), then one row a load; a level with fewer
            loads leaves its last cells empty.

    Returns:
        The curves of every level in the file, rotations converted from deg to rad.

    Raises:
        NotFoundError: ``plane`` is none of the three.
        InputError: The file does not exist; a header names an unknown level, a level twice,
            not ``M`` then ``R``; a value is not a finite number; a level has a moment
            without a rotation, a gap, fewer than 3 rows, or fewer than two rows within
            0.05 N·m of zero moment.
    """
    if plane not in PANJABI_PLANES:
        raise NotFoundError("Panjabi plane", str(plane), PANJABI_PLANES)
    if path is None:
        resource = files("pinneck").joinpath("data", "panjabi", f"{plane}.csv")
        text, source = resource.read_text(encoding="utf-8-sig"), str(resource)
    else:
        text, source = _read_path(Path(path)), str(path)
    levels = _parse_panjabi(text, source)
    return PanjabiPlane(
        plane=plane,
        component=PANJABI_PLANE_COMPONENTS[plane],
        sign_known=_PANJABI_SIGN_KNOWN[plane],
        source=source,
        levels=MappingProxyType(levels),
    )


def _parse_panjabi(text: str, source: str) -> dict[str, PanjabiLevel]:
    """Parse the text of a Panjabi file into one curve per level."""
    rows = [row for row in csv.reader(io.StringIO(text), delimiter=";")]
    while rows and not any(cell.strip() for cell in rows[-1]):
        rows.pop()
    if len(rows) < 2:
        raise InputError(source, None, f"{len(rows)} rows", "a header of two rows, then data")
    names = [cell.strip() for cell in rows[0]]
    quantities = [cell.strip() for cell in rows[1]]
    if len(names) % 2 or len(quantities) != len(names):
        raise InputError(
            source, "header", f"{len(names)} and {len(quantities)} columns", "two columns a level"
        )
    levels: dict[str, PanjabiLevel] = {}
    for c in range(0, len(names), 2):
        level = names[c]
        if level not in PANJABI_LEVELS:
            raise InputError(
                source, f"column {c + 1}", level, f"a level: {', '.join(PANJABI_LEVELS)}"
            )
        if names[c + 1] != level:
            raise InputError(source, f"column {c + 2}", names[c + 1], f"{level} (its R column)")
        if level in levels:
            raise InputError(source, f"column {c + 1}", level, "each level once")
        if (quantities[c], quantities[c + 1]) != ("M", "R"):
            raise InputError(
                source,
                f"{level}, line 2",
                f"{quantities[c]};{quantities[c + 1]}",
                "M;R (moment [N·m], then rotation [deg])",
            )
        levels[level] = _panjabi_level(level, rows, c, source)
    return levels


def _panjabi_level(level: str, rows: list[list[str]], c: int, source: str) -> PanjabiLevel:
    """Read the two columns of one level, from line 3 down to its last filled row."""
    moments: list[float] = []
    rotations: list[float] = []
    ended_at = 0
    for line, row in enumerate(rows[2:], start=3):
        m_cell = row[c].strip() if c < len(row) else ""
        r_cell = row[c + 1].strip() if c + 1 < len(row) else ""
        if not m_cell and not r_cell:
            ended_at = ended_at or line
            continue
        if ended_at:
            raise InputError(
                source, f"{level}, line {ended_at}", "an empty row", "no gap inside a curve"
            )
        if not m_cell or not r_cell:
            raise InputError(
                source,
                f"{level} {'M' if not m_cell else 'R'}, line {line}",
                "",
                "a moment and a rotation on every row of a curve",
            )
        moments.append(_number(m_cell, source, f"{level} M, line {line}"))
        rotations.append(_number(r_cell, source, f"{level} R, line {line}"))
    if len(moments) < 3:
        raise InputError(source, level, f"{len(moments)} rows", "at least 3 rows")
    moment = np.array(moments)
    rotation = np.array(rotations) * _DEG
    near_zero = np.flatnonzero(np.abs(moment) <= NEUTRAL_ZONE_MOMENT)
    if near_zero.size < 2:
        raise InputError(
            source,
            level,
            f"{near_zero.size} rows with |M| <= {NEUTRAL_ZONE_MOMENT} N·m",
            "two or more rows near zero moment (the ends of the neutral zone)",
        )
    lower = int(near_zero[np.argmin(rotation[near_zero])])
    upper = int(near_zero[np.argmax(rotation[near_zero])])
    return PanjabiLevel(
        level=level,
        joint=PANJABI_LEVEL_JOINTS[level],
        moment_nm=_frozen(moment),
        rotation_rad=_frozen(rotation),
        neutral_zone_rad=(float(rotation[lower]), float(rotation[upper])),
        neutral_zone_rows=(lower, upper),
    )
