"""Issue 14's acceptance figures: the compiled core (method CORE) side by side with Python.

Run: ``python benchmarks/bench_core.py [--quick] [--calibrate] [--integration]
[--no-activation]``. Prints, each measured in this process side by side with today's
Python path (times: best of interleaved repeats):

1. the default scenario's integration at rtol 1e-4 (BDF, CVODE, CORE, and CORE with the
   compiled port of scipy's BDF loop it had before: ``core.solve(loop="scipy")``): wall time,
   times real time, right-hand sides, Jacobians, factorizations, head-rotation error against
   a tight reference (CORE at rtol 1e-10, itself checked against scipy's BDF at rtol 1e-9 on
   the Python twin);
2. one right-hand side against one ABA of the model (C++: both timed in C++; Python: the
   NeckSystem against ``pin.aba``);
3. ``import pinneck``, ``pinneck --help`` and ``pinneck run`` of the main job (fresh
   processes; the run as shipped, BDF, and with ``method = "CORE"``);
4. sweep throughput (runs/min) with 1 and 2 worker processes, BDF and CORE, and the parallel
   efficiency;
5. with ``--calibrate``: the default ``pinneck calibrate`` with ``--method CORE`` (minutes);
6. with ``--precision``: work against accuracy of the two compiled loops from rtol 1e-3 to
   1e-6, and of CORE with other error norms (absolute tolerances per kind of coordinate).

MuJoCo: ``benchmarks/bench_mujoco.py`` (it has a CORE row).
"""

from __future__ import annotations

import argparse
import functools
import os
import subprocess
import sys
import tempfile
import time
from dataclasses import replace
from pathlib import Path

import numpy as np
from _common import NBDL, ROOT, table

from pinneck.physics import core
from pinneck.physics.scenario import load_scenario
from pinneck.physics.simulate import IntegrationOptions, NeckSystem, simulate

SPEC = Path(__file__).resolve().parent / "sweep_200.toml"


SCIPY_LOOP = "CORE (scipy loop)"


def _integrate(sc, method: str, rtol: float, atol: float):
    loop = "scipy" if method == SCIPY_LOOP else "cvode"
    opts = replace(sc.options, method="CORE" if loop == "scipy" else method, rtol=rtol,
                   atol=atol)
    solve = core.solve
    core.solve = functools.partial(solve, loop=loop)  # simulate() calls core.solve
    try:
        return simulate(sc.model, sc.tissue, sc.motion, options=opts, gravity=sc.gravity)
    finally:
        core.solve = solve


def integration(repeat: int, activation: bool = True) -> list[tuple]:
    sc = load_scenario(NBDL)
    if not activation and sc.tissue.muscles is not None:  # the muscles always fully active
        sc = replace(sc, tissue=replace(sc.tissue, muscles=replace(sc.tissue.muscles,
                                                                   activation=None)))
    ref = _integrate(sc, "CORE", 1e-10, 1e-12)["head.rot.y"]
    check = _integrate(sc, "BDF", 1e-9, 1e-11)["head.rot.y"]
    methods = ["BDF", "CVODE", SCIPY_LOOP, "CORE"]
    best = dict.fromkeys(methods, np.inf)
    runs = {}
    for _ in range(repeat):  # interleaved
        for m in methods:
            r = _integrate(sc, m, sc.options.rtol, sc.options.atol)
            best[m] = min(best[m], r.meta["integration"]["wall_time_s"])
            runs[m] = r
    rows = []
    for m in methods:
        info = runs[m].meta["integration"]
        err = float(np.max(np.abs(runs[m]["head.rot.y"] - ref)))
        rows.append((m, info["engine"], f"{best[m] * 1e3:.1f}",
                     f"{sc.options.t_end / best[m]:.2f}", info["nfev"], info["njev"],
                     info["nlu"] if info["nlu"] >= 0 else "", f"{err:.2e}",
                     f"{best['BDF'] / best[m]:.1f}x", f"{best[SCIPY_LOOP] / best[m]:.2f}x"))
    print(f"load: {os.getloadavg()[0]:.1f}")
    print("1. Default scenario (examples/nbdl_15g_frontal.toml, 0.299 s simulated), its rtol "
          f"{sc.options.rtol:g} and atol {sc.options.atol:g}; target CORE <= 37 ms (>= 8x real "
          "time), error <= 1e-4 rad"
          + ("" if activation else "; muscles without their reflex activation (a = 1)"))
    print(table(rows, ("method", "engine", "integration [ms]", "x real time", "RHS",
                       "Jacobians", "LU", "head rot err [rad]", "vs BDF",
                       "vs scipy loop")))
    print(f"   reference: CORE rtol 1e-10; its distance to scipy BDF rtol 1e-9 (Python twin): "
          f"{np.max(np.abs(check - ref)):.1e} rad")
    return rows


def rhs_cost() -> list[tuple]:
    from _common import interleaved

    sc = load_scenario(NBDL)
    system = NeckSystem(sc.model, sc.tissue, sc.motion, gravity=sc.gravity)
    compiled = core.build(system)
    n = system.n
    rng = np.random.default_rng(0)
    y = np.concatenate([rng.normal(0, 0.01, n), rng.normal(0, 0.1, n)])
    rows = []
    for label, t in (("rotating (t = 0.1 s)", 0.1), ("translating (t = 0 s)", 0.0)):
        cxx = [compiled.timings(t, y, 2000) for _ in range(9)]
        rhs_us, aba_us = min(c[0] for c in cxx), min(c[1] for c in cxx)
        dyn = system.dynamics
        q = np.concatenate([sc.motion.state(t).q, y[:n]])
        v = np.concatenate([sc.motion.state(t).v, y[n:]])
        tau = np.zeros(dyn.model.nv)
        best = interleaved(_pair(system, t, y, q, v, tau), number=2000, rounds=7)
        rows.append((label, f"{rhs_us:.1f}", f"{aba_us:.1f}", f"{rhs_us / aba_us:.2f}",
                     f"{best['py'] * 1e6:.1f}", f"{best['aba'] * 1e6:.1f}",
                     f"{best['py'] / best['aba']:.2f}"))
    print("\n2. One right-hand side (new time, muscles on) against one ABA of the model; "
          "target <= 1.5")
    print(table(rows, ("torso", "C++ RHS [µs]", "C++ ABA [µs]", "ratio", "Python RHS [µs]",
                       "pin.aba [µs]", "ratio")))
    return rows


def _pair(system, t: float, y: np.ndarray, q: np.ndarray, v: np.ndarray, tau: np.ndarray):
    import pinocchio as pin

    dyn = system.dynamics
    ts = [t + 1e-9 * k for k in range(4000)]  # a new time per call, as in a run
    return {"py": lambda i: system(ts[i], y),
            "aba": lambda i: pin.aba(dyn.model, dyn.data, q, v, tau)}


def _best_wall(cmd: list[str], repeat: int, env: dict | None = None) -> str:
    """Best wall time and best CPU time (user + system) of a command, as "wall (cpu)" [s].

    On a loaded machine the wall time includes waiting for a core; the CPU time does not.
    """
    import resource

    best, cpu = np.inf, np.inf
    for _ in range(repeat):
        r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
        t0 = time.perf_counter()
        subprocess.run(cmd, check=True, capture_output=True, env=env, cwd=ROOT)
        best = min(best, time.perf_counter() - t0)
        r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
        cpu = min(cpu, r1.ru_utime - r0.ru_utime + r1.ru_stime - r0.ru_stime)
    return f"{best:.2f} ({cpu:.2f})"


def startup(repeat: int) -> list[tuple]:
    py = sys.executable
    cli = [py, "-m", "pinneck.apps.cli"]
    rows = [("import pinneck", _best_wall([py, "-c", "import pinneck"], repeat), "0.4"),
            ("pinneck --help", _best_wall(cli + ["--help"], repeat), "0.4")]
    with tempfile.TemporaryDirectory() as tmp:
        text = NBDL.read_text()
        core_toml = Path(tmp) / "nbdl_core.toml"
        core_toml.write_text(text.replace('method = "BDF"', 'method = "CORE"'))
        bdf_toml = Path(tmp) / "nbdl_bdf.toml"
        bdf_toml.write_text(text.replace('method = "CORE"', 'method = "BDF"'))
        for label, path in (("pinneck run (main job as shipped)", NBDL),
                            ("pinneck run (main job, method BDF)", bdf_toml),
                            ("pinneck run (main job, method CORE)", core_toml)):
            wall = _best_wall(cli + ["run", str(path), "--out", str(Path(tmp) / "o"), "-q"],
                              max(1, repeat // 2))
            rows.append((label, wall, "2.5"))
        wall = _best_wall(cli + ["run", str(core_toml), "--out", str(Path(tmp) / "o"), "-q",
                                 "--no-plots", "--no-replay"], max(1, repeat // 2))
        rows.append(("pinneck run (CORE, --no-plots --no-replay)", wall, ""))
    print("\n3. Start-up and the main job (fresh processes, wall)")
    print(table(rows, ("command", "wall (CPU) [s]", "target [s]")))
    return rows


def sweeps(runs: int) -> list[tuple]:
    from pinneck.apps.sweep import grid, load_sweep, run_sweep

    base = load_sweep(SPEC)
    peaks = [-8.0 - 12.0 * i / max(runs - 1, 1) for i in range(runs)]
    rows = []
    for method in ("BDF", "CORE"):
        b = dict(base.base)
        b["integration"] = dict(b["integration"], method=method)
        sweep = type(base)(base.name, b, base.base_dir,
                           tuple(grid({"excitation.x.peak_g": peaks})), injury=True)
        rate = {}
        for workers in (1, 2):
            with tempfile.TemporaryDirectory() as tmp:
                rep = run_sweep(sweep, tmp, workers=workers, progress=False)
            rate[workers] = rep.ran / rep.wall_s * 60.0
            rows.append((method, workers, rep.ran, len(rep.failed), f"{rep.wall_s:.1f}",
                         f"{rate[workers]:.0f}",
                         "" if workers == 1 else f"{rate[2] / rate[1] / 2 * 100:.0f} %"))
    print(f"\n4. Sweep throughput ({runs} runs of benchmarks/sweep_200.toml's scenario, "
          "injury criteria included; 2 workers: a process pool, start-up included); "
          "target >= 1500 runs/min on 2 cores, efficiency >= 85 %")
    print(table(rows, ("method", "workers", "runs", "failed", "wall [s]", "runs/min",
                       "efficiency")))
    return rows


def calibration() -> None:
    with tempfile.TemporaryDirectory() as tmp:
        t0 = time.perf_counter()
        subprocess.run([sys.executable, "-m", "pinneck.apps.cli", "calibrate", "--method", "CORE",
                        "--out", str(Path(tmp) / "t.toml")], check=True, cwd=ROOT,
                       capture_output=True)
        wall = time.perf_counter() - t0
    print(f"\n5. Default pinneck calibrate --method CORE: {wall:.0f} s (target <= 90 s; BDF: "
          "over 11 min in issue 14)")


def precision(repeat: int) -> None:
    """Work-precision of the compiled loops, and the error norm's choice (figure 6)."""
    import math

    from pinneck.physics.options import output_times

    sc = load_scenario(NBDL)
    system = NeckSystem(sc.model, sc.tissue, sc.motion, gravity=sc.gravity)
    module, n = core._load()[0], system.n
    compiled = core.build(system)
    t_eval = output_times(sc.options.t_end, sc.options.dt_out)
    y0 = np.zeros(2 * n)

    def head_rot(y: np.ndarray) -> np.ndarray:
        return core.channels(system, t_eval[: y.shape[1]], y)["head.rot.y"]

    def run(loop: str, rtol: float, atol: np.ndarray) -> tuple[float, object, np.ndarray]:
        best = np.inf
        for _ in range(repeat):
            t0 = time.perf_counter()
            if loop == "scipy":
                it = module.ScipyBdf(compiled, 0.0, y0, sc.options.t_end, rtol, float(atol[0]),
                                     math.inf, t_eval)
            else:
                it = module.Integrator(compiled, 0.0, y0, sc.options.t_end, rtol, atol,
                                       math.inf, t_eval)
            it.advance(math.inf)
            best = min(best, time.perf_counter() - t0)
        return best, it, it.solution()[1]

    ref = head_rot(run("cvode", 1e-10, np.full(2 * n, 1e-12))[2])
    rows = []
    for rtol in (1e-3, 1e-4, 1e-5, 1e-6):
        for loop in ("scipy", "cvode"):
            wall, it, y = run(loop, rtol, np.full(2 * n, rtol * 1e-2))
            rows.append((rtol, loop, f"{wall * 1e3:.1f}", it.nfev, it.njev, it.nlu,
                         f"{np.max(np.abs(head_rot(y) - ref)):.2e}"))
    print(f"\n6. Work-precision of the compiled loops (integration only, atol = rtol / 100; "
          f"load {os.getloadavg()[0]:.1f})")
    print(table(rows, ("rtol", "loop", "wall [ms]", "RHS", "Jacobians", "LU",
                       "head rot err [rad]")))
    translation = np.tile(system._limits > 0.5, 2)
    velocity = np.arange(2 * n) >= n
    norms = {"one atol 1e-6 (CVODE's norm, as BDF/CVODE)": np.full(2 * n, 1e-6),
             "one atol 1e-5": np.full(2 * n, 1e-5),
             "rates' atol x10": np.where(velocity, 1e-5, 1e-6),
             "rates' atol x100": np.where(velocity, 1e-4, 1e-6),
             "translations' atol / 10": np.where(translation, 1e-7, 1e-6),
             "angles' atol x10": np.where(translation, 1e-6, 1e-5)}
    rows = []
    for label, atol in norms.items():
        wall, it, y = run("cvode", 1e-4, atol)
        rows.append((label, f"{wall * 1e3:.1f}", it.nfev,
                     f"{np.max(np.abs(head_rot(y) - ref)):.2e}"))
    print("   error norms of CORE at rtol 1e-4 (WRMS with weights 1 / (rtol |y_i| + atol_i))")
    print(table(rows, ("absolute tolerances", "wall [ms]", "RHS", "head rot err [rad]")))
    wall, it, _ = run("cvode", 1e-4, np.full(2 * n, 1e-6))
    rhs_us = min(compiled.timings(0.1, y0, 2000)[0] for _ in range(5))
    newton = []
    for _ in range(5):
        t0 = time.perf_counter()
        for _ in range(200):
            compiled.newton_solve(0.1, y0, 1e-4, y0)
        newton.append((time.perf_counter() - t0) / 200)
    print(f"   CORE at rtol 1e-4, atol 1e-6: {wall * 1e3:.1f} ms, {it.steps} steps, {it.nfev} "
          f"RHS ({rhs_us:.1f} us each: {it.nfev * rhs_us / 1e3:.1f} ms), "
          f"{it.newton_iterations} Newton iterations, {it.error_test_failures} error-test and "
          f"{it.convergence_failures} convergence failures, {it.njev} Jacobians "
          f"({min(newton) * 1e6:.0f} us each with a factorization and a solve), {it.nlu} LU")


def main(quick: bool = False, calibrate: bool = False, only_integration: bool = False,
         work_precision: bool = False, activation: bool = True) -> None:
    if not core.available():
        sys.exit(f"the compiled core is not available: {core.why_unavailable()}")
    print(f"load: {os.getloadavg()[0]:.1f} (2 cores; other jobs share the machine)\n")
    integration(3 if quick else 5, activation)
    if work_precision:
        precision(3 if quick else 5)
    if only_integration:
        return
    rhs_cost()
    startup(3 if quick else 5)
    sweeps(40 if quick else 100)
    if calibrate:
        calibration()
    _ = IntegrationOptions  # the options every figure above uses


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--calibrate", action="store_true", help="also time the default fit")
    ap.add_argument("--integration", action="store_true", help="only figure 1 (and 6)")
    ap.add_argument("--precision", action="store_true", help="also figure 6")
    ap.add_argument("--no-activation", action="store_true",
                    help="figure 1 with the muscles always fully active (no reflex activation)")
    a = ap.parse_args()
    main(a.quick, a.calibrate, a.integration, a.precision, not a.no_activation)
