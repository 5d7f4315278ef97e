"""``pinneck report``: one HTML file with a run's summary, injury table, replay and figures."""

from __future__ import annotations

import argparse
from pathlib import Path

from pinneck.apps.commands import options

NAME = "report"


#: One-line help of the sub-command (``pinneck --help`` lists it without importing
#: the sub-command's dependencies).
HELP = "write DIR/report.html: summary, injury table, replay and figures (offline)"


def add_parser(subparsers: argparse._SubParsersAction) -> argparse.ArgumentParser:
    """Register ``pinneck report``."""
    p = subparsers.add_parser(
        NAME,
        help=HELP,
        description=(
            "Write a self-contained HTML report of a results folder: the scenario from "
            "meta.json (model, pulse, integrator settings, wall time), the injury table when "
            "DIR/injury.json exists, the 3D replay (needs meshcat; skipped with a note "
            "otherwise) and the figures of 'pinneck plot' (redrawn when DIR/plots is missing "
            "or older than the channels). The page opens offline."
        ),
    )
    options.add_results_dir(p, "results folder")
    p.add_argument("-o", "--output", metavar="FILE", type=Path,
                   help="report file (default: DIR/report.html)")
    p.add_argument("--replay", choices=("embed", "link", "none"), default="embed",
                   help="embed: replay inside the report (one file); link: write replay.html "
                        "beside the report and frame it; none: no replay (default: embed)")
    options.add_speed(p, default=0.1,
                      help="replay speed relative to real time (default: 0.1, slow motion)")
    options.add_fps(p, help="replay frames per simulated second [1/s] (default: the sample "
                            "rate, at most 1000)")
    options.add_repeat(p, default=1000,
                       help="how many times the replay plays (default: 1000, i.e. loops)")
    options.add_follow(p, "replay view: remove the translation of T1 (default), the torso mass "
                          "centre, or nothing (world frame)")
    p.add_argument("--replot", action="store_true",
                   help="redraw the figures even when DIR/plots is up to date")
    p.set_defaults(func=_run)
    return p


def _run(args: argparse.Namespace) -> int:
    from pinneck.apps.viz.report import write_report

    out = write_report(args.directory, args.output, replay=args.replay, replot=args.replot,
                       speed=args.speed, fps=args.fps, repetitions=args.repeat,
                       follow=args.follow)
    print(f"pinneck report: wrote {out} ({out.stat().st_size / 1e6:.2f} MB)")
    return 0
