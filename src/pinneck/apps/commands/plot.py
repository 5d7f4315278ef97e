"""``pinneck plot``: PNG and SVG figures of a run: the pose sequence, then every channel group."""

from __future__ import annotations

import argparse
from pathlib import Path

from pinneck.apps.commands import options

NAME = "plot"


#: One-line help of the sub-command (``pinneck --help`` lists it without importing
#: the sub-command's dependencies).
HELP = "pose sequence and every channel group of a run (PNG and SVG in DIR/plots/)"


def add_parser(subparsers: argparse._SubParsersAction) -> argparse.ArgumentParser:
    """Register ``pinneck plot``."""
    p = subparsers.add_parser(
        NAME,
        help=HELP,
        description=(
            "Write the pose-sequence figure (the head and neck in the replay's side or front "
            "view every 20 or 25 ms, the NBDL subject's head rotation dashed over the model) "
            "and one figure per channel group of a results folder: torso pulse, head linear "
            "acceleration, head angular acceleration/velocity/rotation, head mass-centre "
            "displacement, head rotation relative to the torso, joint coordinates and joint "
            "loads per level. NBDL subject curves are overlaid when DIR/nbdl_subject.csv "
            "exists (or meta.json names a bundled NBDL subject)."
        ),
    )
    options.add_results_dir(p, "results folder (channels.csv, optional meta.json, "
                               "nbdl_subject.csv)")
    p.add_argument("--out-dir", metavar="OUT", type=Path,
                   help="folder for the figures (default: DIR/plots)")
    p.add_argument("--format", dest="formats", nargs="+", default=["png", "svg"],
                   choices=("png", "svg", "pdf"), metavar="FMT",
                   help="file formats: png, svg, pdf (default: png svg)")
    p.add_argument("--dpi", type=int, default=110,
                   help="resolution of PNG figures [dots per inch] (default: 110)")
    p.set_defaults(func=_run)
    return p


def _run(args: argparse.Namespace) -> int:
    from pinneck.apps.viz.plots import make_plots

    files = make_plots(args.directory, args.out_dir, tuple(args.formats), args.dpi)
    for path in files:
        print(path)
    if not files:
        print(f"pinneck plot: no standard channels in {args.directory}; nothing written")
    return 0
