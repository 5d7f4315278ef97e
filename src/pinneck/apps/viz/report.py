"""One-file HTML report of a run: summary, injury table, pose sequence, replay beside the figures.

The page opens offline: figures are PNG data URIs, the replay is meshcat's static page embedded
as an ``<iframe srcdoc>`` (or linked as ``replay.html`` beside the report). meshcat is optional:
without it the report says how to install it instead of showing the replay.
"""

from __future__ import annotations

import base64
import datetime as dt
import html
import json
import os
import warnings
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from pinneck._version import __version__
from pinneck.analysis.injury import evaluate
from pinneck.analysis.injury.domains import pulse_text, status_text
from pinneck.apps.viz.plots import FIGURES, make_plots
from pinneck.apps.viz.results import Run, load_run
from pinneck.exceptions import InputError, ModelError, NotFoundError
from pinneck.io.fileio import atomic_write_text
from pinneck.io.records import InjuryReport
from pinneck.io.results import CHANNELS_FILE, INJURY_FILE, META_FILE, Result, read_injury

REPLAY_MODES = ("embed", "link", "none")

_CSS = """body { font: 14px/1.45 system-ui, sans-serif; margin: 0 auto; max-width: 1180px;
  padding: 0 16px 40px; color: #222; }
h1 { font-size: 22px; } h2 { font-size: 18px; margin-top: 28px; border-bottom: 1px solid #ccc; }
table { border-collapse: collapse; margin: 8px 0; } td, th { border: 1px solid #ddd;
  padding: 3px 8px; text-align: left; vertical-align: top; } th { background: #f3f3f3; }
td.num { text-align: right; font-variant-numeric: tabular-nums; }
tr.exceeds td { background: #fde2e2; } tr.outside td { color: #777; } .note { color: #666; }
figure { margin: 14px 0; } figure img { max-width: 100%; border: 1px solid #eee; }
iframe.replay { width: 100%; height: 560px; border: 1px solid #ccc; }
.sync { display: flex; gap: 12px; align-items: flex-start; }
.sync > .left { flex: 1 1 55%; position: sticky; top: 0; }
.sync > .right { flex: 1 1 45%; max-height: 90vh; overflow-y: auto; overflow-x: hidden; }
.sync figure { margin: 6px 0; }
.plot { position: relative; } .plot img { width: 100%; display: block; }
.cursor { position: absolute; width: 0; border-left: 1.5px solid #d62728; pointer-events: none; }"""

_CURSOR_JS = """<script>
window.addEventListener("message", function (e) {
  if (!e.data || typeof e.data.pinneck_time_ms !== "number") return;
  var ms = e.data.pinneck_time_ms;
  document.querySelectorAll(".cursor").forEach(function (c) {
    var t0 = parseFloat(c.dataset.t0), t1 = parseFloat(c.dataset.t1);
    var x0 = parseFloat(c.dataset.x0), x1 = parseFloat(c.dataset.x1);
    var f = Math.max(0, Math.min(1, (ms - t0) / (t1 - t0)));
    c.style.left = (100 * (x0 + f * (x1 - x0))) + "%";
  });
});
</script>"""


def _flatten(value: object, prefix: str = "") -> list[tuple[str, str]]:
    if isinstance(value, dict):
        rows: list[tuple[str, str]] = []
        for key, item in value.items():
            rows += _flatten(item, f"{prefix}.{key}" if prefix else str(key))
        return rows
    if isinstance(value, list | tuple) and not all(isinstance(v, str | int | float) for v in value):
        text = json.dumps(value)
    elif isinstance(value, list | tuple):
        text = ", ".join(str(v) for v in value)
    else:
        text = str(value)
    return [(prefix or "value", text if len(text) < 400 else text[:400] + " ...")]


def _table(rows: Sequence[Sequence[str]], head: tuple[str, ...] = ()) -> str:
    out = ["<table>"]
    if head:
        out.append("<tr>" + "".join(f"<th>{html.escape(h)}</th>" for h in head) + "</tr>")
    for row in rows:
        out.append("<tr>" + "".join(f"<td>{html.escape(c)}</td>" for c in row) + "</tr>")
    return "\n".join(out + ["</table>"])


def summary_html(run: Run) -> str:
    """Scenario summary tables from the run's metadata and the channels' time base."""
    t = run.time
    dt_s = float(np.median(np.diff(t)))
    rows = [("results folder", str(run.directory)),
            ("samples", f"{len(t)} from {t[0]:g} to {t[-1]:g} s, every {dt_s * 1e3:g} ms"),
            ("bodies with channels", ", ".join(run.bodies) or "(none)"),
            ("joints with channels", ", ".join(run.joints) or "(none)")]
    fine = run.result.high_rate
    if fine is not None:
        rows.append(("high-rate channels", f"{len(fine.channels)} (head acceleration, joint "
                     f"loads) at {fine.rate_hz:g} Hz"))
    meta = run.meta
    if meta is None:
        return _table(rows) + '\n<p class="note">No meta.json in the results folder.</p>'
    wall = meta.integration.get("wall_time_s")
    if isinstance(wall, int | float):
        rows.append(("wall time", f"{wall:.3g} s"))
    rows.append(("pinneck version (run)", meta.pinneck_version))
    parts = [_table(rows)]
    data = meta.to_dict()
    for key in ("model", "excitation", "integration"):
        if data.get(key):
            parts.append(f"<h3>{key.capitalize()}</h3>" + _table(_flatten(data[key])))
    other = {k: v for k, v in data.items()
             if k not in ("model", "excitation", "integration", "pinneck_version", "schema")}
    if other:
        parts.append("<h3>Other metadata</h3>" + _table(_flatten(other)))
    return "\n".join(parts)


def _num(value: object) -> str:
    if isinstance(value, bool) or value is None:
        return "" if value is None else str(value)
    if isinstance(value, int | float):
        return f"{value:.4g}"
    return str(value)


def injury_html(report: InjuryReport, source: str) -> str:
    """The injury table: one row a criterion, then the joint-load margins."""
    head = ("criterion", "value", "unit", "at [ms]", "threshold", "value / threshold",
            "filter", "status")
    out = [f'<p class="note">{html.escape(source)}; size {html.escape(report.size)}; none of '
           "the criteria is validated for the pinneck model.</p>",
           f'<p class="note">{html.escape(pulse_text(report.pulse))}.</p>', "<table>",
           "<tr>" + "".join(f"<th>{h}</th>" for h in head) + "</tr>"]
    for name, c in report.criteria.items():
        ratio = f"{c.value / c.threshold:.3g}" if c.value is not None and c.threshold else ""
        at = (f"{1e3 * c.window_s[0]:.1f} to {1e3 * c.window_s[1]:.1f}" if c.window_s else
              "" if c.time_s is None else f"{1e3 * c.time_s:.1f}")
        value = _num(c.value) + (f" {c.mode}" if c.mode else "")
        cells = [name, value, c.unit, at, _num(c.threshold), ratio,
                 "" if c.filter is None else f"{c.filter} at {c.sample_rate_hz:g} Hz",
                 c.status if not c.computed else status_text(c)]
        css = (' class="exceeds"' if c.exceeds else ' class="outside"' if c.in_domain is False
               else "")
        out.append(f"<tr{css}>" + "".join(
            f'<td class="num">{html.escape(v)}</td>' if i in (1, 3, 4, 5) else
            f"<td>{html.escape(v)}</td>" for i, v in enumerate(cells)) + "</tr>")
    out.append("</table>")
    rows = [(str(m["joint"]), str(m["component"]), str(m["direction"]),
             "-" if m.get("peak") is None else f"{m['peak']:.1f} {m['unit']}",
             f"{m['tolerance']:g} {m['unit']}",
             "-" if m.get("margin") is None else f"{m['margin']:.3f}")
            for m in report.joint_load_margins]
    if rows:
        out += ["<h3>Joint-load margins (peak / tolerance)</h3>",
                _table(rows, ("joint", "load", "direction", "peak", "tolerance", "margin"))]
    return "\n".join(out)


def _injury(run: Run) -> str:
    path = run.directory / INJURY_FILE
    if run.result.directory is not None and path.is_file():
        try:
            return injury_html(read_injury(path), f"from {path.name}")
        except InputError as exc:
            return f'<p class="note">{html.escape(path.name)} not read: {html.escape(str(exc))}</p>'
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # the report lists the filters it used
        report = evaluate(run.result)
    return injury_html(report, "computed for this report (no injury.json: defaults of "
                       "`pinneck injury`)")


def _figures(run: Run, replot: bool) -> list[Path]:
    plots = run.directory / "plots"
    pngs = [plots / f"{stem}.png" for stem in FIGURES]
    inputs = [run.directory / n for n in (CHANNELS_FILE, META_FILE, "nbdl_subject.csv")]
    newest = max((p.stat().st_mtime for p in inputs if p.is_file()), default=0.0)
    existing = [p for p in pngs if p.is_file()]
    from pinneck.apps.viz.plots import CURSOR_FILE

    if (replot or run.result.directory is None or not existing
            or min(p.stat().st_mtime for p in existing) < newest
            or not (plots / CURSOR_FILE).is_file()):
        return make_plots(run, formats=("png",))  # SVGs: pinneck plot
    return existing


def _replay(run: Run, mode: str, out: Path, options: dict) -> str:
    if mode == "none":
        return '<p class="note">Replay not included (--replay none).</p>'
    from pinneck.apps.viz.replay import MeshcatMissingError, replay_html

    try:
        page = replay_html(run.result, **options)
    except (MeshcatMissingError, NotFoundError, ModelError) as exc:  # still write the report
        return f'<p class="note">Replay not included: {html.escape(str(exc))}</p>'
    if mode == "link":
        target = atomic_write_text(out.parent / "replay.html", page, parents=True)
        return (f'<p><a href="{target.name}">Open the replay</a> (self-contained file)</p>'
                f'<iframe class="replay" src="{target.name}" title="replay"></iframe>')
    doc = page.replace("&", "&amp;").replace('"', "&quot;")
    return f'<iframe class="replay" title="replay" srcdoc="{doc}"></iframe>'


def _time_axes(run: Run) -> dict:
    from pinneck.apps.viz.plots import CURSOR_FILE

    try:
        return json.loads((run.directory / "plots" / CURSOR_FILE).read_text(encoding="utf-8"))
    except (OSError, json.JSONDecodeError):
        return {}


def _figure_html(png: Path, cursors: dict) -> str:
    """A figure as a PNG data URI, with one cursor per time axes (from ``time_axes.json``)."""
    data = base64.b64encode(png.read_bytes()).decode("ascii")
    svg = png.with_suffix(".svg")
    link = f' (<a href="plots/{svg.name}">SVG</a>)' if svg.is_file() else ""
    lines = "".join(
        f'<div class="cursor" data-x0="{x0:.5f}" data-x1="{x1:.5f}" data-t0="{t0:.6g}" '
        f'data-t1="{t1:.6g}" style="left: {100 * x0:.3f}%; top: {100 * (1 - y1):.3f}%; '
        f'height: {100 * (y1 - y0):.3f}%"></div>'
        for x0, x1, y0, y1, t0, t1 in cursors.get(png.stem, []))
    return (f'<figure><div class="plot"><img alt="{html.escape(png.stem)}" '
            f'src="data:image/png;base64,{data}">{lines}</div><figcaption>'
            f"{html.escape(png.stem)}{link}</figcaption></figure>")


def write_report(source: Result | Run | str | os.PathLike[str],
                 out: str | os.PathLike[str] | None = None,
                 replay: str = "embed", replot: bool = False, **replay_options: object) -> Path:
    """Write the HTML report of a run.

    Args:
        source: The run, or its results folder.
        out: Report file (default ``DIR/report.html``).
        replay: ``"embed"`` (iframe srcdoc, one file), ``"link"`` (writes ``replay.html`` beside
            the report) or ``"none"``.
        replot: Redraw the figures even when ``DIR/plots`` is up to date.
        **replay_options: Passed to :func:`pinneck.apps.viz.replay.replay_html` (``speed``, ``fps``,
            ``repetitions``...).

    Returns:
        The report file.
    """
    if replay not in REPLAY_MODES:
        raise InputError("--replay", None, replay, ", ".join(REPLAY_MODES))
    run = load_run(source)
    target = Path(out) if out is not None else run.directory / "report.html"
    title = f"pinneck report: {run.title}"
    parts = [f"<h1>{html.escape(title)}</h1>",
             f'<p class="note">Written {dt.datetime.now().isoformat(timespec="seconds")} by '
             f"pinneck {html.escape(__version__)} from {html.escape(str(run.directory))}.</p>",
             "<h2>Injury criteria</h2>", _injury(run)]
    figures = _figures(run, replot)
    poses = [p for p in figures if p.stem == "pose_sequence"]
    if poses:
        parts += ["<h2>Pose sequence</h2>", _figure_html(poses[0], {})]
    cursors = _time_axes(run)
    plots = "\n".join(_figure_html(p, cursors) for p in figures if p.stem != "pose_sequence")
    parts += ["<h2>Replay and time histories</h2>",
              '<p class="note">The red cursor on the figures follows the replay\'s time.</p>',
              f'<div class="sync"><div class="left">{_replay(run, replay, target, replay_options)}'
              f'</div><div class="right">{plots}</div></div>', _CURSOR_JS]
    # What a reader looks at first (criteria, poses, replay) leads; the run's details close.
    parts += ["<h2>Scenario</h2>", summary_html(run)]
    page = (f'<!DOCTYPE html>\n<html lang="en"><head><meta charset="utf-8"><title>'
            f"{html.escape(title)}</title><style>{_CSS}</style></head><body>\n"
            + "\n".join(parts) + "\n</body></html>\n")
    return atomic_write_text(target, page, parents=True)
