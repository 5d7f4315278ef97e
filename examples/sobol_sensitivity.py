"""Sobol sensitivity of the peak head rotation to pulse and neck-tissue parameters (SALib).

Run: ``python examples/sobol_sensitivity.py [--n 16] [--workers 2] [--out out/sobol]``.

Saltelli/Sobol sampling of four factors (pulse peak and duration, a common scale of every
joint's flexion stiffness k0 and k1, and of its damping c0 and c1), N (D + 2) runs of a cheap
plane-locked half-sine scenario through :func:`pinneck.apps.sweep.run_sweep` (resumable: rerun to
continue), then the first-order (S1) and total (ST) indices of the peak head flexion.
With the default N = 16 that is 96 runs, a few minutes on two cores. The indices of so
small a sample are rough (see the confidence intervals); raise N for real studies.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np
import pandas as pd
from SALib.analyze import sobol as sobol_analyze
from SALib.sample import sobol as sobol_sample

from pinneck.apps.sweep import run_sweep, sweep_from_dict

HERE = Path(__file__).resolve().parent
PROBLEM = {
    "num_vars": 4,
    "names": ["excitation.x.peak_g", "excitation.x.duration", "tissue_scale.*.ry.k",
              "tissue_scale.*.ry.c"],
    "bounds": [[-20.0, -8.0], [0.06, 0.14], [0.5, 2.0], [0.5, 2.0]],
}
OUTPUT = "head_flexion_max_rad"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--n", type=int, default=16, help="Sobol base sample size (power of 2)")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--out", type=Path, default=Path("out/sobol"))
    ap.add_argument("--seed", type=int, default=1)
    args = ap.parse_args()

    x = sobol_sample.sample(PROBLEM, args.n, calc_second_order=False, seed=args.seed)
    runs = [dict(zip(PROBLEM["names"], map(float, row), strict=True)) for row in x]
    sweep = sweep_from_dict({
        "sweep": {"name": "sobol_head_flexion", "scenario": "nbdl_15g_frontal.toml",
                  "mode": "list", "injury": False},
        "overrides": {
            "model.lock": "plane",
            "integration": {"t_end": 0.15, "rtol": 1e-3, "atol": 1e-5, "method": "BDF",
                            "dt_out": 0.001, "dt_high_rate": 0.0},  # no injury criteria
            "excitation.x": {"kind": "half_sine", "peak_g": -15.0, "duration": 0.1},
            "excitation.z": {"kind": "none"},
            "excitation.rotation": {"kind": "none"},
        },
        "runs": runs,
    }, source="sobol_sensitivity.py", base_dir=HERE)
    report = run_sweep(sweep, args.out, workers=args.workers)
    print(f"{report.total} runs ({report.ran} now, {report.skipped} resumed) in "
          f"{report.wall_s:.0f} s; summary {report.summary_csv}")
    summary = pd.read_csv(report.summary_csv, dtype={"run_id": str})
    if report.failed or len(summary) != len(runs):
        raise SystemExit(f"{len(report.failed)} runs failed: fix them before the analysis")
    y = summary[OUTPUT].to_numpy(dtype=float)
    si = sobol_analyze.analyze(PROBLEM, y, calc_second_order=False, seed=args.seed)
    print(f"\nSobol indices of {OUTPUT} (mean {np.mean(y):.3f} rad, sd {np.std(y):.3f}):")
    print(f"{'factor':28s} {'S1':>7s} {'±95%':>7s} {'ST':>7s} {'±95%':>7s}")
    for i, name in enumerate(PROBLEM["names"]):
        print(f"{name:28s} {si['S1'][i]:7.3f} {si['S1_conf'][i]:7.3f} {si['ST'][i]:7.3f} "
              f"{si['ST_conf'][i]:7.3f}")


if __name__ == "__main__":
    main()
