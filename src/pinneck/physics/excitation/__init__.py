"""Prescribed torso motion: the seed's "input acceleration of B1" (section 11.1.1, input 3).

The torso (B1) follows a given motion; the neck and head respond. A motion has

* a **translation** of a driven point of the torso (by default its reference point; for NBDL
  runs T1): its acceleration in the inertial frame, one :class:`Profile` per world axis
  [m/s²], integrated exactly (the profiles carry their own first and second integrals) to
  velocity [m/s] and position [m]; the torso starts at rest at the origin (the inertial frame
  moves with the sled's speed before the pulse, which Galilean invariance allows);
* a **rotation** about a fixed axis (a unit vector, world frame at t = 0) by an angle
  :class:`AngleProfile` [rad] with its first and second derivatives.

Tables are interpolated as follows: an acceleration table with a shape-preserving cubic
(PCHIP: C1, no overshoot between samples, so the integrator sees a continuous right-hand side
and no ringing from noisy samples), zero outside the table; an angle table with a C2 cubic
spline (so that its second derivative, the angular acceleration, is continuous).
"""

from pinneck.physics.excitation.profiles import (
    FastPoly,
    HalfSine,
    Profile,
    SplineProfile,
    ZeroProfile,
    acceleration_table,
    check_table,
    delta_v_pulse,
    trapezoid,
)
from pinneck.physics.excitation.torso import AngleProfile, TorsoMotion, TorsoState

__all__ = [
    "AngleProfile",
    "FastPoly",
    "HalfSine",
    "Profile",
    "SplineProfile",
    "TorsoMotion",
    "TorsoState",
    "ZeroProfile",
    "acceleration_table",
    "check_table",
    "delta_v_pulse",
    "trapezoid",
]
