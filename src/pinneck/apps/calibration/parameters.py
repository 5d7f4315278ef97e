"""The dynamic parameters of the NBDL fit and the tissue set they define.

:data:`DYNAMIC` lists the shared parameters (bounds, start, unit); :func:`tissue_dict` and
:func:`build_tissue` turn a point of them into a complete tissue set (Panjabi fits per level,
literature translations, muscles); :func:`to_unit` and :func:`from_unit` map a parameter to
the search box. See :mod:`pinneck.apps.calibration` for what each parameter means.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from pinneck.analysis.panjabi import panjabi_fits, stiffen
from pinneck.analysis.validation import PANJABI_LEVEL_JOINTS
from pinneck.apps.calibration.upper import stiffen_ry, upper_stops, upper_stops_note
from pinneck.physics.tissue import TissueSet, Unloading, tissue_from_dict


@dataclass(frozen=True)
class Parameter:
    """One dynamic (NBDL) parameter: name, bounds, start, whether searched in log, unit."""

    name: str
    lower: float
    upper: float
    start: float
    log: bool
    unit: str
    what: str


#: The dynamic parameters fitted to NBDL. Start values: the best point of the previous seeded
#: run of a chain (docs/validation.md, "Calibration"), to 4 digits. Passive chain (runs 1-5,
#: seven parameters) ended at cost 0.810 with 10 of 12 ratings; with the muscles (runs 6-12,
#: ten parameters, --acceptance) at 11 of 12. Run 14 starts from run 12's best with shear_k1
#: at 0.2 of the literature set's assumed 2e8 N/m² (a one-at-a-time probe: 12 of 12 ratings,
#: 1637's peak 1 deg above the range), 30 evaluations, seed 0. Runs 17 and 18 (issue 15:
#: every validation case at once, ``--cases``) start from run 14's best with muscle_max at
#: 20 N·m instead of 28.35 (a one-at-a-time probe: the NBDL 8 g peaks move from 44-58 to
#: 63-72 deg, docs/validation.md "Why the 8 g head turned too little"); run 18 adds
#: upper_ext, started at 0.8 (a probe: Nightingale's OC-C2 extension inside at 4 of 7 moments
#: with Panjabi's C0-C1 and C1-C2 within 20 %). Run 19 starts at the same point with run 18's
#: upper_ext (0.7823), with the Kang side ax read as the lateral head acceleration. Run 20
#: (the reflex activation, the lateral parameters) starts at run 19's best with muscle_tone
#: 0.5, muscle_aref 100 m/s², muscle_max 26 N·m, ry_stiffen 3, upper_c0 10 N·m·s/rad,
#: rx_stiffen 3 and shear_y_k1 8e6 N/m² (probes over the whole catalogue, docs/validation.md
#: "Calibration over the catalogue": Kang side kinematics 0.86 and base loads 0.67 against
#: 0.68 and 0.52 with the assumed 2e8 N/m²; Nightingale 37 of 42 moments against 31 at
#: ry_stiffen 8.46; the 8 g head's oscillation after 130 ms damped by upper_c0). Run 21 starts
#: at run 20's best (to 4 digits), its damping split as shipped before run 21 (ry_c0 1.39 and
#: upper_c0 4.5 N·m·s/rad passive, muscle_c0 4.3 the muscles', lateral_c0 5.69), with the
#: tensed muscles' damping of the joints' translations muscle_shear_c 1800 N·s/m and
#: muscle_axial_c 4500 N·s/m (with the tissue's 200 and 500: ten times the assumed damping;
#: one-at-a-time probes, docs/validation.md "The 8 g angular acceleration (run 21)": the NBDL
#: 8 g angular acceleration 0.637 -> 0.708), muscle_aref 250 m/s² (a probe: the 8 g head
#: rotation 0.849 -> 0.859) and the stops' viscoelastic arm off (ry_g1 0). Run 22 starts at
#: run 21's best (to 4 digits) with two probe points merged (docs/validation.md, "Nightingale
#: 2007 at every moment" and "Kang frontal: the stops' recoil and the muscles' share of c1"):
#: the upper cervical joints' extension as one fraction of both rotations (upper_ext_rot
#: 0.77, upper_ext 1), upper_k0 3.2 N·m/rad, the discs' neutral-zone stiffness ry_k0
#: 7.2 N·m/rad, ry_stiffen and upper_stiffen 2.912, ry_c0 1.062, upper_c0 4.46, muscle_max
#: 26.73 N·m, muscle_tone 0.5266;
#: the stops' growth damping split into the tissue's ry_c1 600 and the muscles' muscle_c1 688
#: N·m·s/rad² (the volunteers keep 1288), none of the tissue's kept while a stop recoils
#: (unloading_damping 0), and muscle_kd 14 N·m·s/rad (the 8 g head rotation back over 0.85).
DYNAMIC: tuple[Parameter, ...] = (
    Parameter("ry_k0", 0.05, 40.0, 7.2, True, "N·m/rad", "ry stiffness inside the range"),
    Parameter("ry_c0", 0.5, 150.0, 1.062, True, "N·m·s/rad", "ry damping inside the range"),
    Parameter("ry_c1", 1.0, 5000.0, 600.0, True, "N·m·s/rad²", "ry damping growth beyond a stop"),
    Parameter("ry_stiffen", 0.5, 30.0, 2.912, True, "-", "factor on Panjabi ry k1 (±1 N·m kept)"),
    Parameter("t1_scale", 0.2, 10.0, 7.846, True, "-", "C7-T1 ry k1 / C6-C7 ry k1"),
    Parameter("upper_k0", 0.05, 40.0, 3.2, True, "N·m/rad", "ry k0 of C0-C1 and C1-C2"),
    Parameter("upper_c0", 0.5, 150.0, 4.46, True, "N·m·s/rad", "ry c0 of C0-C1 and C1-C2"),
    Parameter("muscle_kp", 10.0, 5000.0, 118.5, True, "N·m/rad", "muscles: head-in-space gain"),
    Parameter("muscle_kd", 0.5, 100.0, 14.0, True, "N·m·s/rad", "muscles: head rate gain"),
    Parameter("muscle_max", 5.0, 100.0, 26.73, True, "N·m",
              "muscles: strength at full activation"),
    Parameter("shear_k1", 1.0e6, 1.0e9, 5.896e7, True, "N/m²",
              "x (antero-posterior) shear stiffening beyond ±1 mm, every joint"),
    Parameter("upper_ext", 0.75, 1.0, 1.0, False, "-",
              "C0-C1 and C1-C2 extension stop (xmin) x this: Panjabi's upper-cervical "
              "extension is 1.7 x Nightingale's OC-C2 at -1 N·m"),
    Parameter("muscle_tone", 0.05, 1.0, 0.5266, True, "-",
              "muscles: activation before the reflex (pinneck.physics.activation)"),
    Parameter("muscle_aref", 5.0, 500.0, 260.5, True, "m/s²",
              "muscles: pulse acceleration exciting the reflex to tanh(1) of its range"),
    Parameter("rx_stiffen", 0.5, 30.0, 3.0, True, "-",
              "factor on Panjabi rx k1 (lateral bending; ±1 N·m kept)"),
    Parameter("shear_y_k1", 1.0e6, 1.0e9, 8.0e6, True, "N/m²",
              "y (lateral) shear stiffening beyond ±1 mm, every joint"),
    Parameter("muscle_c0", 0.0, 20.0, 5.058, False, "N·m·s/rad",
              "muscles: ry damping they add to every joint torso-head while they act "
              "(ry_c0, upper_c0: the passive tissue's; pinneck.physics.muscle_damping)"),
    Parameter("lateral_c0", 0.5, 150.0, 5.971, True, "N·m·s/rad",
              "rx, rz damping inside the range (absent: as ry, ry_c0 + muscle_c0)"),
    Parameter("shear_c0", 20.0, 2.0e4, 200.0, True, "N·s/m",
              "x (antero-posterior) shear damping of the tissue, every joint (c0 of x)"),
    Parameter("axial_c0", 50.0, 5.0e4, 500.0, True, "N·s/m",
              "z (axial) damping of the tissue, every joint (c0 of z)"),
    Parameter("muscle_shear_c", 10.0, 2.0e4, 1511.0, True, "N·s/m",
              "muscles: damping they add to every joint's x shear when they act"),
    Parameter("muscle_axial_c", 10.0, 5.0e4, 8281.0, True, "N·s/m",
              "muscles: damping they add to every joint's z (axial) translation"),
    Parameter("ry_g1", 0.0, 10.0, 0.0, False, "-",
              "every ry stop's viscoelastic arm: relaxation strength g1 (0: none; "
              "pinneck.physics.tissue.visco)"),
    Parameter("ry_tau1", 0.003, 0.3, 0.03351, True, "s",
              "every ry stop's viscoelastic arm: relaxation time tau1"),
    Parameter("muscle_c1", 0.0, 5000.0, 688.0, False, "N·m·s/rad²",
              "muscles: growth damping they add beyond every ry stop torso-head while they "
              "act (ry_c1: the passive tissue's; pinneck.physics.muscle_damping)"),
    Parameter("unloading_damping", 0.0, 1.0, 0.0, False, "-",
              "fraction of every stop's tissue c1 kept while it unloads (1: the seed's "
              "elastic law; pinneck.physics.tissue.recoil)"),
    Parameter("upper_stiffen", 0.5, 30.0, 2.912, True, "-",
              "factor on C0-C1 and C1-C2's Panjabi ry k1 (±1 N·m kept; absent: ry_stiffen; "
              "pinneck.apps.calibration.upper)"),
    Parameter("upper_ext_rot", 0.75, 1.0, 0.77, False, "-",
              "C0-C1 and C1-C2 rotation at -1 N·m x this (after upper_ext; xmin moved): "
              "the same fraction of both joints' Panjabi rotation"),
)
#: Reflex latency of the neck muscles after the sled's onset [s] (not fitted).
REFLEX_DELAY_S = 0.07
#: Excitation-activation time constant [s] (not fitted).
ACTIVATION_TIME_S = 0.02
ACTIVATION_SOURCE = ("delay 70 ms: neck-muscle EMG onset 60-80 ms after the sled's onset in "
                     "volunteers (Siegmund et al. 2003, Spine 28(7):671-679); time constant "
                     "20 ms, between the 10 ms activation and 40 ms deactivation times of "
                     "Zajac 1989 (Crit Rev Biomed Eng 17:359-411); pinneck.physics.activation")
#: The upper cervical joints (C0-C1, C1-C2: no disc), with their own k0 and c0 in ry.
UPPER: tuple[str, ...] = ("c1_head", "c2_c1")

_MOR = ("Moroney et al. 1988, J Biomech 21(9):769-779, lower cervical motion segments: "
        "{what} of order {value}; stiffening beyond ±{stop} mm assumed (not measured)")
#: Literature translation stiffnesses and their damping, not fitted, except x's k1: the
#: assumed 2e8 N/m² here is replaced by the fitted ``shear_k1`` (:func:`tissue_dict`).
TRANSLATIONS: Mapping[str, dict[str, Any]] = {
    "x": dict(k0=6.0e4, k1=2.0e8, c0=200.0, c1=1.0e5, xmin=-0.001, xmax=0.001,
              source=_MOR.format(what="antero-posterior shear stiffness", value="60 N/mm",
                                 stop=1) + "; damping c0 ~0.5 of critical for a 0.25 kg "
              "vertebra"),
    "y": dict(k0=3.5e4, k1=2.0e8, c0=200.0, c1=1.0e5, xmin=-0.001, xmax=0.001,
              source=_MOR.format(what="lateral shear stiffness", value="35 N/mm", stop=1)),
    "z": dict(k0=1.3e6, k1=5.0e8, c0=500.0, c1=2.0e5, xmin=-0.0005, xmax=0.0005,
              source=_MOR.format(what="axial compression stiffness", value="1.3 kN/mm",
                                 stop=0.5) + "; damping ~0.5 of critical"),
}


def _jaw_entry() -> dict[str, Any]:
    """The jaw hinge's tissue entry (head_neck_jaw model only).

    No data constrains it, so it is not calibrated: it comes from the placeholder set, its one
    source of truth.
    """
    from dataclasses import asdict

    from pinneck.physics.tissue import load_tissue

    return asdict(load_tissue("placeholder").params("head_jaw", "ry"))


def tissue_dict(x: Mapping[str, float], *, unloading: Unloading | str = Unloading.ELASTIC,
                name: str = "nbdl_calibrated", provenance: Mapping[str, Any] | None = None,
                fit_note: str = "fit: NBDL") -> dict[str, Any]:
    """The TOML-like dict of a full tissue set from the dynamic parameters ``x``."""
    fits = panjabi_fits()
    damp = {"c0": x["ry_c0"], "c1": x["ry_c1"]}
    dsrc = f"c0, c1 {fit_note} (ry_c0, ry_c1)"
    # rx, rz: their own c0 (lateral_c0), else as ry's whole (live) damping
    side = {"c0": x.get("lateral_c0", x["ry_c0"] + x.get("muscle_c0", 0.0)), "c1": x["ry_c1"]}
    ssrc = (f"c0 {fit_note} (lateral_c0), c1 {fit_note} (ry_c1)" if "lateral_c0" in x
            else dsrc)
    g1 = float(x.get("ry_g1", 0.0))
    if g1 > 0.0:  # the stops' viscoelastic arm on every ry stop (pinneck.physics.tissue.visco)
        arm = {"g1": g1, "tau1": float(x["ry_tau1"])}
        dsrc += (f"; viscoelastic arm g1 = {g1:.4g}, tau1 = {x['ry_tau1']:.4g} s {fit_note} "
                 "(ry_g1, ry_tau1)")
    else:
        arm = {}
    joints: dict[str, dict[str, Any]] = {}
    for (joint, comp), (fit, src) in fits.items():
        upper = joint in UPPER and comp == "ry"
        k0 = x["upper_k0"] if upper else x["ry_k0"]
        if upper:  # the extension stop moved in (upper_ext, upper_ext_rot < 1: stiffer)
            fit = upper_stops(fit, x)
        if comp == "ry":
            vals, note = stiffen_ry(fit, x, k0, upper=upper, fit_note=fit_note)
        elif comp == "rx" and "rx_stiffen" in x:
            vals = stiffen(fit, x["rx_stiffen"])
            note = (f"; k1 x rx_stiffen = {x['rx_stiffen']:.4g} with the stops moved to keep "
                    f"the ±1 N·m rotations ({fit_note}); c0, c1 as ry (assumed, lateral "
                    "damping not measured)")
        else:
            vals = dict(fit)
            note = "; c0, c1 as ry (assumed, lateral/axial damping not measured)"
        own = {"c0": x["upper_c0"], "source": src + note + f"; k0, c0 {fit_note} (upper_k0, "
               f"upper_c0: upper cervical spine); " + upper_stops_note(x, fit_note)
               + f"; c1 {fit_note} (ry_c1)"
               } if upper else {}
        dmp, dsc = (damp, dsrc) if comp == "ry" else (side, ssrc)
        joints.setdefault(joint, {})[comp] = {**vals, **dmp, "source": src + note + "; " + dsc,
                                              **own, **(arm if comp == "ry" else {})}
    c67 = fits[(PANJABI_LEVEL_JOINTS["C6C7"], "ry")][0]
    t1 = stiffen(c67, x["ry_stiffen"] * x["t1_scale"], x["ry_k0"])
    joints["torso_c7"] = {
        "ry": {**t1, **damp, **arm, "source": "C7-T1 not measured by Panjabi 2001: C6C7 "
               f"flexion-extension fit with k1 x {x['ry_stiffen'] * x['t1_scale']:.4g} "
               f"(ry_stiffen x t1_scale, {fit_note}); {dsrc}"},
        **{c: {**joints["c7_c6"][c], "source": "C7-T1 not measured: as C6C7 ("
               + joints["c7_c6"][c]["source"] + ")"} for c in ("rx", "rz")}}
    joints["head_jaw"] = {"ry": _jaw_entry()}
    defaults = {c: dict(v) for c, v in TRANSLATIONS.items()}
    defaults["x"]["k1"] = x["shear_k1"]
    if "shear_y_k1" in x:
        defaults["y"]["k1"] = x["shear_y_k1"]
        defaults["y"]["source"] = (
            "Moroney et al. 1988, J Biomech 21(9):769-779, lower cervical motion segments: "
            "lateral shear stiffness of order 35 N/mm (k0); k1, the stiffening beyond ±1 mm "
            f"(not measured), {fit_note} (shear_y_k1)")
    defaults["x"]["source"] = (
        "Moroney et al. 1988, J Biomech 21(9):769-779, lower cervical motion segments: "
        "antero-posterior shear stiffness of order 60 N/mm (k0); k1, the stiffening beyond "
        f"±1 mm (not measured), {fit_note} (shear_k1); damping c0 ~0.5 of critical for a "
        "0.25 kg vertebra")
    if "shear_c0" in x:  # the damping of the head's shear mode (docs/validation.md)
        defaults["x"]["c0"] = x["shear_c0"]
        defaults["x"]["source"] = defaults["x"]["source"].replace(
            "damping c0 ~0.5 of critical for a 0.25 kg vertebra",
            f"damping c0 {fit_note} (shear_c0)")
    if "axial_c0" in x:
        defaults["z"]["c0"] = x["axial_c0"]
        defaults["z"]["source"] = defaults["z"]["source"].replace(
            "damping ~0.5 of critical", f"damping c0 {fit_note} (axial_c0)")
    head: dict[str, Any] = {"name": name, "status": "calibrated",
                            "unloading": Unloading(unloading).value}
    if x.get("unloading_damping", 1.0) != 1.0:  # pinneck.physics.tissue.recoil
        head["unloading_damping"] = float(x["unloading_damping"])
    msrc = (f"kp, kd, max_moment {fit_note} (muscle_kp, muscle_kd, muscle_max); "
            "flexion-extension only (the NBDL tests load no other axis)")
    muscles: dict[str, Any] = {"kp": x["muscle_kp"], "kd": x["muscle_kd"],
                               "max_moment": x["muscle_max"], "axes": ["y"], "source": msrc}
    if x.get("muscle_c0", 0.0) > 0.0:
        muscles["joint_damping"] = x["muscle_c0"]
        muscles["source"] = msrc + (f"; joint_damping {fit_note} (muscle_c0: the c0 the muscles"
                                    " add to every joint's ry; the tissue's own c0 is the "
                                    "passive one)")
    if x.get("muscle_c1", 0.0) > 0.0:  # their growth damping beyond the stops
        muscles["joint_damping_growth"] = float(x["muscle_c1"])
        muscles["source"] += (f"; joint_damping_growth {fit_note} (muscle_c1: the c1 the "
                              "muscles add beyond every joint's ry stop; the tissue's own c1 "
                              "is the passive one)")
    if "muscle_shear_c" in x:  # the tensed muscles' damping of the joints' translations
        muscles["shear_damping"] = x["muscle_shear_c"]
        muscles["axial_damping"] = x["muscle_axial_c"]
        muscles["source"] += (f"; shear_damping, axial_damping {fit_note} "
                              "(muscle_shear_c, muscle_axial_c: the damping of the head's "
                              "translations on the neck)")
    if "muscle_tone" in x:
        muscles["activation"] = {
            "tone": x["muscle_tone"], "reference_acceleration": x["muscle_aref"],
            "delay": REFLEX_DELAY_S, "time_constant": ACTIVATION_TIME_S,
            "source": f"tone, reference_acceleration {fit_note} (muscle_tone, muscle_aref); "
                      + ACTIVATION_SOURCE}
    data: dict[str, Any] = {"tissue": head, "muscles": muscles, "defaults": defaults,
                            "joints": joints}
    if provenance:
        data["provenance"] = dict(provenance)
    return data


def build_tissue(x: Mapping[str, float], **kw: Any) -> TissueSet:
    """A :class:`TissueSet` from the dynamic parameters (see :func:`tissue_dict`)."""
    return tissue_from_dict(tissue_dict(x, **kw), source="<calibration>")


def start_point() -> dict[str, float]:
    """The dynamic parameters' start values."""
    return {p.name: p.start for p in DYNAMIC}


def to_unit(p: Parameter, value: float) -> float:
    """Map a parameter value to [0, 1] (log-scaled when ``p.log``)."""
    if p.log:
        return (math.log(value) - math.log(p.lower)) / (math.log(p.upper) - math.log(p.lower))
    return (value - p.lower) / (p.upper - p.lower)


def from_unit(p: Parameter, u: float) -> float:
    """Inverse of :func:`to_unit`, clipped to the bounds."""
    u = min(max(u, 0.0), 1.0)
    if p.log:
        return math.exp(math.log(p.lower) + u * (math.log(p.upper) - math.log(p.lower)))
    return p.lower + u * (p.upper - p.lower)
