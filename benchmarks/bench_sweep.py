"""Sweep figures of issue 14: CPU per run in a warm worker, and runs/min on 1 and 2 workers.

Run: ``python benchmarks/bench_sweep.py [--runs N] [--repeat R] [--method CORE|BDF]
[--cpu-only]``. The scenario is ``benchmarks/sweep_200.toml``'s (plane lock, 150 ms, rtol
1e-3, injury criteria on, 10 kHz high-rate channels), ``method = "CORE"`` by default:

1. **CPU per run** (``time.process_time``) of ``run_one``, in this process after three warm-up
   runs, split into its parts: the scenario (parameters applied, parsed), the run (integration
   and channels), the folder's files, the injury criteria, the rest (peaks, marker). The
   primary figure: it does not depend on the other jobs of a shared machine. Then the wall
   time the run's files wait for the disk (``os.fsync``, not CPU) and their number.
2. **Throughput**: a sweep of ``--runs`` runs with 1 worker (in-process) and with 2 worker
   processes, interleaved, ``--repeat`` times; each row gives the load average next to it and
   the CPU of all processes (each sweep in a fresh process: its start-up included, its pool
   forked as ``pinneck sweep``'s is). The efficiency is the 2-worker rate over
   twice the 1-worker rate of the same round. On a machine others use it is noise: read
   the CPU per run, and time the rates when the machine is quiet.
"""

from __future__ import annotations

import argparse
import os
import tempfile
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

from _common import NBDL, table

from pinneck.apps.sweep import Sweep, grid, load_sweep

SPEC = Path(__file__).resolve().parent / "sweep_200.toml"


def sweep_of(runs: int, method: str) -> Sweep:
    """``runs`` runs of sweep_200.toml's scenario, the pulse's peak from -8 g to -20 g."""
    base = load_sweep(SPEC)
    assert base.base_dir == NBDL.parent  # the cheap overrides of sweep_200.toml
    b = dict(base.base)
    b["integration"] = dict(b["integration"], method=method)
    peaks = [-8.0 - 12.0 * i / max(runs - 1, 1) for i in range(runs)]
    return Sweep(base.name, b, base.base_dir, tuple(grid({"excitation.x.peak_g": peaks})),
                 injury=True)


def cpu_per_run(sweep: Sweep, warm: int = 3) -> dict[str, float]:
    """Mean CPU [ms] of one run_one in this process, by part, after ``warm`` runs."""
    import pinneck.apps.sweep.run as runmod
    import pinneck.physics.scenario as scenario
    from pinneck.io import results

    parts = dict.fromkeys(("scenario", "run", "files", "criteria"), 0.0)
    patched: list[tuple[Any, str, Any]] = []

    def clock(owner: Any, name: str, part: str) -> None:
        fn = getattr(owner, name)

        def timed(*args: Any, **kwargs: Any) -> Any:
            t0 = time.process_time()
            try:
                return fn(*args, **kwargs)
            finally:
                parts[part] += time.process_time() - t0
        patched.append((owner, name, fn))
        setattr(owner, name, timed)

    flushes = [0.0, 0]  # the wall time of the disk flushes (os.fsync): not CPU
    fsync = os.fsync

    def timed_fsync(fd: int) -> None:
        t0 = time.perf_counter()
        fsync(fd)
        flushes[0] += time.perf_counter() - t0
        flushes[1] += 1

    patched.append((os, "fsync", fsync))
    os.fsync = timed_fsync
    clock(scenario, "scenario_from_dict", "scenario")
    clock(scenario.Scenario, "run", "run")
    clock(results.Result, "save", "files")
    clock(runmod, "injury_values", "criteria")
    total = 0.0
    try:
        with tempfile.TemporaryDirectory() as tmp:
            tasks = [{"id": rid, "params": dict(p), "base": dict(sweep.base),
                      "base_dir": str(sweep.base_dir), "run_dir": str(Path(tmp) / rid),
                      "name": sweep.name, "injury": True}
                     for rid, p in zip(sweep.run_ids(), sweep.runs, strict=True)]
            for task in tasks[:warm]:
                runmod.run_one(task)
            for key in parts:
                parts[key] = 0.0
            flushes[:] = [0.0, 0]
            t0 = time.process_time()
            for task in tasks[warm:]:
                runmod.run_one(task)
            total = time.process_time() - t0
    finally:
        for owner, name, fn in patched:
            setattr(owner, name, fn)
    count = len(sweep.runs) - warm
    out = {k: v / count * 1e3 for k, v in parts.items()}
    out["other"] = total / count * 1e3 - sum(out.values())
    out["total"] = total / count * 1e3
    out["fsync wall"] = flushes[0] / count * 1e3
    out["fsyncs"] = flushes[1] / count
    return out


#: One sweep in a fresh process (its pool forks from a process that has run nothing yet, as
#: ``pinneck sweep`` does): prints runs/min, wall, load, CPU of the process and its workers.
DRIVER = """
import json, os, resource, sys, tempfile, time
sys.path.insert(0, sys.argv[1])
import bench_sweep
from pinneck.apps.sweep import run_sweep
if __name__ == "__main__":
    sweep = bench_sweep.sweep_of(int(sys.argv[2]), sys.argv[3])
    load = os.getloadavg()[0]
    with tempfile.TemporaryDirectory() as tmp:
        rep = run_sweep(sweep, tmp, workers=int(sys.argv[4]), progress=False)
    kids = resource.getrusage(resource.RUSAGE_CHILDREN)
    assert not rep.failed, rep.failed
    print(json.dumps({"rate": rep.ran / rep.wall_s * 60.0, "wall": rep.wall_s, "load": load,
                      "cpu": time.process_time(), "children": kids.ru_utime + kids.ru_stime}))
"""


def throughput(runs: int, method: str, workers: int) -> dict[str, float]:
    """One sweep in a fresh process (:data:`DRIVER`): runs/min, wall, CPU of all processes."""
    import json
    import subprocess
    import sys

    done = subprocess.run([sys.executable, "-c", DRIVER, str(Path(__file__).parent), str(runs),
                           method, str(workers)], check=True, capture_output=True, text=True)
    return json.loads(done.stdout.strip().splitlines()[-1])


def main(runs: int = 40, repeat: int = 1, method: str = "CORE", cpu_only: bool = False,
         out: Callable[[str], None] = print) -> dict:
    """Print both tables; return {1: best 1-worker rate, 2: best 2-worker rate, "cpu": ...}."""
    cpu = cpu_per_run(sweep_of(max(runs // 2, 13), method))
    out(f"1. CPU per run in a warm worker ({method}, {max(runs // 2, 13) - 3} runs, "
        f"load {os.getloadavg()[0]:.1f}) [ms]")
    out(table([tuple(f"{cpu[k]:.1f}" for k in cpu)], tuple(cpu)))  # the last two: the disk
    result: dict[Any, Any] = {"cpu": cpu}
    if cpu_only:
        return result
    rows, best = [], {1: 0.0, 2: 0.0}
    for r in range(repeat):
        got = {w: throughput(runs, method, w) for w in (1, 2)}  # interleaved
        for w, g in got.items():
            best[w] = max(best[w], g["rate"])
            eff = "" if w == 1 else f"{got[2]['rate'] / got[1]['rate'] / 2 * 100:.0f} %"
            rows.append((r + 1, w, f"{g['wall']:.2f}", f"{g['rate']:.0f}", eff,
                         f"{(g['cpu'] + g['children']) / runs * 1e3:.1f}", f"{g['load']:.1f}"))
    out(f"\n2. Sweep of {runs} runs ({method}; pool start, summary included); target >= 1500 "
        "runs/min on 2 cores, efficiency >= 85 %")
    out(table(rows, ("round", "workers", "wall [s]", "runs/min", "efficiency",
                     "CPU/run, all processes [ms]", "load")))
    out(f"best: 1 worker {best[1]:.0f}, 2 workers {best[2]:.0f} runs/min "
        f"({best[2] / best[1] / 2 * 100:.0f} % of twice the best 1-worker rate)")
    result.update(best)
    return result


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--runs", type=int, default=40)
    ap.add_argument("--repeat", type=int, default=1)
    ap.add_argument("--method", default="CORE")
    ap.add_argument("--cpu-only", action="store_true")
    a = ap.parse_args()
    main(a.runs, a.repeat, a.method, a.cpu_only)
