"""Sweep throughput (runs per minute) with 1 and 2 local workers.

Run: ``python benchmarks/bench_sweep.py [--runs N]``. A grid of N cheap runs (plane lock,
150 ms, BDF rtol 1e-3, injury criteria included) into a temporary folder, once with one
worker (in-process, warm) and once with a pool of two spawned processes (their start-up,
a few seconds each, included).
"""

from __future__ import annotations

import argparse
import tempfile
from pathlib import Path

from _common import NBDL, table

from pinneck.apps.sweep import grid, load_sweep, run_sweep

SPEC = Path(__file__).resolve().parent / "sweep_200.toml"


def main(runs: int = 40) -> dict:
    base = load_sweep(SPEC)
    assert base.base_dir == NBDL.parent  # the cheap overrides of sweep_200.toml
    peaks = [-8.0 - 12.0 * i / max(runs - 1, 1) for i in range(runs)]
    sweep = type(base)(base.name, base.base, base.base_dir,
                       tuple(grid({"excitation.x.peak_g": peaks})), injury=True)
    rows, out = [], {}
    for workers in (1, 2):
        with tempfile.TemporaryDirectory() as tmp:
            rep = run_sweep(sweep, tmp, workers=workers, progress=False)
        rate = rep.ran / rep.wall_s * 60.0
        out[workers] = rate
        rows.append((workers, rep.ran, len(rep.failed), f"{rep.wall_s:.1f}", f"{rate:.1f}"))
    print(table(rows, ("workers", "runs", "failed", "wall [s]", "runs/min")))
    print(f"2 workers / 1 worker: {out[2] / out[1]:.2f}x (2 cores, shared)")
    return out


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--runs", type=int, default=40)
    main(ap.parse_args().runs)
