"""Accuracy and cost of integration settings on the default scenario (nonlinear stops).

Run: ``python benchmarks/bench_accuracy.py [--scenario FILE]`` (about a minute). Against a
tight reference (DOP853, rtol 1e-10, atol 1e-12), prints for each setting the wall time,
right-hand sides and the errors of the head rotation (max |Δ head.rot.y| [rad]) and of the
peaks of head acceleration, head angular acceleration and upper-neck force and moment
(relative). This is the evidence for the [integration] defaults of
``examples/nbdl_15g_frontal.toml``.
"""

from __future__ import annotations

import argparse
import dataclasses
import time

import numpy as np
from _common import NBDL, table

from pinneck.physics import cvode
from pinneck.physics.scenario import load_scenario
from pinneck.physics.simulate import simulate

SETTINGS = [("BDF", 1e-3, 1e-5), ("BDF", 1e-4, 1e-6), ("BDF", 1e-5, 1e-7),
            ("BDF", 1e-6, 1e-8), ("LSODA", 1e-4, 1e-6), ("Radau", 1e-4, 1e-6)]
if cvode.available():  # SUNDIALS CVODE (optional): the same tolerances as BDF
    SETTINGS += [("CVODE", r, a) for _, r, a in SETTINGS[:4]]


def main(path=NBDL) -> None:
    sc = load_scenario(path)

    def run(method: str, rtol: float, atol: float):
        opts = dataclasses.replace(sc.options, method=method, rtol=rtol, atol=atol,
                                   dt_high_rate=0.0)
        start = time.perf_counter()
        res = simulate(sc.model, sc.tissue, sc.motion, options=opts, gravity=sc.gravity)
        return res, time.perf_counter() - start

    ref, wref = run("DOP853", 1e-10, 1e-12)
    channels = (("head", "acc"), ("head", "angacc"), ("c1_head", "force"),
                ("c1_head", "moment"))

    def peak(res, name, q):
        return float(np.linalg.norm(res.vector(name, q), axis=1).max())

    rows = []
    for method, rtol, atol in SETTINGS:
        res, wall = run(method, rtol, atol)
        err = float(np.abs(res["head.rot.y"] - ref["head.rot.y"]).max())
        rel = [abs(peak(res, n, q) / peak(ref, n, q) - 1.0) for n, q in channels]
        rows.append((f"{method} {rtol:g}/{atol:g}", f"{wall:.2f}",
                     res.meta["integration"]["nfev"], f"{err:.1e}",
                     *(f"{r:.1e}" for r in rel)))
    print(f"{sc.name}: reference DOP853 1e-10/1e-12 took {wref:.1f} s "
          f"({ref.meta['integration']['nfev']} RHS); peak |head.rot.y| "
          f"{np.abs(ref['head.rot.y']).max():.3f} rad")
    print(table(rows, ("method rtol/atol", "wall [s]", "RHS", "head rot err [rad]",
                       "head acc peak", "head angacc peak", "C1 force peak",
                       "C1 moment peak")))


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--scenario", default=str(NBDL))
    main(ap.parse_args().scenario)
