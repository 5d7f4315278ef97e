"""The muscles' damping of the joints they cross: live neck against post-mortem specimen.

The stop law's c0 [N·m·s/rad] of a rotation lumps every rate-dependent resistance of a
joint. In a live neck part of it is the muscles': a toned muscle resists lengthening in
proportion to its rate (Hill's force-velocity relation, whose slope grows with the
activation), and the neck muscles cross every joint from T1 to the skull. A post-mortem
specimen (PMHS) keeps the ligaments', discs' and facets' own damping only. One c0 cannot
serve both: fitted to the volunteers (NBDL) it makes the PMHS rear case's lower neck resist
its first 80 ms almost by damping alone (at 60 ms, C6-C7 carries 7 N·m of damping and no
elastic moment: ``docs/validation.md``, "The muscles' joint damping").

So a tissue set's ``[muscles] joint_damping`` [N·m·s/rad] is added to c0 of the components
of the muscles' axes (``ry`` for ``"y"``) of every joint between the torso and the head
while the muscles act (:class:`pinneck.physics.simulate.NeckSystem` with ``muscles=True``);
with the muscles off (``[tissue] muscles = false``, the passive PMHS cases) the joints keep
the tissue's own, passive, c0. The moment is constant in time (not multiplied by the
activation: the torso's motion is prescribed, and a time-varying c0 would be a new input of
the compiled core). The jaw's hinge is not crossed by the neck muscles.

The muscles also damp the joints' translations (``[muscles] shear_damping`` for every joint's
x, antero-posterior shear, and ``axial_damping`` for its z, axial, both [N·s/m]): the
muscles that span the cervical joints, mostly along the spine, are stretched by the joints'
axial and shear motions, which a tensed muscle resists in proportion to their rate. Fitted to
the volunteers, this damps the head's translational mode on the neck (the 8 g angular
acceleration's oscillation, ``docs/validation.md``, "The 8 g angular acceleration (run 21)").

Beyond a stop the same toned muscles, stretched further, resist more: ``[muscles]
joint_damping_growth`` [N·m·s/rad²] is added to the stop law's growth damping c1 of the same
rotations (and to its unloading value, :mod:`pinneck.physics.tissue.recoil`: a muscle's
damping is viscous, both ways). Fitted to the volunteers, the whole c1 held the post-mortem
specimens' flexed necks (Kang 2018 frontal) where they recoil; the part of it that is the
muscles' is absent in a PMHS.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from pinneck.occupant.model import NeckModel
from pinneck.physics.muscles import MuscleParams
from pinneck.physics.tissue.law import StopLawArrays


def head_path(neck: NeckModel) -> list[str]:
    """Names of the connections between the torso and the head, head first."""
    by_child = {c.child: c for c in neck.connections}
    out: list[str] = []
    body = "head"
    while body in by_child:
        conn = by_child[body]
        out.append(conn.name)
        body = conn.parent
    return out


def damped_coordinates(neck: NeckModel, muscles: MuscleParams) -> np.ndarray:
    """Indices into the neck velocity vector that the muscles damp, shape (m,)."""
    comps = {"r" + a for a in muscles.axes}
    on_path = set(head_path(neck))
    return np.array([c.v_slice.start + i for c in neck.connections if c.name in on_path
                     for i, k in enumerate(c.components) if k in comps], dtype=int)


def with_joint_damping(params: StopLawArrays, neck: NeckModel,
                       muscles: MuscleParams) -> StopLawArrays:
    """The stop-law arrays with the muscles' damping added (a copy).

    Args:
        params: The tissue's arrays (:meth:`pinneck.physics.tissue.TissueSet.arrays_for`).
        neck: The model they belong to.
        muscles: The acting muscles; ``joint_damping`` [N·m·s/rad] is added to c0 of their
            axes' rotations, ``shear_damping`` and ``axial_damping`` [N·s/m] to c0 of the x
            and z translations, ``joint_damping_growth`` [N·m·s/rad²] to c1 (and c1_back).

    Returns:
        ``params`` itself when every one is 0, else a copy with the new c0 (c1, c1_back).
    """
    if not (muscles.joint_damping or muscles.shear_damping or muscles.axial_damping
            or muscles.joint_damping_growth):
        return params
    c0 = np.array(params.c0, dtype=float, copy=True)
    if muscles.joint_damping:
        c0[damped_coordinates(neck, muscles)] += muscles.joint_damping
    for comp, value in (("x", muscles.shear_damping), ("z", muscles.axial_damping)):
        if value:
            c0[translation_coordinates(neck, comp)] += value
    if not muscles.joint_damping_growth:
        return replace(params, c0=c0)
    idx = damped_coordinates(neck, muscles)  # the muscles' c1: beyond the stops, both ways
    c1 = np.array(params.c1, dtype=float, copy=True)
    c1[idx] += muscles.joint_damping_growth
    back = None
    if params.c1_back is not None:
        back = np.array(params.c1_back, dtype=float, copy=True)
        back[idx] += muscles.joint_damping_growth
    return replace(params, c0=c0, c1=c1, c1_back=back)


def translation_coordinates(neck: NeckModel, component: str) -> np.ndarray:
    """Indices into the neck velocity vector of a translation of every torso-head joint.

    Args:
        neck: The model.
        component: ``x`` (antero-posterior shear) or ``z`` (axial).
    """
    on_path = set(head_path(neck))
    return np.array([c.v_slice.start + i for c in neck.connections if c.name in on_path
                     for i, k in enumerate(c.components) if k == component], dtype=int)
