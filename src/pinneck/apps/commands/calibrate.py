"""``pinneck calibrate --subjects ... --out tissue.toml``: fit the tissue to NBDL and Panjabi."""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from pinneck.apps.commands import options

#: One-line help of the sub-command (``pinneck --help`` lists it without importing
#: the sub-command's dependencies).
HELP = "fit the tissue parameters to NBDL volunteers and Panjabi 2001"


def add_parser(subparsers: argparse._SubParsersAction) -> None:
    """Register the ``calibrate`` sub-command."""
    from pinneck.apps.calibration import DYNAMIC, SHORTFALL_WEIGHT
    from pinneck.physics import core
    from pinneck.physics.simulate import IMPLICIT

    params = "; ".join(f"{p.name} [{p.unit}] in [{p.lower:g}, {p.upper:g}]: {p.what}"
                       for p in DYNAMIC)
    p = subparsers.add_parser(
        "calibrate", help=HELP,
        description="Fit the tissue set in two stages: every measured level's rotational "
        "stop (k1, xmin, xmax) quasi-statically to Panjabi et al. (2001), then a few shared "
        "dynamic parameters to NBDL 15 g frontal volunteers by a seeded Latin hypercube + "
        "Nelder-Mead search on 1 - ISO/TS 18571 overall rating (one run per subject per "
        "evaluation, ~1.5 s each). Writes a tissue TOML with a [provenance] table (data, "
        f"channels, objective, final ratings, date, wall time). Parameters: {params}.")
    p.add_argument("--subjects", nargs="*", default=None,
                   help="bundled NBDL subject ids or CSV paths (default: the four bundled, "
                   "none with --cases)")
    p.add_argument("--cases", nargs="+", type=Path, default=[],
                   help="validation case files fitted at once (pinneck validate's cases; "
                   "e.g. pinneck/data/cases/*.toml): every channel's rating, their "
                   "thresholds and peak ranges with --acceptance")
    p.add_argument("--channels", nargs="+",
                   default=["head_roty_deg", "head_alphay_rad_s2", "head_ax_g"],
                   help="response channels rated (default: head_roty_deg head_alphay_rad_s2 "
                   "head_ax_g)")
    p.add_argument("--panjabi", action="store_true",
                   help="add the Panjabi flexion-extension rotation errors to the objective")
    p.add_argument("--acceptance", action="store_true",
                   help=f"also penalise (x{SHORTFALL_WEIGHT:g}) each rating's shortfall below "
                   "the issue-3 "
                   "acceptance thresholds (head_roty_deg 0.80, head_alphay_rad_s2 and "
                   "head_ax_g 0.65) and each peak head rotation outside the subjects' range")
    options.add_out(p, "tissue TOML file to write")
    p.add_argument("--seed", type=int, default=0, help="seed of the search (default 0)")
    p.add_argument("--budget", type=int, default=100,
                   help="objective evaluations (default 100; about 0.5-1.5 s each for 4 "
                   "subjects with CORE, 6 s with BDF)")
    p.add_argument("--initial", type=int, default=None,
                   help="start points of the Latin hypercube, the start point included "
                   "(default: budget/4, at most 6; 1: Nelder-Mead from the start point)")
    p.add_argument("--method", choices=sorted(IMPLICIT), default=None,
                   help=f"integration method of the NBDL runs (default CORE, the compiled "
                   f"core, where it is built, else {core.FALLBACK}; CVODE needs "
                   "scikit-sundae; the method is recorded in the fit's provenance)")
    p.add_argument("--workers", type=int, default=None,
                   help="processes running an evaluation's subjects (default: one per core; "
                   "1: in this process); the fit does not depend on it")
    options.add_unloading(p, default="elastic",
                          help="unloading branch of the stops during the fit (default elastic)")
    p.add_argument("--free", nargs="+", default=None, metavar="PARAMETER",
                   help="fit only these parameters, the others held at their start values "
                   "(default: all)")
    p.add_argument("--name", default=None, help="tissue set name (default: the file stem)")
    options.add_quiet(p)
    p.set_defaults(func=_run)


def _run(args: argparse.Namespace) -> int:
    from pinneck.analysis.nbdl import RESPONSE_COLUMNS
    from pinneck.analysis.validation import load_nbdl
    from pinneck.apps.calibration import ACCEPTANCE, calibrate, tissue_dict
    from pinneck.exceptions import InputError
    from pinneck.io.fileio import atomic_write_text
    from pinneck.physics.tissue import tissue_from_dict

    for c in args.channels:
        if c not in RESPONSE_COLUMNS:
            raise InputError("--channels", None, c, "channels among " + ", ".join(
                RESPONSE_COLUMNS))
    if args.method is None:
        from pinneck.physics import core

        args.method = _default_method(args.subjects, core.FALLBACK)
    if args.workers is not None and args.workers < 1:
        raise InputError("--workers", None, args.workers, "a positive number of processes")
    if args.budget < 1:
        raise InputError("--budget", None, args.budget, "a positive number of evaluations")
    from pinneck.analysis.validation.case import load_case

    if args.subjects is None:
        args.subjects = [] if args.cases else ["1635", "1636", "1637", "1638"]
    for s in args.subjects:  # fail early, naming the file and the column
        load_nbdl(Path(s) if Path(s).suffix else s)
    for c in args.cases:
        load_case(c)
    if not args.subjects and not args.cases:
        raise InputError("--subjects", None, "none", "NBDL subjects or --cases")
    result = calibrate(list(args.subjects), tuple(args.channels), panjabi=args.panjabi,
                       cases=[str(c) for c in args.cases], initial=args.initial,
                       seed=args.seed, budget=args.budget, unloading=args.unloading,
                       progress=not args.quiet, method=args.method, free=args.free,
                       workers=args.workers,
                       thresholds={c: v for c, v in ACCEPTANCE.items() if c in args.channels}
                       if args.acceptance else None)
    name = args.name or args.out.stem
    note = f"fit: {args.out.name} [provenance]"
    data = tissue_dict(result.best.x, unloading=args.unloading, name=name,
                       provenance=result.provenance, fit_note=note)
    text = tissue_from_dict(data, source=str(args.out)).to_toml()
    header = ("# Tissue set written by `pinneck calibrate` (see [provenance] and "
              "docs/validation.md).\n# Units: translations k0 N/m, k1 N/m^2, c0 N s/m, "
              "c1 N s/m^2, xmin/xmax m; rotations k0 N m/rad, k1 N m/rad^2, c0 N m s/rad, "
              "c1 N m s/rad^2, xmin/xmax rad; viscoelastic arms g1 -, tau1 s; muscles' "
              "shear_damping, axial_damping N s/m.\n\n")
    args.out.parent.mkdir(parents=True, exist_ok=True)
    atomic_write_text(args.out, header + text)
    if not args.quiet:
        print(f"calibrated in {result.wall_time_s:.0f} s, {len(result.history)} evaluations; "
              f"cost {result.best.cost:.4f}")
        print("  parameters: " + json.dumps({k: round(v, 4) for k, v in result.best.x.items()}))
        for subject, rt in result.best.ratings.items():
            print(f"  {subject}: " + ", ".join(f"{c} {v:.3f}" for c, v in rt.items()))
        print(f"  wrote {args.out}")
    return 0


def _default_method(subjects: list[str] | None, fallback: str) -> str:
    """The default method of the fit's NBDL runs.

    CORE where the compiled core is built and runs the fit's model and start tissue (the same
    fit, several times faster), else ``fallback``, so that the method recorded in the
    provenance is the one that ran.
    """
    from pinneck.physics import core

    if not core.available():
        return fallback
    from pinneck.analysis.nbdl import nbdl_motion, options_for
    from pinneck.analysis.validation import load_nbdl
    from pinneck.apps.calibration.parameters import build_tissue, start_point
    from pinneck.occupant.model import load_model
    from pinneck.physics.simulate import NeckSystem

    model = load_model("head_neck", lock="plane")
    first = (subjects or ["1635"])[0]
    test = load_nbdl(Path(first) if Path(first).suffix else first)
    system = NeckSystem(model, build_tissue(dict(start_point())), nbdl_motion(test, model))
    options = options_for(test, method=core.NAME)
    return core.NAME if not core.unsupported(system, options) else fallback
