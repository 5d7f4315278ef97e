"""Where each injury criterion applies: the crash-pulse directions its tolerance data came from.

A criterion is a threshold fitted to tests of one kind. NIC (Boström et al. 1996) and Nkm
(Schmitt et al. 2001) were built for low-speed rear impacts (whiplash): NIC squares the
head-T1 relative velocity, which its window reads as the head's *rearward* motion relative to
T1; Nkm's intercepts (845 N shear, 88.1 N·m flexion, 47.5 N·m extension) come from the
non-injurious volunteer and dummy levels of that domain. In a frontal pulse the head moves
forward relative to T1 and both give numbers above 1 (or 15 m²/s²) for loads that volunteers
take unhurt: on the NBDL 15 g frontal test of volunteer 1635, the volunteer's own head
kinematics give an upper-neck anterior shear of 1.25 kN and Nkm 2.0 (docs/injury.md,
"Domains"). Such a value is reported as *outside its domain*, not as a failure.

The run's pulse direction is read from the torso's motion at T1 (:func:`pulse_direction`):
the axis and sign of its largest velocity change.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from types import MappingProxyType
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike

from pinneck.analysis.signals import check_signal, check_time, cumulative_trapezoid
from pinneck.exceptions import InputError

if TYPE_CHECKING:  # pragma: no cover
    from pinneck.io.records import Criterion

#: Pulse directions, named for the impact: ``frontal`` = the torso is pushed rearward (-X, the
#: head loads forward, flexion), ``rear`` = pushed forward (+X, extension, retraction),
#: ``lateral`` (Y), ``vertical`` (Z); ``none``: no pulse found.
DIRECTIONS = ("frontal", "rear", "lateral", "vertical")
#: Velocity change below which a run has no pulse to classify [m/s] (1.8 km/h).
MIN_DELTA_V = 0.5


@dataclass(frozen=True)
class Domain:
    """The pulse directions a criterion was defined for.

    Attributes:
        pulses: Directions (of :data:`DIRECTIONS`) its tolerance data cover.
        basis: What the tolerance was fitted to.
        source: Where that is said.
    """

    pulses: tuple[str, ...]
    basis: str
    source: str

    def covers(self, direction: str) -> bool:
        """Whether a pulse of ``direction`` lies inside the domain."""
        return direction in self.pulses


#: Domain of each criterion of :func:`pinneck.analysis.injury.evaluate`.
DOMAINS: Mapping[str, Domain] = MappingProxyType({
    "HIC15": Domain(DIRECTIONS, "head acceleration, any direction (frontal, side and interior "
                    "head impacts)", "49 CFR 571.208 S6.2 (frontal); 571.214 S7 (side, HIC36); "
                    "571.201 S7 (interior head impact)"),
    "HIC36": Domain(DIRECTIONS, "head acceleration, any direction", "49 CFR 571.208; 571.214"),
    "Nij": Domain(("frontal",), "frontal crashes and out-of-position airbag deployments "
                  "(Hybrid III, animal and PMHS tests)", "Kleinberger et al. (1998), NHTSA; "
                  "Eppinger et al. (2000), NHTSA; 49 CFR 571.208 S6.6"),
    "Nkm": Domain(("rear",), "low-speed rear-end impacts (whiplash); intercepts from "
                  "non-injurious volunteer and dummy levels", "Schmitt et al. (2001), IRCOBI; "
                  "Traffic Inj Prev 3:117-126 (2002): 'a neck protection criterion for "
                  "low-speed rear-end impacts'"),
    "NIC": Domain(("rear",), "low-speed rear-end impacts: the head's rearward motion relative "
                  "to T1 (retraction), from pig neck-extension trauma", "Boström et al. (1996), "
                  "IRCOBI: 'a new neck injury criterion candidate based on injury findings in "
                  "the cervical spine ganglia after experimental neck extension trauma'"),
    "BrIC": Domain(DIRECTIONS, "critical angular velocity about each head axis, from brain "
                   "finite-element models; frontal, oblique and side crash tests",
                   "Takhounts et al. (2013), Stapp Car Crash J 57:243-266"),
})


@dataclass(frozen=True)
class Pulse:
    """The direction of a run's crash pulse.

    Attributes:
        direction: One of :data:`DIRECTIONS`, or ``"none"`` (no velocity change of at least
            :data:`MIN_DELTA_V`, or the check is off).
        delta_v_m_s: The largest velocity change of the torso point along X, Y, Z [m/s]
            (``None`` when the direction was given, not found).
        source: What it was read from (``"t1.acc (largest velocity change)"``, ``"given"``).
    """

    direction: str
    delta_v_m_s: tuple[float, float, float] | None
    source: str


def pulse_direction(time_s: ArrayLike, acc_x: ArrayLike, acc_y: ArrayLike, acc_z: ArrayLike,
                    *, source: str = "torso acceleration") -> Pulse:
    """Classify a pulse by the torso's acceleration, world axes [m/s²] (gravity not included).

    Each axis' velocity change is the trapezoid integral of its acceleration, taken where its
    magnitude is largest; the axis with the largest change and its sign name the pulse: -X
    ``frontal`` (the torso pushed rearward, as in a sled decelerated from forward travel),
    +X ``rear``, Y ``lateral``, Z ``vertical``.

    Raises:
        InputError: On bad inputs (:func:`pinneck.analysis.signals.check_signal`).
    """
    t = check_time(time_s)
    changes = []
    for name, acc in (("acc_x", acc_x), ("acc_y", acc_y), ("acc_z", acc_z)):
        dv = cumulative_trapezoid(check_signal(acc, t.size, name=name), t)
        changes.append(float(dv[int(np.argmax(np.abs(dv)))]))
    axis = int(np.argmax(np.abs(changes)))
    if abs(changes[axis]) < MIN_DELTA_V:
        direction = "none"
    elif axis == 0:
        direction = "frontal" if changes[0] < 0 else "rear"
    else:
        direction = DIRECTIONS[axis + 1]
    return Pulse(direction, (changes[0], changes[1], changes[2]), source)


def given_pulse(direction: str) -> Pulse:
    """A pulse direction stated by the caller (``"none"`` turns the domain check off).

    Raises:
        InputError: ``direction`` is not one of :data:`DIRECTIONS` or ``"none"``.
    """
    if direction not in (*DIRECTIONS, "none"):
        raise InputError("pulse", None, direction,
                         f"one of auto, {', '.join(DIRECTIONS)}, none")
    return Pulse(direction, None, "given")


def applicability(criterion: str, pulse: Pulse) -> tuple[bool | None, str]:
    """Whether ``criterion`` applies to ``pulse``, and a sentence that says why.

    Returns:
        ``(True | False | None, note)``; ``None`` when it cannot be told (no pulse, or a
        criterion without a domain in :data:`DOMAINS`).
    """
    domain = DOMAINS.get(criterion)
    if domain is None or pulse.direction == "none":
        why = "no domain on record" if domain is None else "no pulse direction"
        return None, f"domain not checked ({why})"
    where = ("any pulse direction" if set(domain.pulses) == set(DIRECTIONS)
             else f"{' and '.join(domain.pulses)} impacts")
    if domain.covers(pulse.direction):
        return True, f"defined for {where}; this pulse is {pulse.direction}"
    return False, (f"outside its domain: defined for {where} ({domain.basis}); this pulse is "
                   f"{pulse.direction}, so the threshold does not apply")


def status_text(criterion: Criterion) -> str:
    """The status of a computed criterion as the tables show it.

    Its validation (``computed only``), ``outside its domain (rear impacts)``, or
    ``computed only; above threshold``.
    """
    if criterion.in_domain is False:
        return f"outside its domain ({' and '.join(criterion.domain or ())} impacts)"
    if criterion.exceeds:
        return f"{criterion.validation}; above threshold"
    return criterion.validation


def pulse_text(pulse: Mapping[str, Any]) -> str:
    """One line on a report's pulse (:attr:`pinneck.io.records.InjuryReport.pulse`)."""
    if not pulse:
        return "pulse: not recorded (criteria domains not checked)"
    dv = pulse.get("delta_v_m_s")
    change = "" if dv is None else " (velocity change " + ", ".join(
        f"{a} {v:+.1f}" for a, v in zip("xyz", dv, strict=True)) + " m/s)"
    return (f"pulse: {pulse['direction']}{change}, from {pulse['source']}; a criterion "
            "outside its domain is not compared with its threshold")
