"""Worker processes that run and rate a fit's NBDL subjects, kept for the whole fit.

An evaluation of the fit runs every subject once with the candidate tissue and rates the
response (ISO/TS 18571). Threads scale poorly on that work: the compiled integration
releases the GIL, but the rating (a dynamic time warping per channel) and the run's Python
hold it. :class:`SubjectPool` keeps one process per core for the whole fit; each loads the
model and receives the tests once, and keeps the torso motion of each subject (it does not
depend on the tissue), so an evaluation sends only the parameters and gets the ratings back.
Each subject is run exactly as :func:`pinneck.apps.calibration.search.evaluate` runs it in
process (same model, tissue, motion and options), so the ratings are the same numbers.
"""

from __future__ import annotations

import multiprocessing as mp
import os
import threading
from collections.abc import Mapping, Sequence
from concurrent.futures import ProcessPoolExecutor
from typing import Any

#: Per worker process: the model, the tests and their torso motions (by cfc).
_STATE: dict[str, Any] = {}


def rate_subject(test: Any, model: Any, tissue: Any, channels: tuple[str, ...],
                 cfc: float, method: str | None, motion: Any = None
                 ) -> tuple[dict[str, float], float, bool]:
    """Run one NBDL subject with ``tissue`` and rate it.

    Returns:
        (overall rating per channel, peak head rotation [deg], diverged?). A diverged run
        rates 0 on every channel, with a NaN peak.
    """
    import numpy as np

    from pinneck.analysis.nbdl import options_for, rate_response, response, run_nbdl
    from pinneck.exceptions import IntegrationError
    from pinneck.physics.simulate import simulate

    options = options_for(test, dt_high_rate=0.0,  # rated only
                          **({"method": method} if method else {}))
    try:
        if motion is None:
            result = run_nbdl(test, model, tissue, cfc=cfc, options=options)
        else:  # run_nbdl's simulation with the motion it would build (kept per worker)
            result = simulate(model, tissue, motion, options=options)
        resp = response(test, result)
        rt = rate_response(test, resp, channels)
        return ({c: r.overall for c, r in rt.items()}, float(np.max(resp["head_roty_deg"])),
                False)
    except IntegrationError:
        return dict.fromkeys(channels, 0.0), float("nan"), True


def _init(tests: list[Any], model_name: str, lock: str | None) -> None:
    from pinneck.io.loadcache import cached_model

    _STATE.clear()
    _STATE.update(tests=tests, model=cached_model(model_name, lock=lock), motions={})


def _work(index: int, x: Mapping[str, float], unloading: str, channels: tuple[str, ...],
          cfc: float, method: str | None) -> tuple[dict[str, float], float, bool]:
    from pinneck.analysis.nbdl import nbdl_motion
    from pinneck.apps.calibration.parameters import build_tissue

    test, model = _STATE["tests"][index], _STATE["model"]
    key = (index, cfc)
    motion = _STATE["motions"].get(key)
    if motion is None:
        motion = _STATE["motions"][key] = nbdl_motion(test, model, cfc=cfc)
    tissue = build_tissue(dict(x), unloading=unloading)
    return rate_subject(test, model, tissue, channels, cfc, method, motion)


class SubjectPool:
    """Processes that run the subjects of a fit (a context manager).

    Args:
        tests: The NBDL tests (:func:`pinneck.analysis.validation.load_nbdl`), sent once.
        model_name: The model every run uses (a bundled name or a URDF path).
        lock: Its lock (``"plane"`` for the fit).
        workers: Processes (default: one per core, at most one per test).
    """

    def __init__(self, tests: Sequence[Any], model_name: str = "head_neck",
                 lock: str | None = "plane", workers: int | None = None) -> None:
        self.tests = list(tests)
        self.workers = max(1, min(workers or os.cpu_count() or 1, len(self.tests)))
        # fork from this process when it runs no other thread (instant, and the workers
        # inherit the imports); else from a clean single-threaded forkserver
        methods = mp.get_all_start_methods()
        ctx: Any
        if "fork" in methods and threading.active_count() == 1:
            ctx = mp.get_context("fork")
        else:
            ctx = mp.get_context("forkserver" if "forkserver" in methods else "spawn")
            if "forkserver" in methods:
                ctx.set_forkserver_preload(["pinneck.apps.calibration.pool",
                                            "pinneck.analysis.nbdl",
                                            "pinneck.analysis.validation",
                                            "pinneck.physics.core"])
        self._pool = ProcessPoolExecutor(max_workers=self.workers, mp_context=ctx,
                                         initializer=_init,
                                         initargs=(self.tests, model_name, lock))
        self._pool.submit(os.getpid).result()  # start the workers now, before any thread

    def rate(self, x: Mapping[str, float], unloading: str, channels: tuple[str, ...],
             cfc: float, method: str | None) -> list[tuple[dict[str, float], float, bool]]:
        """:func:`rate_subject` of every test with the tissue of parameters ``x``, in order."""
        futures = [self._pool.submit(_work, i, dict(x), unloading, channels, cfc, method)
                   for i in range(len(self.tests))]
        return [f.result() for f in futures]

    def close(self) -> None:
        """Stop the worker processes."""
        self._pool.shutdown(wait=True, cancel_futures=True)

    def __enter__(self) -> SubjectPool:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
