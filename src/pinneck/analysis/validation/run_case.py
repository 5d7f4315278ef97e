"""Run one validation case: simulate its scenario, rate every channel, write the outputs.

Per case, in its output folder: ``run/`` (the run: channels.csv, meta.json), ``rating.json``
(every channel's ISO/TS 18571 overall and sub-scores, the reference kind, the window, the
peaks, the time inside the corridor or specimen band, each group's mean and whether it meets
the case's threshold) and ``<case>.png`` (model vs reference, one panel a channel).
"""

from __future__ import annotations

import time
from dataclasses import asdict
from pathlib import Path
from typing import Any

import numpy as np

from pinneck.analysis.validation.case import CaseChannel, ValidationCase, load_case
from pinneck.analysis.validation.derived import model_signal
from pinneck.analysis.validation.iso18571 import rate
from pinneck.analysis.validation.rating import CaseRating, write_case_rating
from pinneck.analysis.validation.reference import (
    RawCurve,
    ReferenceCurve,
    read_columns,
    read_multiheader,
    reduce,
)
from pinneck.exceptions import InputError
from pinneck.io.results import Result

#: Rating time step when the case gives none [ms].
DT_MS = 0.5


def raw_curves(case: ValidationCase, channel: CaseChannel) -> list[RawCurve]:
    """The reference's raw curves of one channel (one a specimen, or one outline)."""
    t = case.table
    if t.get("format", "columns") == "columns":
        tcol = channel.spec.get("time_column", t.get("time_column", "time_ms"))
        return [read_columns(case.reference, str(tcol), channel.column)]
    specimens = channel.spec.get("specimens", t.get("specimens", ["1"]))
    return [read_multiheader(case.reference, channel.column, str(s),
                             rows=int(t.get("header_rows", 3)),
                             specimen_row=int(t.get("specimen_row", 1)),
                             quantity_row=int(t.get("quantity_row", 0))) for s in specimens]


def reference_curve(case: ValidationCase, channel: CaseChannel, *, whole: bool = False
                    ) -> ReferenceCurve:
    """The channel's reference on the rating's time base and window.

    With ``whole``, on the case's whole ``window_ms`` (a ``window = "peak"`` not applied).
    """
    t = case.table
    curves = raw_curves(case, channel)
    kind = str(channel.spec.get("reference_kind", case.reference_kind))
    dt = float(t.get("dt_ms", DT_MS))
    w0, w1 = channel.spec.get("window_ms", t.get("window_ms", [0.0, None]))
    if w1 is None:
        w1 = min(float(np.max(c.time_ms)) for c in curves)
    grid = np.arange(float(w0), float(w1) + 0.5 * dt, dt)
    ref = reduce(kind, curves, grid, str(case.path))
    if t.get("window", "fixed") == "peak" and not whole:  # 0 to peak_factor x the time of the peak
        t_peak = float(ref.time_s[int(np.argmax(np.abs(ref.values)))]) * 1e3
        end = max(float(t.get("peak_factor", 1.2)) * t_peak, float(w0) + 10 * dt)
        ref = reduce(kind, curves, grid[grid <= end + 1e-9], str(case.path))
    return ref


def rate_channel(case: ValidationCase, channel: CaseChannel, result: Result
                 ) -> tuple[dict[str, Any], ReferenceCurve, np.ndarray]:
    """Rate one channel; returns its rating row, the reference and the model on its base."""
    signal = model_signal(result, channel.spec, source=str(case.path))
    return rate_signal(case, channel, result.time_s, signal, key="integration.t_end")


def rate_signal(case: ValidationCase, channel: CaseChannel, time_s: np.ndarray,
                signal: np.ndarray, *, key: str = "time_s"
                ) -> tuple[dict[str, Any], ReferenceCurve, np.ndarray]:
    """Rate one signal already in the reference's frame and unit (any model's output).

    Args:
        case: The case.
        channel: The rated channel.
        time_s: The signal's times [s], increasing, shape (N,).
        signal: The signal, in the channel's frame, sign and unit, shape (N,).
        key: What to name when the signal ends before the rating window.

    Returns:
        The rating row, the reference and the signal on the reference's time base.
    """
    ref = reference_curve(case, channel)
    if ref.time_s[-1] > time_s[-1] + 1e-9:
        raise InputError(case.path, key, float(time_s[-1]),
                         f"at least the rating window's end, {ref.time_s[-1]:.4g} s")
    model = np.interp(ref.time_s, time_s, signal)
    r = rate(ref.time_s, ref.values, model)
    row: dict[str, Any] = {"group": channel.group, **asdict(r),
                           "reference_kind": channel.spec.get("reference_kind",
                                                              case.reference_kind),
                           "window_ms": [float(ref.time_s[0] * 1e3),
                                         float(ref.time_s[-1] * 1e3)],
                           "unit": channel.spec.get("unit", "1"),
                           "peak_model": float(model[np.argmax(np.abs(model))]),
                           "peak_reference": float(ref.values[np.argmax(np.abs(ref.values))])}
    if ref.lower is not None and ref.upper is not None:
        inside = (model >= ref.lower) & (model <= ref.upper)
        row["inside_band"] = float(np.mean(inside))
    return row, ref, model


def summarise(case: ValidationCase, rows: dict[str, dict[str, Any]]) -> dict[str, Any]:
    """Each group's mean overall rating and whether it meets the case's threshold.

    With ``inside_threshold`` in the case, also each group's smallest time fraction inside
    the corridor and whether every channel is inside for more than that fraction.
    """
    groups: dict[str, list[float]] = {}
    for row in rows.values():
        groups.setdefault(row["group"], []).append(row["overall"])
    out = {}
    inside_thr = case.table.get("inside_threshold")
    for g, values in groups.items():
        mean = float(np.mean(values))
        thr = case.thresholds.get(g)
        out[g] = {"mean_overall": mean, "threshold": thr,
                  "met": None if thr is None else bool(mean >= thr)}
        if inside_thr is not None:  # "inside the corridor most of the time", every channel
            inside = [float(r["inside_band"]) for r in rows.values()
                      if r["group"] == g and "inside_band" in r]
            out[g].update(inside_band_min=min(inside), inside_threshold=float(inside_thr),
                          met_inside=bool(min(inside) > float(inside_thr)))
    return out


def case_scenario(case: ValidationCase, *, tissue: Any = None, method: str | None = None
                  ) -> Any:
    """The case's scenario, optionally with another tissue set or integration method.

    A replaced tissue keeps the case's muscle switch (``[tissue] muscles = false``: passive).
    """
    from dataclasses import replace

    from pinneck.physics.scenario import load_scenario

    scenario = load_scenario(case.path)
    if tissue is not None:
        muscles = scenario.raw.get("tissue", {}).get("muscles", True)
        scenario = replace(scenario, tissue=tissue if muscles else replace(tissue, muscles=None))
    if method is not None:
        scenario = replace(scenario, options=replace(scenario.options, method=method))
    return scenario


def rate_case(case: ValidationCase, *, tissue: Any = None, method: str | None = None
              ) -> dict[str, dict[str, Any]]:
    """Every channel's rating row of a case, in memory (no files; for the fit).

    Segment cases give the fraction of moments inside the bounds as ``overall``.
    """
    if case.kind == "segments":
        from pinneck.analysis.validation.segments import segment_rows

        return segment_rows(case, tissue=tissue)
    result = case_scenario(case, tissue=tissue, method=method).run()
    return {ch.label: rate_channel(case, ch, result)[0] for ch in case.channels}


def run_case(case: ValidationCase | str | Path, out: str | Path, *,
             progress: bool = False) -> CaseRating:
    """Run and rate one case; write ``run/``, ``rating.json`` and the figure into ``out``.

    Returns:
        The rating (the record of ``rating.json``,
        :class:`~pinneck.analysis.validation.rating.CaseRating`).
    """
    case = case if isinstance(case, ValidationCase) else load_case(case)
    folder = Path(out)
    folder.mkdir(parents=True, exist_ok=True)
    start = time.perf_counter()
    if case.kind == "segments":
        from pinneck.analysis.validation.segments import run_segments

        report = run_segments(case, folder)
    else:
        result = case_scenario(case).run(progress=progress)
        result.save(folder / "run")
        rows: dict[str, dict[str, Any]] = {}
        panels = []
        for ch in case.channels:
            row, ref, model = rate_channel(case, ch, result)
            rows[ch.label] = row
            panels.append((ch.label, row, ref, model))
        from pinneck.apps.viz.charts import plot_validation_case

        png = plot_validation_case(case.name, panels, folder / f"{case.name}.png")
        tissue = result.meta.get("tissue", {})
        report = CaseRating(
            case=case.name, file=str(case.path), kind=case.kind, reference=str(case.reference),
            reference_kind=case.reference_kind,
            description=str(case.table.get("description", "")), tissue=tissue.get("name"),
            muscles=result.meta.get("muscles"), channels=rows, groups=summarise(case, rows),
            figure=png.name)
    report = report.replace(wall_time_s=round(time.perf_counter() - start, 2))
    write_case_rating(report, folder)
    return report
