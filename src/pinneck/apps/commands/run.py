"""``pinneck run SCENARIO.toml --out DIR``: simulate a scenario and write its results."""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path
from typing import Any

from pinneck.apps.commands import options

#: One-line help of the sub-command (``pinneck --help`` lists it without importing
#: the sub-command's dependencies).
HELP = "simulate a scenario file and write channels, metadata, plots and replay"


def add_parser(subparsers: argparse._SubParsersAction) -> None:
    """Register the ``run`` sub-command."""
    p = subparsers.add_parser(
        "run", help=HELP,
        description="Simulate a scenario (TOML: model, tissue, torso excitation, integration) "
        "and write DIR/channels.csv (SI units, one column per channel), DIR/meta.json, a copy "
        "of the model's URDF, plots (DIR/plots/) and a self-contained browser replay "
        "(DIR/replay.html) when the viz extra is installed.")
    p.add_argument("scenario", type=Path, help="scenario TOML file (see examples/)")
    options.add_out(p, "results folder to write")
    p.add_argument("--no-plots", action="store_true", help="do not write DIR/plots/")
    p.add_argument("--no-replay", action="store_true", help="do not write DIR/replay.html")
    options.add_quiet(p)
    p.set_defaults(func=_run)


def _run(args: argparse.Namespace) -> int:
    import numpy as np

    from pinneck.io.results import save_result
    from pinneck.io.staging import check_target, staged_folder
    from pinneck.occupant.seed_tables import STANDARD_GRAVITY

    check_target("--out", args.out)  # before the run: a bad folder costs no simulation
    drawers = _start_drawers(args)  # they import the plotting stack while this one runs
    try:
        from pinneck.physics.scenario import load_scenario  # Pinocchio: after the fork

        scenario = load_scenario(args.scenario)
        start = time.perf_counter()
        result = scenario.run(progress=not args.quiet)
        wall = time.perf_counter() - start
        with staged_folder(args.out) as stage:  # renamed to args.out once complete
            staged = save_result(result, stage)
            if not (args.no_plots and args.no_replay):
                from pinneck.apps.postprocess import write_outputs  # plots and replay

                staged += write_outputs(result, plots=not args.no_plots,
                                        replay=not args.no_replay, drawers=drawers)
    finally:
        if drawers is not None:
            drawers.close()
    result.directory = Path(args.out)  # where the staged folder now is
    written = [Path(args.out) / Path(p).relative_to(stage) for p in staged]
    if not args.quiet:
        rot = result["head.rot.y"]
        acc = np.linalg.norm(result.vector("head", "acc"), axis=1)
        print(f"{scenario.name}: {result.time_s[-1] * 1e3:.0f} ms simulated in {wall:.2f} s "
              f"({result.meta.integration['nfev'] if result.meta else 0} right-hand sides)")
        print(f"  peak head flexion {max(rot.max(), 0.0):.3f} rad, extension "
              f"{max(-rot.min(), 0.0):.3f} rad; peak resultant head acceleration "
              f"{acc.max() / STANDARD_GRAVITY:.1f} g")
        for path in written:
            print(f"  wrote {path}", file=sys.stdout)
    return 0


def _start_drawers(args: argparse.Namespace) -> Any:
    """The drawing processes of :mod:`pinneck.apps.drawers`, or None (none wanted or possible)."""
    if args.no_plots and args.no_replay:
        return None
    from pinneck.apps.drawers import Drawers, can_fork

    return Drawers(plots=not args.no_plots, replay=not args.no_replay) if can_fork() else None
