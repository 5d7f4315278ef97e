"""``pinneck scale``: write a scaled occupant (URDF + tissue file) by dimensional analysis."""

from __future__ import annotations

import argparse
from pathlib import Path

from pinneck.apps.commands import options

#: One-line help of the sub-command (``pinneck --help`` lists it without importing
#: the sub-command's dependencies).
HELP = "write a scaled occupant model (URDF + tissue file) for another size"


def add_parser(subparsers: argparse._SubParsersAction) -> None:
    """Register the ``scale`` sub-command."""
    from pinneck.occupant.scaling import PRESETS, REFERENCE

    presets = "; ".join(f"{k}: {s:.3f} m, {m:.1f} kg" for k, (s, m, _) in PRESETS.items())
    p = subparsers.add_parser(
        "scale", help=HELP,
        description="Scale the model and its tissue set to another body size by dimensional "
        "analysis (Eppinger et al. 1984; Mertz 1984): lengths by L, masses by M, inertias by "
        "M L^2, tissue modulus unchanged (or by --modulus-factor E), stiffness by E L, time by "
        "sqrt(M / (E L)), acceleration by L / T^2. Give exactly one of --preset, --stature with "
        f"--mass, or --length-factor with --mass-factor; ratios are to the {REFERENCE} size "
        f"the bundled model is taken to represent. Presets (Hybrid III family): {presets}. "
        "Writes DIR/<model>_scaled.urdf (each mesh's URDF scale attribute times L, the mesh "
        "files copied to DIR/meshes) "
        "and DIR/tissue_scaled.toml, and prints the factors (time and acceleration factors "
        "scale a pulse for a dynamically similar run). See docs/scaling.md.")
    size = p.add_mutually_exclusive_group(required=True)
    size.add_argument("--preset", choices=sorted(PRESETS), help="a Hybrid III family size")
    size.add_argument("--stature", type=float, metavar="M", help="stature [m] (with --mass)")
    size.add_argument("--length-factor", type=float, metavar="L",
                      help="length factor (with --mass-factor)")
    p.add_argument("--mass", type=float, metavar="KG", help="body mass [kg] (with --stature)")
    p.add_argument("--mass-factor", type=float, metavar="M",
                   help="mass factor (with --length-factor)")
    p.add_argument("--modulus-factor", type=float, default=1.0, metavar="E",
                   help="tissue modulus factor (default 1: same tissue material)")
    p.add_argument("--segment-factors", type=Path, metavar="FILE",
                   help="TOML of per-link overrides: [head] length = 1.05, mass = 1.1 "
                   "(geometry and inertia only; the tissue uses the global factors)")
    p.add_argument("--model", default="head_neck",
                   help="bundled model name or URDF path (default: head_neck)")
    p.add_argument("--tissue", default=None,
                   help="bundled tissue set or tissue TOML path (default: the default set)")
    options.add_out(p, "folder to write")
    p.set_defaults(func=_run)


def _run(args: argparse.Namespace) -> int:
    from pinneck.exceptions import InputError
    from pinneck.occupant.model import load_model
    from pinneck.occupant.scaling import factors_for, read_segment_factors, write_scaled

    if args.stature is not None and args.mass is None:
        raise InputError("pinneck scale", "--mass", None, "a body mass [kg] with --stature")
    if args.length_factor is not None and args.mass_factor is None:
        raise InputError("pinneck scale", "--mass-factor", None,
                         "a mass factor with --length-factor")
    if args.preset is not None and (args.mass is not None or args.mass_factor is not None):
        raise InputError("pinneck scale", "--preset", args.preset,
                         "a preset alone (no --mass or --mass-factor)")
    factors = factors_for(preset=args.preset, stature=args.stature, mass=args.mass,
                          length_factor=args.length_factor, mass_factor=args.mass_factor,
                          modulus_factor=args.modulus_factor)
    segments = read_segment_factors(args.segment_factors) if args.segment_factors else None
    urdf, tissue = write_scaled(args.out, factors, model=args.model, tissue=args.tissue,
                                segment_factors=segments)
    load_model(urdf)  # the written model loads and passes the inertia checks
    for name, value in factors.describe().items():
        print(f"  {name:<13} {value:.6g}")
    print(f"wrote {urdf}\nwrote {tissue}")
    return 0
