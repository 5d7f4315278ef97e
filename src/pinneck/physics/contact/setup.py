"""What a scenario's ``[contacts]`` describes: surfaces, their carrier, and the seat.

Frames: every position is given in the world frame at t = 0, which is also the sled frame
(it translates with the excitation's driven point and does not rotate). A surface is fixed
to the sled (``attached = "sled"``) or to the seatback (``"seat"``); the seatback rotates about
its recliner pivot (fixed to the sled) under the occupant's load, if a ``[contacts.seat]`` is
given, and is the sled otherwise. The head restraint moves with the seat, not with T1.

A head restraint is placed relative to the head at t = 0 (the rearmost point and the top of
the head's contact sphere): ``backset`` is the horizontal gap from the back of the head to the
restraint's front face, ``height`` the height of the restraint's top above the top of the
head (negative: below). Other surfaces give their ``centre``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from pinneck.exceptions import InputError
from pinneck.physics.contact.characteristic import Characteristic

#: What a surface may be fixed to.
CARRIERS: tuple[str, ...] = ("sled", "seat")


@dataclass(frozen=True)
class Surface:
    """A rounded box the head can meet.

    Attributes:
        name: Channel prefix (``head_restraint``, ``airbag``).
        size: Outer size (x, y, z) [m] in the surface's frame.
        rounding: Edge radius [m] (at most half the smallest size).
        characteristic: Force against penetration.
        attached: ``"sled"`` or ``"seat"``.
        pitch: Rotation about +Y at t = 0 [rad] (seatback-like inclination: + tips the top
            forward).
        centre: Centre at t = 0, world frame [m]; or None for a head restraint placed by
            ``backset`` and ``height``.
        backset: Gap from the back of the head to the front face at t = 0 [m].
        height: Top of the surface above the top of the head at t = 0 [m].
    """

    name: str
    size: tuple[float, float, float]
    rounding: float
    characteristic: Characteristic
    attached: str = "sled"
    pitch: float = 0.0
    centre: tuple[float, float, float] | None = None
    backset: float | None = None
    height: float | None = None

    def __post_init__(self) -> None:
        src = f"contacts.{self.name}"
        if any(not (s > 0 and math.isfinite(s)) for s in self.size):
            raise InputError(src, "size", list(self.size), "three positive lengths [m]")
        if not (0.0 <= self.rounding <= 0.5 * min(self.size)):
            raise InputError(src, "rounding", self.rounding,
                             f"0 to half the smallest size ({0.5 * min(self.size):g} m)")
        if self.attached not in CARRIERS:
            raise InputError(src, "attached", self.attached, "one of " + ", ".join(CARRIERS))
        if (self.centre is None) == (self.backset is None or self.height is None):
            raise InputError(src, "centre", self.centre,
                             "either centre [x, y, z] or both backset and height [m]")

    def centre_at_start(self, head_centre: np.ndarray, head_radius: float) -> np.ndarray:
        """The centre at t = 0 [m], from ``centre`` or from the head's position."""
        if self.centre is not None:
            return np.asarray(self.centre, float)
        assert self.backset is not None and self.height is not None  # __post_init__
        half = 0.5 * np.asarray(self.size, float)
        return np.array([head_centre[0] - head_radius - self.backset - half[0],
                         head_centre[1],
                         head_centre[2] + head_radius + self.height - half[2]])


@dataclass(frozen=True)
class Seat:
    """A seatback that rotates rearward under load about its recliner pivot.

    The spring is elastic-plastic with a memory: moment k θ up to the yield moment, then a
    hardening slope; unloading from the largest rotation reached, θ_max, with the elastic slope
    k (so a yielded seatback stays reclined). θ is rearward rotation [rad].

    Attributes:
        pivot: Recliner pivot at t = 0, world frame [m].
        stiffness: Elastic rotational stiffness k [N·m/rad].
        yield_moment: Moment at which it yields [N·m] (inf: elastic).
        hardening: Slope beyond yield [N·m/rad].
        damping: Rotational damping [N·m·s/rad].
        inertia: Moment of inertia of the seatback and head restraint about the pivot [kg·m²].
    """

    pivot: tuple[float, float, float]
    stiffness: float
    yield_moment: float = math.inf
    hardening: float = 0.0
    damping: float = 0.0
    inertia: float = 1.0

    def __post_init__(self) -> None:
        for key, low in (("stiffness", 0.0), ("yield_moment", 0.0), ("inertia", 0.0)):
            v = getattr(self, key)
            if not v > low:
                raise InputError("contacts.seat", key, v, "a positive number")
        for key in ("hardening", "damping"):
            v = getattr(self, key)
            if not (v >= 0 and math.isfinite(v)):
                raise InputError("contacts.seat", key, v, "a non-negative number")

    def moment(self, theta: float, theta_max: float) -> tuple[float, float, float]:
        """Spring moment resisting rearward rotation [N·m] and d/dθ, d/dθ_max."""
        k = self.stiffness
        theta_y = self.yield_moment / k

        def load(x: float) -> tuple[float, float]:
            if x <= theta_y:
                return k * x, k
            return self.yield_moment + self.hardening * (x - theta_y), self.hardening

        if theta >= theta_max:
            m, s = load(theta)
            return m, s, 0.0
        mm, sm = load(theta_max)
        return mm - k * (theta_max - theta), k, sm - k


@dataclass(frozen=True)
class ContactSetup:
    """The contacts of a run.

    Attributes:
        surfaces: The surfaces.
        seat: The rotating seatback, or None (the seat is the sled).
        head_link: URDF link whose collision spheres meet the surfaces.
    """

    surfaces: tuple[Surface, ...]
    seat: Seat | None = None
    head_link: str = "head"

    def __post_init__(self) -> None:
        names = [s.name for s in self.surfaces]
        if len(set(names)) != len(names):
            raise InputError("contacts", "surface.name", names, "distinct names")

    def describe(self) -> dict:
        """JSON-able description (meta.json; the replay draws the surfaces from it)."""
        return {"head_link": self.head_link,
                "surfaces": [{"name": s.name, "size": list(s.size), "rounding": s.rounding,
                              "attached": s.attached, "pitch_rad": s.pitch,
                              "centre": None if s.centre is None else list(s.centre),
                              "backset": s.backset, "height": s.height,
                              "characteristic": s.characteristic.describe()}
                             for s in self.surfaces],
                "seat": None if self.seat is None else {
                    "pivot": list(self.seat.pivot), "stiffness": self.seat.stiffness,
                    "yield_moment": self.seat.yield_moment, "hardening": self.seat.hardening,
                    "damping": self.seat.damping, "inertia": self.seat.inertia}}
