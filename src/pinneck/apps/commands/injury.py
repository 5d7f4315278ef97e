"""``pinneck injury DIR``: injury criteria of a results folder, as a table and as JSON."""

from __future__ import annotations

import argparse
import math
import sys
import warnings
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from pinneck.io.records import InjuryReport

DESCRIPTION = """\
Compute the injury criteria of a simulation results folder (DIR/channels.csv) and write them,
with every threshold, filter, channel and citation, to DIR/injury.json.

Criteria: HIC15 and HIC36 (head mass-centre acceleration), Nij (FMVSS 208) and Nkm (neck
loads at the occipital condyle), NIC (T1 and head X kinematics), BrIC (head angular velocity),
and the margin (peak / tolerance) of each joint load named in the tolerance table. A criterion
whose channels are missing is reported as "not computed". None of the criteria is validated
for the pinneck model: all are reported as "computed only".

Domains: each criterion is defined for some crash-pulse directions (NIC and Nkm: low-speed
rear impacts; Nij: frontal; HIC, BrIC and the load margins: any). The pulse's direction is
read from the T1 acceleration (--pulse to state it); a criterion outside its domain keeps its
value but is reported as "outside its domain", not compared with its threshold.

Filters (SAE J211/1): head acceleration CFC 1000, neck forces and moments CFC 600, angular
velocity and NIC kinematics CFC 60. Head acceleration and joint loads are read from
DIR/channels_high_rate.csv when the run wrote it (pinneck run does, at 10 kHz). A class is
skipped, with a warning, when the sample rate is below 10 x CFC.
"""


#: One-line help of the sub-command (``pinneck --help`` lists it without importing
#: the sub-command's dependencies).
HELP = "compute injury criteria (HIC, Nij, Nkm, NIC, BrIC, load margins) of a results folder"


def add_parser(subparsers: Any) -> argparse.ArgumentParser:
    """Register the ``injury`` sub-command on an ``argparse`` sub-parsers object."""
    from pinneck.analysis.injury.domains import DIRECTIONS
    from pinneck.analysis.injury.neck import NIJ_INTERCEPTS
    from pinneck.analysis.injury.report import REPORT_FILE

    p = subparsers.add_parser(
        "injury",
        help=HELP,
        description=DESCRIPTION,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("dir", metavar="DIR", type=Path,
                   help="results folder written by 'pinneck run' (holds channels.csv)")
    p.add_argument("--no-filter", action="store_true",
                   help="use the channels as written, without CFC filtering (model output is "
                   "already smooth)")
    p.add_argument("--tolerances", metavar="FILE", type=Path, default=None,
                   help="joint-load tolerance table (TOML, see docs/injury.md); default: the "
                   "bundled pinneck/data/tolerances/default.toml")
    p.add_argument("--size", choices=tuple(NIJ_INTERCEPTS), default="50th_male",
                   help="occupant size for the Nij intercepts and the HIC15 limit "
                   "(default: %(default)s)")
    p.add_argument("--pulse", choices=("auto", *DIRECTIONS, "none"), default="auto",
                   help="the crash pulse's direction, against which each criterion's domain "
                   "is checked (NIC and Nkm: rear impacts; Nij: frontal): auto reads it from "
                   "the T1 acceleration; none checks nothing (default: %(default)s)")
    p.add_argument("--json", metavar="PATH", type=Path, default=None,
                   help=f"where to write the JSON report (default: DIR/{REPORT_FILE})")
    p.set_defaults(func=_run)
    return p


def _run(args: argparse.Namespace) -> int:
    """Run the sub-command; return the exit code (errors are raised as PinneckError)."""
    from pinneck.analysis.injury import evaluate
    from pinneck.analysis.injury.report import REPORT_FILE
    from pinneck.io.results import load_result, write_injury

    result = load_result(args.dir)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # the report carries its warnings; printed below
        report = evaluate(result, apply_filter=not args.no_filter, tolerances=args.tolerances,
                          size=args.size, pulse=args.pulse)
    target = write_injury(report, args.json or args.dir / REPORT_FILE)
    print(format_report(report))
    print(f"\nwrote {target}")
    for message in report.warnings:
        print(f"pinneck injury: warning: {message}", file=sys.stderr)
    return 0


def format_report(report: InjuryReport) -> str:
    """Format a report as a plain-text table (its ``warnings`` are not included)."""
    from pinneck.analysis.injury.domains import pulse_text, status_text

    lines = [f"injury criteria of {report.run} (sample rate {report.sample_rate_hz:g} Hz, "
             f"{1e3 * report.duration_s:.1f} ms, size {report.size})", pulse_text(report.pulse),
             ""]
    rows: list[tuple[str, ...]]  # both tables below: their rows differ in length
    rows = [("criterion", "value", "at [ms]", "threshold", "filter", "status")]
    for name, c in report.criteria.items():
        threshold = _num(c.threshold) + (
            f" {c.unit}" if c.threshold is not None and c.unit != "-" else "")
        if not c.computed:
            rows.append((name, "-", "-", threshold, "-", c.status))
            continue
        at = (f"{1e3 * c.window_s[0]:.1f}-{1e3 * c.window_s[1]:.1f}" if c.window_s
              else f"{1e3 * (c.time_s or 0.0):.1f}")
        value = _num(c.value) + (f" {c.mode}" if c.mode else "")
        rows.append((name, value, at, threshold, f"{c.filter} at {c.sample_rate_hz:g} Hz",
                     status_text(c)))
    lines += _table(rows)
    lines += ["", f"joint-load margins (peak / tolerance; {report.tolerances_file})"]
    rows = [("joint", "load", "direction", "peak", "at [ms]", "tolerance", "margin")]
    for m in report.joint_load_margins:
        if m["status"] != "computed":
            rows.append((m["joint"], m["component"], m["direction"], "-", "-",
                         f"{m['tolerance']:g} {m['unit']}", m["status"]))
            continue
        rows.append((m["joint"], m["component"], m["direction"], f"{m['peak']:.1f} {m['unit']}",
                     f"{1e3 * m['time_s']:.1f}", f"{m['tolerance']:g} {m['unit']}",
                     f"{m['margin']:.3f}"))
    lines += _table(rows)
    return "\n".join(lines)


def _num(value: float | None) -> str:
    return "n/a" if value is None else (f"{value:.4g}" if math.isfinite(value) else str(value))


def _table(rows: Sequence[Sequence[str]]) -> list[str]:
    widths = [max(len(str(r[i])) for r in rows) for i in range(len(rows[0]))]
    return ["  ".join(str(c).ljust(w) for c, w in zip(r, widths, strict=True)).rstrip()
            for r in rows]
