"""Physical-plausibility checks of rigid-body inertia (mass, definiteness, triangle inequality).

No rigid body has principal moments that violate ``I1 + I2 >= I3`` (for any ordering), since
``I1 + I2 - I3 = 2 ∫ z² dm >= 0``. The seed's C5 (Table 11.1.4) does; some engines refuse it,
others integrate it silently. pinneck refuses it with the link's name.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from pinneck.exceptions import ImpossibleInertiaError

#: Relative tolerance on the triangle inequality, to accept laminas written in decimal.
TRIANGLE_RTOL = 1e-9


def check_inertia(source: str | Path, link: str, mass: float, inertia: np.ndarray) -> None:
    """Raise if ``mass`` and the 3x3 central ``inertia`` [kg·m²] cannot be a rigid body's.

    Args:
        source: File the link came from (for the message).
        link: Link name (for the message).
        mass: Mass [kg]; must be finite and positive.
        inertia: Central inertia matrix [kg·m²], in any frame.

    Raises:
        ImpossibleInertiaError: naming the link, with the principal moments found.
    """
    inertia = np.asarray(inertia, dtype=float)
    if inertia.shape != (3, 3) or not np.all(np.isfinite(inertia)):
        raise ImpossibleInertiaError(source, link, f"inertia must be a finite 3x3 matrix, "
                                     f"found {inertia.tolist()}", [])
    if not np.isfinite(mass) or mass <= 0.0:
        raise ImpossibleInertiaError(source, link, f"mass must be positive, found {mass!r} kg",
                                     [])
    if not np.allclose(inertia, inertia.T, rtol=0.0, atol=1e-12 * max(1.0, np.abs(inertia).max())):
        raise ImpossibleInertiaError(source, link, "inertia matrix is not symmetric", [])
    moments = np.linalg.eigvalsh(inertia)
    if moments[0] <= 0.0:
        raise ImpossibleInertiaError(
            source, link, f"inertia is not positive definite: principal moments "
            f"{moments.tolist()} kg·m²", moments)
    i1, i2, i3 = moments
    if i1 + i2 < i3 * (1.0 - TRIANGLE_RTOL):
        raise ImpossibleInertiaError(
            source, link, f"principal moments {moments.tolist()} kg·m² violate the triangle "
            f"inequality I1 + I2 >= I3 ({i1 + i2:.6g} < {i3:.6g}); no rigid body has this "
            "inertia", moments)
