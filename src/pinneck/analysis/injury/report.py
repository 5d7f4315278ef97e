"""Injury report of a run: every criterion, one :class:`~pinneck.io.records.InjuryReport`.

Joint-load channels give the load on the upper body; Nij, Nkm and the tolerance tables use the
SAE J211/1 load-cell convention (tension and flexion positive), so the report negates them:
``Fz = -c1_head.force.z``, ``My = -c1_head.moment.y``, ``Fx = -c1_head.force.x``.

Filtering follows the usual practice of SAE J211/1 and FMVSS 208: head linear acceleration at
CFC 1000 (HIC), neck forces and moments at CFC 600 (Nij, Nkm, joint-load margins), head angular
velocity at CFC 60 (BrIC, as NHTSA does), T1 and head X kinematics at CFC 60 (NIC, as the UN
GTR 7 whiplash procedure does). Components are filtered before resultants are taken. A class
is skipped, with a :class:`~pinneck.analysis.signals.SignalWarning`, when the sample rate is below
10 x CFC (SAE J211/1); model output is smooth, so filtering can also be switched off.
"""

from __future__ import annotations

import dataclasses
import warnings
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from pinneck.analysis.injury.bric import bric
from pinneck.analysis.injury.channels import Channels
from pinneck.analysis.injury.domains import (
    DOMAINS,
    Pulse,
    applicability,
    given_pulse,
    pulse_direction,
)
from pinneck.analysis.injury.hic import hic
from pinneck.analysis.injury.neck import (
    NIC_THRESHOLD,
    NIJ_INTERCEPTS,
    NIJ_THRESHOLD,
    NKM_INTERCEPTS,
    NKM_THRESHOLD,
    nic,
    nij,
    nkm,
)
from pinneck.analysis.injury.tolerances import ToleranceTable, joint_load_margins, load_tolerances
from pinneck.analysis.signals import SignalWarning
from pinneck.exceptions import InputError
from pinneck.io.records import Criterion, InjuryReport
from pinneck.io.results import INJURY_FILE, Result, load_result, write_injury

REPORT_FILE = INJURY_FILE
#: HIC15 limits of 49 CFR 571.208 by occupant size (none for the 95th male, not an FMVSS 208
#: occupant).
HIC15_LIMITS: dict[str, float | None] = {
    "50th_male": 700.0, "5th_female": 700.0, "95th_male": None, "6yo": 700.0, "3yo": 570.0,
    "12mo": 390.0,
}
SIGN_CONVENTION = ("SAE J211/1 load cell: load of the upper body on the lower one = minus the "
                   "channel (tension, flexion positive)")
VALIDATION = "computed only"  # no criterion is validated for the pinneck model yet
_FMVSS = "49 CFR 571.208 (FMVSS 208)"


def evaluate(
    result: Result,
    *,
    apply_filter: bool = True,
    tolerances: ToleranceTable | str | Path | None = None,
    size: str = "50th_male",
    pulse: str = "auto",
) -> InjuryReport:
    """Compute every injury criterion of a run.

    Each criterion is also checked against its domain (:mod:`pinneck.analysis.injury.domains`): the
    pulse directions its tolerance was defined for. A criterion outside its domain (NIC or
    Nkm, rear-impact criteria, in a frontal pulse) keeps its value, with ``in_domain =
    False``: its threshold does not apply.

    Args:
        result: The run (in memory, or read by :func:`pinneck.io.results.load_result`).
        apply_filter: Filter channels at their usual CFC (see the module docstring).
        tolerances: Joint-load tolerance table, or a TOML file, or ``None`` for the bundled
            default.
        size: Occupant size for the Nij intercepts and HIC15 limit (:data:`NIJ_INTERCEPTS`).
        pulse: The pulse direction: ``"auto"`` (read from the T1 acceleration,
            :func:`~pinneck.analysis.injury.domains.pulse_direction`), one of
            :data:`~pinneck.analysis.injury.domains.DIRECTIONS`, or ``"none"`` (no domain check).

    Returns:
        The report. A criterion whose channels are missing has ``status = "not computed:
        missing channel <name>"``; its ``warnings`` say which filters were skipped.

    Raises:
        InputError: On a bad tolerance table, size or pulse.
    """
    if size not in NIJ_INTERCEPTS:
        raise InputError("size", None, size, f"one of {', '.join(NIJ_INTERCEPTS)}")
    table = tolerances if isinstance(tolerances, ToleranceTable) else load_tolerances(tolerances)
    run = Channels(result, apply_filter)
    found = _pulse(result) if pulse == "auto" else given_pulse(pulse)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        criteria = {name: _in_domain(name, _criterion(run, spec), found)
                    for name, spec in _specs(size).items()}
        margins = _margins(run, table)
    messages = list(dict.fromkeys(str(w.message) for w in caught))
    for message in messages:
        warnings.warn(message, SignalWarning, stacklevel=2)
    return InjuryReport(
        run=str(result.directory) if result.directory is not None else result.label,
        sample_rate_hz=run.rate, duration_s=float(run.time[-1] - run.time[0]), size=size,
        filtering="enabled" if apply_filter else "disabled", tolerances_file=table.source,
        criteria=criteria, joint_load_margins=tuple(margins), warnings=tuple(messages),
        pulse=vars(found))


def evaluate_results_dir(results_dir: str | Path, **options: Any) -> InjuryReport:
    """:func:`evaluate` of a results folder (read by :func:`pinneck.io.results.load_result`)."""
    return evaluate(load_result(results_dir), **options)


def write_report_json(report: InjuryReport, path: str | Path) -> Path:
    """Write a report as ``injury.json`` atomically (:func:`pinneck.io.results.write_injury`)."""
    return write_injury(report, path)


def _specs(size: str) -> dict[str, dict[str, Any]]:
    """What each criterion needs and how it is computed."""
    head_acc = [f"head.acc.{a}" for a in "xyz"]
    neck = ["c1_head.force.z", "c1_head.moment.y"]
    hic_limit = HIC15_LIMITS[size]
    return {
        "HIC15": dict(channels=head_acc, group="head_acceleration", points="head mass centre",
                      uses="head kinematics", threshold=hic_limit, unit="-",
                      threshold_source=f"{_FMVSS} S6.2 and the child/small-female sections"
                      if hic_limit else "no FMVSS 208 limit for this size",
                      compute=lambda t, x, extra: _hic(t, x, 0.015),
                      citation=f"{_FMVSS} S6.2 (HIC15)"),
        "HIC36": dict(channels=head_acc, group="head_acceleration", points="head mass centre",
                      uses="head kinematics", unit="-",
                      threshold=1000.0 if size == "50th_male" else None,
                      threshold_source="HIC36 <= 1000, FMVSS 208 before the 2000 amendment "
                      "(50th percentile male)", compute=lambda t, x, extra: _hic(t, x, 0.036),
                      citation="FMVSS 208 (HIC36)"),
        "Nij": dict(channels=neck, group="neck_load", points="occipital condyle (joint c1_head)",
                    uses="joint loads", threshold=NIJ_THRESHOLD, unit="-",
                    threshold_source=f"{_FMVSS} S6.6(a)",
                    compute=lambda t, x, extra: _four(nij(t, -x[:, 0], -x[:, 1], size=size)),
                    citation=NIJ_INTERCEPTS[size].source),
        "Nkm": dict(channels=["c1_head.force.x", "c1_head.moment.y"], group="neck_load",
                    points="occipital condyle (joint c1_head)", uses="joint loads",
                    threshold=NKM_THRESHOLD, unit="-", threshold_source=NKM_INTERCEPTS.source,
                    compute=lambda t, x, extra: _four(nkm(t, -x[:, 0], -x[:, 1])),
                    citation=NKM_INTERCEPTS.source),
        "NIC": dict(channels=["t1.acc.x", "oc.acc.x"], optional=["t1.vel.x", "oc.vel.x"],
                    group="nic", points="T1 (top of torso) and head at the occipital condyle",
                    uses="T1 and head kinematics (world X)", threshold=NIC_THRESHOLD,
                    unit="m²/s²", threshold_source="Boström et al. (1996), IRCOBI",
                    compute=_nic, citation="Boström et al. (1996), IRCOBI, Dublin"),
        "BrIC": dict(channels=[f"head.angvel.{a}" for a in "xyz"],
                     optional=[f"head.rot.{a}" for a in "xyz"], group="angular_velocity",
                     points="head (rigid body)", uses="head kinematics", threshold=None,
                     unit="-", threshold_source="no regulatory limit; BrIC = 1 at the critical "
                     "angular velocities", compute=_bric,
                     citation="Takhounts et al. (2013), Stapp Car Crash J 57:243-266"),
    }


def _pulse(result: Result) -> Pulse:
    """The pulse direction from the T1 (else the torso origin's) acceleration."""
    for point in ("t1", "torso"):
        names = [f"{point}.acc.{a}" for a in "xyz"]
        if all(n in result.channels for n in names):
            return pulse_direction(result.time_s, *(result[n] for n in names),
                                   source=f"{point}.acc (largest velocity change)")
    return Pulse("none", None, "no t1.acc or torso.acc channels")


def _in_domain(name: str, criterion: Criterion, pulse: Pulse) -> Criterion:
    """``criterion`` with its domain and whether the pulse lies inside it."""
    inside, note = applicability(name, pulse)
    domain = DOMAINS.get(name)
    details = {**criterion.details, "domain_note": note}
    if domain is not None:
        details["domain_source"] = domain.source
    return dataclasses.replace(criterion, domain=domain.pulses if domain else None,
                               in_domain=inside, details=details)


def _criterion(run: Channels, spec: dict[str, Any]) -> Criterion:
    details = {"threshold_source": spec["threshold_source"], "channels": list(spec["channels"]),
               "points": spec["points"], "uses": spec["uses"]}
    base = {"threshold": spec["threshold"], "unit": spec["unit"], "validation": VALIDATION,
            "citation": spec["citation"]}
    missing = run.missing(spec["channels"])
    if missing:
        return Criterion(status=f"not computed: missing channel {', '.join(missing)}",
                         details=details, **base)
    optional = [n for n in spec.get("optional", []) if not run.missing([n])]
    if len(optional) != len(spec.get("optional", [])):
        optional = []  # an incomplete optional group is not used
    time, data, used_filter, rate = run.get([*spec["channels"], *optional], spec["group"])
    n = len(spec["channels"])
    found = spec["compute"](time, data[:, :n], data[:, n:] if optional else None)
    details["channels"] += optional
    fields = {k: found.pop(k) for k in ("value", "time_s", "window_s", "mode") if k in found}
    return Criterion(status="computed", filter=used_filter, sample_rate_hz=rate,
                     details={**details, **found}, **fields, **base)


def _hic(t: NDArray[np.float64], acc: NDArray[np.float64], window: float) -> dict[str, Any]:
    r = hic(t, acc, window, units="m/s^2")
    return {"value": r.value, "time_s": r.t1, "window_s": [r.t1, r.t2],
            "mean_acceleration_g": r.mean_acceleration_g}


def _four(r: Any) -> dict[str, Any]:
    return {"value": r.value, "mode": r.mode, "time_s": r.time_s,
            "modes": {k: {"value": p.value, "time_s": p.time_s} for k, p in r.peaks.items()},
            "sign_convention": SIGN_CONVENTION,
            "intercepts": {k: v for k, v in vars(r.intercepts).items() if k != "source"}}


def _nic(t: NDArray[np.float64], acc: NDArray[np.float64], vel: Any) -> dict[str, Any]:
    kw = {} if vel is None else {"t1_vel_x": vel[:, 0], "oc_vel_x": vel[:, 1]}
    r = nic(t, acc[:, 0], acc[:, 1], **kw)
    return {"value": r.value, "time_s": r.time_s, "evaluation_window_s":
            [r.window_start_s, r.window_end_s], "onset_found": r.onset_found,
            "window_definition": "150 ms from the first sample at which T1 minus head X "
            "velocity reaches 0.01 m/s" + ("" if vel is not None else
                                          " (velocity integrated from the accelerations)")}


def _bric(t: NDArray[np.float64], omega: NDArray[np.float64], rot: Any) -> dict[str, Any]:
    r = bric(t, omega, world_rotation_vector=rot)
    frame = ("head axes (world-frame angular velocity rotated by head.rot; head axes assumed "
             "aligned with the world at t = 0)" if rot is not None else
             "world axes (head.rot missing: not rotated into head axes)")
    k = int(np.argmax(np.array(r.peaks_rad_s) / np.array([r.critical.x, r.critical.y,
                                                          r.critical.z])))
    return {"value": r.value, "time_s": r.peak_times_s[k], "frame": frame,
            "peaks_rad_s": dict(zip("xyz", r.peaks_rad_s, strict=True)),
            "peak_times_s": dict(zip("xyz", r.peak_times_s, strict=True)),
            "critical_rad_s": {"x": r.critical.x, "y": r.critical.y, "z": r.critical.z,
                               "basis": r.critical.basis}}


def _margins(run: Channels, table: ToleranceTable) -> list[dict[str, Any]]:
    entries = [(tol, f"{tol.joint}.{tol.component.replace('_', '.')}") for tol in table.entries]
    present = list(dict.fromkeys(n for _, n in entries if not run.missing([n])))
    loads: dict[str, dict[str, NDArray[np.float64]]] = {}
    used_filter, time = None, run.time
    if present:  # one time base for every load
        time, data, used_filter, _ = run.get(present, "neck_load")
        for tol, name in entries:
            if name in present:  # J211 convention
                loads.setdefault(tol.joint, {})[tol.component] = -data[:, present.index(name)]
    return [dict(vars(m), filter=used_filter if m.joint in loads and m.component in loads[
                m.joint] else None, validation=VALIDATION, sign_convention=SIGN_CONVENTION)
            for m in joint_load_margins(time, loads, table)]
