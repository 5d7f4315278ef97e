"""Cost of one right-hand side (RHS) evaluation vs one ``pin.aba`` on the same model.

Run: ``python benchmarks/bench_rhs.py``. Prints, for a rotating torso (NBDL input: T1
translation and rotation) and a translating torso (half-sine sled pulse), the time of one
``pin.aba`` call on the full model (54 DOF), of one RHS at a new time (the torso state is
evaluated) and at a repeated time (implicit methods' Newton iterations: the torso state is
cached), and their ratios. Targets: <= 3x aba (rotating), <= 2x aba (translating).
Rows ``*_numba`` use the numba-compiled stop law (opt-in: ``PINNECK_NUMBA=1``). Rows
``*_passive`` are the same system without the tissue set's postural muscles (``muscles=False``),
timed side by side, so the muscles' cost is the difference.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin
from _common import HALFSINE, NBDL, interleaved, table

from pinneck.physics.scenario import load_scenario
from pinneck.physics.simulate import NeckSystem
from pinneck.physics.tissue.law import StopLawEvaluator, jit_kernel

TARGET = {"rotating": 3.0, "translating": 2.0}


def measure(path, label: str, number: int = 400, rounds: int = 12) -> dict:
    sc = load_scenario(path)
    system = NeckSystem(sc.model, sc.tissue, sc.motion, gravity=sc.gravity)
    n = system.n
    y = np.random.default_rng(0).normal(0.0, 1e-3, 2 * n)
    dyn = system.dynamics
    q = pin.neutral(dyn.model)
    v = np.zeros(dyn.model.nv)
    tau = np.zeros(dyn.model.nv)
    q[7:] = y[:n]
    v[6:] = y[n:]
    state = sc.motion.state(0.1)
    q[:7] = state.q
    v[:6] = state.v
    passive = NeckSystem(sc.model, sc.tissue, sc.motion, gravity=sc.gravity, muscles=False)
    fns = {
        "aba": lambda i: pin.aba(dyn.model, dyn.data, q, v, tau),
        "rhs_new_t": lambda i: system(0.1 + 1e-9 * i, y),
        "rhs_same_t": lambda i: system(0.1, y),
    }
    if system.muscles is not None:
        fns["rhs_new_t_passive"] = lambda i: passive(0.1 + 1e-9 * i, y)
        fns["rhs_same_t_passive"] = lambda i: passive(0.1, y)
    jitted = None
    if jit_kernel() is not None:  # the same system with the numba stop-law kernel
        jitted = NeckSystem(sc.model, sc.tissue, sc.motion, gravity=sc.gravity)
        jitted._stop = StopLawEvaluator(jitted.params, jitted.unloading, jitted.preload,
                                        jit=True)
        jitted._stop_key = (id(jitted.params), jitted.unloading, id(jitted.preload))
        fns["rhs_new_t_numba"] = lambda i: jitted(0.1 + 1e-9 * i, y)
        fns["rhs_same_t_numba"] = lambda i: jitted(0.1, y)
    best = interleaved(fns, number=number, rounds=rounds)
    return {"label": label, "dof": dyn.model.nv, **best}


def main() -> list[dict]:
    out = [measure(NBDL, "rotating"), measure(HALFSINE, "translating")]
    rows = []
    for r in out:
        target = TARGET[r["label"]]
        for key in ("rhs_new_t", "rhs_same_t", "rhs_new_t_passive", "rhs_same_t_passive",
                    "rhs_new_t_numba", "rhs_same_t_numba"):
            if key not in r:
                continue
            ratio = r[key] / r["aba"]
            rows.append((r["label"], r["dof"], f"{r['aba'] * 1e6:.1f}", key,
                         f"{r[key] * 1e6:.1f}", f"{ratio:.2f}", f"<= {target:g}",
                         "ok" if ratio <= target else "MISS"))
    print(table(rows, ("torso", "DOF", "aba [µs]", "RHS", "RHS [µs]", "ratio", "target",
                       "")))
    return out


if __name__ == "__main__":
    main()
