"""Replay saved runs in the browser with meshcat: live viewer or one self-contained HTML file.

meshcat is optional (``pip install 'pinneck[viz]'``); nothing here imports it until a replay is
asked for, and its absence raises :class:`MeshcatMissingError` with the install command.

Playback: the animation's frame rate is ``speed / frame spacing``, so ``speed=1`` plays in real
time and the default ``speed=0.05`` twenty times slower, looping. The ``--html`` page has its own
control bar (play/pause, speed menu, scrubber and time readout in simulated ms) and colours the
model by its loads (:mod:`pinneck.apps.viz.controls`); meshcat's own panel (time in playback
seconds, ``timeScale``) still works.
"""

from __future__ import annotations

import html
import time
import webbrowser
from collections.abc import Sequence
from dataclasses import dataclass, fields, replace
from pathlib import Path
from typing import Any

import numpy as np

from pinneck.apps.viz.live import DEFAULT_HOST, Stopped, serving
from pinneck.apps.viz.motion import FOLLOW, frame_times
from pinneck.apps.viz.results import load_run
from pinneck.apps.viz.urdf_visuals import load_visuals
from pinneck.exceptions import InputError, PinneckError
from pinneck.io.fileio import atomic_write_text
from pinneck.io.results import Result

#: Largest default frame rate [frames per simulated second] (``--fps`` overrides it).
DEFAULT_MAX_FPS = 1000.0
#: Y offset between runs shown side by side [m].
DEFAULT_OFFSET = 0.45
#: Opacity of the compared runs (ghosts) in the overlaid layout.
DEFAULT_OPACITY = 0.35
#: Default playback speed (0.05: twenty times slower than real time).
DEFAULT_SPEED = 0.05
#: Plays of an animation that loops (``repetitions=None``): loops for days.
LOOP = 1_000_000
LAYOUTS = ("overlay", "side")


class MeshcatMissingError(PinneckError, ImportError):
    """meshcat is not installed; the message gives the install command."""

    def __init__(self, command: str = "pinneck replay") -> None:
        super().__init__(f"{command} needs meshcat: pip install 'pinneck[viz]'")


def require_meshcat(command: str = "pinneck replay") -> None:
    """Raise :class:`MeshcatMissingError` unless meshcat can be imported."""
    try:
        import meshcat  # noqa: F401
    except ImportError as exc:
        raise MeshcatMissingError(command) from exc


@dataclass(frozen=True)
class ReplayOptions:
    """How a replay is drawn and played (:func:`replay_html`, :func:`serve_replay`).

    Attributes:
        fps: Frames per simulated second [1/s]; default: the sample rate, at most 1000.
        speed: Playback speed relative to real time (0.05: twenty times slower); the page's
            speed menu changes it.
        layout: ``"overlay"`` (compared runs as grey translucent ghosts in place) or
            ``"side"`` (offset in Y).
        offset: Y offset between runs side by side [m].
        opacity: Opacity of compared runs when overlaid (0 to 1).
        repetitions: How many times the animation plays; ``None``: it loops.
        follow: Keep this point in place by removing its translation: ``"t1"`` (default; the
            torso mass centre when T1 has no channels), ``"torso"``, or ``"none"`` (world).
        view: ``"auto"`` (sagittal for frontal and rear pulses, frontal for side pulses),
            ``"sagittal"`` or ``"frontal"``.
        anatomy: Draw the anatomical shapes (``False``: the URDF visuals).

    Raises:
        InputError: On an option out of range (named as its command-line flag).
    """

    fps: float | None = None
    speed: float = DEFAULT_SPEED
    layout: str = "overlay"
    offset: float = DEFAULT_OFFSET
    opacity: float = DEFAULT_OPACITY
    repetitions: int | None = None
    follow: str = "t1"
    view: str = "auto"
    anatomy: bool = True

    def __post_init__(self) -> None:
        if self.repetitions is not None and self.repetitions < 1:
            raise InputError("--repeat", None, self.repetitions,
                             "a whole number of plays, at least 1")
        if self.follow not in FOLLOW:
            raise InputError("--follow", None, self.follow, ", ".join(FOLLOW))
        if self.layout not in LAYOUTS:
            raise InputError("--layout", None, self.layout, " or ".join(LAYOUTS))
        if not self.speed > 0:
            raise InputError("--speed", None, self.speed,
                             "a positive playback speed (1: real time)")
        if not 0.0 <= self.opacity <= 1.0:
            raise InputError("--opacity", None, self.opacity, "a number from 0 to 1")

    @classmethod
    def of(cls, options: ReplayOptions | None = None, **changes: Any) -> ReplayOptions:
        """``options`` (default: the defaults) with ``changes``; an unknown name is refused.

        Raises:
            InputError: On an unknown option (the known ones listed) or a bad value.
        """
        known = [f.name for f in fields(cls)]
        for name in changes:
            if name not in known:
                raise InputError("replay option", name, changes[name], ", ".join(known))
        return replace(options or cls(), **changes)


def _prepare(directories: Sequence[Result | str | Path], options: ReplayOptions
             ) -> tuple[list, np.ndarray]:
    """Load the runs and place them; return them and the frame times."""
    from pinneck.apps.viz.scene import SceneRun

    runs = [load_run(d) for d in directories]
    placed = []
    side = options.layout == "side"
    for k, run in enumerate(runs):
        placed.append(SceneRun(run, load_visuals(run.urdf_path),
                               offset=(0.0, k * options.offset if side else 0.0, 0.0),
                               opacity=1.0 if (side or k == 0) else options.opacity,
                               follow=options.follow))
    fps = options.fps
    if fps is None:
        finest = min(1.0 / float(np.median(np.diff(r.time))) for r in runs)
        fps = min(finest, DEFAULT_MAX_FPS)
    return placed, frame_times(runs, fps)


def _legend(placed: list, speed: float, layout: str) -> str:
    parts = []
    for p in placed:
        where = f"+{p.offset[1]:.2f} m Y" if p.offset[1] else "origin"
        look = "grey ghost" if p.opacity < 1 else "solid"
        parts.append(f"{p.run.label} ({where}, {look})")
    follow = placed[0].follow if placed else "none"
    view = "world frame" if follow == "none" else f"view follows the {follow.upper()} translation"
    return " | ".join(parts) + f"  -  written at {speed:g}x real time; {layout} layout; {view}"


def _notes(placed: list, info: object) -> list[str]:
    """Legend lines: the view, the lines drawn, the ghosts (``"#rrggbb text"``: a swatch)."""
    from pinneck.apps.viz.scene import PATH_COLORS
    from pinneck.apps.viz.subject import load_subject

    side = {"sagittal": "sagittal view, from the right", "frontal": "frontal view, from the front"}
    view = str(info.view)  # type: ignore[attr-defined]
    notes = [side.get(view, view)]
    for k, p in enumerate(placed):
        colour = f"#{PATH_COLORS[k % len(PATH_COLORS)]:06x}"
        what = f": {p.run.label}" + (" (ghost)" if p.opacity < 1 else "") if k else ""
        notes.append(f"{colour} head path{what}")
    subject = load_subject(placed[0].run) if placed else None
    if subject is not None:
        notes.append(f"#333333 head axis: {subject.label}")
        notes.append(f"head axes: the model's (red) and {subject.label}'s (dark grey, turned "
                     "by its measured head rotation), through the model's head mass centre")
    return notes


def replay_html(
    directory: Result | str | Path,
    compare: Sequence[Result | str | Path] = (),
    options: ReplayOptions | None = None,
    **changes: Any,
) -> str:
    """The self-contained, offline replay page of one run (and the runs compared with it).

    Args:
        directory: The run, or its results folder.
        compare: Further runs (or their folders) shown with it (see ``layout``).
        options: How it is drawn and played (:class:`ReplayOptions`; default: its defaults).
        **changes: Single options changed by name (``speed=0.1``, ``fps=100``...).

    Returns:
        The HTML page (meshcat viewer inlined, geometry once, transforms per frame, the
        page's controls and load colours).

    Raises:
        MeshcatMissingError: meshcat is not installed.
        InputError: On an unknown or bad option.
    """
    require_meshcat()
    from pinneck.apps.viz.controls import controls_html
    from pinneck.apps.viz.scene import build_scene
    from pinneck.apps.viz.static import static_visualizer

    opts = ReplayOptions.of(options, **changes)
    placed, times = _prepare([directory, *compare], opts)
    names = ", ".join(p.run.label for p in placed)
    vis = static_visualizer(f"pinneck replay: {names}", _legend(placed, opts.speed, opts.layout))
    info = build_scene(vis, placed, times, speed=opts.speed,
                       repetitions=opts.repetitions or LOOP, view=opts.view,
                       anatomy=opts.anatomy)
    vis.window.extra = controls_html(info, speed=opts.speed, notes=_notes(placed, info))
    return vis.static_html()


def write_replay_html(directory: Result | str | Path, out: str | Path, **options: object) -> Path:
    """Write :func:`replay_html` of ``directory`` to the file ``out`` atomically.

    Args:
        directory: The run, or its results folder.
        out: HTML file to write.
        **options: As for :func:`replay_html` (``compare``, ``fps``, ``speed``...).

    Returns:
        The file written.
    """
    return atomic_write_text(out, replay_html(directory, **options),  # type: ignore[arg-type]
                             parents=True)


def serve_replay(
    directory: Result | str | Path,
    compare: Sequence[Result | str | Path] = (),
    options: ReplayOptions | None = None,
    *,
    zmq_url: str | None = None,
    open_browser: bool = False,
    wait: bool = True,
    host: str = DEFAULT_HOST,
    **changes: Any,
) -> str:
    """Show runs in a live meshcat viewer and print its URL.

    Args:
        directory: The run, or its results folder.
        compare: Further results folders (see :func:`replay_html`).
        options: How it is drawn and played (:class:`ReplayOptions`; default: its defaults).
        zmq_url: Existing ``meshcat-server`` to use (``tcp://127.0.0.1:6000``); default: start
            one in a subprocess, which lives as long as this process.
        open_browser: Open the viewer URL in the default browser.
        wait: Block until Ctrl-C (needed to keep a server started here alive).
        host: Address the server started here binds to: loopback (``127.0.0.1``, the
            default) or another address of this machine (``0.0.0.0``: every interface; then
            anyone who can reach the machine can open the viewer, which has no password).
        **changes: Single options changed by name (``speed=0.1``...).

    Returns:
        The viewer URL. The server started here serves the ``--html`` page's legend, control
        bar and load colours with meshcat's viewer; with ``zmq_url`` (a server the user runs)
        the page is meshcat's own, with its own animation controls and the load colours
        carried by the animation (:mod:`pinneck.apps.viz.colour_tracks`).

    Raises:
        MeshcatMissingError: meshcat is not installed.
    """
    require_meshcat()
    import meshcat

    from pinneck.apps.viz.scene import build_scene

    opts = ReplayOptions.of(options, **changes)
    placed, times = _prepare([directory, *compare], opts)

    def show(url_zmq: str, own: bool) -> str:
        vis = meshcat.Visualizer(zmq_url=url_zmq)
        info = build_scene(vis, placed, times, speed=opts.speed,
                           repetitions=opts.repetitions or LOOP, view=opts.view,
                           anatomy=opts.anatomy, colour_tracks=True)
        if own:  # the server started here serves the page's controls too
            from pinneck.apps.viz.controls import controls_html
            from pinneck.apps.viz.meshcat_server import PAGE_COMMAND

            legend = html.escape(_legend(placed, opts.speed, opts.layout))
            extra = (f'<div id="pinneck-legend" style="position: absolute; padding: 4px 8px; '
                     f'font: 12px sans-serif; color: #fff; background: rgba(0, 0, 0, 0.45); '
                     f'border-radius: 4px;">{legend}</div>'
                     + controls_html(info, speed=opts.speed, notes=_notes(placed, info)))
            socket = vis.window.zmq_socket
            socket.send_multipart([PAGE_COMMAND.encode(), b"", extra.encode("utf-8")])
            socket.recv()
        url = vis.url()
        print(f"pinneck replay: {_legend(placed, opts.speed, opts.layout)}")
        if open_browser:
            webbrowser.open(url, new=2)
        if wait:
            print(f"pinneck replay: viewer at {url} - press Ctrl-C to stop", flush=True)
            try:
                while True:
                    time.sleep(3600)
            except (KeyboardInterrupt, Stopped):
                pass
        return url

    if zmq_url is not None:  # a server the user runs: meshcat's page, the colours animated
        return show(zmq_url, own=False)
    with serving(host) as (own_zmq, web):  # ends with this command, whatever ends it
        try:
            return show(own_zmq, own=True)
        except Stopped:  # a signal while the scene was being sent
            return web
