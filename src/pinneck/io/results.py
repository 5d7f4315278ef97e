"""Simulation results: every channel's time history in memory, and the results folder on disk.

This module is the only reader and writer of a results folder:

* ``channels.csv``: ``time_s`` then every channel (:mod:`pinneck.physics.channels` names them), SI;
* ``channels_high_rate.csv``: the channels the injury criteria filter at CFC 1000 and 600
  (head acceleration, joint loads) at the high rate SAE J211/1 asks for (10 kHz by default);
* ``meta.json`` (:class:`~pinneck.io.records.RunMeta`), ``injury.json``
  (:class:`~pinneck.io.records.InjuryReport`), ``rating.json``
  (:class:`~pinneck.io.records.RatingReport`), each with its schema version;
* ``model.urdf`` and ``meshes/``: the model that ran.

Everything else (injury criteria, plots, replay, report, sweeps, validation) takes a
:class:`Result` in memory.
"""

from __future__ import annotations

import json
import shutil
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any, TypeVar

import numpy as np

from pinneck.exceptions import InputError, NotFoundError
from pinneck.io.csvformat import csv_bytes
from pinneck.io.fileio import atomic_write_bytes, atomic_write_text
from pinneck.io.records import RatingReport, RunMeta, check_schema

if TYPE_CHECKING:  # pragma: no cover
    import pandas as pd

    from pinneck.io.records import InjuryReport

CHANNELS_FILE = "channels.csv"
HIGH_RATE_FILE = "channels_high_rate.csv"
META_FILE = "meta.json"
INJURY_FILE = "injury.json"
RATING_FILE = "rating.json"
_XYZ = ("x", "y", "z")
_R = TypeVar("_R")


@dataclass(frozen=True)
class Series:
    """Channels on one time base.

    Attributes:
        time_s: Sample times, shape (N,) [s].
        channels: Channel name -> samples, shape (N,).
    """

    time_s: np.ndarray
    channels: dict[str, np.ndarray] = field(default_factory=dict)

    @property
    def rate_hz(self) -> float:
        """Mean sample rate [Hz] (0 with fewer than two samples)."""
        t = self.time_s
        return float((t.size - 1) / (t[-1] - t[0])) if t.size > 1 and t[-1] > t[0] else 0.0


class Result:
    """Time histories of a run.

    Args:
        time_s: Output times, shape (N,) [s].
        channels: Channel name -> samples, shape (N,), SI units (see
            :mod:`pinneck.physics.channels`).
        meta: What the run was (``None`` for a folder without ``meta.json``).
        urdf_path: The model's URDF.
        high_rate: The head-acceleration and joint-load channels at a higher rate, if any.
        directory: The results folder it was read from or last saved to.
    """

    def __init__(self, time_s: np.ndarray, channels: dict[str, np.ndarray],
                 meta: RunMeta | None = None, urdf_path: Path | None = None, *,
                 high_rate: Series | None = None, directory: Path | None = None) -> None:
        self.time_s = np.asarray(time_s, dtype=float)
        self.channels = {k: np.asarray(v, dtype=float) for k, v in channels.items()}
        self.meta = meta
        self.urdf_path = urdf_path
        self.high_rate = high_rate
        self.directory = directory

    @property
    def names(self) -> list[str]:
        """All channel names (of the main time base)."""
        return list(self.channels)

    @property
    def label(self) -> str:
        """Short name for legends: the folder's name (as published if staged), or the scenario's."""
        if self.directory is not None:
            from pinneck.io.staging import published_name  # a staged folder: its final name

            return published_name(self.directory.resolve()) or str(self.directory)
        scenario = self.meta.scenario if self.meta is not None else None
        return str(scenario.get("name", "run")) if scenario else "run"


    @property
    def title(self) -> str:
        """What the run is, for figure titles: its scenario's name, or its NBDL subject."""
        meta = self.meta
        if meta is not None and meta.scenario and meta.scenario.get("name"):
            return str(meta.scenario["name"])
        if meta is not None and meta.nbdl and meta.nbdl.get("subject"):
            return f"NBDL {meta.nbdl['subject']}"
        return self.label

    def __getitem__(self, name: str) -> np.ndarray:
        """Samples of one channel, e.g. ``result["head.rot.y"]``, shape (N,)."""
        try:
            return self.channels[name]
        except KeyError:
            prefix = name.split(".")[0]
            near = [k for k in self.channels if k.startswith(prefix + ".")] or list(
                self.channels)
            raise NotFoundError("channel", name, near) from None

    def vector(self, name: str, quantity: str) -> np.ndarray:
        """A 3-vector channel as an array of shape (N, 3), e.g. ``vector("head", "acc")``."""
        return np.column_stack([self[f"{name}.{quantity}.{ax}"] for ax in _XYZ])

    def finest(self, names: Sequence[str]) -> Series:
        """The named channels on the finest time base that holds all of them.

        Raises:
            NotFoundError: A name is not a channel.
        """
        fine = self.high_rate
        if fine is not None and all(n in fine.channels for n in names):
            return Series(fine.time_s, {n: fine.channels[n] for n in names})
        return Series(self.time_s, {n: self[n] for n in names})

    def to_dataframe(self) -> pd.DataFrame:
        """All channels as a pandas DataFrame with a ``time_s`` column first."""
        import pandas as pd

        return pd.DataFrame({"time_s": self.time_s, **self.channels})

    def save(self, directory: str | Path) -> Path:
        """Write the results folder (:func:`save_result`); return the folder."""
        return save_result(self, directory)[0].parent

    @classmethod
    def load(cls, directory: str | Path) -> Result:
        """Read a results folder (:func:`load_result`)."""
        return load_result(directory)


def _csv_bytes(series: Series) -> bytes:
    return csv_bytes(["time_s", *series.channels], [series.time_s, *series.channels.values()])


def save_result(result: Result, directory: str | Path) -> list[Path]:
    """Write ``channels.csv``, ``channels_high_rate.csv``, ``meta.json`` and the model.

    Every file is written atomically; a high-rate file left by an earlier run is removed when
    this result has none.

    Returns:
        The files and folders written: channels, high-rate channels (if any), metadata,
        ``model.urdf`` and ``meshes`` (if the model has them).
    """
    out = Path(directory)
    out.mkdir(parents=True, exist_ok=True)
    written = [atomic_write_bytes(out / CHANNELS_FILE, _csv_bytes(Series(result.time_s,
                                                                        result.channels)))]
    if result.high_rate is not None and result.high_rate.channels:
        written.append(atomic_write_bytes(out / HIGH_RATE_FILE, _csv_bytes(result.high_rate)))
    else:
        (out / HIGH_RATE_FILE).unlink(missing_ok=True)
    meta = result.meta.to_dict() if result.meta is not None else {}
    if result.meta is not None:
        files: dict[str, Any] = {"channels": CHANNELS_FILE}
        if result.high_rate is not None and result.high_rate.channels:
            files["high_rate"] = {"file": HIGH_RATE_FILE, "rate_hz": result.high_rate.rate_hz,
                                  "channels": list(result.high_rate.channels)}
        written.append(write_json(out / META_FILE, {**meta, "files": files}))
    if result.urdf_path is not None and Path(result.urdf_path).is_file():
        src = Path(result.urdf_path)
        if src.resolve() != (out / "model.urdf").resolve():
            written.append(atomic_write_text(out / "model.urdf", src.read_text()))
            meshes = src.parent / "meshes"
            if meshes.is_dir():
                shutil.copytree(meshes, out / "meshes", dirs_exist_ok=True)
                written.append(out / "meshes")
    result.directory = out
    return written


def write_json(path: Path, data: dict[str, Any]) -> Path:
    """Write a JSON document atomically (NaN refused before anything is written).

    Raises:
        InputError: The folder of ``path`` cannot be written.
    """
    text = json.dumps(data, indent=2, allow_nan=False) + "\n"
    try:
        return atomic_write_text(path, text)
    except OSError as exc:
        raise InputError(path, None, exc.strerror or str(exc),
                         "a path in an existing, writable folder") from None


def _read_csv(path: Path, what: str) -> Series:
    from pinneck.checks.results_folder import read_channels_frame

    # UTF-8 CSV, a time_s column, a number in every cell (the line and column named)
    frame = read_channels_frame(path)
    if frame.columns[0] != "time_s":
        raise InputError(path, "time_s", list(frame.columns[:5]),
                         f"a first column 'time_s' [s] ({what})")
    columns: dict[str, np.ndarray] = {}
    for name in frame.columns:
        x = frame[name].to_numpy(dtype=np.float64)
        bad = np.flatnonzero(~np.isfinite(x))
        if bad.size:
            raise InputError(path, f"{name} (row {bad[0]})", float(x[bad[0]]),
                             "finite values (no NaN or empty cells)")
        columns[str(name)] = x
    time = columns.pop("time_s")
    if time.size < 2:
        raise InputError(path, None, f"{time.size} rows", "at least 2 samples")
    from pinneck.analysis.signals import check_time

    try:
        check_time(time)
    except InputError as exc:
        raise InputError(path, f"time_s ({exc.key})" if exc.key else "time_s", exc.value,
                         exc.allowed) from None
    return Series(time, columns)


def read_json(path: Path, parse: Callable[[Any, str | Path], _R]) -> _R:
    """Read a JSON file of a results folder into its record: ``parse(data, path)``.

    Raises:
        InputError: The file is missing, not UTF-8 JSON (the line named), or ``parse``
            refuses it.
    """
    from pinneck.checks.results_folder import read_meta

    return parse(read_meta(path), path)  # UTF-8 JSON (the line named), then the record


def load_result(directory: str | Path) -> Result:
    """Read a results folder written by :func:`save_result` (or by an older pinneck).

    Raises:
        NotFoundError: The folder or its ``channels.csv`` does not exist.
        InputError: A file is malformed, or of a newer schema than this pinneck reads.
    """
    folder = Path(directory)
    if not folder.is_dir():
        parent = folder.parent if folder.parent.is_dir() else Path(".")
        raise NotFoundError("results folder", str(folder),
                            [p.name for p in parent.iterdir() if p.is_dir()][:20])
    csv = folder / CHANNELS_FILE
    if not csv.is_file():
        raise NotFoundError(f"file in results folder {folder} (written by `pinneck run`)",
                            CHANNELS_FILE, [p.name for p in folder.iterdir()])
    meta_path = folder / META_FILE
    meta = read_json(meta_path, RunMeta.from_dict) if meta_path.is_file() else None
    main = _read_csv(csv, "channels")
    fine_path = folder / HIGH_RATE_FILE
    fine = _read_csv(fine_path, "high-rate channels") if fine_path.is_file() else None
    urdf = folder / "model.urdf"
    return Result(main.time_s, main.channels, meta, urdf if urdf.is_file() else None,
                  high_rate=fine, directory=folder)


def write_injury(report: InjuryReport, path: str | Path) -> Path:
    """Write ``injury.json`` atomically."""
    return write_json(Path(path), report.to_dict())


def read_injury(path: str | Path) -> InjuryReport:
    """Read ``injury.json`` (a file, or the results folder holding one).

    Raises:
        InputError: The file is not an injury report, or of a newer schema.
    """
    from pinneck.io.records import InjuryReport

    p = Path(path)
    return read_json(p / INJURY_FILE if p.is_dir() else p, InjuryReport.from_dict)


def write_rating(report: RatingReport, directory: str | Path) -> Path:
    """Write ``rating.json`` into a results folder, atomically."""
    return write_json(Path(directory) / RATING_FILE, report.to_dict())


def read_rating(directory: str | Path) -> RatingReport:
    """Read ``rating.json`` of a results folder.

    Raises:
        InputError: The file is not a rating, or of a newer schema.
    """
    return read_json(Path(directory) / RATING_FILE, RatingReport.from_dict)


__all__ = ["CHANNELS_FILE", "HIGH_RATE_FILE", "INJURY_FILE", "META_FILE", "RATING_FILE",
           "Result", "Series", "check_schema", "load_result", "read_injury", "read_json",
           "read_rating", "save_result", "write_injury", "write_json", "write_rating"]
