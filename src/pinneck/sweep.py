"""Parameter sweeps: many runs of one scenario with some of its keys changed.

A sweep is a base scenario (a TOML file, or a parsed dict) plus a list of runs, each a table
of *parameters*: dotted paths into the scenario's TOML dict (``excitation.x.peak_g``,
``integration.rtol``, ``model.lock``) with their values, or tissue scale factors
``tissue_scale.<joint>.<component>.<parameter>`` (``*`` for every joint or every component;
parameter ``k0 k1 c0 c1 xmin xmax``, or ``k`` for k0 and k1, ``c`` for c0 and c1), or
``tissue_scale.muscles.<kp|kd|max_moment>`` for the postural muscles. A scaled tissue set is
written into the run's folder (``tissue.toml``) and used for that run.

The runs come from a spec file (see ``docs/sweeps.md``): a full grid, a seeded Monte Carlo
sample, or an explicit list. They run on a local process pool (or in-process with one
worker) or on a Dask distributed cluster. Each run writes ``DIR/runs/<id>/`` (via
:meth:`pinneck.results.Result.save`) and, last and atomically, a completion marker
``run.json`` holding its parameters and peaks; a failed run writes ``failed.json`` with its
error instead and does not stop the others. A rerun skips the runs whose marker matches
their parameters, so a killed sweep resumes where it stopped. The summary (``summary.csv``
and ``summary.parquet``) has one row per run: id, status, parameters, peaks and, when
:mod:`pinneck.injury` is installed, injury criteria.
"""

from __future__ import annotations

import copy
import itertools
import json
import math
import shutil
import time
import tomllib
import traceback
import uuid
import warnings
from collections.abc import Callable, Iterable, Mapping, Sequence
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np

from pinneck.exceptions import InputError
from pinneck.results import atomic_write_text
from pinneck.seed_tables import STANDARD_GRAVITY

#: Marker written last (atomically) by a finished run; its presence means "done".
DONE_FILE = "run.json"
#: Written by a run that raised; the run counts as finished (with an error) unless retried.
FAILED_FILE = "failed.json"
#: The sweep's description, written at the top of the output folder.
SWEEP_FILE = "sweep.json"
TISSUE_PREFIX = "tissue_scale."
_TISSUE_PARAMS = {"k0": ("k0",), "k1": ("k1",), "c0": ("c0",), "c1": ("c1",),
                  "xmin": ("xmin",), "xmax": ("xmax",), "k": ("k0", "k1"), "c": ("c0", "c1")}
_MUSCLE_PARAMS = ("kp", "kd", "max_moment")  # tissue_scale.muscles.<parameter>
_DISTRIBUTIONS = ("uniform", "loguniform", "normal", "lognormal", "choice")
_MODES = ("grid", "monte_carlo", "list")
_G = STANDARD_GRAVITY  # [m/s²]


@dataclass(frozen=True)
class Sweep:
    """A base scenario and the parameters of every run.

    Attributes:
        name: Sweep name.
        base: The base scenario as a TOML dict (overrides already applied).
        base_dir: Folder that relative paths of the base scenario are relative to.
        runs: One parameter table per run (dotted key -> value).
        source: Where the sweep came from (spec file or ``"<api>"``).
        injury: Evaluate injury criteria of every run (if :mod:`pinneck.injury` has
            ``evaluate_results_dir``).
        description: Free text.
    """

    name: str
    base: Mapping[str, Any]
    base_dir: Path
    runs: tuple[Mapping[str, Any], ...]
    source: str = "<api>"
    injury: bool = True
    description: str = ""

    def run_ids(self) -> list[str]:
        """Identifiers of the runs (zero-padded indices), in order."""
        width = max(5, len(str(len(self.runs) - 1)))
        return [f"{i:0{width}d}" for i in range(len(self.runs))]

    def parameter_names(self) -> list[str]:
        """Every parameter key used by some run, in first-seen order."""
        return list(dict.fromkeys(k for r in self.runs for k in r))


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
# Building the runs


def grid(parameters: Mapping[str, Sequence[Any]]) -> list[dict[str, Any]]:
    """Every combination of the values (the last key varies fastest).

    Args:
        parameters: Key -> list of values.
    """
    keys = list(parameters)
    return [dict(zip(keys, combo, strict=True))
            for combo in itertools.product(*(list(parameters[k]) for k in keys))]


def monte_carlo(parameters: Mapping[str, Any], samples: int, seed: int,
                *, source: str = "sweep") -> list[dict[str, Any]]:
    """A seeded random sample: each key drawn independently from its distribution.

    Args:
        parameters: Key -> distribution: ``{uniform = [lo, hi]}``, ``{loguniform = [lo,
            hi]}``, ``{normal = [mean, sd]}``, ``{lognormal = [mu, sigma]}`` (of the log),
            ``{choice = [a, b, ...]}``, a plain list (a choice) or a constant.
        samples: Number of runs.
        seed: Seed of :func:`numpy.random.default_rng` (same seed, same runs).
        source: Name used in error messages.
    """
    if isinstance(samples, bool) or not isinstance(samples, int) or samples < 1:
        raise InputError(source, "sweep.samples", samples, "a positive integer")
    rng = np.random.default_rng(seed)
    columns: dict[str, list[Any]] = {}
    for key, dist in parameters.items():
        columns[key] = _draw(source, key, dist, samples, rng)
    return [{k: columns[k][i] for k in columns} for i in range(samples)]


def _draw(source: str, key: str, dist: Any, n: int, rng: np.random.Generator) -> list[Any]:
    where = f"parameters.{key}"
    if isinstance(dist, list):
        dist = {"choice": dist}
    if not isinstance(dist, Mapping):
        return [dist] * n  # a constant
    if len(dist) != 1 or next(iter(dist)) not in _DISTRIBUTIONS:
        raise InputError(source, where, dict(dist), "one of " + ", ".join(
            f"{{{d} = [...]}}" for d in _DISTRIBUTIONS) + ", a list or a constant")
    kind, args = next(iter(dist.items()))
    if kind == "choice":
        if not isinstance(args, list) or not args:
            raise InputError(source, f"{where}.choice", args, "a non-empty list")
        return [args[int(i)] for i in rng.integers(0, len(args), n)]
    if (not isinstance(args, list) or len(args) != 2 or not all(
            isinstance(a, int | float) and not isinstance(a, bool) and math.isfinite(a)
            for a in args)):
        raise InputError(source, f"{where}.{kind}", args, "a list of two finite numbers")
    a, b = float(args[0]), float(args[1])
    if kind == "uniform":
        if not a <= b:
            raise InputError(source, f"{where}.uniform", args, "[low, high] with low <= high")
        return [float(x) for x in rng.uniform(a, b, n)]
    if kind == "loguniform":
        if not 0 < a <= b:
            raise InputError(source, f"{where}.loguniform", args, "[low, high], 0 < low <= high")
        return [float(x) for x in np.exp(rng.uniform(math.log(a), math.log(b), n))]
    if b < 0:
        raise InputError(source, f"{where}.{kind}", args, "[mean, standard deviation >= 0]")
    draws = rng.normal(a, b, n)
    return [float(x) for x in (np.exp(draws) if kind == "lognormal" else draws)]


def _grid_values(source: str, key: str, value: Any) -> list[Any]:
    if isinstance(value, list):
        if not value:
            raise InputError(source, f"parameters.{key}", value, "a non-empty list")
        return value
    if isinstance(value, Mapping) and len(value) == 1 and next(iter(value)) in (
            "linspace", "geomspace"):
        kind, args = next(iter(value.items()))
        if (not isinstance(args, list) or len(args) != 3 or isinstance(args[2], bool)
                or not isinstance(args[2], int) or args[2] < 1):
            raise InputError(source, f"parameters.{key}.{kind}", args,
                             "[start, stop, count] with count a positive integer")
        fn = np.linspace if kind == "linspace" else np.geomspace
        try:
            return [float(x) for x in fn(float(args[0]), float(args[1]), args[2])]
        except (TypeError, ValueError) as exc:
            raise InputError(source, f"parameters.{key}.{kind}", args, str(exc)) from None
    return [value]


def set_dotted(data: dict[str, Any], key: str, value: Any) -> None:
    """Set ``data[a][b][c] = value`` for ``key = "a.b.c"``, creating tables as needed."""
    parts = key.split(".")
    node = data
    for i, part in enumerate(parts[:-1]):
        nxt = node.get(part)
        if nxt is None:
            nxt = node[part] = {}
        elif not isinstance(nxt, dict):
            raise InputError("sweep", key, value, f"a path into tables ({'.'.join(parts[:i + 1])}"
                             f" is {nxt!r}, not a table)")
        node = nxt
    node[parts[-1]] = value


def apply_parameters(base: Mapping[str, Any], params: Mapping[str, Any]) -> tuple[
        dict[str, Any], dict[str, float]]:
    """The scenario dict of one run, and its tissue scale factors.

    Args:
        base: Base scenario (TOML dict); not modified.
        params: Dotted key -> value; ``tissue_scale.*`` keys are returned separately.

    Returns:
        (scenario dict, {``joint.component.parameter``: factor}).
    """
    data = copy.deepcopy(dict(base))
    scales: dict[str, float] = {}
    for key, value in params.items():
        if key.startswith(TISSUE_PREFIX):
            rest = key[len(TISSUE_PREFIX):]
            if rest.count(".") != 2 and not (rest.startswith("muscles.")
                                             and rest.count(".") == 1):
                raise InputError("sweep", key, value, "tissue_scale.<joint>.<component>."
                                 "<parameter> (joint and component may be *) or "
                                 "tissue_scale.muscles.<kp|kd|max_moment>")
            if (isinstance(value, bool) or not isinstance(value, int | float)
                    or not math.isfinite(value)):
                raise InputError("sweep", key, value, "a finite scale factor")
            scales[rest] = float(value)
        else:
            set_dotted(data, key, value)
    return data, scales


def scale_tissue(tissue: Any, model: Any, scales: Mapping[str, float]) -> Any:
    """A copy of a tissue set with parameters multiplied by factors, validated.

    Args:
        tissue: :class:`pinneck.tissue.TissueSet`.
        model: :class:`pinneck.model.NeckModel` (its joints are what ``*`` expands to).
        scales: ``joint.component.parameter`` -> factor (``*`` wildcards; parameter groups
            ``k`` and ``c``).

    Returns:
        A new TissueSet whose joints table holds every scaled value explicitly.
    """
    from pinneck.tissue import tissue_from_dict

    joints: dict[str, dict[str, Any]] = {j: dict(c) for j, c in tissue.joints.items()}
    muscles = tissue.muscles
    for spec, factor in scales.items():
        if spec.count(".") == 1:  # muscles.<parameter>
            pname = spec.split(".")[1]
            if pname not in _MUSCLE_PARAMS:
                raise InputError("sweep", TISSUE_PREFIX + spec, pname,
                                 "a muscle parameter among " + ", ".join(_MUSCLE_PARAMS))
            if muscles is None:
                raise InputError("sweep", TISSUE_PREFIX + spec, None,
                                 f"a tissue set with [muscles] ({tissue.source} has none)")
            muscles = replace(muscles, **{pname: getattr(muscles, pname) * factor})
            continue
        jname, comp, pname = spec.split(".")
        if pname not in _TISSUE_PARAMS:
            raise InputError("sweep", TISSUE_PREFIX + spec, pname,
                             "a parameter among " + ", ".join(_TISSUE_PARAMS))
        conns = [c for c in model.connections if jname in ("*", c.name)]
        if not conns:
            raise InputError("sweep", TISSUE_PREFIX + spec, jname, "a joint of the model: " +
                             ", ".join(c.name for c in model.connections) + " or *")
        hits = 0
        for c in conns:
            for k in c.components:
                if comp not in ("*", k):
                    continue
                p = joints.get(c.name, {}).get(k) or tissue.params(c.name, k)
                p = replace(p, **{n: getattr(p, n) * factor for n in _TISSUE_PARAMS[pname]})
                joints.setdefault(c.name, {})[k] = p
                hits += 1
        if not hits:
            raise InputError("sweep", TISSUE_PREFIX + spec, comp,
                             "a free component of the joint(s), or *")
    scaled = replace(tissue, joints=joints, name=f"{tissue.name}_scaled", muscles=muscles,
                     provenance={**tissue.provenance, "sweep_scales": dict(scales)})
    text = scaled.to_toml()  # round trip through the file format: validated like a file
    return tissue_from_dict(tomllib.loads(text), source=str(tissue.source))


def load_sweep(path: str | Path) -> Sweep:
    """Read a sweep spec (TOML; see ``docs/sweeps.md``).

    Raises:
        InputError: A bad key or value; the message names the file and the key.
    """
    p = Path(path)
    if not p.is_file():
        raise InputError("sweep", "file", str(p), "an existing TOML file")
    try:
        data = tomllib.loads(p.read_text())
    except tomllib.TOMLDecodeError as exc:
        raise InputError(p, None, "invalid TOML", str(exc)) from None
    return sweep_from_dict(data, source=str(p), base_dir=p.parent.resolve())


def sweep_from_dict(data: Mapping[str, Any], *, source: str = "<dict>",
                    base_dir: Path | None = None) -> Sweep:
    """Build a :class:`Sweep` from a parsed spec (see :func:`load_sweep`)."""
    base_dir = base_dir or Path.cwd()
    for key in data:
        if key not in ("sweep", "overrides", "parameters", "runs"):
            raise InputError(source, key, key, "tables sweep, overrides, parameters, runs")
    head = data.get("sweep", {})
    allowed = {"name", "description", "scenario", "mode", "samples", "seed", "injury"}
    for key in head:
        if key not in allowed:
            raise InputError(source, f"sweep.{key}", key, "keys " + ", ".join(sorted(allowed)))
    scen = head.get("scenario")
    if not isinstance(scen, str) or not scen:
        raise InputError(source, "sweep.scenario", scen, "the base scenario TOML file (path)")
    spath = Path(scen) if Path(scen).is_absolute() else base_dir / scen
    if not spath.is_file():
        raise InputError(source, "sweep.scenario", scen, f"an existing file (looked for {spath})")
    try:
        base = tomllib.loads(spath.read_text())
    except tomllib.TOMLDecodeError as exc:
        raise InputError(spath, None, "invalid TOML", str(exc)) from None
    overrides = data.get("overrides", {})
    if not isinstance(overrides, Mapping):
        raise InputError(source, "overrides", overrides, "a table of dotted keys")
    base, _ = apply_parameters(base, {k: v for k, v in _flatten(overrides).items()})
    mode = head.get("mode", "grid")
    if mode not in _MODES:
        raise InputError(source, "sweep.mode", mode, "one of " + ", ".join(_MODES))
    params = data.get("parameters", {})
    if not isinstance(params, Mapping):
        raise InputError(source, "parameters", params, "a table: dotted key -> values")
    params = _flatten(params)
    if mode == "grid":
        runs = grid({k: _grid_values(source, k, v) for k, v in params.items()})
    elif mode == "monte_carlo":
        seed = head.get("seed", 0)
        if isinstance(seed, bool) or not isinstance(seed, int):
            raise InputError(source, "sweep.seed", seed, "an integer")
        runs = monte_carlo(params, head.get("samples", 0), seed, source=source)
    else:
        listed = data.get("runs", [])
        if not isinstance(listed, list) or not all(isinstance(r, Mapping) for r in listed):
            raise InputError(source, "runs", listed, "an array of tables ([[runs]])")
        runs = [_flatten(r) for r in listed]
    if not runs:
        raise InputError(source, "parameters", {}, "at least one run")
    injury = head.get("injury", True)
    if not isinstance(injury, bool):
        raise InputError(source, "sweep.injury", injury, "true or false")
    return Sweep(str(head.get("name", Path(source).stem)), base, spath.parent.resolve(),
                 tuple(runs), source, injury, str(head.get("description", "")))


def _flatten(table: Mapping[str, Any], prefix: str = "") -> dict[str, Any]:
    """``{"a": {"b": 1}}`` -> ``{"a.b": 1}``.

    A key that already holds dots (a quoted TOML key, ``"excitation.x" = {...}``) is a path
    whose value is set as a whole: a table there *replaces* the scenario's table, whereas
    nested tables (``[overrides.excitation.x]``) merge key by key.
    """
    out: dict[str, Any] = {}
    for k, v in table.items():
        key = f"{prefix}{k}"
        if "." not in k and isinstance(v, Mapping) and not (len(v) == 1 and next(iter(v)) in (
                *_DISTRIBUTIONS, "linspace", "geomspace")):
            out.update(_flatten(v, key + "."))
        else:
            out[key] = v
    return out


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
    out["head_acc_peak_g"] = norm_max("head", "acc") / _G
    for quantity, unit in (("force", "N"), ("moment", "Nm")):
        key = f"c1_head.{quantity}.x"
        if key in result.channels:
            out[f"upper_neck_{quantity}_peak_{unit}"] = norm_max("c1_head", quantity)
    return out


def injury_values(run_dir: Path) -> dict[str, Any]:
    """Scalar injury criteria of a results folder (HIC15, Nij, BrIC, ...), if available.

    Uses ``pinneck.injury.evaluate_results_dir`` when it exists; returns ``{}`` otherwise.
    """
    try:
        from pinneck.injury import evaluate_results_dir
    except ImportError:
        return {}
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        report = evaluate_results_dir(run_dir)
    out: dict[str, Any] = {}
    for name, crit in (report.get("criteria") or {}).items():
        value = crit.get("value") if isinstance(crit, Mapping) else None
        if isinstance(value, int | float) and not isinstance(value, bool):
            out[f"injury.{name}"] = float(value)
    return out


def run_one(task: Mapping[str, Any]) -> dict[str, Any]:
    """Execute one run of a sweep and write its folder; never raises for a run's error.

    Args:
        task: ``id``, ``params``, ``base``, ``base_dir``, ``run_dir``, ``name``, ``injury``
            (as built by :func:`run_sweep`).

    Returns:
        The run's summary row (``status`` ``"ok"`` or ``"failed"``).
    """
    from pinneck.scenario import scenario_from_dict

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
            from pinneck.tissue import load_tissue

            scaled = scale_tissue(scenario.tissue, scenario.model, scales)
            path = run_dir / "tissue.toml"
            atomic_write_text(path, scaled.to_toml() + "\n")
            raw = copy.deepcopy(dict(scenario.raw))
            raw.setdefault("tissue", {})["file"] = str(path)
            scenario = replace(scenario, tissue=load_tissue(path), raw=raw)
        result = scenario.run()
        result.save(run_dir)
        row["peaks"] = peaks(result)
        info = result.meta.get("integration", {})
        row["nfev"] = int(info.get("nfev", 0))
        row["integration_wall_s"] = float(info.get("wall_time_s", math.nan))
        if task.get("injury", True):
            try:
                row["injury"] = injury_values(run_dir)
            except Exception as exc:  # the criteria are optional: record, do not fail
                row["injury_error"] = f"{type(exc).__name__}: {exc}"
    except Exception as exc:  # any failure of this run is recorded, the sweep goes on
        row.update(status="failed", error=f"{type(exc).__name__}: {exc}",
                   traceback=traceback.format_exc(limit=8))
    row["wall_s"] = time.perf_counter() - start
    marker = DONE_FILE if row["status"] == "ok" else FAILED_FILE
    atomic_write_text(run_dir / marker, json.dumps(_jsonable(row), indent=1) + "\n")
    return row


def _jsonable(obj: Any) -> Any:
    if isinstance(obj, Mapping):
        return {str(k): _jsonable(v) for k, v in obj.items()}
    if isinstance(obj, list | tuple):
        return [_jsonable(v) for v in obj]
    if isinstance(obj, np.generic):
        return obj.item()
    if isinstance(obj, float) and not math.isfinite(obj):
        return str(obj)
    return obj


def read_marker(run_dir: Path) -> dict[str, Any] | None:
    """The finished run's row (from ``run.json`` or ``failed.json``), or None."""
    for name in (DONE_FILE, FAILED_FILE):
        path = run_dir / name
        if path.is_file():
            try:
                return json.loads(path.read_text())
            except (OSError, ValueError):
                return None  # unreadable marker: treat as unfinished
    return None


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
    atomic_write_text(out / SWEEP_FILE, json.dumps(_jsonable({
        "name": sweep.name, "source": sweep.source, "description": sweep.description,
        "base_dir": str(sweep.base_dir), "base": sweep.base,
        "runs": {ids[i]: sweep.runs[i] for i in range(len(ids))}}), indent=1) + "\n")
    todo, skipped = [], 0
    for i in chosen:
        run_dir = out / "runs" / ids[i]
        marker = read_marker(run_dir)
        if (marker is not None and marker.get("params") == _jsonable(dict(sweep.runs[i]))
                and (marker["status"] == "ok" or not retry_failed)):
            skipped += 1
            continue
        todo.append({"id": ids[i], "params": dict(sweep.runs[i]), "base": dict(sweep.base),
                     "base_dir": str(sweep.base_dir), "run_dir": str(run_dir),
                     "name": sweep.name, "injury": sweep.injury})
    fn = runner or run_one
    bar = _bar(len(chosen), skipped, progress, sweep.name)
    try:
        if not todo:
            pass
        elif scheduler is not None or client is not None:
            _run_dask(fn, todo, bar, scheduler, client)
        elif workers == 1:
            for task in todo:
                fn(task)
                bar.update(1)
        else:
            _run_pool(fn, todo, bar, workers)
    finally:
        bar.close()
    csv, parquet, failed = write_summary(out, [ids[i] for i in chosen])
    missing = [ids[i] for i in chosen if read_marker(out / "runs" / ids[i]) is None]
    return SweepReport(out, len(chosen), len(todo), skipped, failed, missing, csv, parquet,
                       time.perf_counter() - start)


def _bar(total: int, done: int, enabled: bool, name: str) -> Any:
    from tqdm import tqdm

    return tqdm(total=total, initial=done, disable=not enabled, desc=f"sweep {name}",
                unit="run", dynamic_ncols=True)


def _run_pool(fn: Callable, todo: list[dict], bar: Any, workers: int) -> None:
    import multiprocessing as mp

    # forkserver: workers fork from a clean, single-threaded server that imported pinneck
    # once (no inherited BLAS threads or Pinocchio state; faster start than spawn)
    ctx = mp.get_context("forkserver")
    ctx.set_forkserver_preload(["pinneck.scenario", "pinneck.sweep", "pinneck.injury"])
    with ProcessPoolExecutor(max_workers=workers, mp_context=ctx) as ex:
        pending = {ex.submit(fn, task) for task in todo}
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


def collect_rows(out: str | Path, ids: Sequence[str] | None = None) -> list[dict[str, Any]]:
    """Flat summary rows of the runs of an output folder, from their markers.

    Parameter columns keep their dotted keys; runs without a marker have status "missing".
    """
    runs = Path(out) / "runs"
    names = list(ids) if ids is not None else sorted(p.name for p in runs.iterdir()
                                                      if p.is_dir())
    rows = []
    for rid in names:
        marker = read_marker(runs / rid)
        if marker is None:
            rows.append({"run_id": rid, "status": "missing"})
            continue
        row = {"run_id": rid, "status": marker.get("status"), "error": marker.get("error", "")}
        row.update(marker.get("params", {}))
        row.update(marker.get("peaks", {}))
        row.update(marker.get("injury", {}))
        for key in ("nfev", "integration_wall_s", "wall_s", "injury_error"):
            if key in marker:
                row[key] = marker[key]
        rows.append(row)
    return rows


def write_summary(out: str | Path, ids: Sequence[str] | None = None) -> tuple[
        Path, Path | None, list[str]]:
    """Write ``summary.csv`` and ``summary.parquet`` from the runs' markers.

    Returns:
        (CSV path, Parquet path or None if pyarrow is missing, ids of failed runs).
    """
    import pandas as pd

    out = Path(out)
    rows = collect_rows(out, ids)
    frame = pd.DataFrame(rows)
    for col in frame.columns:  # mixed-type parameter columns (e.g. lock names) as text
        if frame[col].dtype == object and col not in ("run_id", "status", "error"):
            kinds = {type(v) for v in frame[col] if v is not None and v == v}
            if len(kinds) > 1:
                frame[col] = frame[col].astype(str)
    csv = out / "summary.csv"
    atomic_write_text(csv, frame.to_csv(index=False))
    target = out / "summary.parquet"
    parquet: Path | None = target
    try:
        tmp = out / ".summary.parquet.tmp"
        frame.to_parquet(tmp, index=False)
        tmp.replace(target)
    except ImportError:
        warnings.warn("pyarrow is not installed: summary.parquet not written", stacklevel=2)
        parquet = None
    failed = [r["run_id"] for r in rows if r.get("status") == "failed"]
    return csv, parquet, failed
