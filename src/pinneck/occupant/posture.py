"""Initial posture: the torso pitched, the head level, the neck in static equilibrium there.

Some tests start from a posture other than pinneck's upright one: Stemper et al. (2004) pot T1
inclined 25 deg anteriorly with the Frankfort plane horizontal (head level). A
:class:`Posture` says so in a scenario (``[posture]``, see ``docs/scenario.md``):

* the torso starts pitched forward by ``torso_pitch`` [rad] about Y (flexion positive), and
  any prescribed torso rotation adds to that start;
* the head is level: the neck's flexion-extension angles (``ry`` of every joint from the
  torso up to the head) sum to ``-torso_pitch``. The share of each joint is its compliance
  in extension: the rotation its stop law gives under a 1 N·m extension moment
  (:func:`pinneck.analysis.panjabi.quasi_static_rotation`), so the lordosis is the shape a pure
  moment would bend the tissue into;
* that posture is the tissue's neutral posture (the stop law acts on ``q - q0``: a seated
  spine's lordosis is its natural shape, and Panjabi's and Nightingale's segments were
  measured from their own neutral posture), and the preload that holds it against gravity is
  the static load of that posture (:meth:`pinneck.physics.dynamics.HybridDynamics.static_load`), so
  t = 0 is a static equilibrium, as for the upright start.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from pinneck.exceptions import InputError
from pinneck.occupant.model import NeckModel
from pinneck.physics.excitation import AngleProfile, TorsoMotion
from pinneck.physics.tissue import TissueSet

#: Keys of a ``[posture]`` table.
KEYS: tuple[str, ...] = ("torso_pitch_deg", "head")
#: Head orientations a posture may ask for.
HEADS: tuple[str, ...] = ("level",)
#: Extension moment whose rotations share the neck's extension among the joints [N·m].
SHARE_MOMENT = 1.0


class OffsetAngle(AngleProfile):
    """An angle profile plus a constant start angle: θ(t) = θ0 + θ_base(t) [rad]."""

    def __init__(self, base: AngleProfile, offset_rad: float) -> None:
        self._base = base
        self.offset_rad = float(offset_rad)
        self._range = base.time_range
        self.description = {**base.description, "offset_rad": self.offset_rad}

    def __call__(self, t: float) -> tuple[float, float, float]:
        """Return (θ [rad], θ' [rad/s], θ'' [rad/s²]) at time t [s]."""
        th, d1, d2 = self._base(t)
        return th + self.offset_rad, d1, d2


@dataclass(frozen=True)
class Posture:
    """A start posture: torso pitch and the neck coordinates that keep the head level.

    Attributes:
        torso_pitch: Torso rotation about Y at t = 0 [rad] (forward, flexion, positive).
        neck_q0: Neck coordinates at t = 0, shape (nv_neck,) [m, rad]; also the tissue's
            neutral posture.
        shares: Fraction of the neck's extension taken by each joint (joint -> share).
    """

    torso_pitch: float
    neck_q0: np.ndarray
    shares: Mapping[str, float]

    def torso_motion(self, motion: TorsoMotion, *, source: str = "posture") -> TorsoMotion:
        """The motion started from this posture: its rotation about Y offset by the pitch.

        Raises:
            InputError: The motion rotates about an axis other than Y (the start pitch and
                that rotation would not compose about one axis).
        """
        axis = np.asarray(motion.axis)
        if motion.rotation.description.get("kind") != "none" and not np.allclose(
                axis, (0.0, 1.0, 0.0)):
            raise InputError(source, "excitation.rotation.axis", list(motion.axis),
                             "[0, 1, 0] with a [posture] torso pitch")
        return replace(motion, rotation=OffsetAngle(motion.rotation, self.torso_pitch),
                       axis=(0.0, 1.0, 0.0))

    def describe(self) -> dict[str, Any]:
        """JSON-able description for meta.json."""
        return {"torso_pitch_deg": math.degrees(self.torso_pitch), "head": "level",
                "extension_shares": dict(self.shares),
                "tissue_neutral": "the posture (stop law on q - q0)"}


def head_level_posture(model: NeckModel, tissue: TissueSet, torso_pitch: float) -> Posture:
    """The posture with the torso pitched by ``torso_pitch`` [rad] and the head level."""
    from pinneck.analysis.panjabi import quasi_static_rotation

    chain = [c for c in model.connections if c.parent != "head" and "ry" in c.components]
    if not chain:
        raise InputError("posture", "torso_pitch_deg", math.degrees(torso_pitch),
                         "0 for a model without flexion-extension (ry) joints")
    weights = {c.name: abs(quasi_static_rotation(tissue.params(c.name, "ry"), -SHARE_MOMENT))
               for c in chain}
    total = sum(weights.values())
    q0 = np.zeros(model.nv_neck)
    shares = {}
    for c in chain:
        share = weights[c.name] / total if total > 0 else 1.0 / len(chain)
        shares[c.name] = share
        q0[c.v_slice.start + c.components.index("ry")] = -share * torso_pitch
    return Posture(float(torso_pitch), q0, shares)


def posture_from_table(src: str, table: Any, model: NeckModel,
                       tissue: TissueSet) -> Posture | None:
    """Read a scenario's ``[posture]`` table (``None`` when absent).

    Raises:
        InputError: An unknown key or a bad value; the message names the file and the key.
    """
    if table is None:
        return None
    if not isinstance(table, Mapping):
        raise InputError(src, "posture", table, "a table with keys " + ", ".join(KEYS))
    for key in table:
        if key not in KEYS:
            raise InputError(src, f"posture.{key}", key, "keys " + ", ".join(KEYS))
    pitch = table.get("torso_pitch_deg", 0.0)
    if isinstance(pitch, bool) or not isinstance(pitch, int | float) or not (
            math.isfinite(pitch) and -60.0 <= pitch <= 60.0):
        raise InputError(src, "posture.torso_pitch_deg", pitch,
                         "a number of degrees in [-60, 60] (forward positive)")
    head = table.get("head", "level")
    if head not in HEADS:
        raise InputError(src, "posture.head", head, "one of " + ", ".join(HEADS))
    return head_level_posture(model, tissue, math.radians(float(pitch)))
