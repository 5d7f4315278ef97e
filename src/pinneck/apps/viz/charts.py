"""Charts of the studies and the validation (line, bar, moment-rotation, NBDL response).

Line and bar charts of the seed studies, the Panjabi moment-rotation curves, the NBDL response
against the volunteer. Like :mod:`pinneck.apps.viz.plots`, matplotlib's object API without pyplot
(nothing needs a display, no global backend is switched); every PNG is written atomically at
110 dpi (NBDL response: 100 dpi), its folder made.
"""

from __future__ import annotations

import io
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
from matplotlib.figure import Figure

from pinneck.io.fileio import atomic_write_bytes

if TYPE_CHECKING:  # pragma: no cover
    from pinneck.analysis.panjabi import LevelComparison
    from pinneck.analysis.validation import NbdlTest, Rating


def save_png(fig: Figure, path: str | Path, dpi: int = 110) -> Path:
    """Lay ``fig`` out tightly and write it as a PNG at ``path`` (folders made)."""
    fig.tight_layout()
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=dpi)
    return atomic_write_bytes(path, buffer.getvalue(), parents=True)


def plot_lines(path: Path, series: list[tuple[str, np.ndarray, np.ndarray]], *, title: str,
               ylabel: str, xlabel: str = "Time [ms]") -> Path:
    """Write a line plot of (label, x, y) series as a PNG."""
    fig = Figure(figsize=(6.4, 4.0))
    ax = fig.subplots()
    for label, x, y in series:
        ax.plot(x, y, label=label)
    ax.set(title=title, xlabel=xlabel, ylabel=ylabel)
    ax.grid(alpha=0.3)
    ax.legend()
    return save_png(fig, path)


def plot_pulse(path: Path, time_s: np.ndarray, deceleration: np.ndarray, *, figure: str
               ) -> Path:
    """Write the half-sine approximation of a seed figure's sled deceleration [m/s²] as a PNG."""
    return plot_lines(path, [("approximation (half-sine)", time_s * 1e3, deceleration)],
                      title=f"Figure {figure} (approximate): horizontal deceleration",
                      ylabel="Deceleration [m/s²]")


def plot_bars(path: Path, groups: list[str], bars: dict[str, list[float]], *, title: str,
              ylabel: str) -> Path:
    """Write a grouped bar chart (one group per name, one bar per series) as a PNG."""
    fig = Figure(figsize=(6.4, 4.0))
    ax = fig.subplots()
    width = 0.8 / max(len(bars), 1)
    for k, (label, values) in enumerate(bars.items()):
        ax.bar(np.arange(len(groups)) + k * width, values, width, label=label)
    ax.set_xticks(np.arange(len(groups)) + 0.4 - width / 2, groups)
    ax.set(title=title, ylabel=ylabel)
    ax.legend()
    return save_png(fig, path)


def plot_panels(path: Path, x: list[float], panels: list[tuple[str, list[float], str]], *,
                title: str, xlabel: str, reference: dict[str, float] | None = None) -> Path:
    """Write one panel per (label, values, key) against ``x`` as a PNG.

    ``reference[key]``, when given, is drawn as a dashed line (the case without a head
    restraint in the whiplash study).
    """
    fig = Figure(figsize=(3.3 * len(panels), 3.6))
    axes = np.atleast_1d(fig.subplots(1, len(panels)))
    for ax, (label, values, key) in zip(axes, panels, strict=True):
        ax.plot(x, values, "o-", label="head restraint")
        if reference is not None and key in reference:
            ax.axhline(reference[key], color="grey", ls="--", label="no head restraint")
        ax.set(xlabel=xlabel, ylabel=label)
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=8)
    fig.suptitle(title)
    return save_png(fig, path)


def plot_virtual_test(rows: list[LevelComparison], path: str | Path) -> Path:
    """Plot every level's moment-rotation curve, data vs model, one panel a plane (PNG)."""
    from matplotlib import rcParams

    from pinneck.analysis.panjabi import quasi_static_rotation

    planes = list(dict.fromkeys(r.plane for r in rows))
    fig = Figure(figsize=(5.5 * len(planes), 4.5))
    axes = fig.subplots(1, len(planes), squeeze=False)
    colours = rcParams["axes.prop_cycle"].by_key()["color"]
    for ax, plane in zip(axes[0], planes, strict=True):
        for k, r in enumerate(x for x in rows if x.plane == plane):
            col = colours[k % len(colours)]
            order = np.argsort(r.moment_nm)
            ax.plot(np.degrees(r.data_rad[order]), r.moment_nm[order], "o", color=col, ms=4)
            mm = np.linspace(r.moment_nm.min(), r.moment_nm.max(), 81)
            p_rot = [quasi_static_rotation(r.params, float(x)) for x in mm]
            ax.plot(np.degrees(p_rot), mm, "-", color=col, label=r.level)
        comp = next(x.component for x in rows if x.plane == plane)
        ax.set(title=f"{plane} ({comp})", xlabel="rotation [deg]", ylabel="moment [N·m]")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7, title="model (line) / Panjabi 2001 (dots)", title_fontsize=7)
    return save_png(fig, path)


def plot_nbdl_response(test: NbdlTest, resp: dict[str, np.ndarray], path: str | Path,
                       ratings: dict[str, Rating] | None = None) -> Path:
    """Plot every response channel, model vs subject, one panel a channel (PNG).

    Each panel's y axis names the channel and its unit in the NBDL file
    (:data:`pinneck.analysis.validation.NBDL_CHANNELS`).
    """
    from pinneck.analysis.nbdl import RESPONSE_COLUMNS, measured
    from pinneck.analysis.validation import NBDL_CHANNELS

    labels = {c.column: f"{c.description} [{c.file_unit}]" for c in NBDL_CHANNELS}
    data = measured(test)
    fig = Figure(figsize=(13, 7))
    axes = fig.subplots(2, 3, sharex=True)
    for ax, col in zip(axes.ravel(), RESPONSE_COLUMNS, strict=True):
        ax.plot(data["time_ms"], data[col], "k-", lw=1.2, label=f"NBDL {test.subject}")
        ax.plot(resp["time_ms"], resp[col], "C3-", lw=1.2, label="model")
        title = col
        if ratings and col in ratings:
            title += f"  (ISO 18571 {ratings[col].overall:.2f})"
        ax.set_title(title, fontsize=9)
        ax.set_ylabel(labels[col].replace("rad/s^2", "rad/s²"), fontsize=8)
        ax.grid(alpha=0.3)
    for ax in axes[1]:
        ax.set_xlabel("time [ms]")
    axes[0, 0].legend(fontsize=8)
    return save_png(fig, path, dpi=100)


def plot_validation_case(name: str, panels: list[tuple[str, dict[str, Any], Any, np.ndarray]],
                         path: Path) -> Path:
    """Model vs reference of a validation case, one panel a channel (PNG).

    ``panels``: (label, rating row, :class:`~pinneck.analysis.validation.references.ReferenceCurve`,
    model samples) per channel (:func:`pinneck.analysis.validation.run_case.run_case`).
    """
    n = len(panels)
    cols = min(3, n)
    rows_n = (n + cols - 1) // cols
    fig = Figure(figsize=(4.3 * cols, 3.2 * rows_n))
    axes = fig.subplots(rows_n, cols, squeeze=False)
    for ax, (label, row, ref, model) in zip(axes.ravel(), panels, strict=False):
        t = ref.time_s * 1e3
        if ref.lower is not None and ref.upper is not None:
            ax.fill_between(t, ref.lower, ref.upper, color="0.85",
                            label="corridor" if row["reference_kind"] == "corridor"
                            else "specimens' range")
        for k, c in enumerate(ref.curves if len(ref.curves) > 1 else ()):
            ax.plot(t, c, color="0.55", lw=0.8, ls="--", label="specimens" if k == 0 else None)
        what = {"corridor": "corridor mid-line", "mean": "mean"}.get(row["reference_kind"],
                                                                      "test")
        ax.plot(t, ref.values, "k-", lw=1.4, label=what)
        ax.plot(t, model, "C3-", lw=1.4, label="model")
        ax.set_title(f"{label} [{row['unit']}]  ISO 18571 {row['overall']:.2f}", fontsize=9)
        ax.set_xlabel("time [ms]", fontsize=8)
        ax.grid(alpha=0.3)
        ax.tick_params(labelsize=7)
    for ax in axes.ravel()[n:]:
        ax.axis("off")
    axes[0, 0].legend(fontsize=7)
    fig.suptitle(name, fontsize=10)
    return save_png(fig, path, dpi=90)


def figure_grid(rows: int, cols: int, size: tuple[float, float]) -> tuple[Figure, np.ndarray]:
    """A figure of ``rows`` x ``cols`` axes (always a 2-D array) and its size [in]."""
    fig = Figure(figsize=size)
    return fig, fig.subplots(rows, cols, squeeze=False)
