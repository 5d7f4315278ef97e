"""A run as the viz code reads it: a :class:`~pinneck.io.results.Result` with optional channels.

The viz code depends only on a result (in memory, or read from its folder by
:func:`pinneck.io.results.load_result`, the one reader), never on the simulator: a results folder
written by ``pinneck run`` on another machine (or by :mod:`pinneck.apps.viz.demo`) can be plotted,
reported and replayed anywhere.
"""

from __future__ import annotations

import os
from functools import cached_property
from pathlib import Path

import numpy as np

from pinneck.checks.results_folder import check_motion_channels
from pinneck.io.records import RunMeta
from pinneck.io.results import CHANNELS_FILE, Result, load_result

#: Standard body order, from the torso up (extra bodies such as ``jaw`` or a helmet follow).
BODY_ORDER: tuple[str, ...] = ("torso", "c7", "c6", "c5", "c4", "c3", "c2", "c1", "head", "jaw")
#: Standard joint order, from the torso up.
JOINT_ORDER: tuple[str, ...] = (
    "torso_c7", "c7_c6", "c6_c5", "c5_c4", "c4_c3", "c3_c2", "c2_c1", "c1_head", "head_jaw",
)
#: Point channels (not bodies: no rotation).
POINTS: tuple[str, ...] = ("t1", "oc")
AXES: tuple[str, ...] = ("x", "y", "z")


def _ordered(names: set[str], order: tuple[str, ...]) -> list[str]:
    return [n for n in order if n in names] + sorted(names - set(order))


class Run:
    """One run, for plots, report and replay.

    Args:
        result: The run's result.
    """

    def __init__(self, result: Result) -> None:
        self.result = result

    @property
    def directory(self) -> Path:
        """The results folder (the working folder for a result never saved)."""
        return self.result.directory or Path(".")

    @property
    def meta(self) -> RunMeta | None:
        """The run's metadata (:class:`~pinneck.io.records.RunMeta`, ``None`` when absent)."""
        return self.result.meta

    @property
    def time(self) -> np.ndarray:
        """Sample times [s]."""
        return self.result.time_s

    @property
    def label(self) -> str:
        """Short name of the run for legends (the folder name, as published if staged)."""
        return self.result.label

    @property
    def title(self) -> str:
        """What the run is, for figure titles (scenario name, NBDL subject, else the label)."""
        return self.result.title

    @property
    def urdf_path(self) -> Path:
        """The URDF copy that was simulated (``model.urdf``)."""
        return self.result.urdf_path or self.directory / "model.urdf"

    def has(self, column: str) -> bool:
        """Whether a channel column exists."""
        return column in self.result.channels

    def column(self, column: str) -> np.ndarray | None:
        """One channel as floats, or ``None`` when absent."""
        return self.result.channels.get(column)

    def vector(self, name: str, quantity: str, axes: tuple[str, ...] = AXES) -> np.ndarray | None:
        """Channels ``name.quantity.<axis>`` stacked as an (n, len(axes)) array, or ``None``.

        Missing axes are filled with zeros as long as at least one axis exists.
        """
        cols = [f"{name}.{quantity}.{a}" for a in axes]
        if not any(self.has(c) for c in cols):
            return None
        n = self.result.time_s.size
        return np.column_stack([self.result.channels.get(c, np.zeros(n)) for c in cols])

    @cached_property
    def names(self) -> dict[str, set[str]]:
        """Quantities present for each channel name (``{"head": {"pos", "rot", ...}}``)."""
        out: dict[str, set[str]] = {}
        for col in self.result.channels:
            parts = col.split(".")
            if len(parts) == 3:
                out.setdefault(parts[0], set()).add(parts[1])
        return out

    @property
    def bodies(self) -> list[str]:
        """Names with a mass-centre position and a rotation, from the torso up."""
        found = {n for n, q in self.names.items() if {"pos", "rot"} <= q and n not in POINTS}
        found.discard("head_rel_torso")
        return _ordered(found, BODY_ORDER)

    @property
    def joints(self) -> list[str]:
        """Names with joint coordinates or loads, from the torso up."""
        found = {n for n, q in self.names.items() if q & {"q", "qd", "force", "moment"}}
        return _ordered(found, JOINT_ORDER)


def load_run(source: Result | Run | str | os.PathLike[str]) -> Run:
    """A run from a result, or from a results folder (:func:`pinneck.io.results.load_result`).

    Raises:
        NotFoundError: The folder or its ``channels.csv`` does not exist.
        InputError: A file of the folder is malformed.
    """
    if isinstance(source, Run):
        return source
    if isinstance(source, Result):
        return Run(source)
    result = load_result(Path(source))
    # what the viewers draw must be finite and bounded (pinneck.checks.results_folder)
    check_motion_channels(Path(source) / CHANNELS_FILE, result.to_dataframe())
    return Run(result)
