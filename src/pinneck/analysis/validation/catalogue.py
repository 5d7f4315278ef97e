"""The validation catalogue page: every case and channel with its rating, on one offline page.

:func:`series_means` averages a series of cases (the NBDL subjects of one severity) channel by
channel: the acceptance thresholds of a series apply to those means. :func:`write_page` writes
``index.html`` (figures embedded as base64 PNG, no external file or script) with the model
and tissue version that produced it.
"""

from __future__ import annotations

import base64
import hashlib
import html
from collections.abc import Mapping, Sequence
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

import numpy as np

from pinneck._version import __version__
from pinneck.analysis.validation.rating import CaseRating
from pinneck.io.fileio import atomic_write_text


def series_means(reports: Sequence[CaseRating], series: dict[str, str],
                 peak_channels: Mapping[str, Sequence[str]] | None = None
                 ) -> dict[str, dict[str, Any]]:
    """Per series: each channel's mean overall rating, its threshold, met or not.

    Args:
        reports: The cases' rating reports (:func:`pinneck.analysis.validation.run_case.run_case`).
        series: Case name -> series name (cases without a series are left out).
        peak_channels: Series -> channels whose model peaks are compared with the range of
            the series' reference peaks (the cases' ``peak_channels``; default: none).
    """
    out: dict[str, dict[str, Any]] = {}
    for rep in reports:
        s = series.get(rep.case)
        if not s:
            continue
        for label, row in rep.channels.items():
            entry = out.setdefault(s, {}).setdefault(label, {"ratings": [], "threshold": None,
                                                             "peaks_model": [],
                                                             "peaks_reference": []})
            entry["ratings"].append(row["overall"])
            entry["peaks_model"].append(row.get("peak_model"))
            entry["peaks_reference"].append(row.get("peak_reference"))
            thr = rep.groups.get(row["group"], {}).get("threshold")
            entry["threshold"] = thr
    for chans in out.values():
        for entry in chans.values():
            entry["mean_overall"] = float(np.mean(entry["ratings"]))
            entry["n"] = len(entry["ratings"])
            thr = entry["threshold"]
            entry["met"] = None if thr is None else bool(entry["mean_overall"] >= thr)
    for s_name, chans in out.items():
        for label, entry in chans.items():
            if label not in (peak_channels or {}).get(s_name, ()):
                continue
            ref = [abs(float(v)) for v in entry["peaks_reference"] if v is not None]
            model = [abs(float(v)) for v in entry["peaks_model"] if v is not None]
            if ref and model:  # |peaks| of the model inside the range of the series' |peaks|
                entry["peak_range"] = [min(ref), max(ref)]
                entry["peaks_inside"] = sum(min(ref) <= v <= max(ref) for v in model)
    return out


def tissue_version(name: str) -> str:
    """The tissue set's name, fit date and the first 12 hex digits of its file's SHA-256."""
    from pinneck.io.tomlfile import read_toml
    from pinneck.physics.tissue import load_tissue

    tissue = load_tissue(name)
    path = Path(tissue.source)
    if not path.is_file():
        return name
    digest = hashlib.sha256(path.read_bytes()).hexdigest()[:12]
    date = read_toml(path, source="tissue", key="file").get("provenance", {}).get("date", "")
    return f"{tissue.name} (fit {date}, sha256 {digest})"


def _fmt(v: Any) -> str:
    if v is None:
        return ""
    if isinstance(v, bool):
        return "yes" if v else "no"
    if isinstance(v, float):
        return f"{v:.3f}"
    return html.escape(str(v))


def write_page(out: Path, reports: Sequence[CaseRating], series: dict[str, str],
               *, wall_time_s: float, peak_channels: Mapping[str, Sequence[str]] | None = None
               ) -> Path:
    """Write ``out/index.html``: the catalogue's table, the series means and the figures."""
    tissues = sorted({str(r.tissue) for r in reports if r.tissue})
    head = ["case", "channel", "reference", "overall", "corridor", "phase", "magnitude",
            "slope", "inside band", "peak model", "peak reference", "group threshold", "met"]
    rows = []
    for rep in reports:
        for label, r in rep.channels.items():
            g = rep.groups.get(r["group"], {})
            rows.append([rep.case, label, r.get("reference_kind"), r.get("overall"),
                         r.get("corridor"), r.get("phase"), r.get("magnitude"), r.get("slope"),
                         r.get("inside_band"), r.get("peak_model"), r.get("peak_reference"),
                         g.get("threshold"), g.get("met") if not series.get(rep.case)
                         else None])
    table = "".join("<tr>" + "".join(f"<td>{_fmt(c)}</td>" for c in row) + "</tr>"
                    for row in rows)
    means = series_means(reports, series, peak_channels)
    mrows = "".join(
        f"<tr><td>{html.escape(s)}</td><td>{html.escape(c)}</td><td>{e['n']}</td>"
        f"<td>{e['mean_overall']:.3f}</td><td>{_fmt(e['threshold'])}</td>"
        f"<td>{_fmt(e['met'])}</td><td>{html.escape(_peaks(e))}</td></tr>"
        for s, chans in means.items() for c, e in chans.items())
    groups = "".join(
        f"<tr><td>{html.escape(rep.case)}</td><td>{html.escape(g)}</td>"
        f"<td>{v['mean_overall']:.3f}</td><td>{_fmt(v['threshold'])}</td>"
        f"<td>{_fmt(v['met'])}</td><td>{_fmt(v.get('inside_band_min'))}</td>"
        f"<td>{_fmt(v.get('met_inside'))}</td></tr>" for rep in reports
        if not series.get(rep.case) for g, v in rep.groups.items())
    figs = []
    for rep in reports:
        png = out / rep.case / rep.figure
        if png.is_file():
            data = base64.b64encode(png.read_bytes()).decode("ascii")
            figs.append(f'<figure><img src="data:image/png;base64,{data}" '
                        f'alt="{html.escape(rep.case)}"><figcaption>'
                        f'{html.escape(rep.case)}: {html.escape(rep.description)}'
                        "</figcaption></figure>")
    versions = ", ".join(tissue_version(t) for t in tissues)
    when = datetime.now(UTC).isoformat(timespec="seconds")
    page = f"""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>pinneck validation catalogue</title>
<style>body{{font-family:sans-serif;margin:1.5em}}table{{border-collapse:collapse;font-size:12px}}
td,th{{border:1px solid #bbb;padding:2px 6px;text-align:right}}td:first-child,td:nth-child(2)
{{text-align:left}}.figs{{display:flex;flex-wrap:wrap;gap:12px}}figure{{margin:0;max-width:49%}}
img{{max-width:100%}}figcaption{{font-size:12px}}</style></head><body>
<h1>pinneck validation catalogue</h1>
<p>pinneck {html.escape(__version__)}; tissue {html.escape(versions)}; {len(reports)} cases run
in {wall_time_s:.0f} s on {html.escape(when)}. Ratings: ISO/TS 18571 overall
(0.4 corridor + 0.2 phase + 0.2 magnitude + 0.2 slope); corridors are rated against their
mid-line; segments: fraction of loaded moments inside the bounds. See docs/validation.md.</p>
<h2>Series means (acceptance on the mean over the series' subjects)</h2>
<table><tr><th>series</th><th>channel</th><th>cases</th><th>mean overall</th><th>threshold</th>
<th>met</th><th>model peaks in the series' range</th></tr>{mrows}</table>
<h2>Case groups (acceptance on a group's mean)</h2>
<table><tr><th>case</th><th>group</th><th>mean overall</th><th>threshold</th><th>met</th>
<th>least time inside the corridor</th><th>every channel inside most of the time</th></tr>
{groups}</table>
<h2>Every case and channel</h2>
<table><tr>{''.join(f'<th>{h}</th>' for h in head)}</tr>{table}</table>
<h2>Figures</h2><div class="figs">{''.join(figs)}</div>
</body></html>
"""
    return atomic_write_text(out / "index.html", page)


def _peaks(e: dict[str, Any]) -> str:
    if "peak_range" not in e:
        return ""
    lo, hi = e["peak_range"]
    model = [abs(float(v)) for v in e["peaks_model"]]
    return (f"{e['peaks_inside']} of {e['n']} (model {min(model):.1f}-{max(model):.1f}, "
            f"tests {lo:.1f}-{hi:.1f})")


def markdown(reports: Sequence[CaseRating], series: dict[str, str],
             peak_channels: Mapping[str, Sequence[str]] | None = None) -> str:
    """The catalogue's ratings as Markdown tables (series means, groups, every channel)."""
    means = series_means(reports, series, peak_channels)
    out = ["| series | channel | cases | mean overall | threshold | met | model peaks in the "
           "series' range |", "|---|---|---|---|---|---|---|"]
    out += [f"| {s} | {c} | {e['n']} | {e['mean_overall']:.3f} | {_fmt(e['threshold'])} | "
            f"{_fmt(e['met'])} | {_peaks(e)} |" for s, chans in means.items()
            for c, e in chans.items()]
    out += ["", "| case | group | mean overall | threshold | met | least time inside the "
            "corridor | every channel inside > half the time |", "|---|---|---|---|---|---|---|"]
    out += [f"| {r.case} | {g} | {v['mean_overall']:.3f} | {_fmt(v['threshold'])} | "
            f"{_fmt(v['met'])} | {_fmt(v.get('inside_band_min'))} | "
            f"{_fmt(v.get('met_inside'))} |" for r in reports if not series.get(r.case)
            for g, v in r.groups.items()]
    out += ["", "| case | channel | reference | overall | corridor | phase | magnitude | slope "
            "| inside band | peak model | peak reference |", "|---|---|---|---|---|---|---|---|---|"
            "---|---|"]
    for r in reports:
        for label, row in r.channels.items():
            cells = [row.get(k) for k in ("overall", "corridor", "phase", "magnitude", "slope",
                                          "inside_band", "peak_model", "peak_reference")]
            out.append(f"| {r.case} | {label} | {row.get('reference_kind', '')} | "
                       + " | ".join(_fmt(c) if not isinstance(c, float) or k < 6 else
                                    f"{c:.1f}" for k, c in enumerate(cells)) + " |")
    return "\n".join(out) + "\n"
