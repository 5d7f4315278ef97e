"""The NBDL fit: objective (:func:`evaluate`) and seeded search (:func:`calibrate`)."""

from __future__ import annotations

import math
import os
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from pinneck.analysis.panjabi import panjabi_residuals, tolerance_shortfalls
from pinneck.apps.calibration.parameters import (
    DYNAMIC,
    build_tissue,
    from_unit,
    start_point,
    tissue_dict,
    to_unit,
)
from pinneck.exceptions import InputError
from pinneck.physics.tissue import TissueSet, Unloading, tissue_from_dict

#: Weight of a rating's shortfall below its acceptance threshold (``thresholds``) [-].
SHORTFALL_WEIGHT = 10.0
#: Scale of a peak head rotation's distance outside the subjects' range in the objective [deg].
PEAK_SCALE_DEG = 10.0
#: Acceptance thresholds of issue 3 (minimum ISO/TS 18571 overall rating per channel).
ACCEPTANCE: Mapping[str, float] = {"head_roty_deg": 0.80, "head_alphay_rad_s2": 0.65,
                                   "head_ax_g": 0.65}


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
             thresholds: Mapping[str, float] | None = None,
             cases: Sequence[Any] = (), pool: Any = None) -> tuple[list[float], Evaluation]:
    """Residuals (1 − overall rating of every subject and channel, plus Panjabi terms).

    With ``thresholds`` (channel -> minimum overall rating), each rating below its threshold
    adds the residual ``SHORTFALL_WEIGHT`` x (threshold − rating), and each subject's peak head
    rotation outside the range of the tests' own peaks adds ``SHORTFALL_WEIGHT`` x (distance
    outside / :data:`PEAK_SCALE_DEG`): the peak-range criterion of issue 3; with ``panjabi``
    too, each level's rotation at ±1 N·m beyond Panjabi's 25 % adds ``SHORTFALL_WEIGHT`` x
    the excess (:func:`pinneck.analysis.panjabi.tolerance_shortfalls`). ``method``: the
    integration method of the NBDL runs (default: :data:`pinneck.analysis.nbdl.NBDL_OPTIONS`'s).
    ``cases``: validation cases (:class:`pinneck.analysis.validation.case.ValidationCase`) whose
    residuals (:func:`pinneck.apps.calibration.cases.case_residuals`, with ``thresholds``' switch
    for their own acceptance terms) are added; their ratings are keyed by case name.
    ``pool``: a :class:`pinneck.apps.calibration.pool.SubjectPool` of these ``tests`` and
    ``model`` that runs the subjects in its processes (the same numbers; default: in this
    process, in threads for compiled runs).
    """
    import numpy as np

    from pinneck.analysis.nbdl import T1_CFC
    from pinneck.apps.calibration.pool import rate_subject

    tissue = build_tissue(x, unloading=unloading)
    res: list[float] = []
    ratings: dict[str, dict[str, float]] = {}
    peaks: dict[str, float] = {}
    failed = []
    measured_peaks = [float(np.max(test.file_columns()["head_roty_deg"])) for test in tests]
    lo, hi = (min(measured_peaks), max(measured_peaks)) if measured_peaks else (0.0, 0.0)

    cfc_hz = T1_CFC if cfc is None else cfc

    def rate(test: Any) -> tuple[dict[str, float], float, bool]:
        return rate_subject(test, model, tissue, channels, cfc_hz, method)

    outcomes = (pool.rate(x, Unloading(unloading).value, channels, cfc_hz, method)
                if pool is not None else _map(rate, tests, method))
    for test, (rating, peak, diverged) in zip(tests, outcomes, strict=True):
        ratings[test.subject], peaks[test.subject] = rating, peak
        if diverged:
            failed.append(test.subject)
        res += [1.0 - v for v in ratings[test.subject].values()]
        if thresholds:
            res += [SHORTFALL_WEIGHT * max(thresholds[c] - v, 0.0)
                    for c, v in ratings[test.subject].items() if c in thresholds]
            outside = max(peak - hi, lo - peak, 0.0) if math.isfinite(peak) else PEAK_SCALE_DEG
            res.append(SHORTFALL_WEIGHT * outside / PEAK_SCALE_DEG)
    if cases:
        from pinneck.apps.calibration.cases import case_residuals

        cres, cratings, cpeaks = case_residuals(tissue, cases, method=method,
                                                acceptance=thresholds is not None)
        res += cres
        ratings.update(cratings)
        peaks.update({c: p.get("head_roty_deg", float("nan")) for c, p in cpeaks.items()
                      if "head_roty_deg" in p})
    pres = panjabi_residuals(tissue) if panjabi else []
    prms = float(np.sqrt(np.mean(np.square(pres)))) / 0.2 if pres else float("nan")
    if panjabi and thresholds is not None:  # the acceptance: every level within 25 % at ±1 N·m
        res += [SHORTFALL_WEIGHT * s for s in tolerance_shortfalls(tissue)]
    allres = res + pres
    cost = float(np.sum(np.square(allres)))
    return allres, Evaluation(dict(x), cost, ratings, prms, failed, peaks)


def _map(fn: Callable[[Any], Any], items: list[Any], method: str | None) -> list[Any]:
    """``[fn(x) for x in items]``; in threads for compiled runs (they release the GIL)."""
    from pinneck.physics import core

    if method != core.NAME or len(items) < 2 or not core.available():
        return [fn(x) for x in items]
    from concurrent.futures import ThreadPoolExecutor

    with ThreadPoolExecutor(max_workers=min(len(items), os.cpu_count() or 1)) as pool:
        return list(pool.map(fn, items))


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
              method: str | None = None, cases: Sequence[str] = (),
              free: Sequence[str] | None = None,
              workers: int | None = None) -> CalibrationResult:
    """Fit the dynamic parameters (:data:`DYNAMIC`) to NBDL subjects, seeded and reproducible.

    Method: ``initial`` points of a seeded Latin hypercube in the (log-)scaled box, plus the
    start point, then Nelder-Mead from the best of them, until ``budget`` objective evaluations
    (each = one run per subject) are spent. Objective: sum of squared residuals of
    :func:`evaluate` (1 − ISO/TS 18571 overall rating per subject and channel, plus Panjabi
    flexion-extension rotation errors weighted 0.2 when ``panjabi``). ``method``: integration
    method of the NBDL runs (default BDF, :data:`pinneck.analysis.nbdl.NBDL_OPTIONS`; ``"CVODE"`` is
    about twice as fast where scikit-sundae is installed, and gives slightly different
    ratings, so a fit is reproducible only with the same method). ``cases``: validation case
    files fitted at once with the subjects (:func:`evaluate`); ``subjects`` may then be empty.
    ``free``: names of the parameters searched (default all); the others stay at their start.
    ``workers``: processes running the subjects of an evaluation
    (:class:`~pinneck.apps.calibration.pool.SubjectPool`; default one per core; 1: in this
    process). The fit is the same whatever the number.

    Raises:
        InputError: A name in ``free`` is not a parameter of :data:`DYNAMIC`.
    """
    import time
    from datetime import UTC, datetime

    import numpy as np
    from scipy.optimize import minimize
    from scipy.stats import qmc
    from tqdm import tqdm

    from pinneck.analysis.nbdl import NBDL_OPTIONS, T1_CFC
    from pinneck.analysis.validation import load_nbdl
    from pinneck.apps.calibration.pool import SubjectPool
    from pinneck.occupant.model import load_model

    t0 = time.perf_counter()
    model = load_model("head_neck", lock="plane")
    from pinneck.analysis.validation.case import load_case

    tests = [load_nbdl(Path(s) if Path(s).suffix else s) for s in subjects]
    case_list = [load_case(c) for c in cases]
    history: list[Evaluation] = []
    x_start = dict(start or start_point())
    names = [p.name for p in DYNAMIC]
    for f in free or ():
        if f not in names:
            raise InputError("--free", None, f, "parameters among " + ", ".join(names))
    searched = [p for p in DYNAMIC if free is None or p.name in free]
    # the pool before the progress bar: its processes fork from a single-threaded parent
    use_pool = len(tests) > 1 and (workers or os.cpu_count() or 1) > 1
    pool = SubjectPool(tests, "head_neck", "plane", workers) if use_pool else None
    bar = tqdm(total=budget, desc="calibrate", unit="eval", disable=not progress, leave=False)

    def cost_of(u: np.ndarray) -> float:
        if len(history) >= budget:
            return history[-1].cost + 1e9  # budget spent: refuse further moves
        x = dict(x_start)
        x.update({p.name: from_unit(p, float(v)) for p, v in zip(searched, u, strict=True)})
        _, ev = evaluate(x, tests, channels, model, unloading=unloading, panjabi=panjabi,
                         thresholds=thresholds, method=method, cases=case_list, pool=pool)
        history.append(ev)
        best = min(h.cost for h in history)
        bar.set_postfix(cost=f"{ev.cost:.3f}", best=f"{best:.3f}")
        bar.update(1)
        return ev.cost

    n_init = max(1, min(budget // 4, 6) if initial is None else initial)
    points = [np.array([to_unit(p, x_start[p.name]) for p in searched])]
    points += list(qmc.LatinHypercube(d=len(searched), seed=seed).random(n_init - 1))
    try:
        scores = [cost_of(u) for u in points[:budget]]
        u_best = points[int(np.argmin(scores))]
        if len(history) < budget:
            minimize(cost_of, u_best, method="Nelder-Mead",
                     options={"maxfev": budget - len(history), "xatol": 1e-3, "fatol": 1e-4,
                              "initial_simplex": _simplex(u_best)})
    finally:
        if pool is not None:
            pool.close()
    bar.close()
    best = min(history, key=lambda h: h.cost)
    wall = time.perf_counter() - t0
    data = ("NBDL 15 g frontal volunteers (Ewing and Thomas 1972; NHTSA Biomechanics "
            "Test Database; ARCGen packaging), subjects " + ", ".join(subjects) + "; "
            if subjects else "")
    if case_list:
        data += "validation cases " + ", ".join(c.name for c in case_list) + "; "
    prov = {
        "data": data + ("Panjabi et al. 2001 (quasi-static, per level)" if panjabi else ""),
        "subjects": list(subjects), "channels": list(channels),
        **({"cases": [str(c.path.name) for c in case_list],
            "case_objective": "per case channel (1 - ISO/TS 18571 overall)/sqrt(cases in its "
                              "series); with --acceptance, 10 x each group's (series') shortfall "
                              "below the case's threshold, 10 x each series peak outside the "
                              "series' range / 10 deg / sqrt(n) and 10 x each corridor channel's "
                              "time inside short of the case's inside_threshold / sqrt(n) "
                              "(pinneck.apps.calibration.cases)"}
           if case_list else {}),
        "objective": "sum of squares of (1 - ISO/TS 18571 overall rating) per subject and "
                     "channel" + (" + (0.2 x relative Panjabi flexion-extension rotation "
                                  "error)^2 per loaded point" if panjabi else "")
                     + (f" + ({SHORTFALL_WEIGHT:g} x shortfall below the thresholds "
                        f"{dict(thresholds)})^2 + ({SHORTFALL_WEIGHT:g} x peak head rotation "
                        f"outside the subjects' range / {PEAK_SCALE_DEG:g} deg)^2 per subject"
                        if thresholds else "")
                     + (f" + ({SHORTFALL_WEIGHT:g} x each Panjabi level's rotation error at "
                        "±1 N·m beyond 25 %)^2" if thresholds and panjabi else ""),
        "method": f"seeded Latin hypercube ({n_init} points incl. start) + Nelder-Mead, "
                  f"seed {seed}, budget {budget} evaluations"
                  + ("" if free is None else ", free: " + ", ".join(p.name for p in searched)
                     + " (the others at their start values)"),
        "drive": f"T1 ax, az (lab frame assumed, CFC {T1_CFC:g}) and T1 rotation about Y",
        "integration": method or str(NBDL_OPTIONS["method"]),
        "parameters": {k: float(v) for k, v in best.x.items()},
        "final_ratings": best.ratings, "final_peaks_deg": best.peaks_deg,
        "final_cost": best.cost,
        "evaluations": len(history), "date": datetime.now(UTC).isoformat(timespec="seconds"),
        "wall_time_s": round(wall, 1), "unloading": Unloading(unloading).value,
    }
    fitted = "+".join(subjects) if subjects else f"{len(case_list)} cases"
    note = f"fit: NBDL {fitted}, seed {seed}, {prov['date']}"
    tissue = tissue_from_dict(tissue_dict(best.x, unloading=unloading, provenance=prov,
                                          fit_note=note), source="<calibration>")
    return CalibrationResult(best, tissue, history, wall, prov)


def _simplex(u: Any, step: float = 0.12) -> Any:
    import numpy as np

    base = np.asarray(u, dtype=float)
    moves = np.where(base + step <= 1.0, step, -step)
    return np.vstack([base, base + np.diag(moves)])
