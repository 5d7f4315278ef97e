"""The upper cervical spine's own stops and stiffening in the calibrated tissue set.

C0-C1 and C1-C2 have no disc: their flexion-extension is held by ligaments (tectorial
membrane, alar, transverse and nuchal ligaments, the atlanto-occipital membranes) and by bony
contact (the occiput on the posterior arch of C1 in extension; the dens in C1's ring), not by
an annulus. Their stops' stiffening has no reason to follow the subaxial discs'. Three
parameters of :data:`pinneck.apps.calibration.DYNAMIC` act on them alone:

* ``upper_ext``: the Panjabi fit's extension stop (xmin) of both joints times this factor;
* ``upper_ext_rot``: then that fit's rotation at -1 N·m times this factor, xmin moved to
  give it (absent or 1: unchanged). Unlike ``upper_ext``, which moves both joints' stop by the
  same fraction (C0-C1's rotation at -1 N·m is nearly all free range, C1-C2's is 3 deg beyond
  its stop, so C0-C1's rotation falls faster), it takes the same fraction of both joints'
  rotation, which is what Panjabi's acceptance measures;
* ``upper_stiffen``: the factor on their Panjabi ry k1 (the stops then moved to keep the
  rotations at ±1 N·m of the fit so scaled, :func:`pinneck.analysis.panjabi.stiffen`);
  absent: ``ry_stiffen``, every level's factor, so a parameter set written before it existed
  keeps its meaning bit for bit.

Panjabi et al. 2001 (C0-C1 and C1-C2 separately, to ±1 N·m) and Nightingale et al. 2007
(OC-C2 as one segment, to 3.5 N·m) both measure these joints quasi-statically; their sum is
what the segment case rates (:mod:`pinneck.analysis.validation.segments`).
"""

from __future__ import annotations

from collections.abc import Mapping

from pinneck.analysis.panjabi import quasi_static_rotation, stiffen, stop_for_rotation
from pinneck.physics.tissue import ComponentParams


def upper_stiffen(x: Mapping[str, float]) -> float:
    """The upper cervical joints' factor on their Panjabi ry k1 [-] (``ry_stiffen`` if unset)."""
    return float(x.get("upper_stiffen", x["ry_stiffen"]))


def upper_stops(fit: Mapping[str, float], x: Mapping[str, float]) -> dict[str, float]:
    """An upper joint's Panjabi ry fit with its extension stop moved by the upper parameters.

    First xmin x ``upper_ext`` (absent: 1); then, unless ``upper_ext_rot`` is absent or 1,
    the rotation of that fit at -1 N·m times ``upper_ext_rot``, its xmin moved to give it
    (:func:`pinneck.analysis.panjabi.stop_for_rotation`): both joints then rotate the same
    fraction of their fit's rotation at -1 N·m, the quantity Panjabi's acceptance (within
    25 %) measures.

    Args:
        fit: ``{"k0", "k1", "xmin", "xmax"}`` of the Panjabi fit [N·m/rad, N·m/rad², rad].
        x: The dynamic parameters.

    Returns:
        The fit with its xmin moved (a factor < 1: the stop moved in, a stiffer extension).
    """
    out = dict(fit, xmin=fit["xmin"] * x.get("upper_ext", 1.0))
    factor = float(x.get("upper_ext_rot", 1.0))
    if factor != 1.0:
        law = ComponentParams(out["k0"], out["k1"], 0.0, 0.0, out["xmin"], out["xmax"])
        theta = abs(quasi_static_rotation(law, -1.0))
        out["xmin"] = stop_for_rotation(out, -1.0, theta * factor)
    return out


def upper_stops_note(x: Mapping[str, float], fit_note: str) -> str:
    """The source's words for :func:`upper_stops`."""
    note = f"xmin of the Panjabi fit x upper_ext = {x.get('upper_ext', 1.0):.4g} ({fit_note})"
    if float(x.get("upper_ext_rot", 1.0)) != 1.0:
        note += (f"; its rotation at -1 N·m x upper_ext_rot = {x['upper_ext_rot']:.4g} (xmin "
                 f"moved, {fit_note})")
    return note


def stiffen_ry(fit: Mapping[str, float], x: Mapping[str, float], k0: float, *, upper: bool,
               fit_note: str) -> tuple[dict[str, float], str]:
    """A level's ry stop-law constants and the source's note on their stiffening.

    Args:
        fit: The level's (for an upper joint, already scaled) Panjabi fit.
        x: The dynamic parameters.
        k0: The level's neutral-zone stiffness [N·m/rad].
        upper: Whether the level is C0-C1 or C1-C2 (``upper_stiffen``, else ``ry_stiffen``).
        fit_note: Where the fitted values come from (``"fit: NBDL"``).

    Returns:
        (``{"k0", "k1", "xmin", "xmax"}``, the note appended to the level's source).
    """
    name = "upper_stiffen" if upper and "upper_stiffen" in x else "ry_stiffen"
    factor = upper_stiffen(x) if upper else float(x["ry_stiffen"])
    note = (f"; k1 x {name} = {factor:.4g} with the stops moved to keep the ±1 N·m rotations "
            f"({fit_note})")
    return stiffen(fit, factor, k0), note
