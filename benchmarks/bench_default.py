"""Wall time and peak memory of the default run (NBDL-style, 54 DOF, nonlinear stops).

Run: ``python benchmarks/bench_default.py``. Runs ``examples/nbdl_15g_frontal.toml`` (its own
[integration] table: the default tolerances) and the clean half-sine sled pulse
``benchmarks/halfsine_sled.toml``, each ``--repeat`` times (best kept), and prints the wall
time of ``Scenario.run()`` (integration + channels), of the integration alone, the number
of right-hand sides, simulated seconds per wall second, and the peak RSS of a fresh process
doing one default run (``resource.getrusage``). Where scikit-sundae is installed, each scenario
is also run with ``method = "CVODE"`` (same tolerances), its runs alternating with the
scenario's own method so that both see the same machine load, and the ratio of their
integration times is printed.
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import time
from dataclasses import replace

from _common import HALFSINE, NBDL, table

from pinneck.physics import cvode
from pinneck.physics.scenario import load_scenario

TARGET_SPEEDUP = 10.0  # >= 10x faster than real time

_RSS = """
import resource, sys
from pinneck.physics import cvode
from pinneck.physics.scenario import load_scenario
sc = load_scenario(sys.argv[1])
base = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
sc.run()
print(base, resource.getrusage(resource.RUSAGE_SELF).ru_maxrss)
"""


def peak_rss(path) -> tuple[float, float]:
    """(peak RSS after imports and loading, peak RSS after one run) [MiB], fresh process."""
    out = subprocess.run([sys.executable, "-c", _RSS, str(path)], capture_output=True,
                         text=True, check=True).stdout.split()
    return float(out[0]) / 1024, float(out[1]) / 1024  # ru_maxrss is in KiB on Linux


def measure(path, repeat: int, methods: tuple[str | None, ...] = (None,)) -> list[dict]:
    """Best of ``repeat`` runs per method (None: the scenario's own), runs interleaved."""
    base = load_scenario(path)
    scenarios = [base if m is None else replace(base, options=replace(base.options, method=m))
                 for m in methods]
    for sc in scenarios:
        sc.run()  # warm up (numba cache, Pinocchio)
    best: list[dict | None] = [None] * len(scenarios)
    for _ in range(repeat):
        for k, sc in enumerate(scenarios):
            start = time.perf_counter()
            res = sc.run()
            wall = time.perf_counter() - start
            info = res.meta["integration"]
            if best[k] is None or wall < best[k]["wall_s"]:
                best[k] = {"wall_s": wall, "integration_s": info["wall_time_s"],
                           "nfev": info["nfev"], "njev": info["njev"], "nlu": info["nlu"],
                           "t_end": float(res.time_s[-1]), "method": info["method"],
                           "rtol": info["rtol"], "atol": info["atol"]}
    return [{"name": base.name, "dof": base.model.model.nv, **b} for b in best if b]


def main(repeat: int = 3) -> list[dict]:
    methods: tuple[str | None, ...] = (None, cvode.NAME) if cvode.available() else (None,)
    out = measure(NBDL, repeat, methods) + measure(HALFSINE, repeat, methods)
    rows = []
    for r in out:
        speed = r["t_end"] / r["wall_s"]
        rows.append((r["name"], r["dof"], f"{r['method']} {r['rtol']:g}/{r['atol']:g}",
                     f"{r['t_end']:.3f}", f"{r['wall_s']:.3f}", f"{r['integration_s']:.3f}",
                     r["nfev"], f"{speed:.3f}", f"{r['t_end'] / r['integration_s']:.3f}",
                     "ok" if speed >= TARGET_SPEEDUP else f"MISS (target {TARGET_SPEEDUP:g})"))
    print(table(rows, ("scenario", "DOF", "method rtol/atol", "simulated [s]", "wall [s]",
                       "integration [s]", "RHS", "sim s / wall s", "sim s / integ. s", "")))
    for own, other in zip(out[::len(methods)], out[len(methods) - 1::len(methods)],
                          strict=True):
        if other is not own:
            print(f"{own['name']}: {other['method']} integration {other['integration_s']:.3f} s "
                  f"against {own['method']} {own['integration_s']:.3f} s: "
                  f"{own['integration_s'] / other['integration_s']:.2f}x faster "
                  f"({other['nfev']} against {own['nfev']} RHS)")
    base, peak = peak_rss(NBDL)
    print(f"peak RSS of a default run (fresh process): {peak:.0f} MiB "
          f"({base:.0f} MiB after imports and loading, +{peak - base:.0f} MiB for the run)")
    out.append({"rss_mib": peak, "rss_base_mib": base})
    return out


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--repeat", type=int, default=3)
    main(ap.parse_args().repeat)
