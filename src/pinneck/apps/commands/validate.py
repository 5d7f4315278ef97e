"""``pinneck validate CASE.toml [...] --out DIR`` and ``pinneck validate --all --out DIR``."""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path
from typing import TYPE_CHECKING, Any

from pinneck.apps.commands import options

if TYPE_CHECKING:
    from pinneck.analysis.validation.rating import CaseRating

#: One-line help of the sub-command (``pinneck --help`` lists it without importing
#: the sub-command's dependencies).
HELP = "run validation cases and rate them (ISO/TS 18571)"


def add_parser(subparsers: argparse._SubParsersAction) -> None:
    """Register the ``validate`` sub-command."""
    p = subparsers.add_parser(
        "validate", help=HELP,
        description="Run validation cases (a scenario TOML with a [validation] table: the "
        "reference file, the channel mapping, the window and the reference kind; see "
        "docs/validation.md) in parallel. Per case, DIR/<case>/ gets run/ (the run's "
        "channels.csv and meta.json), rating.json (every channel's ISO/TS 18571 overall and "
        "sub-scores, group means and thresholds) and <case>.png (model vs reference). With "
        "--all, the shipped catalogue (pinneck/data/cases) is run and DIR/index.html (one "
        "offline page: every case and channel with its rating, the figures, the model and "
        "tissue version) and DIR/summary.json are written.")
    p.add_argument("cases", nargs="*", type=Path, help="case files")
    p.add_argument("--all", action="store_true",
                   help="run every case of the shipped catalogue (and write index.html)")
    options.add_out(p, "output folder")
    p.add_argument("--jobs", "-j", type=int, default=2,
                   help="cases run at once (processes; default 2)")
    p.add_argument("--summary", type=Path, default=None,
                   help="also write the summary (every channel's rating) to this JSON file "
                   "(the shipped one: pinneck/data/cases/ratings.json)")
    p.add_argument("--markdown", type=Path, default=None,
                   help="also write the ratings as Markdown tables to this file "
                   "(docs/validation_catalogue.md)")
    options.add_quiet(p)
    p.set_defaults(func=_run)


def _one(args: tuple[str, str]) -> dict[str, Any]:
    """Run one case; its rating as a dict (a record's read-only mappings do not pickle)."""
    from pinneck.analysis.validation.run_case import run_case

    case, out = args
    return run_case(case, out).to_dict()


def _print(rep: CaseRating) -> None:
    print(f"{rep.case} ({rep.wall_time_s or 0.0:.1f} s)")
    for label, row in rep.channels.items():
        extra = (f" inside {row['inside_band']:.2f}" if "inside_band" in row else "")
        subs = (f" (Z {row['corridor']:.2f} P {row['phase']:.2f} M {row['magnitude']:.2f} "
                f"S {row['slope']:.2f})" if "corridor" in row else "")
        print(f"  {label:20s} {row['overall']:.3f}{subs}{extra}")


def _run(args: argparse.Namespace) -> int:
    from concurrent.futures import ProcessPoolExecutor, as_completed

    from pinneck.analysis.validation.case import bundled_cases, load_case
    from pinneck.exceptions import InputError
    from pinneck.io.fileio import atomic_write_text

    if args.jobs < 1:
        raise InputError("--jobs", None, args.jobs, "a positive number of processes")
    files = list(args.cases) + (bundled_cases() if args.all else [])
    if not files:
        raise InputError("cases", None, "none", "case files, or --all")
    cases = [load_case(f) for f in files]  # fail early, naming the file and the key
    names = [c.name for c in cases]
    dup = sorted({n for n in names if names.count(n) > 1})
    if dup:
        raise InputError("cases", "name", ", ".join(dup), "distinct case names")
    args.out.mkdir(parents=True, exist_ok=True)
    start = time.perf_counter()
    jobs = [(str(c.path), str(args.out / c.name)) for c in cases]
    from tqdm import tqdm

    bar = tqdm(total=len(jobs), desc="validate", unit="case", disable=args.quiet, leave=False)
    from pinneck.analysis.validation.rating import CaseRating

    if args.jobs == 1 or len(jobs) == 1:
        reports = []
        for j in jobs:
            reports.append(CaseRating.from_dict(_one(j)))
            bar.update(1)
    else:
        with ProcessPoolExecutor(max_workers=min(args.jobs, len(jobs))) as pool:
            futures = [pool.submit(_one, j) for j in jobs]
            for _ in as_completed(futures):
                bar.update(1)
            reports = [CaseRating.from_dict(f.result()) for f in futures]
    bar.close()
    wall = time.perf_counter() - start
    if not args.quiet:
        for rep in reports:
            _print(rep)
    series = {c.name: str(c.table["series"]) for c in cases if c.table.get("series")}
    peaks = {str(c.table["series"]): list(c.table.get("peak_channels", [])) for c in cases
             if c.table.get("series")}
    if args.all or len(cases) > 1 or args.summary or args.markdown:
        import json

        from pinneck.analysis.validation.catalogue import markdown, series_means, write_page

        means = series_means(reports, series, peaks)
        from pinneck.io.fileio import jsonable

        summary = {"cases": {r.case: {"groups": r.groups, "channels": {
            k: v["overall"] for k, v in r.channels.items()}} for r in reports},
            "series": means}
        text = json.dumps(jsonable(summary), indent=2) + "\n"
        atomic_write_text(args.out / "summary.json", text)
        if args.summary:
            atomic_write_text(args.summary, text)
        if args.markdown:
            atomic_write_text(args.markdown, markdown(reports, series, peaks))
        page = write_page(args.out, reports, series, wall_time_s=wall, peak_channels=peaks)
        if not args.quiet:
            for s, chans in means.items():
                print(f"series {s}: " + ", ".join(
                    f"{c} {e['mean_overall']:.3f}" for c, e in chans.items()))
            print(f"wrote {page} ({len(reports)} cases, {wall:.0f} s)", file=sys.stdout)
    return 0
