"""``pinneck nbdl SUBJECT.csv --out DIR``: drive the model with a volunteer's T1 motion, rate it."""

from __future__ import annotations

import argparse
import shutil
import sys
from dataclasses import replace
from pathlib import Path
from typing import TYPE_CHECKING, Any

from pinneck.apps.commands import options

if TYPE_CHECKING:  # pragma: no cover
    from pinneck.analysis.validation import NbdlTest
    from pinneck.io.records import RatingReport

#: Name of the copy of the subject file in the output folder (the plot module overlays it).
SUBJECT_COPY = "nbdl_subject.csv"


#: One-line help of the sub-command (``pinneck --help`` lists it without importing
#: the sub-command's dependencies).
HELP = "run an NBDL 15 g frontal volunteer test and rate the head response"


def add_parser(subparsers: argparse._SubParsersAction) -> None:
    """Register the ``nbdl`` sub-command."""
    from pinneck.analysis.nbdl import NBDL_OPTIONS
    from pinneck.physics.simulate import IMPLICIT

    p = subparsers.add_parser(
        "nbdl", help=HELP,
        description="Drive the torso at T1 with a subject's measured T1 motion (t1_ax_g, "
        "t1_az_g low-pass filtered by the SAE J211 filter design at CFC 10 and taken in the "
        "laboratory frame unless --t1-frame t1; t1_roty_deg) and compare the head mass "
        "centre's response with the subject's. Writes "
        "DIR/response.csv (time_ms and head_roty_deg, head_alphay_rad_s2, head_ax_g, "
        "head_az_g, head_x_mm, head_z_mm in the input's units and signs; displacements "
        "relative to the sled), DIR/rating.json (ISO/TS 18571 overall, corridor, phase, "
        "magnitude and slope of each channel), DIR/nbdl_response.png, the full results "
        "(channels.csv, meta.json) and a copy of the input as DIR/nbdl_subject.csv.",
        epilog="SUBJECT is a CSV file with the columns of pinneck/data/nbdl/README.md "
        "(time_ms, t1_ax_g, t1_az_g, t1_x_mm, t1_z_mm, t1_roty_deg, head_ax_g, head_az_g, "
        "head_x_mm, head_z_mm, head_roty_deg, head_alphay_rad_s2), or a bundled subject id "
        "(1635, 1636, 1637, 1638). Each bundled subject (and the ten 8 g ones) is also a "
        "validation case, pinneck/data/cases/nbdl_<15g|8g>_<id>.toml: `pinneck validate` rates "
        "the same run the same way, as one kind of case among the catalogue's.")
    p.add_argument("subject", help="subject CSV file, or a bundled subject id")
    options.add_out(p, "results folder to write")
    p.add_argument("--tissue", default=None,
                   help="tissue set: bundled name or TOML path (default: the default set)")
    options.add_unloading(p, default=None,
                          help="override the tissue file's unloading branch beyond a stop")
    p.add_argument("--no-muscles", action="store_true",
                   help="switch off the tissue set's postural muscles ([muscles]): passive "
                   "tissue only")
    p.add_argument("--t1-frame", choices=("lab", "t1"), default="lab",
                   help="frame of the T1 accelerations: lab (the default assumption) or t1 "
                   "(axes turning with the measured T1 rotation)")
    p.add_argument("--lock", default="plane",
                   help="model lock (plane: sagittal only, the default; none: full 3-D)")
    p.add_argument("--method", choices=sorted(IMPLICIT), default=NBDL_OPTIONS["method"],
                   help=f"integration method (default {NBDL_OPTIONS['method']}; CVODE needs "
                   "scikit-sundae)")
    options.add_quiet(p)
    p.set_defaults(func=_run)


def _load_subject(spec: str) -> NbdlTest:
    from pinneck.analysis.validation import load_nbdl

    path = Path(spec)
    return load_nbdl(path if (path.suffix or path.exists()) else spec)


def _run(args: argparse.Namespace) -> int:
    from pinneck.analysis.nbdl import options_for, run_nbdl
    from pinneck.io.staging import check_target, staged_folder
    from pinneck.occupant.model import load_model
    from pinneck.physics.tissue import DEFAULT_TISSUE, Unloading, load_tissue

    check_target("--out", args.out)  # before the run: a bad folder costs no simulation
    test = _load_subject(args.subject)
    tissue = load_tissue(args.tissue or DEFAULT_TISSUE)
    if args.unloading:
        tissue = replace(tissue, unloading=Unloading(args.unloading))
    if args.no_muscles:
        tissue = replace(tissue, muscles=None)
    model = load_model("head_neck", lock=None if args.lock == "none" else args.lock)
    result = run_nbdl(test, model, tissue, progress=not args.quiet, t1_frame=args.t1_frame,
                      options=options_for(test, method=args.method))
    with staged_folder(args.out) as stage:  # renamed to args.out once complete
        report, ratings, peak = _write(args, test, tissue, result, stage)
    out = Path(args.out)
    if not args.quiet:
        print(f"NBDL {test.subject}: peak head flexion {peak:.1f} deg "
              f"(subject {report.peak_head_roty_deg['subject']:.1f} deg)")
        for c, r in ratings.items():
            print(f"  {c:20s} ISO/TS 18571 overall {r.overall:.3f} (corridor {r.corridor:.2f}, "
                  f"phase {r.phase:.2f}, magnitude {r.magnitude:.2f}, slope {r.slope:.2f})")
        for name in ("response.csv", "rating.json", "channels.csv", SUBJECT_COPY,
                     "nbdl_response.png"):
            print(f"  wrote {out / name}", file=sys.stdout)
    return 0


def _write(args: argparse.Namespace, test: NbdlTest, tissue: Any, result: Any, out: Path
           ) -> tuple[RatingReport, dict[str, Any], float]:
    """Write the results of an NBDL run into ``out``; return the report, ratings, peak."""
    import numpy as np

    from pinneck.analysis.nbdl import RESPONSE_COLUMNS, rate_response, ratings_table
    from pinneck.analysis.nbdl import response as model_response
    from pinneck.apps.viz.charts import plot_nbdl_response
    from pinneck.io.fileio import atomic_write_text
    from pinneck.io.records import RatingReport
    from pinneck.io.results import write_rating

    result.save(out)
    shutil.copyfile(test.source, out / SUBJECT_COPY)
    resp = model_response(test, result)
    cols = ["time_ms", *RESPONSE_COLUMNS]
    body = np.column_stack([resp[c] for c in cols])
    lines = [",".join(cols)] + [",".join(f"{v:.8g}" for v in row) for row in body]
    atomic_write_text(out / "response.csv", "\n".join(lines) + "\n")
    ratings = rate_response(test, resp)
    peak = float(np.max(resp["head_roty_deg"]))
    report = RatingReport(
        subject=test.subject, source=str(test.source), tissue=tissue.name,
        unloading=tissue.unloading.value, muscles=tissue.muscles is not None,
        t1_frame=args.t1_frame, head_point="head mass centre",
        peak_head_roty_deg={"model": peak,
                            "subject": float(np.degrees(np.max(test.head_rot_y)))},
        ratings=ratings_table(ratings))
    write_rating(report, out)
    plot_nbdl_response(test, resp, out / "nbdl_response.png", ratings)
    return report, ratings, peak
