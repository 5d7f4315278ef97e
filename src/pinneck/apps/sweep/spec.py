"""The sweep specification: a base scenario plus the parameter table of every run.

:class:`Sweep` holds the runs; :func:`grid` and :func:`monte_carlo` build them (a full grid or
a seeded random sample); :func:`set_dotted`, :func:`apply_parameters` and
:func:`sweep_tissue` turn one run's parameters into its scenario dict and scaled tissue set;
:func:`load_sweep` and :func:`sweep_from_dict` read a spec file (see ``docs/sweeps.md``).
"""

from __future__ import annotations

import copy
import itertools
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from pinneck.exceptions import InputError
from pinneck.io.tomlfile import parse_toml_file, read_toml

TISSUE_PREFIX = "tissue_scale."
_TISSUE_PARAMS = {"k0": ("k0",), "k1": ("k1",), "c0": ("c0",), "c1": ("c1",),
                  "xmin": ("xmin",), "xmax": ("xmax",), "k": ("k0", "k1"), "c": ("c0", "c1")}
_MUSCLE_PARAMS = ("kp", "kd", "max_moment")  # tissue_scale.muscles.<parameter>
_DISTRIBUTIONS = ("uniform", "loguniform", "normal", "lognormal", "choice")
_MODES = ("grid", "monte_carlo", "list")


@dataclass(frozen=True)
class Sweep:
    """A base scenario and the parameters of every run.

    Attributes:
        name: Sweep name.
        base: The base scenario as a TOML dict (overrides already applied).
        base_dir: Folder that relative paths of the base scenario are relative to.
        runs: One parameter table per run (dotted key -> value).
        source: Where the sweep came from (spec file or ``"<api>"``).
        injury: Evaluate injury criteria of every run (if :mod:`pinneck.analysis.injury` has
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
    """Set ``data[a][b][c] = value`` for ``key = "a.b.c"``, creating tables as needed.

    A number indexes an array of tables: ``contacts.surface.0.backset`` is the first
    ``[[contacts.surface]]``'s backset.
    """
    parts = key.split(".")
    node: Any = data
    for i, part in enumerate(parts):
        last = i == len(parts) - 1
        if isinstance(node, list):
            if not (part.isdigit() and int(part) < len(node)):
                raise InputError("sweep", key, value, f"an index 0 to {len(node) - 1} into "
                                 f"{'.'.join(parts[:i])} (an array of {len(node)} tables)")
            if last:
                node[int(part)] = value
                return
            node = node[int(part)]
            continue
        if last:
            node[part] = value
            return
        nxt = node.get(part)
        if nxt is None:
            nxt = node[part] = {}
        elif not isinstance(nxt, dict | list):
            raise InputError("sweep", key, value, f"a path into tables ({'.'.join(parts[:i + 1])}"
                             f" is {nxt!r}, not a table)")
        node = nxt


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


def sweep_tissue(tissue: Any, model: Any, scales: Mapping[str, float]) -> Any:
    """A copy of a tissue set with parameters multiplied by factors, validated.

    Args:
        tissue: :class:`pinneck.physics.tissue.TissueSet`.
        model: :class:`pinneck.occupant.model.NeckModel` (its joints are what ``*`` expands to).
        scales: ``joint.component.parameter`` -> factor (``*`` wildcards; parameter groups
            ``k`` and ``c``), or ``muscles.<parameter>`` -> factor.

    Returns:
        A new TissueSet (:func:`pinneck.physics.tissue.scale_tissue`) whose joints table holds every
        value of the model's joints explicitly; its defaults are unchanged.

    Raises:
        InputError: A spec that names no parameter, joint or free component of the model.
    """
    from pinneck.physics.tissue import scale_tissue

    muscles: dict[str, float] = {}
    stops: list[tuple[str, str, tuple[str, ...], float]] = []
    for spec, factor in scales.items():
        if spec.count(".") == 1:  # muscles.<parameter>
            pname = spec.split(".")[1]
            if pname not in _MUSCLE_PARAMS:
                raise InputError("sweep", TISSUE_PREFIX + spec, pname,
                                 "a muscle parameter among " + ", ".join(_MUSCLE_PARAMS))
            if tissue.muscles is None:
                raise InputError("sweep", TISSUE_PREFIX + spec, None,
                                 f"a tissue set with [muscles] ({tissue.source} has none)")
            muscles[pname] = muscles.get(pname, 1.0) * factor
            continue
        jname, comp, pname = spec.split(".")
        if pname not in _TISSUE_PARAMS:
            raise InputError("sweep", TISSUE_PREFIX + spec, pname,
                             "a parameter among " + ", ".join(_TISSUE_PARAMS))
        conns = [c for c in model.connections if jname in ("*", c.name)]
        if not conns:
            raise InputError("sweep", TISSUE_PREFIX + spec, jname, "a joint of the model: " +
                             ", ".join(c.name for c in model.connections) + " or *")
        if not any(comp in ("*", k) for c in conns for k in c.components):
            raise InputError("sweep", TISSUE_PREFIX + spec, comp,
                             "a free component of the joint(s), or *")
        stops.append((jname, comp, _TISSUE_PARAMS[pname], factor))

    def factor_of(joint: str | None, comp: str, name: str) -> float:
        out = 1.0
        for jname, c, names, f in stops:
            if joint is not None and jname in ("*", joint) and c in ("*", comp) and name in names:
                out *= f
        return out

    explicit = [(c.name, k) for c in model.connections for k in c.components]
    return scale_tissue(tissue, factor_of, explicit=explicit, muscles=muscles,
                        provenance={"sweep_scales": dict(scales)})


def load_sweep(path: str | Path) -> Sweep:
    """Read a sweep spec (TOML; see ``docs/sweeps.md``).

    Raises:
        InputError: A bad key or value; the message names the file and the key.
    """
    p = Path(path)
    data = read_toml(p, source="sweep", key="file")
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
    base = parse_toml_file(spath)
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
