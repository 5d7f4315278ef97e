r"""Brain Injury Criterion (BrIC) of Takhounts et al. (2013).

.. math::

    BrIC = \sqrt{(\omega_x/\omega_{xC})^2 + (\omega_y/\omega_{yC})^2
                  + (\omega_z/\omega_{zC})^2}

with ``ω_i`` the peak absolute value of each component of the head angular velocity, in the
head's own (anatomical) axes, and ``ω_iC`` critical values. Takhounts E.G., Craig M.J.,
Moorhouse K., McFadden J., Hasija V.: Development of Brain Injury Criteria (BrIC), Stapp Car
Crash Journal 57:243-266 (2013). The published BrIC uses the average of the CSDM- and
MPS-based critical values (66.25, 56.45, 42.87 rad/s); both underlying sets are also given here
(values as tabulated by the Elemance BrIC knowledge-base page, which cites Takhounts 2013).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.spatial.transform import Rotation

from pinneck.analysis.signals import check_signal, check_time
from pinneck.exceptions import InputError


@dataclass(frozen=True)
class BricCritical:
    """Critical angular velocities of BrIC.

    Attributes:
        x: ω_xC [rad/s].
        y: ω_yC [rad/s].
        z: ω_zC [rad/s].
        basis: What the values were derived from.
    """

    x: float
    y: float
    z: float
    basis: str


#: Critical values of Takhounts et al. (2013). ``average`` is the published BrIC.
BRIC_CRITICAL: dict[str, BricCritical] = {
    "average": BricCritical(66.25, 56.45, 42.87, "average of CSDM- and MPS-based (BrIC 2013)"),
    "csdm": BricCritical(66.20, 59.10, 44.25, "cumulative strain damage measure (CSDM)"),
    "mps": BricCritical(66.30, 53.80, 41.50, "maximum principal strain (MPS)"),
}


@dataclass(frozen=True, eq=False)
class BricResult:
    """Result of :func:`bric`.

    Attributes:
        value: BrIC [-].
        peaks_rad_s: Peak absolute angular velocity about x, y, z [rad/s].
        peak_times_s: Times of those peaks [s].
        critical: Critical values used.
        angular_velocity: The angular velocity used, in head axes [rad/s], shape (n, 3).
    """

    value: float
    peaks_rad_s: tuple[float, float, float]
    peak_times_s: tuple[float, float, float]
    critical: BricCritical
    angular_velocity: NDArray[np.float64]


def bric(
    time_s: ArrayLike,
    angular_velocity_rad_s: ArrayLike,
    *,
    critical: str | BricCritical = "average",
    world_rotation_vector: ArrayLike | None = None,
) -> BricResult:
    """Compute BrIC from the head angular velocity.

    Args:
        time_s: Evenly spaced sample times [s].
        angular_velocity_rad_s: Head angular velocity [rad/s], shape (n, 3). In head axes,
            unless ``world_rotation_vector`` is given.
        critical: Key of :data:`BRIC_CRITICAL` or explicit critical values.
        world_rotation_vector: Head rotation vector relative to its initial orientation, in
            the world frame [rad], shape (n, 3). When given, ``angular_velocity_rad_s`` is read
            as world-frame and turned into head axes (``R(t).T @ ω``), assuming the head axes
            coincide with the world axes at the first sample.

    Raises:
        InputError: On bad inputs or an unknown critical-value set.
    """
    if isinstance(critical, str):
        if critical not in BRIC_CRITICAL:
            raise InputError("critical", None, critical, f"one of {', '.join(BRIC_CRITICAL)}")
        critical = BRIC_CRITICAL[critical]
    for axis, value in zip("xyz", (critical.x, critical.y, critical.z), strict=True):
        if not (np.isfinite(value) and value > 0):
            raise InputError("critical", axis, value, "a positive critical velocity [rad/s]")
    t = check_time(time_s)
    omega = check_signal(angular_velocity_rad_s, t.size, name="angular_velocity_rad_s", columns=3)
    if world_rotation_vector is not None:
        rotvec = check_signal(world_rotation_vector, t.size, name="world_rotation_vector",
                              columns=3)
        omega = Rotation.from_rotvec(rotvec).inv().apply(omega)
    index = np.argmax(np.abs(omega), axis=0)
    peaks = tuple(float(abs(omega[index[j], j])) for j in range(3))
    times = tuple(float(t[index[j]]) for j in range(3))
    value = float(np.sqrt((peaks[0] / critical.x) ** 2 + (peaks[1] / critical.y) ** 2
                          + (peaks[2] / critical.z) ** 2))
    return BricResult(value=value, peaks_rad_s=peaks, peak_times_s=times,  # type: ignore[arg-type]
                      critical=critical, angular_velocity=omega)
