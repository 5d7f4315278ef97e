"""The fit over validation cases: residuals of a tissue set on a list of case files.

:func:`case_residuals` runs every case (:func:`pinneck.analysis.validation.run_case.rate_case`) with
the candidate tissue set and returns the residuals the search minimises:

* ``1 - overall`` for every channel of every case (for a segment case, the rms distance of
  the rotation outside the bounds over ``SEGMENT_SCALE_DEG``: continuous, unlike the fraction
  of moments inside), divided by ``sqrt(n)`` for a case in a series of ``n``
  cases (the NBDL subjects of one severity), so a series weighs as much as one case;
* with ``acceptance``: ``SHORTFALL_WEIGHT x`` the shortfall of each group's mean rating (a
  series: each channel's mean over its cases) below the case's threshold, and for each
  channel named in a series' ``peak_channels``, ``SHORTFALL_WEIGHT x`` each case's model peak
  outside the range of the series' reference peaks, over ``PEAK_SCALE_DEG`` (the peak-range
  criterion of the NBDL acceptance), divided by ``sqrt(n)``; for a case with an
  ``inside_threshold`` (a corridor case: "inside the corridor most of the time"),
  ``SHORTFALL_WEIGHT x`` each channel's time fraction inside the corridor short of it.

A case whose integration fails scores 0 on every channel.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np

from pinneck.analysis.validation.case import ValidationCase

#: Weight of a shortfall below an acceptance threshold (as the NBDL fit's).
SHORTFALL_WEIGHT = 10.0
#: Scale of a peak's distance outside the series' range [deg].
PEAK_SCALE_DEG = 10.0
#: Scale of a segment rotation's distance outside its bounds (rms over the moments) [deg].
SEGMENT_SCALE_DEG = 2.0


def case_residuals(tissue: Any, cases: Sequence[ValidationCase], *,
                   method: str | None = None, acceptance: bool = True
                   ) -> tuple[list[float], dict[str, dict[str, float]],
                              dict[str, dict[str, float]]]:
    """Residuals, ratings (case -> channel -> overall) and peaks (case -> channel -> peak)."""
    from pinneck.analysis.validation.run_case import rate_case
    from pinneck.exceptions import IntegrationError

    rows: dict[str, dict[str, dict[str, Any]]] = {}
    for case in cases:
        try:
            rows[case.name] = rate_case(case, tissue=tissue, method=method)
        except IntegrationError:
            rows[case.name] = {ch.label: {"overall": 0.0, "group": ch.group,
                                          "peak_model": math.nan, "peak_reference": math.nan}
                               for ch in case.channels}
    series: dict[str, list[ValidationCase]] = {}
    for case in cases:
        series.setdefault(str(case.table.get("series", case.name)), []).append(case)
    res: list[float] = []
    for members in series.values():
        w = 1.0 / math.sqrt(len(members))
        for case in members:
            if case.kind == "segments":  # continuous: the rotation's distance outside
                res += [w * float(r["rms_outside_deg"]) / SEGMENT_SCALE_DEG
                        for r in rows[case.name].values()]
            else:
                res += [w * (1.0 - float(r["overall"])) for r in rows[case.name].values()]
        if not acceptance:
            continue
        first = members[0]
        groups: dict[str, list[float]] = {}
        for case in members:
            for r in rows[case.name].values():
                groups.setdefault(str(r["group"]), []).append(float(r["overall"]))
        for g, values in groups.items():
            thr = first.thresholds.get(g)
            if thr is not None:
                res.append(SHORTFALL_WEIGHT * max(thr - float(np.mean(values)), 0.0))
        for case in members:
            inside_thr = case.table.get("inside_threshold")
            if inside_thr is not None:
                res += [w * SHORTFALL_WEIGHT * max(float(inside_thr) - float(r["inside_band"]),
                                                   0.0)
                        for r in rows[case.name].values() if "inside_band" in r]
        for label in first.table.get("peak_channels", []):
            ref = [float(rows[c.name][label]["peak_reference"]) for c in members]
            lo, hi = min(ref), max(ref)
            for c in members:
                peak = float(rows[c.name][label]["peak_model"])
                outside = (max(peak - hi, lo - peak, 0.0) if math.isfinite(peak)
                           else PEAK_SCALE_DEG)
                res.append(w * SHORTFALL_WEIGHT * outside / PEAK_SCALE_DEG)
    ratings = {c: {k: float(r["overall"]) for k, r in rr.items()} for c, rr in rows.items()}
    peaks = {c: {k: float(r.get("peak_model", math.nan)) for k, r in rr.items()}
             for c, rr in rows.items()}
    return res, ratings, peaks
