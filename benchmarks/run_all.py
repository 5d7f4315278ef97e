"""Run every pinneck benchmark and print its table: ``python benchmarks/run_all.py``.

Figures are wall-clock times on whatever machine runs them; on a shared machine compare the
ratios printed (each measured side by side in one process), not absolute times.
Options: ``--quick`` (MuJoCo reference at 10 µs instead of 1 µs, fewer sweep runs),
``--skip-mujoco``, ``--skip-sweep``, ``--pipeline`` (also ``bench_pipeline.py``: ``pinneck
run``, sweeps and calibrate against an earlier revision, about 10 min).
"""

from __future__ import annotations

import argparse
import platform
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

import bench_default  # noqa: E402
import bench_rhs  # noqa: E402
import bench_sweep  # noqa: E402


def section(title: str) -> None:
    print(f"\n== {title} " + "=" * max(0, 70 - len(title)))


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--skip-mujoco", action="store_true")
    ap.add_argument("--skip-sweep", action="store_true")
    ap.add_argument("--pipeline", action="store_true", help="also bench_pipeline.py")
    args = ap.parse_args()
    import numpy as np
    import pinocchio as pin

    print(f"pinneck benchmarks: Python {platform.python_version()}, Pinocchio "
          f"{pin.__version__}, NumPy {np.__version__}, {platform.machine()}, "
          f"{time.strftime('%Y-%m-%d %H:%M')}")
    section("1. right-hand side vs one pin.aba (same model, same process)")
    bench_rhs.main()
    section("2. default run: wall time, simulated s per wall s, peak memory")
    bench_default.main(repeat=2 if args.quick else 3)
    if not args.skip_mujoco:
        section("3. pinneck vs MuJoCo (linear tissue, same chain, pulse and gravity)")
        try:
            import bench_mujoco
        except ImportError as exc:
            print(f"skipped: {exc} (pip install mujoco)")
        else:
            bench_mujoco.main(quick=args.quick)
    if not args.skip_sweep:
        section("4. sweep throughput")
        bench_sweep.main(runs=12 if args.quick else 40)
    section("5. compiled core (issue 14's acceptance figures)")
    import bench_core

    from pinneck.physics import core

    if core.available():
        bench_core.main(quick=args.quick)
    else:
        print(f"skipped: {core.why_unavailable()}")
    if args.pipeline:
        section("6. the pipeline around the core, against an earlier revision")
        import bench_pipeline

        bench_pipeline.main(bench_pipeline.BEFORE, 2 if args.quick else 3,
                            40 if args.quick else 100, calibrate=not args.quick)
    return 0


if __name__ == "__main__":
    sys.exit(main())
