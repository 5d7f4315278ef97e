"""Calibration of the tissue parameters against Panjabi (2001) and NBDL, in two stages.

1. Quasi-static, per level and plane (cheap): k1, xmin, xmax of every rotation component of
   the measured levels are fitted to the Panjabi moment-rotation curves
   (:func:`pinneck.analysis.panjabi.fit_level`), k0 fixed small (the neutral zone is lax).
2. Dynamic, shared (NBDL): a few parameters common to all levels, fitted by a seeded
   derivative-free search on 1 − ISO/TS 18571 overall rating of the chosen channels of the
   chosen subjects (see :data:`DYNAMIC`):

   * ``ry_c0``, ``ry_c1``: damping of every ``ry`` component [N·m·s/rad, N·m·s/rad²];
   * ``ry_stiffen``: factor on every measured level's ``ry`` k1, with the stop moved so that
     the rotation at ±1 N·m is unchanged (:func:`stiffen`): Panjabi's ±1 N·m points hold
     while the response at the large NBDL moments (tens of N·m, outside Panjabi's range)
     stiffens; it stands in for the muscles the isolated specimens lack;
   * ``t1_scale``: the unmeasured C7-T1 level (``torso_c7``) takes C6-C7's ``ry`` curve with
     its k1 multiplied by this factor;
   * ``ry_k0``: neutral-zone stiffness of the subaxial levels (C2-C3 ... C7-T1), and
     ``upper_k0``, ``upper_c0``: k0 and c0 of the upper cervical joints (C0-C1, C1-C2; no
     disc, their own ligaments); ``upper_ext``, ``upper_ext_rot``: their extension stops,
     ``upper_stiffen``: their own factor on k1 (absent: ``ry_stiffen``;
     :mod:`pinneck.apps.calibration.upper`);
   * ``muscle_kp``, ``muscle_kd``, ``muscle_max``: the head-in-space postural muscles
     (:mod:`pinneck.physics.muscles`): gains on the head's rotation and angular velocity and the
     strength. Isolated segments have no muscles, so the Panjabi terms do not see them;
   * ``shear_k1``: the antero-posterior shear (``x``) stiffening beyond the ±1 mm stop of
     every joint [N/m²]. Moroney's data give the shear stiffness inside the range (k0), not
     what happens beyond it, which the literature set only assumed;
   * ``muscle_c0``: the ry damping the acting muscles add to every joint torso-head
     (``[muscles] joint_damping``, :mod:`pinneck.physics.muscle_damping`) [N·m·s/rad]; with it
     ``ry_c0`` and ``upper_c0`` are the passive tissue's, what the PMHS cases keep;
     ``lateral_c0``: c0 of rx and rz [N·m·s/rad] (absent: ry's, ``ry_c0 + muscle_c0``);
   * ``muscle_c1``: the growth damping the acting muscles add beyond every ry stop torso-head
     (``[muscles] joint_damping_growth``) [N·m·s/rad²]; with it ``ry_c1`` is the passive
     tissue's; ``unloading_damping``: the fraction of the tissue's c1 kept while a stop
     unloads (``[tissue] unloading_damping``, :mod:`pinneck.physics.tissue.recoil`) [-].
     Absent (0 and 1), the set is the one without them.

   The other translation constants (y, z, and x's k0, c0, c1 and stops) are not fitted (see
   :data:`TRANSLATIONS`).
"""

from pinneck.analysis.panjabi import K0_ROT, panjabi_fits, panjabi_residuals, stiffen
from pinneck.apps.calibration.parameters import (
    DYNAMIC,
    TRANSLATIONS,
    UPPER,
    Parameter,
    build_tissue,
    from_unit,
    start_point,
    tissue_dict,
    to_unit,
)
from pinneck.apps.calibration.search import (
    ACCEPTANCE,
    PEAK_SCALE_DEG,
    SHORTFALL_WEIGHT,
    CalibrationResult,
    Evaluation,
    calibrate,
    evaluate,
)

__all__ = [
    "ACCEPTANCE",
    "DYNAMIC",
    "K0_ROT",
    "PEAK_SCALE_DEG",
    "SHORTFALL_WEIGHT",
    "TRANSLATIONS",
    "UPPER",
    "CalibrationResult",
    "Evaluation",
    "Parameter",
    "build_tissue",
    "calibrate",
    "evaluate",
    "from_unit",
    "panjabi_fits",
    "panjabi_residuals",
    "start_point",
    "stiffen",
    "tissue_dict",
    "to_unit",
]
