"""``pinneck sweep SPEC.toml --out DIR``: run (or resume) a parameter sweep."""

from __future__ import annotations

import argparse
from pathlib import Path

from pinneck.apps.commands import options

#: One-line help of the sub-command (``pinneck --help`` lists it without importing
#: the sub-command's dependencies).
HELP = "run a grid or Monte Carlo sweep of a scenario (resumable)"


def add_parser(subparsers: argparse._SubParsersAction) -> None:
    """Register the ``sweep`` sub-command."""
    p = subparsers.add_parser(
        "sweep", help=HELP,
        description="Run every run of a sweep spec (TOML: a base scenario, overrides, and "
        "parameters as dotted scenario keys or tissue_scale.<joint>.<component>.<parameter> "
        "factors, on a grid, a seeded Monte Carlo sample or an explicit list; see "
        "docs/sweeps.md). Each run writes DIR/runs/<id>/ and, last, a completion marker "
        "run.json (failed.json for a failed run, which does not stop the others). Rerunning "
        "the same command skips finished runs, so an interrupted sweep resumes. The summary "
        "(DIR/summary.csv and DIR/summary.parquet) has one row per run: parameters, peaks "
        "(head rotation, angular velocity and acceleration, resultant acceleration in g, "
        "upper-neck loads) and injury criteria when available. Exit status: 0 if every run "
        "succeeded, 1 if some failed, 2 on a bad spec.")
    p.add_argument("spec", type=Path, help="sweep spec TOML file (see examples/)")
    options.add_out(p, "output folder (created; reused to resume)", metavar="DIR")
    p.add_argument("--workers", "-j", type=int, default=1, metavar="N",
                   help="local worker processes (default 1: run in this process)")
    p.add_argument("--scheduler", metavar="ADDRESS", default=None,
                   help="Dask distributed scheduler address (e.g. tcp://10.0.0.5:8786) to "
                   "run on instead of local processes; workers need pinneck and the output "
                   "folder on a shared file system")
    p.add_argument("--retry-failed", action="store_true",
                   help="run again the runs that failed before (default: keep their record)")
    p.add_argument("--runs", metavar="I:J", default=None,
                   help="only the runs with index I <= i < J (a Python-style slice)")
    p.add_argument("--dry-run", action="store_true",
                   help="print the runs' parameters and exit")
    options.add_quiet(p)
    p.set_defaults(func=_run)


def _select(text: str | None, count: int) -> list[int] | None:
    from pinneck.exceptions import InputError

    if text is None:
        return None
    try:
        parts = [int(x) if x else None for x in text.split(":")]
        if len(parts) == 1:
            parts = [parts[0], parts[0] + 1 if parts[0] is not None else None]
        sl = slice(*parts[:3])
    except (ValueError, TypeError):
        raise InputError("sweep", "--runs", text, "I:J (e.g. 0:100)") from None
    return list(range(count))[sl]


def _run(args: argparse.Namespace) -> int:
    from pinneck.apps.sweep import load_sweep, run_sweep

    sweep = load_sweep(args.spec)
    select = _select(args.runs, len(sweep.runs))
    if args.dry_run:
        ids = sweep.run_ids()
        for i in select if select is not None else range(len(ids)):
            print(ids[i], sweep.runs[i])
        return 0
    report = run_sweep(sweep, args.out, workers=args.workers, scheduler=args.scheduler,
                       retry_failed=args.retry_failed, select=select,
                       progress=not args.quiet)
    if not args.quiet:
        print(f"{sweep.name}: {report.total} runs ({report.ran} run now, {report.skipped} "
              f"already finished) in {report.wall_s:.1f} s; {len(report.failed)} failed"
              + (f" ({', '.join(report.failed[:10])}{' ...' if len(report.failed) > 10 else ''})"
                 if report.failed else ""))
        print(f"  summary: {report.summary_csv}"
              + (f", {report.summary_parquet}" if report.summary_parquet else ""))
    return 1 if report.failed or report.missing else 0
