"""Calibration of the tissue parameters against Panjabi (2001) and NBDL, in two stages.

1. Quasi-static, per level and plane (cheap): k1, xmin, xmax of every rotation component of
   the measured levels are fitted to the Panjabi moment-rotation curves
   (:func:`pinneck.panjabi.fit_level`), k0 fixed small (the neutral zone is lax).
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
     disc, their own ligaments);
   * ``muscle_kp``, ``muscle_kd``, ``muscle_max``: the head-in-space postural muscles
     (:mod:`pinneck.muscles`): gains on the head's rotation and angular velocity and the
     strength. Isolated segments have no muscles, so the Panjabi terms do not see them;
   * ``shear_k1``: the antero-posterior shear (``x``) stiffening beyond the ±1 mm stop of
     every joint [N/m²]. Moroney's data give the shear stiffness inside the range (k0), not
     what happens beyond it, which the literature set only assumed.

   The other translation constants (y, z, and x's k0, c0, c1 and stops) and the rx, rz
   damping are not fitted (see :data:`TRANSLATIONS`).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from pinneck.panjabi import K0_ROT, panjabi_fits, panjabi_residuals, stiffen  # noqa: F401
from pinneck.tissue import TissueSet, Unloading, tissue_from_dict
from pinneck.validation import PANJABI_LEVEL_JOINTS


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
#: 1637's peak 1 deg above the range), 30 evaluations, seed 0: the shipped nbdl_calibrated.
DYNAMIC: tuple[Parameter, ...] = (
    Parameter("ry_k0", 0.05, 40.0, 0.8042, True, "N·m/rad", "ry stiffness inside the range"),
    Parameter("ry_c0", 0.5, 150.0, 5.528, True, "N·m·s/rad", "ry damping inside the range"),
    Parameter("ry_c1", 1.0, 5000.0, 844.4, True, "N·m·s/rad²", "ry damping growth beyond a stop"),
    Parameter("ry_stiffen", 0.5, 30.0, 6.722, True, "-", "factor on Panjabi ry k1 (±1 N·m kept)"),
    Parameter("t1_scale", 0.2, 10.0, 6.374, True, "-", "C7-T1 ry k1 / C6-C7 ry k1"),
    Parameter("upper_k0", 0.05, 40.0, 0.9133, True, "N·m/rad", "ry k0 of C0-C1 and C1-C2"),
    Parameter("upper_c0", 0.5, 150.0, 2.062, True, "N·m·s/rad", "ry c0 of C0-C1 and C1-C2"),
    Parameter("muscle_kp", 10.0, 5000.0, 149.6, True, "N·m/rad", "muscles: head-in-space gain"),
    Parameter("muscle_kd", 0.5, 100.0, 13.0, True, "N·m·s/rad", "muscles: head rate gain"),
    Parameter("muscle_max", 5.0, 100.0, 28.35, True, "N·m", "muscles: strength"),
    Parameter("shear_k1", 1.0e6, 1.0e9, 4.0e7, True, "N/m²",
              "x (antero-posterior) shear stiffening beyond ±1 mm, every joint"),
)
#: Weight of a rating's shortfall below its acceptance threshold (``thresholds``) [-].
SHORTFALL_WEIGHT = 10.0
#: Scale of a peak head rotation's distance outside the subjects' range in the objective [deg].
PEAK_SCALE_DEG = 10.0
#: Acceptance thresholds of issue 3 (minimum ISO/TS 18571 overall rating per channel).
ACCEPTANCE: Mapping[str, float] = {"head_roty_deg": 0.80, "head_alphay_rad_s2": 0.65,
                                   "head_ax_g": 0.65}
#: The upper cervical joints (C0-C1, C1-C2: no disc), with their own k0 and c0 in ry.
UPPER: tuple[str, ...] = ("c1_head", "c2_c1")

_MOR = ("Moroney et al. 1988, J Biomech 21(9):769-779, lower cervical motion segments: "
        "{what} of order {value}; stiffening beyond ±{stop} mm assumed (not measured)")
#: Literature translation stiffnesses (not fitted) and their damping.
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

    from pinneck.tissue import load_tissue

    return asdict(load_tissue("placeholder").params("head_jaw", "ry"))


def tissue_dict(x: Mapping[str, float], *, unloading: Unloading | str = Unloading.ELASTIC,
                name: str = "nbdl_calibrated", provenance: Mapping[str, Any] | None = None,
                fit_note: str = "fit: NBDL") -> dict[str, Any]:
    """The TOML-like dict of a full tissue set from the dynamic parameters ``x``."""
    fits = panjabi_fits()
    damp = {"c0": x["ry_c0"], "c1": x["ry_c1"]}
    dsrc = f"c0, c1 {fit_note} (ry_c0, ry_c1)"
    joints: dict[str, dict[str, Any]] = {}
    for (joint, comp), (fit, src) in fits.items():
        upper = joint in UPPER and comp == "ry"
        k0 = x["upper_k0"] if upper else x["ry_k0"]
        vals = stiffen(fit, x["ry_stiffen"], k0) if comp == "ry" else dict(fit)
        note = (f"; k1 x ry_stiffen = {x['ry_stiffen']:.4g} with the stops moved to keep the "
                f"±1 N·m rotations ({fit_note})" if comp == "ry" else
                "; c0, c1 as ry (assumed, lateral/axial damping not measured)")
        own = {"c0": x["upper_c0"], "source": src + note + f"; k0, c0 {fit_note} (upper_k0, "
               f"upper_c0: upper cervical spine); c1 {fit_note} (ry_c1)"} if upper else {}
        joints.setdefault(joint, {})[comp] = {**vals, **damp, "source": src + note + "; " + dsrc,
                                              **own}
    c67 = fits[(PANJABI_LEVEL_JOINTS["C6C7"], "ry")][0]
    t1 = stiffen(c67, x["ry_stiffen"] * x["t1_scale"], x["ry_k0"])
    joints["torso_c7"] = {
        "ry": {**t1, **damp, "source": "C7-T1 not measured by Panjabi 2001: C6C7 flexion-"
               f"extension fit with k1 x {x['ry_stiffen'] * x['t1_scale']:.4g} "
               f"(ry_stiffen x t1_scale, {fit_note}); {dsrc}"},
        **{c: {**joints["c7_c6"][c], "source": "C7-T1 not measured: as C6C7 ("
               + joints["c7_c6"][c]["source"] + ")"} for c in ("rx", "rz")}}
    joints["head_jaw"] = {"ry": _jaw_entry()}
    defaults = {c: dict(v) for c, v in TRANSLATIONS.items()}
    defaults["x"]["k1"] = x["shear_k1"]
    defaults["x"]["source"] = (
        "Moroney et al. 1988, J Biomech 21(9):769-779, lower cervical motion segments: "
        "antero-posterior shear stiffness of order 60 N/mm (k0); k1, the stiffening beyond "
        f"±1 mm (not measured), {fit_note} (shear_k1); damping c0 ~0.5 of critical for a "
        "0.25 kg vertebra")
    head = {"name": name, "status": "calibrated", "unloading": Unloading(unloading).value}
    muscles = {"kp": x["muscle_kp"], "kd": x["muscle_kd"], "max_moment": x["muscle_max"],
               "axes": ["y"], "source": f"kp, kd, max_moment {fit_note} (muscle_kp, muscle_kd, "
               "muscle_max); flexion-extension only (the NBDL tests load no other axis)"}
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


@dataclass
class Evaluation:
    """One objective evaluation: parameters, residuals, ratings, NBDL and Panjabi parts."""

    x: dict[str, float]
    cost: float
    ratings: dict[str, dict[str, float]]
    panjabi_rms: float
    failed: list[str]
    peaks_deg: dict[str, float] = field(default_factory=dict)


def evaluate(x: Mapping[str, float], tests: list[Any], channels: tuple[str, ...],
             model: Any, *, unloading: Unloading | str = Unloading.ELASTIC,
             panjabi: bool = True, cfc: float | None = None, method: str | None = None,
             thresholds: Mapping[str, float] | None = None) -> tuple[list[float], Evaluation]:
    """Residuals (1 − overall rating of every subject and channel, plus Panjabi terms).

    With ``thresholds`` (channel -> minimum overall rating), each rating below its threshold
    adds the residual ``SHORTFALL_WEIGHT`` x (threshold − rating), and each subject's peak head
    rotation outside the range of the tests' own peaks adds ``SHORTFALL_WEIGHT`` x (distance
    outside / :data:`PEAK_SCALE_DEG`): the peak-range criterion of issue 3. ``method``: the
    integration method of the NBDL runs (default: :data:`pinneck.nbdl.NBDL_OPTIONS`'s).
    """
    import numpy as np

    from pinneck.exceptions import IntegrationError
    from pinneck.nbdl import T1_CFC, options_for, rate_response, response, run_nbdl

    tissue = build_tissue(x, unloading=unloading)
    res: list[float] = []
    ratings: dict[str, dict[str, float]] = {}
    peaks: dict[str, float] = {}
    failed = []
    measured_peaks = [float(np.max(test.file_columns()["head_roty_deg"])) for test in tests]
    lo, hi = min(measured_peaks), max(measured_peaks)
    for test in tests:
        try:
            result = run_nbdl(test, model, tissue, cfc=T1_CFC if cfc is None else cfc,
                              options=options_for(test, **({"method": method} if method else {})))
            resp = response(test, result)
            rt = rate_response(test, resp, channels)
            ratings[test.subject] = {c: r.overall for c, r in rt.items()}
            peaks[test.subject] = float(np.max(resp["head_roty_deg"]))
        except IntegrationError:
            failed.append(test.subject)
            ratings[test.subject] = dict.fromkeys(channels, 0.0)
            peaks[test.subject] = float("nan")
        res += [1.0 - v for v in ratings[test.subject].values()]
        if thresholds:
            res += [SHORTFALL_WEIGHT * max(thresholds[c] - v, 0.0)
                    for c, v in ratings[test.subject].items() if c in thresholds]
            peak = peaks[test.subject]
            outside = max(peak - hi, lo - peak, 0.0) if math.isfinite(peak) else PEAK_SCALE_DEG
            res.append(SHORTFALL_WEIGHT * outside / PEAK_SCALE_DEG)
    pres = panjabi_residuals(tissue) if panjabi else []
    prms = float(np.sqrt(np.mean(np.square(pres)))) / 0.2 if pres else float("nan")
    allres = res + pres
    cost = float(np.sum(np.square(allres)))
    return allres, Evaluation(dict(x), cost, ratings, prms, failed, peaks)


@dataclass
class CalibrationResult:
    """Outcome of :func:`calibrate`: best parameters, their evaluation, the tissue and history."""

    best: Evaluation
    tissue: TissueSet
    history: list[Evaluation]
    wall_time_s: float
    provenance: dict[str, Any]


def calibrate(subjects: list[str], channels: tuple[str, ...], *, panjabi: bool = True,
              seed: int = 0, budget: int = 60, unloading: Unloading | str = Unloading.ELASTIC,
              progress: bool = True, start: Mapping[str, float] | None = None,
              initial: int | None = None, thresholds: Mapping[str, float] | None = None,
              method: str | None = None) -> CalibrationResult:
    """Fit the dynamic parameters (:data:`DYNAMIC`) to NBDL subjects, seeded and reproducible.

    Method: ``initial`` points of a seeded Latin hypercube in the (log-)scaled box, plus the
    start point, then Nelder-Mead from the best of them, until ``budget`` objective evaluations
    (each = one run per subject) are spent. Objective: sum of squared residuals of
    :func:`evaluate` (1 − ISO/TS 18571 overall rating per subject and channel, plus Panjabi
    flexion-extension rotation errors weighted 0.2 when ``panjabi``). ``method``: integration
    method of the NBDL runs (default BDF, :data:`pinneck.nbdl.NBDL_OPTIONS`; ``"CVODE"`` is
    about twice as fast where scikit-sundae is installed, and gives slightly different
    ratings, so a fit is reproducible only with the same method).
    """
    import time
    from datetime import UTC, datetime

    import numpy as np
    from scipy.optimize import minimize
    from scipy.stats import qmc
    from tqdm import tqdm

    from pinneck.model import load_model
    from pinneck.nbdl import NBDL_OPTIONS, T1_CFC
    from pinneck.validation import load_nbdl

    t0 = time.perf_counter()
    model = load_model("head_neck", lock="plane")
    tests = [load_nbdl(Path(s) if Path(s).suffix else s) for s in subjects]
    history: list[Evaluation] = []
    bar = tqdm(total=budget, desc="calibrate", unit="eval", disable=not progress, leave=False)
    x_start = dict(start or start_point())

    def cost_of(u: np.ndarray) -> float:
        if len(history) >= budget:
            return history[-1].cost + 1e9  # budget spent: refuse further moves
        x = {p.name: from_unit(p, float(v)) for p, v in zip(DYNAMIC, u, strict=True)}
        _, ev = evaluate(x, tests, channels, model, unloading=unloading, panjabi=panjabi,
                         thresholds=thresholds, method=method)
        history.append(ev)
        best = min(h.cost for h in history)
        bar.set_postfix(cost=f"{ev.cost:.3f}", best=f"{best:.3f}")
        bar.update(1)
        return ev.cost

    n_init = max(1, min(budget // 4, 6) if initial is None else initial)
    points = [np.array([to_unit(p, x_start[p.name]) for p in DYNAMIC])]
    points += list(qmc.LatinHypercube(d=len(DYNAMIC), seed=seed).random(n_init - 1))
    scores = [cost_of(u) for u in points[:budget]]
    u_best = points[int(np.argmin(scores))]
    if len(history) < budget:
        minimize(cost_of, u_best, method="Nelder-Mead",
                 options={"maxfev": budget - len(history), "xatol": 1e-3, "fatol": 1e-4,
                          "initial_simplex": _simplex(u_best)})
    bar.close()
    best = min(history, key=lambda h: h.cost)
    wall = time.perf_counter() - t0
    prov = {
        "data": "NBDL 15 g frontal volunteers (Ewing and Thomas 1972; NHTSA Biomechanics "
                "Test Database; ARCGen packaging), subjects " + ", ".join(subjects)
                + ("; Panjabi et al. 2001 (quasi-static, per level)" if panjabi else ""),
        "subjects": list(subjects), "channels": list(channels),
        "objective": "sum of squares of (1 - ISO/TS 18571 overall rating) per subject and "
                     "channel" + (" + (0.2 x relative Panjabi flexion-extension rotation "
                                  "error)^2 per loaded point" if panjabi else "")
                     + (f" + ({SHORTFALL_WEIGHT:g} x shortfall below the thresholds "
                        f"{dict(thresholds)})^2 + ({SHORTFALL_WEIGHT:g} x peak head rotation "
                        f"outside the subjects' range / {PEAK_SCALE_DEG:g} deg)^2 per subject"
                        if thresholds else ""),
        "method": f"seeded Latin hypercube ({n_init} points incl. start) + Nelder-Mead, "
                  f"seed {seed}, budget {budget} evaluations",
        "drive": f"T1 ax, az (lab frame assumed, CFC {T1_CFC:g}) and T1 rotation about Y",
        "integration": method or str(NBDL_OPTIONS["method"]),
        "parameters": {k: float(v) for k, v in best.x.items()},
        "final_ratings": best.ratings, "final_peaks_deg": best.peaks_deg,
        "final_cost": best.cost,
        "evaluations": len(history), "date": datetime.now(UTC).isoformat(timespec="seconds"),
        "wall_time_s": round(wall, 1), "unloading": Unloading(unloading).value,
    }
    note = f"fit: NBDL {'+'.join(subjects)}, seed {seed}, {prov['date']}"
    tissue = tissue_from_dict(tissue_dict(best.x, unloading=unloading, provenance=prov,
                                          fit_note=note), source="<calibration>")
    return CalibrationResult(best, tissue, history, wall, prov)


def _simplex(u: Any, step: float = 0.12) -> Any:
    import numpy as np

    base = np.asarray(u, dtype=float)
    moves = np.where(base + step <= 1.0, step, -step)
    return np.vstack([base, base + np.diag(moves)])
