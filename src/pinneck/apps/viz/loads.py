"""Loads on the model over time, for colouring: joint load / tolerance, head resultant acceleration.

The joint ratio at each time is the largest, over the tolerance table's entries for that joint,
of the load in the entry's direction divided by its limit: the loads are the negated joint-load
channels (SAE J211/1: the load the upper body exerts on the lower one), filtered at CFC 600 when
the sample rate allows, exactly as ``pinneck injury`` computes its joint-load margins (whose peaks
these ratios reach). Joints without a tolerance have no ratio (drawn neutral, said in the legend).
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass

import numpy as np

from pinneck.analysis.injury.channels import Channels
from pinneck.analysis.injury.tolerances import ToleranceTable, joint_load_margins, load_tolerances
from pinneck.apps.viz.results import Run
from pinneck.occupant.seed_tables import STANDARD_GRAVITY

#: Load-ratio colour stops: (ratio, RGB). Grey at no load, yellow at half, red at the tolerance,
#: purple beyond 1.5.
RATIO_STOPS: tuple[tuple[float, tuple[float, float, float]], ...] = (
    (0.0, (0.72, 0.76, 0.82)), (0.5, (1.0, 0.83, 0.2)), (1.0, (0.86, 0.1, 0.1)),
    (1.5, (0.42, 0.0, 0.4)))
RATIO_MAX = 1.5
#: Head colour stops by acceleration as a fraction of the scale's top: skin to orange to red.
HEAD_STOPS: tuple[tuple[float, tuple[float, float, float]], ...] = (
    (0.0, (0.93, 0.76, 0.64)), (0.5, (1.0, 0.55, 0.25)), (1.0, (0.75, 0.05, 0.1)))


@dataclass
class Loads:
    """Colouring data of one run.

    Attributes:
        time: Sample times of the ratios and head acceleration [s] (the finest time base).
        ratios: Joint name -> load / tolerance at each time [-] (tabulated joints only).
        peaks: Joint name -> (peak ratio, time [s], "component direction") as ``pinneck injury``.
        head_g: Head mass-centre resultant acceleration at each time [g], or ``None``.
        source: The tolerance table's file.
        components: Joint name -> the load components it has a tolerance of (and channels).
    """

    time: np.ndarray
    ratios: dict[str, np.ndarray]
    peaks: dict[str, tuple[float, float, str]]
    head_g: np.ndarray | None
    source: str
    components: dict[str, tuple[str, ...]]


def run_loads(run: Run, table: ToleranceTable | None = None) -> Loads:
    """Joint load ratios and head acceleration of a run (see the module docstring).

    The channels come as ``pinneck injury`` takes them (:class:`pinneck.analysis.injury.channels.
    Channels`): on the finest time base that holds them (the 10 kHz high-rate channels of
    ``pinneck run``), filtered at CFC 600 (loads) and CFC 1000 (head) when the rate allows.
    """
    table = load_tolerances() if table is None else table
    channels = Channels(run.result, apply_filter=True)
    entries = [(tol, f"{tol.joint}.{tol.component.replace('_', '.')}") for tol in table.entries]
    names = list(dict.fromkeys(n for _, n in entries if run.has(n)))
    ratios: dict[str, np.ndarray] = {}
    components: dict[str, tuple[str, ...]] = {}
    series: dict[str, dict[str, np.ndarray]] = {}
    time = run.time
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # a coarse run: unfiltered, as pinneck injury says
        if names:
            time, data, _, _ = channels.get(names, "neck_load")
            for tol, name in entries:
                if name not in names:
                    continue
                x = -data[:, names.index(name)]  # SAE J211/1: the load on the lower body
                series.setdefault(tol.joint, {})[tol.component] = x
                comps = components.setdefault(tol.joint, ())
                if tol.component not in comps:
                    components[tol.joint] = (*comps, tol.component)
                for sign, limit in ((1.0, tol.positive), (-1.0, tol.negative)):
                    if limit is not None:
                        r = np.maximum(sign * x, 0.0) / limit
                        ratios[tol.joint] = np.maximum(ratios.get(tol.joint, r), r)
        head = [f"head.acc.{a}" for a in "xyz"]
        head_g = None
        if all(run.has(n) for n in head):
            t_head, acc, _, _ = channels.get(head, "head_acceleration")
            head_g = np.linalg.norm(acc, axis=1) / STANDARD_GRAVITY
            if not names:
                time = t_head
            elif t_head.shape != time.shape or not np.array_equal(t_head, time):
                head_g = np.interp(time, t_head, head_g)
    peaks: dict[str, tuple[float, float, str]] = {}
    for m in joint_load_margins(time, series, table):
        if m.margin is not None and m.margin >= peaks.get(m.joint, (-1.0, 0.0, ""))[0]:
            peaks[m.joint] = (m.margin, float(m.time_s or 0.0), f"{m.component} {m.direction}")
    return Loads(time, ratios, peaks, head_g, table.source, components)


def head_scale_g(loads: list[Loads]) -> float:
    """Top of the head-acceleration colour scale [g]: the largest peak rounded up to 10 g."""
    peak = max((float(np.max(x.head_g)) for x in loads if x.head_g is not None), default=0.0)
    return max(10.0, 10.0 * np.ceil(peak / 10.0))


def colormap(stops: tuple[tuple[float, tuple[float, float, float]], ...], values: np.ndarray,
             top: float) -> np.ndarray:
    """RGB (n, 3) of ``values`` on the stops, the stops' positions scaled so the last is ``top``."""
    pos = np.array([s for s, _ in stops]) / stops[-1][0] * top
    rgb = np.array([c for _, c in stops])
    v = np.clip(np.asarray(values, float), 0.0, top)
    return np.column_stack([np.interp(v, pos, rgb[:, k]) for k in range(3)])


def lut(stops: tuple[tuple[float, tuple[float, float, float]], ...], n: int = 256) -> np.ndarray:
    """The colour map as an (n, 3) table over the stops' range."""
    return colormap(stops, np.linspace(0.0, stops[-1][0], n), stops[-1][0])
