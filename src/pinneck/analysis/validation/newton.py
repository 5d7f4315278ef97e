"""Newton's check of a reference: do its head kinematics and its base force agree?

A head-neck held at its base obeys, along a horizontal axis a (no gravity along it),

    F_base,a = m_head a_head,a + m_neck a_neck,a

with F_base the force the base (the load cell, the torso) exerts on the specimen. A case that
measures the head's accelerations (head axes), its rotation and the base force along the
same horizontal axis gives everything but the neck's term, so its reference implies the
neck's mass-centre acceleration::

    a_neck,a = (F_base,a - m_head (R_head a_head)_a) / m_neck

with ``R_head`` the rotation about the other horizontal axis (sagittal: force along X,
rotation about Y; lateral: force along Y, rotation about X). A physical test gives a neck
that moves with the base and the head, a few g; a reference whose channels are envelopes of
different specimens (corridors) need not. With bands (corridor outlines, specimen ranges),
:attr:`NewtonCheck.least_neck_force_n` is the smallest neck force any combination of values
inside every band allows: where it is not zero, no motion inside the bands obeys Newton.

The same check on a run of the model (``result``) is the positive control: it reads the
model's own channels through the same case mapping and must give the model's neck.

The head is turned by its one rotation about the other horizontal axis: exact for planar
motion (the frontal case: 4e-9 g on the model), close for a lateral one (0.13 g, lateral
bending couples some twist), not for 3-D motion (the oblique case: 2.4-3.4 g off on the
model), where the references do not say how their three angles were formed.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray
from scipy.spatial.transform import Rotation

from pinneck.analysis.signals import cumulative_trapezoid
from pinneck.analysis.validation.case import CaseChannel, ValidationCase
from pinneck.analysis.validation.derived import model_signal, reference_to_model
from pinneck.exceptions import InputError
from pinneck.occupant.seed_tables import STANDARD_GRAVITY

if TYPE_CHECKING:  # pragma: no cover
    from pinneck.io.results import Result
    from pinneck.occupant.model import NeckModel

#: Rotation axis of the head for a base force along each horizontal axis (pinneck frame).
ROTATION_AXIS = {"x": "y", "y": "x"}
#: The bodies between the base and the head.
NECK_BODIES: tuple[str, ...] = ("c1", "c2", "c3", "c4", "c5", "c6", "c7")
#: Head rotations sampled across a rotation band, for the band's extreme head force.
ROTATION_SAMPLES = 9


@dataclass(frozen=True)
class NewtonCheck:
    """The base force a case's reference gives and the head's share it implies.

    Attributes:
        case: The case's name.
        axis: The force's axis, pinneck frame (``x`` sagittal, ``y`` lateral).
        time_s: Sample times [s], shape (N,).
        base_force_n: Base force on the specimen along ``axis`` [N] (mid-line or mean).
        head_force_n: ``m_head`` times the head's acceleration along ``axis`` [N], from the
            head's accelerations and rotation (mid-lines or means).
        base_band_n: (lower, upper) of the base force's band [N], or ``None``.
        head_band_n: (lower, upper) of the head force over every value inside the head
            channels' bands [N], or ``None``.
        head_mass_kg: Head mass used [kg].
        neck_mass_kg: Neck mass used [kg].
    """

    case: str
    axis: str
    time_s: NDArray[np.float64]
    base_force_n: NDArray[np.float64]
    head_force_n: NDArray[np.float64]
    base_band_n: tuple[NDArray[np.float64], NDArray[np.float64]] | None
    head_band_n: tuple[NDArray[np.float64], NDArray[np.float64]] | None
    head_mass_kg: float
    neck_mass_kg: float

    @property
    def neck_acceleration_g(self) -> NDArray[np.float64]:
        """The neck's mass-centre acceleration along ``axis`` the mid-lines imply [g]."""
        return (self.base_force_n - self.head_force_n) / (self.neck_mass_kg * STANDARD_GRAVITY)

    @property
    def least_neck_force_n(self) -> NDArray[np.float64]:
        """The smallest neck force (signed) any values inside the bands allow [N].

        Zero where the base band and the head band overlap; without bands, the mid-lines'.
        """
        b_lo, b_hi = self.base_band_n or (self.base_force_n, self.base_force_n)
        h_lo, h_hi = self.head_band_n or (self.head_force_n, self.head_force_n)
        return np.where(b_lo > h_hi, b_lo - h_hi, np.where(b_hi < h_lo, b_hi - h_lo, 0.0))

    def worst_span(self) -> tuple[float, float, float]:
        """The longest run of one sign of :attr:`least_neck_force_n`.

        Returns:
            (start [s], end [s], impulse [N·s]): the least impulse the neck alone must take
            in it; divided by the neck mass it is the least change of the neck's velocity.
        """
        f = self.least_neck_force_n
        sign = np.sign(f)
        best = (0, 0)
        i = 0
        while i < f.size:
            j = i
            while j + 1 < f.size and sign[j + 1] == sign[i]:
                j += 1
            if sign[i] != 0 and (j - i) > (best[1] - best[0]):
                best = (i, j)
            i = j + 1
        i, j = best
        if j == i:
            return (float(self.time_s[i]), float(self.time_s[i]), 0.0)
        impulse = float(cumulative_trapezoid(f[i:j + 1], self.time_s[i:j + 1])[-1])
        return (float(self.time_s[i]), float(self.time_s[j]), impulse)


def head_and_neck_masses(model: NeckModel) -> tuple[float, float]:
    """The head's mass and the neck's (C1 to C7) of a model [kg]."""
    head = sum(b.mass for b in model.bodies if b.name == "head")
    neck = sum(b.mass for b in model.bodies if b.name in NECK_BODIES)
    return head, neck


def _find(case: ValidationCase, model: str, *, head_axes: bool = False) -> CaseChannel | None:
    for ch in case.channels:
        if ch.spec.get("model") == model and (
                not head_axes or ch.spec.get("axes", "world") == "head"):
            return ch
    return None


def newton_check(case: ValidationCase, *, axis: str, head_mass_kg: float,
                 neck_mass_kg: float, result: Result | None = None) -> NewtonCheck:
    """Newton's balance of a case's base force and head kinematics along one axis.

    Args:
        case: A time-history case with ``base.force.<axis>``, ``head.rot.<r>`` and the head's
            accelerations in head axes (``axes = "head"``) in the plane of the rotation.
        axis: ``x`` (sagittal; rotation about Y) or ``y`` (lateral; rotation about X),
            pinneck frame.
        head_mass_kg: Head mass [kg] (> 0).
        neck_mass_kg: Mass between the base and the head [kg] (> 0).
        result: A run of the case: check the model's channels instead of the reference's
            (the positive control; no bands).

    Returns:
        The check on the reference's (or the run's) time base.

    Raises:
        InputError: An unknown axis, a mass not positive, or a channel the check needs
            missing from the case (the message names it).
    """
    from pinneck.analysis.validation.run_case import reference_curve

    src = str(case.path)
    if axis not in ROTATION_AXIS:
        raise InputError(src, "axis", axis, "x (sagittal) or y (lateral)")
    for name, m in (("head_mass_kg", head_mass_kg), ("neck_mass_kg", neck_mass_kg)):
        if not np.isfinite(m) or m <= 0:
            raise InputError(src, name, m, "a mass > 0 [kg]")
    rot_axis = ROTATION_AXIS[axis]
    plane = [c for c in "xyz" if c != rot_axis]
    wanted = {"base": f"base.force.{axis}", "rot": f"head.rot.{rot_axis}"}
    found = {k: _find(case, v) for k, v in wanted.items()}
    acc = {c: _find(case, f"head.acc.{c}", head_axes=True) for c in plane}
    missing = [wanted[k] for k, v in found.items() if v is None]
    missing += [f"head.acc.{c} (axes = head)" for c, v in acc.items() if v is None]
    if missing:
        have = ", ".join(str(ch.spec.get("model")) for ch in case.channels)
        raise InputError(src, "validation.channels", have,
                         "for Newton's check also " + ", ".join(missing))
    chans = {"base": found["base"], "rot": found["rot"],
             **{f"acc_{c}": acc[c] for c in plane}}
    base_ref = reference_curve(case, chans["base"], whole=True)  # type: ignore[arg-type]
    t = base_ref.time_s
    mid: dict[str, NDArray[np.float64]] = {}
    band: dict[str, tuple[NDArray[np.float64], NDArray[np.float64]] | None] = {}
    for key, ch in chans.items():
        assert ch is not None  # checked above
        if result is not None:
            own = model_signal(result, ch.spec, source=src)
            mid[key] = reference_to_model(np.interp(t, result.time_s, own), ch.spec, source=src)
            band[key] = None
            continue
        ref = base_ref if key == "base" else reference_curve(case, ch, whole=True)
        mid[key] = reference_to_model(np.interp(t, ref.time_s, ref.values), ch.spec, source=src)
        if ref.lower is None or ref.upper is None:
            band[key] = None
        else:
            a, b = (reference_to_model(np.interp(t, ref.time_s, v), ch.spec, source=src)
                    for v in (ref.lower, ref.upper))
            band[key] = (np.fmin(a, b), np.fmax(a, b))  # a sign flip swaps the bounds
    k = "xyz".index(axis)

    def head_force(rot: NDArray[np.float64], a1: NDArray[np.float64],
                   a2: NDArray[np.float64]) -> NDArray[np.float64]:
        vec = np.zeros((t.size, 3))
        vec[:, "xyz".index(plane[0])] = a1
        vec[:, "xyz".index(plane[1])] = a2
        rotvec = np.zeros((t.size, 3))
        rotvec[:, "xyz".index(rot_axis)] = rot
        return head_mass_kg * Rotation.from_rotvec(rotvec).apply(vec)[:, k]

    acc1, acc2 = f"acc_{plane[0]}", f"acc_{plane[1]}"
    head_mid = head_force(mid["rot"], mid[acc1], mid[acc2])
    head_band = None
    if any(band[key] is not None for key in ("rot", acc1, acc2)):
        def span(key: str) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
            return band[key] or (mid[key], mid[key])

        r_lo, r_hi = span("rot")
        lo = np.full(t.size, np.inf)
        hi = np.full(t.size, -np.inf)
        for s in np.linspace(0.0, 1.0, ROTATION_SAMPLES):
            rot = r_lo + s * (r_hi - r_lo)
            for a1 in span(acc1):
                for a2 in span(acc2):  # linear in each acceleration: its ends bound it
                    f = head_force(rot, a1, a2)
                    lo, hi = np.fmin(lo, f), np.fmax(hi, f)
        head_band = (lo, hi)
    return NewtonCheck(case=case.name, axis=axis, time_s=t, base_force_n=mid["base"],
                       head_force_n=head_mid, base_band_n=band["base"], head_band_n=head_band,
                       head_mass_kg=float(head_mass_kg), neck_mass_kg=float(neck_mass_kg))
