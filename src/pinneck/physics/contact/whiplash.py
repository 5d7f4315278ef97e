"""The whiplash study's runs and measures (``examples/study_whiplash.py``, ``docs/studies.md``).

A case is the base scenario (``examples/rear_16kmh_head_restraint.toml``) with its head
restraint moved (``backset``, ``height``), removed, or given a yielding seat; the measures are
those of the consumer tests' dummies, read from the run's channels:

* NIC (Boström et al. 1996) and Nkm (Schmitt et al. 2001) from :mod:`pinneck.analysis.injury`, on
the
  unfiltered channels (model output is smooth; the 1 kHz output is below the 6 kHz that
  SAE J211's CFC 600 needs);
* head-T1 extension: the largest rearward rotation of the head relative to the torso,
  ``-min(head_rel_torso.rot.y)`` [deg];
* retraction: the largest rearward displacement of the head at the occipital condyle relative
  to T1, ``-min(Δ(oc.pos.x - t1.pos.x))`` [mm] (the torso does not rotate in these runs);
* the head restraint's contact time (first force) and peak force.
"""

from __future__ import annotations

import copy
import math
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

from pinneck.io.results import Result
from pinneck.physics.scenario import scenario_from_dict


def case(base: Mapping[str, Any], *, backset: float | None = None,
         height: float | None = None, restraint: bool = True,
         seat: Mapping[str, Any] | None = None,
         overrides: Mapping[str, Mapping[str, Any]] | None = None) -> dict[str, Any]:
    """A scenario dict: ``base`` with the first surface moved, removed, or on a given seat.

    Args:
        base: Parsed scenario TOML with a ``[[contacts.surface]]`` head restraint.
        backset: New backset [m] (None: the base's).
        height: New height [m] (None: the base's).
        restraint: False removes the ``[contacts]`` table.
        seat: A ``[contacts.seat]`` table (the restraint then rotates with the seat).
        overrides: Tables merged into the scenario's (e.g. ``{"model": {"urdf": ...}}``).
    """
    data = copy.deepcopy(dict(base))
    for key, table in (overrides or {}).items():
        data[key] = {**data.get(key, {}), **table}
    if not restraint:
        data.pop("contacts", None)
        return data
    surface = data["contacts"]["surface"][0]
    if backset is not None:
        surface["backset"] = backset
    if height is not None:
        surface["height"] = height
    if seat is not None:
        data["contacts"]["seat"] = dict(seat)
        surface["attached"] = "seat"
    return data


def run_case(data: Mapping[str, Any], *, source: str, base: Path) -> Result:
    """Run one scenario dict (relative paths from ``base``)."""
    return scenario_from_dict(data, source=source, base=base).run()


def measures(res: Result, surface: str = "head_restraint") -> dict[str, Any]:
    """The study's measures of one run (module docstring)."""
    from pinneck.analysis.injury.neck import nic, nkm

    t = res.time_s
    nic_r = nic(t, res["t1.acc.x"], res["oc.acc.x"], t1_vel_x=res["t1.vel.x"],
                oc_vel_x=res["oc.vel.x"])
    nkm_r = nkm(t, -res["c1_head.force.x"], -res["c1_head.moment.y"])
    rel = res["oc.pos.x"] - res["t1.pos.x"]
    out: dict[str, Any] = {"nic_m2_s2": nic_r.value, "nic_time_ms": 1e3 * nic_r.time_s,
           "nkm": nkm_r.value, "nkm_mode": nkm_r.mode,
           "extension_deg": -math.degrees(float(res["head_rel_torso.rot.y"].min())),
           "retraction_mm": -1e3 * float((rel - rel[0]).min()),
           "head_acc_peak_g": float(np.linalg.norm(res.vector("head", "acc"), axis=1).max())
           / 9.80665}
    key = f"{surface}.contact_force.n"
    if key in res.channels:
        force = res[key]
        touching = np.flatnonzero(force > 0.0)
        out["contact_time_ms"] = 1e3 * float(t[touching[0]]) if touching.size else math.nan
        out["contact_force_peak_n"] = float(force.max())
    else:
        out["contact_time_ms"] = math.nan
        out["contact_force_peak_n"] = 0.0
    return out

