"""The scenario's ``[contacts]`` table (keys documented in ``docs/scenario.md``).

Every value is checked; a bad one raises :class:`~pinneck.exceptions.InputError` naming the
file, the key (``contacts.surface[0].characteristic.loading.force``), the value and what is
allowed.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

from pinneck.exceptions import InputError
from pinneck.physics.contact.characteristic import Characteristic
from pinneck.physics.contact.setup import CARRIERS, ContactSetup, Seat, Surface

_TOP = {"surface", "seat", "head_link"}
_SURFACE = {"name", "attached", "size", "rounding", "pitch_deg", "centre", "backset", "height",
            "characteristic"}
_CHAR = {"loading", "permanent_set", "unloading_exponent", "damping", "damping_ramp",
         "friction", "friction_velocity"}
_LOADING = {"power": {"kind", "stiffness", "exponent"}, "table": {"kind", "penetration", "force"}}
_SEAT = {"pivot", "stiffness", "yield_moment", "hardening", "damping", "inertia"}


def _keys(src: str, key: str, table: Any, allowed: set[str]) -> Mapping[str, Any]:
    if not isinstance(table, Mapping):
        raise InputError(src, key, table, "a table with keys " + ", ".join(sorted(allowed)))
    for k in table:
        if k not in allowed:
            raise InputError(src, f"{key}.{k}", k, "keys " + ", ".join(sorted(allowed)))
    return table


def _num(src: str, key: str, value: Any, *, required: bool = True) -> float:
    if value is None and required:
        raise InputError(src, key, None, "a number (missing)")
    if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
        raise InputError(src, key, value, "a finite number")
    return float(value)


def _list(src: str, key: str, value: Any, length: int | None = None) -> tuple[float, ...]:
    if not isinstance(value, list) or (length is not None and len(value) != length) or (
            not value):
        raise InputError(src, key, value, f"a list of {length or 'some'} numbers")
    return tuple(_num(src, key, v) for v in value)


def characteristic_from_table(src: str, key: str, table: Any) -> Characteristic:
    """A :class:`Characteristic` from a ``characteristic`` table."""
    t = _keys(src, key, table, _CHAR)
    load = t.get("loading")
    kind = load.get("kind") if isinstance(load, Mapping) else None
    if kind not in _LOADING:
        raise InputError(src, f"{key}.loading.kind", kind, "power or table")
    load = _keys(src, f"{key}.loading", load, _LOADING[kind])
    opts: dict[str, Any] = {}
    for k in ("permanent_set", "unloading_exponent", "damping", "damping_ramp", "friction",
              "friction_velocity"):
        if k in t:
            opts[k] = _num(src, f"{key}.{k}", t[k])
    try:
        if kind == "power":
            return Characteristic(stiffness=_num(src, f"{key}.loading.stiffness",
                                                 load.get("stiffness")),
                                  exponent=_num(src, f"{key}.loading.exponent",
                                                load.get("exponent", 1.0)), **opts)
        return Characteristic(
            table_penetration=_list(src, f"{key}.loading.penetration", load.get("penetration")),
            table_force=_list(src, f"{key}.loading.force", load.get("force")), **opts)
    except InputError as exc:
        if exc.source == "characteristic":
            raise InputError(src, f"{key}.{exc.key}", exc.value, exc.allowed) from None
        raise


def _surface(src: str, key: str, table: Any) -> Surface:
    t = _keys(src, key, table, _SURFACE)
    name = t.get("name")
    if not isinstance(name, str) or not name.isidentifier():
        raise InputError(src, f"{key}.name", name, "a name of letters, digits and _ "
                         "(the channels' prefix, e.g. head_restraint)")
    attached = t.get("attached", "sled")
    if attached not in CARRIERS:
        raise InputError(src, f"{key}.attached", attached, "one of " + ", ".join(CARRIERS))
    if "centre" in t and ("backset" in t or "height" in t):
        raise InputError(src, f"{key}.centre", t["centre"],
                         "either centre or backset and height, not both")
    if "centre" not in t and not ("backset" in t and "height" in t):
        raise InputError(src, f"{key}.backset", t.get("backset"),
                         "centre [x, y, z] [m], or both backset and height [m]")
    centre = _list(src, f"{key}.centre", t["centre"], 3) if "centre" in t else None
    try:
        return Surface(
            name=name, size=_list(src, f"{key}.size", t.get("size"), 3),  # type: ignore[arg-type]
            rounding=_num(src, f"{key}.rounding", t.get("rounding", 0.0)),
            characteristic=characteristic_from_table(src, f"{key}.characteristic",
                                                     t.get("characteristic")),
            attached=attached, pitch=math.radians(_num(src, f"{key}.pitch_deg",
                                                       t.get("pitch_deg", 0.0))),
            centre=centre,  # type: ignore[arg-type]
            backset=_num(src, f"{key}.backset", t["backset"]) if "backset" in t else None,
            height=_num(src, f"{key}.height", t["height"]) if "height" in t else None)
    except InputError as exc:
        if exc.source == f"contacts.{name}":
            raise InputError(src, f"{key}.{exc.key}", exc.value, exc.allowed) from None
        raise


def _seat(src: str, table: Any) -> Seat:
    t = _keys(src, "contacts.seat", table, _SEAT)
    values = {k: _num(src, f"contacts.seat.{k}", t[k]) for k in _SEAT - {"pivot"} if k in t}
    if "stiffness" not in values:
        raise InputError(src, "contacts.seat.stiffness", None, "a number [N·m/rad] (missing)")
    if "pivot" not in t:
        raise InputError(src, "contacts.seat.pivot", None, "[x, y, z] [m] (missing)")
    try:
        return Seat(pivot=_list(src, "contacts.seat.pivot", t["pivot"], 3),  # type: ignore[arg-type]
                    **values)
    except InputError as exc:
        raise InputError(src, f"contacts.seat.{exc.key}", exc.value, exc.allowed) from None


def contacts_from_table(src: str, table: Any) -> ContactSetup:
    """A :class:`ContactSetup` from a scenario's ``[contacts]`` table.

    Raises:
        InputError: A missing, unknown or bad key, naming the file and the key.
    """
    t = _keys(src, "contacts", table, _TOP)
    raw = t.get("surface", [])
    if not isinstance(raw, list) or not raw:
        raise InputError(src, "contacts.surface", raw,
                         "one or more [[contacts.surface]] tables")
    surfaces = tuple(_surface(src, f"contacts.surface[{i}]", s) for i, s in enumerate(raw))
    seat = _seat(src, t["seat"]) if "seat" in t else None
    # Without [contacts.seat] a surface attached to the seat moves with the sled.
    head = t.get("head_link", "head")
    if not isinstance(head, str):
        raise InputError(src, "contacts.head_link", head, "a link name")
    try:
        return ContactSetup(surfaces, seat, head)
    except InputError as exc:
        raise InputError(src, exc.key, exc.value, exc.allowed) from None
