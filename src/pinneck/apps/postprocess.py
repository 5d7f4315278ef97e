"""Post-run outputs of ``pinneck run``: plots and the browser replay, on two cores.

The figures and the replay take two to three times the run itself, and each is independent
of the others. :func:`write_outputs` splits them between this process and one forked child
(it inherits the result and the plotting modules, imported once before the fork: nothing
is re-read or pickled but the list of files and the figures' time axes coming back), so on
two cores the wall time is about the larger half. The files are the same bytes as written
one after the other (each figure is drawn the same way in either process); without
``fork`` (Windows, macOS spawn) or on one core they are written in this process.
"""

from __future__ import annotations

import multiprocessing as mp
import os
import sys
from pathlib import Path
from typing import TYPE_CHECKING, Any

from pinneck.io.results import Result

if TYPE_CHECKING:  # pragma: no cover
    from pinneck.apps.drawers import Drawers

#: Figures drawn in the child, the replay and the others here: about equal halves of the
#: main job's drawing time (pose sequence 1.1 s, joint loads 0.7 s, ... ; replay 1.1 s).
CHILD_FIGURES = ("pose_sequence", "joint_loads", "head_angular",
                 "head_rotation_relative_torso")
#: The result the forked child draws (set just before the fork, inherited by the child).
_JOB: dict[str, Any] = {}


def write_plots(result: Result) -> list[Path]:
    """Write the standard plots of a saved result (PNG only, for speed); return the files."""
    from pinneck.apps.viz.plots import make_plots

    return list(make_plots(result, formats=("png",)))


def write_replay(result: Result) -> Path | None:
    """Write ``replay.html`` (offline meshcat replay) beside a saved result, if meshcat is in."""
    try:
        import meshcat  # noqa: F401
    except ImportError:
        print("note: meshcat is not installed, no replay written (pip install 'pinneck[viz]')",
              file=sys.stderr)
        return None
    from pinneck.apps.viz.replay import write_replay_html

    return write_replay_html(result, Path(result.directory or ".") / "replay.html")


def _cores() -> int:
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # pragma: no cover - not Linux
        return os.cpu_count() or 1


def _figures(stems: list[str]) -> tuple[list[Path], dict[str, list[list[float]]]]:
    from pinneck.apps.viz.plots import render_figures
    from pinneck.apps.viz.results import load_run
    from pinneck.apps.viz.subject import load_subject

    run = load_run(_JOB["result"])
    target = run.directory / "plots"
    return render_figures(run, load_subject(run), stems, target, formats=("png",))


def write_outputs(result: Result, *, plots: bool = True, replay: bool = True,
                  parallel: bool | None = None, drawers: Drawers | None = None) -> list[Path]:
    """Write the plots (PNG, as :func:`write_plots`) and the replay of a saved result.

    Args:
        result: The result, saved (its ``directory`` is the results folder).
        plots: Write ``plots/`` (the figures and ``plots/time_axes.json``).
        replay: Write ``replay.html`` (when meshcat is installed).
        parallel: Split the work with a forked child (default: where ``fork`` exists and
            this process may use two cores or more).
        drawers: Drawing processes started earlier (:mod:`pinneck.apps.drawers`): they draw
            everything (``parallel`` is not used).

    Returns:
        The files written: the figures in :data:`pinneck.apps.viz.plots.FIGURES` order, then the
        replay; the same list as :func:`write_plots` then :func:`write_replay`.
    """
    if drawers is not None:  # (this process imports no plotting module)
        from pinneck.apps.viz.cursors import write_time_axes

        drawn, cursors, page, stems = drawers.draw(result)
        files = {p.stem: p for p in drawn}
        if plots:
            write_time_axes(Path(result.directory or ".") / "plots", cursors, stems)
        return [files[s] for s in stems if s in files] + ([page] if page is not None else [])
    if not plots:
        out = write_replay(result) if replay else None
        return [out] if out is not None else []
    # imported before the fork (the plotting library, SciPy's spatial: about 1 s): once, not
    # once in each process
    from pinneck.apps.viz.plots import FIGURES, write_cursors

    if parallel is None:
        parallel = "fork" in mp.get_all_start_methods() and _cores() >= 2
    stems = list(FIGURES)
    child = [s for s in stems if s in CHILD_FIGURES] if replay else stems[::2]
    here = [s for s in stems if s not in child]
    _JOB["result"] = result
    try:
        if parallel:
            from concurrent.futures import ProcessPoolExecutor

            with ProcessPoolExecutor(max_workers=1, mp_context=mp.get_context("fork")) as ex:
                future = ex.submit(_figures, child)
                mine = _figures(here)
                html = write_replay(result) if replay else None
                theirs = future.result()
        else:
            theirs, mine = _figures(child), _figures(here)
            html = write_replay(result) if replay else None
    finally:
        _JOB.clear()
    files = {p.stem: p for p in theirs[0] + mine[0]}
    write_cursors(Path(result.directory or ".") / "plots", {**theirs[1], **mine[1]})
    written = [files[s] for s in stems if s in files]
    return written + ([html] if html is not None else [])
