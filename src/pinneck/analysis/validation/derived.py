"""Model quantities a reference measures, derived from a run's channels.

A case's channel names a model quantity (``model = "head.acc.x"``) and how the reference saw
it. This module turns a :class:`~pinneck.io.results.Result` into that signal:

* any channel of the result (``head.rot.y``, ``c3_c2.q.ry``, ``head_rel_torso.rot.y``...);
* ``axes = "head"``: a head vector channel resolved in the head's own axes (the frame of a
  head-mounted sensor array), ``R_head^T v`` with ``R_head = exp(head.rot)``: the head's
  frame is taken aligned with the world at t = 0 (true of the upright start and of the
  head-level posture, :mod:`pinneck.occupant.posture`);
* ``point_m``: the acceleration of a point of the head other than its mass centre (offset r
  from the mass centre, head axes [m]): a_P = a_G + α × r + ω × (ω × r), world frame;
* ``base.force.<axis>``, ``base.moment.<axis>``: the load at the base, the torso standing for
  the upper thorax and its load cell. The force is the one the torso exerts on C7 at T1
  (``torso_c7.force``, torso axes); the moment is about the load cell's point
  ``base_point_m`` (torso axes, from T1 [m]): M_P = M_T1 + (r_T1 − r_P) × F. The mass
  between the cell and T1 (fixture, potting, vertebrae) is not in the model: see
  ``docs/validation.md``;
* ``minus``: another channel subtracted (a displacement relative to T1), and ``zero_start``:
  the value at t = 0 subtracted (a change from the start posture).

Then the reference's frame and units: ``frame = "sae_j211"`` (x forward, y right, z down: a
half turn about x from pinneck's X forward, Y left, Z up) keeps x components and negates y and
z ones, of vectors and of rotations alike (a proper rotation); ``sign`` multiplies after that
(for conventions such as extension positive); ``unit`` converts from SI.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray
from scipy.spatial.transform import Rotation

from pinneck.exceptions import InputError
from pinneck.occupant.seed_tables import STANDARD_GRAVITY

if TYPE_CHECKING:  # pragma: no cover
    from pinneck.io.results import Result

#: Units a reference may be in, as the SI value of one unit.
UNITS: Mapping[str, float] = {
    "1": 1.0, "m": 1.0, "mm": 1e-3, "rad": 1.0, "deg": math.pi / 180.0, "g": STANDARD_GRAVITY,
    "m/s^2": 1.0, "m/s2": 1.0, "rad/s^2": 1.0, "rad/s2": 1.0, "rad/s": 1.0, "N": 1.0,
    "N·m": 1.0, "N.m": 1.0, "Nm": 1.0,
}
#: Frames a reference may be in.
FRAMES: tuple[str, ...] = ("pinneck", "sae_j211")
_AXES = ("x", "y", "z")


def _axis_of(name: str) -> str:
    return name.rsplit(".", 1)[-1]


def _vec(result: Result, prefix: str) -> NDArray[np.float64]:
    return np.column_stack([result[f"{prefix}.{a}"] for a in _AXES])


def head_rotations(result: Result) -> Rotation:
    """The head's orientation at every sample (world from head axes)."""
    return Rotation.from_rotvec(_vec(result, "head.rot"))


def base_load(result: Result, quantity: str, point_m: Sequence[float]) -> NDArray[np.float64]:
    """Base force [N] or moment about the cell point [N·m], torso axes, shape (N, 3)."""
    force = _vec(result, "torso_c7.force")
    if quantity == "force":
        return force
    moment = _vec(result, "torso_c7.moment")
    r = -np.asarray(point_m, dtype=float)  # from the cell point to T1
    return moment + np.cross(r, force)


def point_acceleration(result: Result, point_m: Sequence[float]) -> NDArray[np.float64]:
    """Acceleration of a head point (offset from the mass centre, head axes), world, (N, 3)."""
    r = head_rotations(result).apply(np.asarray(point_m, dtype=float))
    w, al = _vec(result, "head.angvel"), _vec(result, "head.angacc")
    return _vec(result, "head.acc") + np.cross(al, r) + np.cross(w, np.cross(w, r))


def model_signal(result: Result, spec: Mapping[str, object], *, source: str
                 ) -> NDArray[np.float64]:
    """The model quantity of a case channel in the reference's frame, sign and unit.

    Args:
        result: The case's run.
        spec: The channel table (keys ``model``, ``axes``, ``point_m``, ``base_point_m``,
            ``minus``, ``zero_start``, ``frame``, ``sign``, ``unit``; see
            ``docs/validation.md``).
        source: Case file (for messages).

    Returns:
        Samples on ``result.time_s``, shape (N,).
    """
    name = str(spec["model"])
    axis = _axis_of(name)
    prefix = name[: -len(axis) - 1]
    key = f"channels.{spec.get('label', name)}"
    if prefix in ("base.force", "base.moment"):
        if axis not in _AXES:
            raise InputError(source, f"{key}.model", name, "base.force.x|y|z or base.moment.x|y|z")
        vec = base_load(result, prefix.split(".")[1],
                        spec.get("base_point_m", (0.0, 0.0, 0.0)))  # type: ignore[arg-type]
        values = vec[:, _AXES.index(axis)]
    elif spec.get("point_m") is not None or spec.get("axes", "world") == "head":
        if axis not in _AXES or not prefix.startswith("head."):
            raise InputError(source, f"{key}.model", name,
                             "a head vector channel (head.acc.x ...) with axes or point_m")
        vec = (point_acceleration(result, spec["point_m"])  # type: ignore[arg-type]
               if spec.get("point_m") is not None else _vec(result, prefix))
        if spec.get("axes", "world") == "head":
            vec = head_rotations(result).inv().apply(vec)
        values = vec[:, _AXES.index(axis)]
    else:
        values = np.array(result[name], dtype=float)
    if spec.get("minus"):
        values = values - np.asarray(result[str(spec["minus"])])
    if spec.get("zero_start", False):
        values = values - values[0]
    flip, sign, unit_si = reference_conversion(spec, source=source)
    return sign * (flip * values) / unit_si


def reference_conversion(spec: Mapping[str, object], *, source: str
                         ) -> tuple[float, float, float]:
    """How a model quantity [SI, pinneck frame] becomes the reference's: (flip, sign, unit).

    The reference's value is ``sign * (flip * model) / unit``: ``flip`` is -1 for the y and z
    components in ``frame = "sae_j211"`` (else 1), ``sign`` the channel's ``sign``, ``unit``
    the SI value of one reference unit. :func:`reference_to_model` inverts it.

    Raises:
        InputError: An unknown frame or unit (the message names the channel).
    """
    name = str(spec["model"])
    axis = _axis_of(name)
    key = f"channels.{spec.get('label', name)}"
    frame = spec.get("frame", "pinneck")
    if frame not in FRAMES:
        raise InputError(source, f"{key}.frame", frame, "one of " + ", ".join(FRAMES))
    flip = -1.0 if frame == "sae_j211" and axis.lstrip("r") in ("y", "z") else 1.0
    unit = str(spec.get("unit", "1"))
    if unit not in UNITS:
        raise InputError(source, f"{key}.unit", unit, "one of " + ", ".join(UNITS))
    return flip, float(spec.get("sign", 1.0)), UNITS[unit]  # type: ignore[arg-type]


def reference_to_model(values: NDArray[np.float64], spec: Mapping[str, object], *,
                       source: str) -> NDArray[np.float64]:
    """A reference's values brought to SI and pinneck's frame.

    The inverse of the channel's frame, sign and unit (``zero_start`` and ``minus`` are not
    undone): ``flip * reference * unit / sign``.
    """
    flip, sign, unit_si = reference_conversion(spec, source=source)
    return flip * (np.asarray(values, dtype=float) * unit_si / sign)
