"""NBDL 15 g frontal volunteer runs: drive the torso with a subject's T1 motion, rate the head.

Drive. The torso is prescribed at T1 (the torso's point at the torso-C7 joint): X and Z
translation from the measured T1 linear accelerations ``t1_ax_g``, ``t1_az_g`` and the rotation
about Y from ``t1_roty_deg``. Assumptions (the data do not record them, see
``data/nbdl/README.md``): the T1 accelerations are absolute and in the laboratory frame (not in
a frame turning with T1); the head accelerations likewise. The other reading of the T1
channels is offered (``t1_frame="t1"``, ``pinneck nbdl --t1-frame t1``; docs/validation.md
gives its ratings). The T1 accelerations are low-pass
filtered with the phaseless SAE J211/1 filter of class CFC 10
(:func:`pinneck.analysis.signals.cfc_filter`, -3 dB near 17 Hz; not one of J211's standard classes)
before they are interpolated. Why: the raw T1 channels carry short transients near 100 ms
(``t1_az_g`` +108 g / -71 g in 1635, still +88 g after CFC 60) that none of the head channels shows;
the T1 displacement channels are their double integral, so building the drive from displacements
would not remove them. CFC 10 keeps the velocity change within 0.3 % and the T1 displacement history
within 8 mm (of ~100 mm), and lowers the T1 peak acceleration from ~35 g to ~21 g. The choice
matters for the acceleration ratings (see ``docs/validation.md``, which also gives the CFC 60
numbers).

Response. The model's head channels are those of the head mass centre (``head.*``, inertial
frame), returned in the file's units: ``head_roty_deg`` (flexion from the start, deg),
``head_alphay_rad_s2``, ``head_ax_g``, ``head_az_g`` (kinematic acceleration, gravity not
included) and ``head_x_mm``, ``head_z_mm``: head displacement relative to the sled, where the
sled's position is the absolute T1 position minus the measured T1 excursion
(``t1_x_mm``, ``t1_z_mm``).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import asdict

import numpy as np

from pinneck.analysis.validation import NbdlTest, Rating, rate
from pinneck.exceptions import InputError
from pinneck.io.results import Result
from pinneck.occupant.model import NeckModel
from pinneck.occupant.seed_tables import STANDARD_GRAVITY
from pinneck.physics.excitation import AngleProfile, TorsoMotion, ZeroProfile, acceleration_table
from pinneck.physics.simulate import IntegrationOptions, simulate
from pinneck.physics.tissue import TissueSet

#: Filter class of the T1 accelerations (SAE J211/1 design, non-standard class) [Hz].
T1_CFC = 10.0
#: Response columns written to response.csv, in the file's units.
RESPONSE_COLUMNS: tuple[str, ...] = ("head_roty_deg", "head_alphay_rad_s2", "head_ax_g",
                                     "head_az_g", "head_x_mm", "head_z_mm")
#: Channels rated by default (the acceptance channels of issue 3).
RATED_CHANNELS: tuple[str, ...] = ("head_roty_deg", "head_alphay_rad_s2", "head_ax_g")
#: Readings of the T1 accelerations' frame (the data do not record it; see nbdl_motion).
T1_FRAMES: tuple[str, ...] = ("lab", "t1")
#: Integration options of an NBDL run (BDF, rtol 1e-4, 0.5 ms output = the data's step).
NBDL_OPTIONS = dict(rtol=1e-4, atol=1e-7, method="CORE")


def t1_point(model: NeckModel) -> tuple[float, float, float]:
    """T1 in the torso frame [m]: the torso's point at the torso-C7 joint."""
    placement = model.model.frames[model.points["t1"]].placement
    x, y, z = (float(v) for v in placement.translation)
    return (x, y, z)


def nbdl_motion(test: NbdlTest, model: NeckModel, *, cfc: float | None = T1_CFC,
                t1_frame: str = "lab") -> TorsoMotion:
    """Torso motion prescribed at T1 from a test's T1 channels.

    Args:
        test: The NBDL test.
        model: Model (gives the T1 point).
        cfc: CFC class of the filter applied to the T1 accelerations [Hz]; ``None``: raw.
        t1_frame: Frame the T1 accelerations are read in (:data:`T1_FRAMES`): ``"lab"`` (the
            default assumption) or ``"t1"``, axes turning with T1's measured rotation θ
            about Y, rotated into the lab as a_x = cos θ a'_x + sin θ a'_z,
            a_z = −sin θ a'_x + cos θ a'_z (before filtering).

    Raises:
        InputError: An unknown ``t1_frame``.
    """
    if t1_frame not in T1_FRAMES:
        raise InputError("nbdl", "t1_frame", t1_frame, "one of " + ", ".join(T1_FRAMES))
    t = np.asarray(test.time_s)
    ax, az = np.asarray(test.t1_acc_x), np.asarray(test.t1_acc_z)
    if t1_frame == "t1":
        th = np.asarray(test.t1_rot_y)
        ax, az = np.cos(th) * ax + np.sin(th) * az, -np.sin(th) * ax + np.cos(th) * az
    src = test.source
    return TorsoMotion(
        translation=(acceleration_table(t, ax, source=src, key="t1_ax_g", cfc=cfc),
                     ZeroProfile(),
                     acceleration_table(t, az, source=src, key="t1_az_g", cfc=cfc)),
        rotation=AngleProfile(t, np.asarray(test.t1_rot_y), source=src, key="t1_roty_deg"),
        axis=(0.0, 1.0, 0.0), driven_point=t1_point(model))


def options_for(test: NbdlTest, **overrides: float | str) -> IntegrationOptions:
    """Integration options covering the test's time base, output on its own step."""
    kw = {**NBDL_OPTIONS, "t_end": float(test.time_s[-1]), "dt_out": test.dt_s, **overrides}
    return IntegrationOptions(**kw)  # type: ignore[arg-type]


def run_nbdl(test: NbdlTest, model: NeckModel, tissue: TissueSet, *,
             options: IntegrationOptions | None = None, progress: bool = False,
             cfc: float | None = T1_CFC, t1_frame: str = "lab") -> Result:
    """Simulate one NBDL test: the torso driven by the test's T1 motion (:func:`nbdl_motion`)."""
    motion = nbdl_motion(test, model, cfc=cfc, t1_frame=t1_frame)
    frames = ("T1 and head accelerations in the laboratory frame" if t1_frame == "lab" else
              "T1 accelerations in a frame turning with T1; head accelerations in the "
              "laboratory frame")
    meta = {"nbdl": {"subject": test.subject, "source": test.source, "t1_cfc_hz": cfc,
                     "t1_frame": t1_frame, "frame_assumption": frames,
                     "head_point": "head mass centre"},
            "subject_file": str(test.source)}
    return simulate(model, tissue, motion, options=options or options_for(test),
                    progress=progress, meta=meta)


def response(test: NbdlTest, result: Result) -> dict[str, np.ndarray]:
    """The model's head response on the test's time base, in the file's units and signs.

    Returns:
        ``time_ms`` and :data:`RESPONSE_COLUMNS`, each of shape (N,).
    """
    t = np.asarray(test.time_s)

    def on(name: str) -> np.ndarray:
        return np.interp(t, result.time_s, result[name])

    t1x, t1z = on("t1.pos.x"), on("t1.pos.z")
    sled_x = t1x - t1x[0] - np.asarray(test.t1_disp_x)
    sled_z = t1z - t1z[0] - np.asarray(test.t1_disp_z)
    hx, hz = on("head.pos.x"), on("head.pos.z")
    return {
        "time_ms": t * 1e3,
        "head_roty_deg": np.degrees(on("head.rot.y")),
        "head_alphay_rad_s2": on("head.angacc.y"),
        "head_ax_g": on("head.acc.x") / STANDARD_GRAVITY,
        "head_az_g": on("head.acc.z") / STANDARD_GRAVITY,
        "head_x_mm": (hx - hx[0] - sled_x) * 1e3,
        "head_z_mm": (hz - hz[0] - sled_z) * 1e3,
    }


def measured(test: NbdlTest) -> dict[str, np.ndarray]:
    """The test's own head channels, in the file's units (keys of :data:`RESPONSE_COLUMNS`)."""
    cols = test.file_columns()
    return {c: np.asarray(cols[c]) for c in ("time_ms", *RESPONSE_COLUMNS)}


def rate_response(test: NbdlTest, resp: dict[str, np.ndarray],
                  channels: Sequence[str] = RESPONSE_COLUMNS) -> dict[str, Rating]:
    """ISO/TS 18571 rating of each channel of a response against the test, whole record."""
    data = measured(test)
    t = np.asarray(test.time_s)
    return {c: rate(t, data[c], resp[c]) for c in channels}


def ratings_table(ratings: dict[str, Rating]) -> dict[str, dict[str, float]]:
    """Ratings as plain dicts (for JSON)."""
    return {c: {k: float(v) for k, v in asdict(r).items()} for c, r in ratings.items()}
