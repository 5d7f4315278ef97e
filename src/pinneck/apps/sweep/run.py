"""Running a sweep: each run in its own folder, on a process pool, in-process or on Dask.

:func:`run_one` executes one run and writes its folder and completion marker (never raising
for the run's own error); :func:`run_sweep` skips the runs already finished, dispatches the
others to a local forkserver pool, this process or a Dask distributed cluster, and writes the
summary; :class:`SweepReport` says what it did. :func:`peaks` and :func:`injury_values` are
the per-run values that go into the summary.
"""

from __future__ import annotations

import copy
import json
import math
import shutil
import time
import traceback
import uuid
import warnings
from collections.abc import Callable, Iterable, Mapping
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np

from pinneck.apps.sweep.spec import Sweep, apply_parameters, sweep_tissue
from pinneck.apps.sweep.summary import DONE_FILE, FAILED_FILE, read_marker, write_summary
from pinneck.exceptions import InputError
from pinneck.io.fileio import atomic_write_text, jsonable
from pinneck.io.results import Result
from pinneck.occupant.seed_tables import STANDARD_GRAVITY

#: The sweep's description, written at the top of the output folder.
SWEEP_FILE = "sweep.json"


@dataclass
class SweepReport:
    """What :func:`run_sweep` did.

    Attributes:
        out: Output folder.
        total: Number of runs in the sweep (or in the selection).
        ran: Runs executed now.
        skipped: Runs already finished before (resumed).
        failed: Runs that failed (now or before), by id.
        missing: Runs with no record (a worker crashed or the sweep was interrupted).
        summary_csv: The summary table (CSV).
        summary_parquet: The summary table (Parquet), or None if pyarrow is missing.
        wall_s: Wall time of this call [s].
    """

    out: Path
    total: int
    ran: int
    skipped: int
    failed: list[str] = field(default_factory=list)
    missing: list[str] = field(default_factory=list)
    summary_csv: Path | None = None
    summary_parquet: Path | None = None
    wall_s: float = 0.0


# ----------------------------------------------------------------------------------------
# One run


def peaks(result: Any) -> dict[str, float]:
    """Peak values of one result (SI units; accelerations also in g).

    Columns: head rotation (norm of ``head.rot``; flexion max and extension min of
    ``head.rot.y``; relative to the torso), head angular velocity and acceleration (norm),
    head resultant acceleration [g], upper-neck (``c1_head``) force and moment (norm).
    """
    out: dict[str, float] = {}

    def norm_max(name: str, quantity: str) -> float:
        return float(np.linalg.norm(result.vector(name, quantity), axis=1).max())

    rot_y = result["head.rot.y"]
    out["head_rot_peak_rad"] = norm_max("head", "rot")
    out["head_flexion_max_rad"] = float(rot_y.max())
    out["head_extension_min_rad"] = float(rot_y.min())
    out["head_rel_torso_rot_peak_rad"] = norm_max("head_rel_torso", "rot")
    out["head_angvel_peak_rad_s"] = norm_max("head", "angvel")
    out["head_angacc_peak_rad_s2"] = norm_max("head", "angacc")
    out["head_acc_peak_g"] = norm_max("head", "acc") / STANDARD_GRAVITY
    for quantity, unit in (("force", "N"), ("moment", "Nm")):
        key = f"c1_head.{quantity}.x"
        if key in result.channels:
            out[f"upper_neck_{quantity}_peak_{unit}"] = norm_max("c1_head", quantity)
    return out


def injury_values(result: Result) -> dict[str, float]:
    """Scalar injury criteria of a run (HIC15, Nij, BrIC, ...), from the result in memory."""
    from pinneck.analysis.injury import evaluate

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        report = evaluate(result)
    return {f"injury.{name}": float(c.value) for name, c in report.criteria.items()
            if c.computed and c.value is not None}


def run_one(task: Mapping[str, Any]) -> dict[str, Any]:
    """Execute one run of a sweep and write its folder; never raises for a run's error.

    Args:
        task: ``id``, ``params``, ``base``, ``base_dir``, ``run_dir``, ``name``, ``injury``
            (as built by :func:`run_sweep`).

    Returns:
        The run's summary row (``status`` ``"ok"`` or ``"failed"``).
    """
    from pinneck.physics.scenario import scenario_from_dict

    run_dir = Path(task["run_dir"])
    if run_dir.exists():  # a partial run (killed) or a retried failure: start clean
        shutil.rmtree(run_dir)
    run_dir.mkdir(parents=True)
    row: dict[str, Any] = {"run_id": task["id"], "status": "ok", "error": "",
                           "params": dict(task["params"])}
    start = time.perf_counter()
    try:
        data, scales = apply_parameters(task["base"], task["params"])
        scenario = scenario_from_dict(data, source=f"{task['name']}/runs/{task['id']}",
                                      base=Path(task["base_dir"]))
        if scales:  # write the scaled set into the run folder and run from that file
            from pinneck.physics.tissue import load_tissue

            scaled = sweep_tissue(scenario.tissue, scenario.model, scales)
            path = run_dir / "tissue.toml"
            atomic_write_text(path, scaled.to_toml() + "\n")
            raw = copy.deepcopy(dict(scenario.raw))
            raw.setdefault("tissue", {})["file"] = str(path)
            scenario = replace(scenario, tissue=load_tissue(path), raw=raw)
        result = scenario.run()
        result.save(run_dir)
        row["peaks"] = peaks(result)
        info = result.meta.integration if result.meta is not None else {}
        row["nfev"] = int(info.get("nfev", 0))
        row["integration_wall_s"] = float(info.get("wall_time_s", math.nan))
        if task.get("injury", True):
            try:
                row["injury"] = injury_values(result)
            except Exception as exc:  # the criteria are optional: record, do not fail
                row["injury_error"] = f"{type(exc).__name__}: {exc}"
    except Exception as exc:  # any failure of this run is recorded, the sweep goes on
        row.update(status="failed", error=f"{type(exc).__name__}: {exc}",
                   traceback=traceback.format_exc(limit=8))
    row["wall_s"] = time.perf_counter() - start
    marker = DONE_FILE if row["status"] == "ok" else FAILED_FILE
    atomic_write_text(run_dir / marker, json.dumps(jsonable(row), indent=1) + "\n")
    return row


# ----------------------------------------------------------------------------------------
# The sweep


def run_sweep(sweep: Sweep, out: str | Path, *, workers: int = 1,
              scheduler: str | None = None, client: Any = None, retry_failed: bool = False,
              select: Iterable[int] | None = None, progress: bool = True,
              runner: Callable[[Mapping[str, Any]], dict[str, Any]] | None = None
              ) -> SweepReport:
    """Run (or resume) a sweep and write its summary.

    Args:
        sweep: The sweep.
        out: Output folder (``runs/<id>/``, ``summary.csv``, ``summary.parquet``,
            ``sweep.json``).
        workers: Local worker processes (1: run in this process).
        scheduler: Address of a Dask distributed scheduler (``tcp://host:8786``); the
            workers need pinneck installed and ``out`` on a shared file system.
        client: An existing ``distributed.Client`` (instead of ``scheduler``).
        retry_failed: Run again the runs that failed before (default: keep their record).
        select: Indices of the runs to consider (default all); the summary covers them.
        progress: Show a tqdm progress bar on stderr.
        runner: Function executing one task (default :func:`run_one`; tests inject
            failures with it). Must be picklable for process pools.

    Returns:
        What was run, skipped and failed, and where the summary is.
    """
    if isinstance(workers, bool) or not isinstance(workers, int) or workers < 1:
        raise InputError("sweep", "workers", workers, "a positive integer")
    start = time.perf_counter()
    out = Path(out)
    (out / "runs").mkdir(parents=True, exist_ok=True)
    ids = sweep.run_ids()
    chosen = sorted(set(select)) if select is not None else list(range(len(ids)))
    for i in chosen:
        if not 0 <= i < len(ids):
            raise InputError("sweep", "select", i, f"run indices 0..{len(ids) - 1}")
    atomic_write_text(out / SWEEP_FILE, json.dumps(jsonable({
        "name": sweep.name, "source": sweep.source, "description": sweep.description,
        "base_dir": str(sweep.base_dir), "base": sweep.base,
        "runs": {ids[i]: sweep.runs[i] for i in range(len(ids))}}), indent=1) + "\n")
    todo, skipped = [], 0
    for i in chosen:
        run_dir = out / "runs" / ids[i]
        marker = read_marker(run_dir)
        if (marker is not None and marker.get("params") == jsonable(dict(sweep.runs[i]))
                and (marker["status"] == "ok" or not retry_failed)):
            skipped += 1
            continue
        todo.append({"id": ids[i], "params": dict(sweep.runs[i]), "base": dict(sweep.base),
                     "base_dir": str(sweep.base_dir), "run_dir": str(run_dir),
                     "name": sweep.name, "injury": sweep.injury})
    fn = runner or run_one
    local_pool = bool(todo) and workers > 1 and scheduler is None and client is None
    pool = _pool(workers) if local_pool else None  # before the bar's thread exists
    bar = _bar(len(chosen), skipped, progress, sweep.name)
    try:
        if not todo:
            pass
        elif pool is not None:
            _run_pool(pool, fn, todo, bar)
        elif scheduler is not None or client is not None:
            _run_dask(fn, todo, bar, scheduler, client)
        else:
            for task in todo:
                fn(task)
                bar.update(1)
    finally:
        bar.close()
        if pool is not None:
            pool.shutdown(wait=True, cancel_futures=True)
    csv, parquet, failed = write_summary(out, [ids[i] for i in chosen])
    missing = [ids[i] for i in chosen if read_marker(out / "runs" / ids[i]) is None]
    return SweepReport(out, len(chosen), len(todo), skipped, failed, missing, csv, parquet,
                       time.perf_counter() - start)


def _bar(total: int, done: int, enabled: bool, name: str) -> Any:
    from tqdm import tqdm

    return tqdm(total=total, initial=done, disable=not enabled, desc=f"sweep {name}",
                unit="run", dynamic_ncols=True)


#: What a run imports (the compiled core and its channels, the criteria, the CSV writer):
#: imported once before the workers start, not once in each (0.4 s a worker). No SciPy
#: signal or stats: a run no longer imports them (the CFC filters load SciPy's compiled
#: lfilter alone), and they cost the pool's start 0.9 s.
PRELOAD = ("pinneck.physics.scenario", "pinneck.apps.sweep", "pinneck.apps.sweep.run",
           "pinneck.analysis.injury", "pinneck.analysis.injury.report", "pinneck.physics.core",
           "pinneck.physics.core_channels", "pinneck.analysis.injury.hic_search",
           "pinneck.io.csvformat", "pinneck._core")


def _pool(workers: int) -> ProcessPoolExecutor:
    """A pool of ``workers`` processes, started now, that have imported :data:`PRELOAD`.

    They fork from this process when it runs no other thread (instant; the imports done
    here are inherited), else from a clean single-threaded forkserver that imported them.
    """
    import importlib
    import multiprocessing as mp
    import os
    import threading

    methods = mp.get_all_start_methods()
    ctx: Any
    if "fork" in methods and threading.active_count() == 1:
        for name in PRELOAD:
            try:
                importlib.import_module(name)
            except ImportError:  # e.g. no compiled core: the runs fall back
                pass
        ctx = mp.get_context("fork")
    else:
        ctx = mp.get_context("forkserver" if "forkserver" in methods else "spawn")
        if "forkserver" in methods:
            ctx.set_forkserver_preload(list(PRELOAD))
    pool = ProcessPoolExecutor(max_workers=workers, mp_context=ctx)
    pool.submit(os.getpid).result()  # start the workers now
    return pool


#: What the summary imports (:func:`~pinneck.apps.sweep.summary.write_summary`): imported by
#: this process while the workers run, not after them (0.3-0.5 s).
SUMMARY_IMPORTS = ("pandas", "pyarrow.parquet")


def _run_pool(pool: ProcessPoolExecutor, fn: Callable, todo: list[dict], bar: Any) -> None:
    import importlib

    pending = {pool.submit(fn, task) for task in todo}
    for name in SUMMARY_IMPORTS:
        try:
            importlib.import_module(name)
        except ImportError:  # pyarrow is optional (write_summary warns)
            pass
    while pending:
        done, pending = wait(pending, return_when=FIRST_COMPLETED)
        for fut in done:
            fut.result()  # run_one records its own errors; this raises on a crash
            bar.update(1)


def _run_dask(fn: Callable, todo: list[dict], bar: Any, scheduler: str | None,
              client: Any) -> None:
    try:
        from distributed import Client, as_completed
    except ImportError as exc:  # pragma: no cover - optional dependency
        raise InputError("sweep", "scheduler", scheduler, "dask distributed installed "
                         "(pip install distributed)") from exc
    own = client is None
    if own:
        client = Client(scheduler)
    try:
        stamp = uuid.uuid4().hex[:8]  # unique keys: a retry must not reuse an old future
        futures = client.map(fn, todo, pure=False,
                             key=[f"pinneck-{t['name']}-{t['id']}-{stamp}" for t in todo])
        for fut in as_completed(futures):
            fut.result()
            bar.update(1)
    finally:
        if own:
            client.close()
