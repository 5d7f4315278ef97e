"""Figures of every standard channel group of a run, as PNG and SVG in ``DIR/plots/``.

Uses matplotlib's object API (:class:`matplotlib.figure.Figure`, Agg rendering) without pyplot,
so no global backend is switched and nothing needs a display. Time axes are in ms; linear
accelerations in m/s² with a g axis on the right; rotations in deg. A figure whose channels
are all absent is skipped. The first figure is the pose sequence (:mod:`pinneck.apps.viz.poses`).
The position and time limits of every time axes go to ``plots/time_axes.json`` (the report's
cursor follows the replay's time on them). NBDL subject curves are overlaid in grey when
available (see :mod:`pinneck.apps.viz.subject`).
"""

from __future__ import annotations

import io
import os
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.ticker import ScalarFormatter

from pinneck.apps.viz.cursors import CURSOR_FILE as CURSOR_FILE  # (re-exported)
from pinneck.apps.viz.cursors import write_time_axes
from pinneck.apps.viz.poses import pose_sequence
from pinneck.apps.viz.results import Run, load_run
from pinneck.apps.viz.subject import Subject, load_subject, world_is_sled
from pinneck.io.fileio import atomic_write_bytes
from pinneck.occupant.seed_tables import STANDARD_GRAVITY

if TYPE_CHECKING:
    from matplotlib.typing import LegendLocType  # matplotlib >= 3.8

    from pinneck.io.results import Result

AXIS_COLORS = {"x": "C0", "y": "C1", "z": "C2", "rx": "C0", "ry": "C1", "rz": "C2"}
SUBJECT_STYLE: dict[str, Any] = {"color": "0.35", "linestyle": "--", "linewidth": 1.2}
FORMATS = ("png", "svg")
#: zlib level of the PNG files: the same pixels as the default 6 in a third less time (the
#: files 5-13 % larger).
PNG_COMPRESSION = 3


def _style(ax: Axes, title: str, ylabel: str,
           legend: LegendLocType | None = "best") -> None:
    ax.set_title(title, fontsize=10)
    ax.set_ylabel(ylabel)
    ax.grid(True, alpha=0.3)
    if legend and ax.get_legend_handles_labels()[0]:
        ax.legend(fontsize=7, loc=legend)


def _to_g(a: Any) -> Any:  # matplotlib passes arrays (its stubs say ArrayLike)
    return a / STANDARD_GRAVITY


def _from_g(g: Any) -> Any:
    return g * STANDARD_GRAVITY


def _g_axis(ax: Axes) -> None:
    ax.secondary_yaxis("right", functions=(_to_g, _from_g)).set_ylabel("[g]")


def _plot_axes(ax: Axes, ms: np.ndarray, values: np.ndarray | None, name: str, scale: float,
               axes: tuple[str, ...], bold: str | None = None, offset: int = 0) -> bool:
    """Plot columns of ``values`` (one per axis); the ``bold`` axis full, others faint."""
    if values is None:
        return False
    for k, axis in enumerate(axes):
        faint = bold is not None and axis != bold
        ax.plot(ms, values[:, k + offset] * scale, color=AXIS_COLORS[axis],
                alpha=0.35 if faint else 1.0, linewidth=0.9 if faint else 1.4,
                label=f"{name} {axis}".strip())
    return True


def _subject(ax: Axes, subject: Subject | None, values: np.ndarray | None, what: str,
             linestyle: str = "--") -> None:
    """Overlay one subject curve (grey; dashed, or ``linestyle``)."""
    if subject is not None and values is not None:
        style = {**SUBJECT_STYLE, "linestyle": linestyle}
        ax.plot(subject.time * 1e3, values, label=f"{subject.label} {what}", **style)


def _margins(fig: Figure, left: float = 0.9, right: float = 0.75, hspace: float = 0.45,
             wspace: float = 0.2) -> None:
    """Fixed margins [in]: constrained layout would double the drawing time."""
    w, h = fig.get_figwidth(), fig.get_figheight()
    fig.subplots_adjust(left=left / w, right=1.0 - right / w, bottom=0.6 / h, top=1.0 - 0.75 / h,
                        hspace=hspace, wspace=wspace)


def _figure(rows: int, cols: int = 1, height: float = 2.6) -> tuple[Figure, np.ndarray]:
    fig = Figure(figsize=(8.0 if cols == 1 else 11.0, 0.9 + height * rows))
    axs = np.atleast_1d(fig.subplots(rows, cols, sharex=True, squeeze=False))
    for ax in axs[-1]:
        ax.set_xlabel("time [ms]")
    _margins(fig, right=0.75 if cols == 1 else 0.25)
    return fig, axs


def _one_panel(run: Run, name: str, quantity: str, height: float
               ) -> tuple[Figure, Axes, np.ndarray] | None:
    """A one-panel figure for the 3-vector channel ``name.quantity``, or None when absent."""
    values = run.vector(name, quantity)
    if values is None:
        return None
    fig, axs = _figure(1, height=height)
    return fig, axs[0, 0], values


def _titled(fig: Figure, run: Run, what: str) -> Figure:
    fig.suptitle(f"{run.title}: {what}")
    for ax in fig.axes:
        _pin_title(ax)
    return fig


def _pin_title(ax: Axes) -> None:
    """Keep the title at the top of its axes, where matplotlib would leave it, untested.

    On every draw matplotlib measures the tick labels of the axes and of its secondary axes
    to lift the title above anything in its way: x ticks on top, or the y axis' offset text
    (``1e-5``, ``+1.2e3``); that measuring is a fifth of a figure's drawing time. Where neither
    is there (all of the main job's axes but the g axes) the title stays at y = 1, so it is
    put there once. The axes must hold their data (the offset text depends on the limits).
    """
    if not ax.get_title() or ax.child_axes:
        return
    if ax.xaxis.get_ticks_position() in ("top", "unknown") or \
            ax.xaxis.get_label_position() == "top":
        return
    formatter = ax.yaxis.get_major_formatter()
    if not isinstance(formatter, ScalarFormatter):
        return
    formatter.set_locs(list(ax.yaxis.get_majorticklocs()))  # what the draw does first
    if formatter.get_offset():
        return
    ax.set_title(ax.get_title(), fontsize=ax.title.get_fontsize(), y=1.0)


def torso_pulse(run: Run, subject: Subject | None) -> Figure | None:
    """Torso (and T1) linear acceleration x/z and torso rotation."""
    acc, rot, t1 = run.vector("torso", "acc"), run.vector("torso", "rot"), run.vector("t1", "acc")
    if acc is None and rot is None and t1 is None:
        return None
    fig, axs = _figure(2)
    ms, ax = run.time * 1e3, axs[0, 0]
    _plot_axes(ax, ms, acc[:, [0, 2]] if acc is not None else None, "torso", 1.0, ("x", "z"))
    if t1 is not None:
        for k, axis in ((0, "x"), (2, "z")):
            ax.plot(ms, t1[:, k], color=AXIS_COLORS[axis], linestyle=":", label=f"T1 {axis}")
    sub = subject
    _subject(ax, sub, sub.get("t1_ax_g", STANDARD_GRAVITY) if sub else None, "T1 x")
    _subject(ax, sub, sub.get("t1_az_g", STANDARD_GRAVITY) if sub else None, "T1 z", "-.")
    _style(ax, "Torso pulse: linear acceleration (mass centre; T1 dotted)", "acceleration [m/s²]")
    _g_axis(ax)
    _plot_axes(axs[1, 0], ms, rot, "torso", np.degrees(1.0), ("x", "y", "z"), bold="y")
    _subject(axs[1, 0], sub, sub.get("t1_roty_deg") if sub else None, "T1 rot y")
    _style(axs[1, 0], "Torso rotation (+y: flexion)", "rotation [deg]")
    return _titled(fig, run, "torso pulse")


def head_acceleration(run: Run, subject: Subject | None) -> Figure | None:
    """Head mass-centre linear acceleration x, z and resultant."""
    if (panel := _one_panel(run, "head", "acc", 3.6)) is None:
        return None
    fig, ax, acc = panel
    ms = run.time * 1e3
    _plot_axes(ax, ms, acc[:, [0, 2]], "head", 1.0, ("x", "z"))
    ax.plot(ms, np.linalg.norm(acc, axis=1), color="k", linewidth=1.4, label="head resultant")
    if subject is not None:
        ax_g = subject.get("head_ax_g", STANDARD_GRAVITY)
        az_g = subject.get("head_az_g", STANDARD_GRAVITY)
        _subject(ax, subject, ax_g, "x")
        _subject(ax, subject, az_g, "z", "-.")
        if ax_g is not None and az_g is not None:
            ax.plot(subject.time * 1e3, np.hypot(ax_g, az_g), color="0.35", linestyle=":",
                    label=f"{subject.label} resultant (x, z)")
    _style(ax, "Head linear acceleration (mass centre, world axes)", "acceleration [m/s²]")
    _g_axis(ax)
    return _titled(fig, run, "head linear acceleration")


def head_angular(run: Run, subject: Subject | None) -> Figure | None:
    """Head angular acceleration, velocity and rotation (y bold, x and z faint)."""
    rows = [("angacc", 1.0, "angular acceleration [rad/s²]", "head_alphay_rad_s2", 1.0),
            ("angvel", 1.0, "angular velocity [rad/s]", None, 1.0),
            ("rot", np.degrees(1.0), "rotation [deg]", "head_roty_deg", 1.0)]
    if all(run.vector("head", q) is None for q, *_ in rows):
        return None
    fig, axs = _figure(3)
    ms = run.time * 1e3
    for ax, (quantity, scale, label, column, sub_scale) in zip(axs[:, 0], rows, strict=True):
        _plot_axes(ax, ms, run.vector("head", quantity), "head", scale, ("x", "y", "z"), bold="y")
        if column is not None and subject is not None:
            _subject(ax, subject, subject.get(column, sub_scale), "y")
        _style(ax, f"Head {label.split(' [')[0]} (world axes; +y: flexion)", label)
    return _titled(fig, run, "head angular motion")


def head_displacement(run: Run, subject: Subject | None) -> Figure | None:
    """Head mass-centre displacement x, z: in the world, relative to T1, and its path."""
    pos = run.vector("head", "pos")
    if pos is None:
        return None
    ref_name = "t1" if run.vector("t1", "pos") is not None else "torso"
    ref = run.vector(ref_name, "pos")
    fig = Figure(figsize=(11.0, 7.0))
    _margins(fig, left=0.8, right=0.2, hspace=0.35, wspace=0.22)
    grid = fig.add_gridspec(2, 2, width_ratios=(1.6, 1.0))
    ax_w, ax_r = fig.add_subplot(grid[0, 0]), fig.add_subplot(grid[1, 0])
    ax_p = fig.add_subplot(grid[:, 1])
    ms, world = run.time * 1e3, (pos - pos[0]) * 1e3
    _plot_axes(ax_w, ms, world[:, [0, 2]], "head", 1.0, ("x", "z"))
    if world_is_sled(run) and subject is not None:
        _subject(ax_w, subject, subject.get("head_x_mm"), "x")
        _subject(ax_w, subject, subject.get("head_z_mm"), "z", "-.")
    _style(ax_w, "Head displacement from its initial position (world)", "displacement [mm]")
    rel = None if ref is None else ((pos - ref) - (pos[0] - ref[0])) * 1e3
    _plot_axes(ax_r, ms, rel[:, [0, 2]] if rel is not None else None, "head", 1.0, ("x", "z"))
    sx = subject.diff("head_x_mm", "t1_x_mm") if subject else None
    sz = subject.diff("head_z_mm", "t1_z_mm") if subject else None
    _subject(ax_r, subject, sx, "x - T1 x")
    _subject(ax_r, subject, sz, "z - T1 z", "-.")
    _style(ax_r, f"Head displacement relative to {ref_name.upper()} (translation only)",
           "displacement [mm]")
    ax_r.set_xlabel("time [ms]")
    path = rel if rel is not None else world
    ax_p.plot(path[:, 0], path[:, 2], color="C3", label=f"head rel. {ref_name.upper()}")
    if subject is not None and sx is not None and sz is not None:
        ax_p.plot(sx, sz, label=f"{subject.label}", **SUBJECT_STYLE)
    ax_p.set_aspect("equal", adjustable="datalim")
    ax_p.set_xlabel("x (forward) [mm]")
    _style(ax_p, "Head mass-centre path (x-z plane)", "z (up) [mm]")
    return _titled(fig, run, "head mass-centre displacement")


def head_relative_rotation(run: Run, subject: Subject | None) -> Figure | None:
    """Head rotation relative to the torso."""
    if (panel := _one_panel(run, "head_rel_torso", "rot", 3.4)) is None:
        return None
    fig, ax, rel = panel
    _plot_axes(ax, run.time * 1e3, rel, "head/torso", np.degrees(1.0), ("x", "y", "z"), bold="y")
    _subject(ax, subject, subject.diff("head_roty_deg", "t1_roty_deg") if subject else None,
             "head - T1 rot y")
    _style(ax, "Head rotation relative to the torso (+y: flexion)", "rotation [deg]")
    return _titled(fig, run, "head rotation relative to the torso")


def _per_joint(run: Run, quantities: tuple[tuple[str, tuple[str, ...], float, str, str], ...],
               title: str) -> Figure | None:
    joints = [j for j in run.joints if any(run.vector(j, q[0], q[1]) is not None
                                           for q in quantities)]
    if not joints:
        return None
    fig, axs = _figure(len(joints), 2, height=1.7)  # one legend a column, in the top row
    ms = run.time * 1e3
    for row, joint in enumerate(joints):
        for col, (quantity, axes, scale, unit, what) in enumerate(quantities):
            ax = axs[row, col]
            if not _plot_axes(ax, ms, run.vector(joint, quantity, axes), "", scale, axes):
                # e.g. the postural muscles: a moment on the head, no force
                ax.set_axis_off()
                ax.text(0.5, 0.5, f"{joint}: no {what} channel", ha="center", va="center",
                        transform=ax.transAxes, fontsize=9, color="0.4")
                continue
            where = " (on the head, world axes)" if joint == "muscles" else ""
            _style(ax, f"{joint}: {what}{where}", unit,
                   legend="upper right" if row == 0 else None)
    _margins(fig, right=0.25, hspace=0.6)
    return _titled(fig, run, title)


def joint_coordinates(run: Run, subject: Subject | None) -> Figure | None:
    """Joint coordinates per level: translations [mm] and rotations [deg]."""
    return _per_joint(run, (("q", ("x", "y", "z"), 1e3, "[mm]", "translations"),
                            ("q", ("rx", "ry", "rz"), np.degrees(1.0), "[deg]", "rotations")),
                      "joint coordinates (child relative to parent)")


def joint_loads(run: Run, subject: Subject | None) -> Figure | None:
    """Joint loads per level: forces [N] and moments [N·m]."""
    return _per_joint(run, (("force", ("x", "y", "z"), 1.0, "[N]", "force"),
                            ("moment", ("x", "y", "z"), 1.0, "[N·m]", "moment")),
                      "joint loads")


#: Figure file stem -> builder, in report order.
FIGURES: dict[str, Callable[[Run, Subject | None], Figure | None]] = {
    "pose_sequence": pose_sequence,
    "torso_pulse": torso_pulse,
    "head_linear_acceleration": head_acceleration,
    "head_angular": head_angular,
    "head_displacement": head_displacement,
    "head_rotation_relative_torso": head_relative_rotation,
    "joint_coordinates": joint_coordinates,
    "joint_loads": joint_loads,
}


def make_plots(source: Result | Run | str | os.PathLike[str],
               out_dir: str | os.PathLike[str] | None = None,
               formats: tuple[str, ...] = FORMATS, dpi: int = 110) -> list[Path]:
    """Write the figures of a run.

    Args:
        source: The run, or its results folder.
        out_dir: Where to write (default ``DIR/plots``).
        formats: File formats (``"png"``, ``"svg"``, ``"pdf"``).
        dpi: Resolution of raster formats [dots per inch].

    Returns:
        The files written, figure by figure, in :data:`FIGURES` order.
    """
    run = load_run(source)
    subject = load_subject(run)
    target = Path(out_dir) if out_dir is not None else run.directory / "plots"
    written, cursors = render_figures(run, subject, list(FIGURES), target, formats, dpi)
    write_cursors(target, cursors)
    return written


def render_figures(run: Run, subject: Subject | None, stems: list[str], target: Path,
                   formats: tuple[str, ...] = FORMATS, dpi: int = 110
                   ) -> tuple[list[Path], dict[str, list[list[float]]]]:
    """Write the figures ``stems`` (keys of :data:`FIGURES`) of a run into ``target``.

    Returns:
        The files written, in ``stems`` order, and each time-series figure's time axes
        (:func:`time_axes`) by stem.
    """
    written: list[Path] = []
    cursors: dict[str, list[list[float]]] = {}
    for stem in stems:
        fig = FIGURES[stem](run, subject)
        if fig is None:
            continue
        for fmt in formats:
            buffer = io.BytesIO()
            extra: dict[str, Any] = ({"pil_kwargs": {"compress_level": PNG_COMPRESSION}}
                                     if fmt == "png" else {})
            fig.savefig(buffer, format=fmt, dpi=dpi, metadata={"Date": None} if fmt == "svg"
                        else None, **extra)
            written.append(atomic_write_bytes(target / f"{stem}.{fmt}", buffer.getvalue(),
                                              parents=True))
        if stem != "pose_sequence":
            cursors[stem] = time_axes(fig)
    return written, cursors


def write_cursors(target: Path, cursors: dict[str, list[list[float]]]) -> Path:
    """Write :data:`CURSOR_FILE` (the figures' time axes, in :data:`FIGURES` order)."""
    return write_time_axes(target, cursors, FIGURES)


def time_axes(fig: Figure) -> list[list[float]]:
    """Each time axes as [x0, x1, y0, y1] (figure fractions, y up) and its limits [ms]."""
    out = []
    for ax in fig.axes:
        if ax.get_xlabel() != "time [ms]" and not ax.get_shared_x_axes().get_siblings(ax)[1:]:
            continue
        box = ax.get_position()
        lo, hi = ax.get_xlim()
        out.append([box.x0, box.x1, box.y0, box.y1, float(lo), float(hi)])
    return out
