"""Two drawing processes started with ``pinneck run``, ready when its result is.

The figures and the replay of a run cost about three times the run of the main job, and the
plotting stack (the plotting library, meshcat, SciPy's spatial and ndimage: 0.6-1 s of
imports) does not depend on the run at all. :class:`Drawers` forks one process before the
scenario is even read; it imports the plotting stack while this process imports Pinocchio and
runs, then forks a sibling that inherits those imports, and goes on to import the replay's.
When the result is saved, both get it (pickled through a pipe, with the staged folder it was
saved to) and each draws its share of the figures and the replay: the same files, drawn by
the same functions as :func:`pinneck.apps.postprocess.write_outputs` draws them (which stays
the path without ``fork`` or without two cores). :meth:`Drawers.draw` returns when both are
done; an error in either is raised here, and :meth:`Drawers.close` ends them if the run fails
first.
"""

from __future__ import annotations

import copyreg
import io
import os
import pickle
import signal
import sys
import threading
import traceback
from multiprocessing import connection
from multiprocessing.connection import Connection
from pathlib import Path
from types import MappingProxyType
from typing import Any

from pinneck.io.results import Result

#: CPU cost of each output [s] (the main job: ``benchmarks/bench_run.py --phases`` and the
#: drawing processes' own clocks, at load 4-5): the two shares are balanced on it. The
#: replay's includes its imports (0.3 s), which the first process makes before it can draw.
COST = {"replay": 0.65, "pose_sequence": 0.45, "joint_coordinates": 0.65, "joint_loads": 0.6,
        "torso_pulse": 0.15, "head_linear_acceleration": 0.12, "head_angular": 0.2,
        "head_displacement": 0.2, "head_rotation_relative_torso": 0.08}
#: Drawn by the first process (with the replay): they need SciPy's spatial module.
FIRST = ("pose_sequence",)
#: CPU of importing SciPy's spatial module [s] (the first process's only).
SPATIAL_IMPORT = 0.2


def can_fork() -> bool:
    """Whether drawing processes can be forked and two cores are there for them."""
    if not hasattr(os, "fork") or sys.platform == "darwin":
        return False
    try:
        return len(os.sched_getaffinity(0)) >= 2
    except AttributeError:  # pragma: no cover - not Linux
        return (os.cpu_count() or 1) >= 2


def shares(stems: list[str], replay: bool) -> tuple[list[str], list[str]]:
    """The outputs of the first process and of the second.

    The first draws the replay and the pose sequence (the outputs that need SciPy's spatial
    module and the replay's stack, which only it imports) and the figures of the split of the
    others (in ``stems`` order within each share) whose larger share costs least
    (:data:`COST`; every split is tried: a hundred at most).
    """
    pinned = (["replay"] if replay else []) + [s for s in stems if s in FIRST]
    rest = [s for s in stems if s not in FIRST]
    cost = [COST.get(s, 0.3) for s in rest]
    base = sum(COST[s] for s in pinned) + (SPATIAL_IMPORT if pinned else 0.0)
    best, best_mask = float("inf"), 0
    for mask in range(1 << len(rest)):
        first = base + sum(c for k, c in enumerate(cost) if mask >> k & 1)
        worst = max(first, sum(cost) + base - first)
        if worst < best - 1e-12:
            best, best_mask = worst, mask
    first_share = [s for k, s in enumerate(rest) if best_mask >> k & 1]
    second_share = [s for k, s in enumerate(rest) if not best_mask >> k & 1]
    return pinned + first_share, second_share


def _read_only(mapping: dict[Any, Any]) -> MappingProxyType[Any, Any]:
    return MappingProxyType(mapping)


def _dumps(obj: object) -> bytes:
    """Pickle ``obj``; the frozen records' read-only mappings as plain dicts made read-only."""
    buffer = io.BytesIO()
    pickler = pickle.Pickler(buffer, protocol=pickle.HIGHEST_PROTOCOL)
    pickler.dispatch_table = {**copyreg.dispatch_table,  # type: ignore[misc]
                              MappingProxyType: lambda m: (_read_only, (dict(m),))}
    pickler.dump(obj)
    return buffer.getvalue()


def _rebuild(cls: type[BaseException], args: tuple, state: dict[str, Any]) -> BaseException:
    """An exception of class ``cls`` with its message ``args`` and attributes (unpickling)."""
    exc = cls.__new__(cls)
    BaseException.__init__(exc, *args)
    exc.__dict__.update(state)
    return exc


class _ErrorPickler(pickle.Pickler):
    """Pickles exceptions by class, message and attributes (see :func:`_rebuild`)."""

    def reducer_override(self, obj: Any) -> Any:
        """Exceptions by :func:`_rebuild`; everything else as usual."""
        if isinstance(obj, BaseException):
            return _rebuild, (type(obj), obj.args, dict(vars(obj)))
        return NotImplemented


def _send_error(conn: Connection, exc: BaseException) -> None:
    """Send an exception back: its class, message and attributes.

    pinneck's errors take other arguments than their message, so the default pickling cannot
    rebuild them.
    """
    from pinneck.exceptions import PinneckError

    if not isinstance(exc, PinneckError):  # a bug: its traceback is only here
        traceback.print_exc()
    buffer = io.BytesIO()
    try:
        _ErrorPickler(buffer, protocol=pickle.HIGHEST_PROTOCOL).dump(exc)
        conn.send(("error", buffer.getvalue()))
    except Exception:  # noqa: BLE001 - attributes that do not pickle
        conn.send(("error", pickle.dumps(RuntimeError(
            "".join(traceback.format_exception_only(type(exc), exc)).strip()))))


def _draw(items: list[str], result: Result) -> dict[str, Any]:
    """Draw ``items`` (figure stems and ``"replay"``) of a saved result; what came out."""
    from pinneck.apps.postprocess import write_replay
    from pinneck.apps.viz.plots import FIGURES, render_figures
    from pinneck.apps.viz.results import load_run
    from pinneck.apps.viz.subject import load_subject

    out: dict[str, Any] = {"files": [], "cursors": {}, "replay": None, "order": list(FIGURES)}
    stems = [s for s in items if s != "replay"]
    if stems:
        run = load_run(result)
        files, cursors = render_figures(run, load_subject(run), stems,
                                        run.directory / "plots", formats=("png",))
        out["files"], out["cursors"] = files, cursors
    if "replay" in items:
        out["replay"] = write_replay(result)
    return out


def _serve(conn: Connection, which: int) -> None:
    """A drawing process: wait for (result, shares), draw its share, send what it wrote."""
    try:
        message = conn.recv()
    except (EOFError, OSError):  # the run failed or was interrupted: nothing to draw
        return
    if message is None:
        return
    result, plots, replay = pickle.loads(message)
    try:
        from pinneck.apps.viz.plots import FIGURES

        work = shares(list(FIGURES) if plots else [], replay)
        conn.send(("done", _draw(work[which], result)))
    except BaseException as exc:  # noqa: BLE001 - every failure goes back to the parent
        _send_error(conn, exc)


def _send_quietly(conn: Connection, message: bytes) -> None:
    """Send ``message``; a process that has ended is reported by its pipe's ``recv``."""
    try:
        conn.send(message)
    except OSError:  # BrokenPipeError: draw() then reads EOF and says the process ended
        pass


def _prepare_plots() -> None:
    import pinneck.apps.viz.plots  # noqa: F401 - the figures and their libraries


def _prepare_first(replay: bool) -> None:
    """What the first process's share needs beyond the figures: SciPy's spatial, meshcat."""
    import scipy.spatial  # noqa: F401 - the pose sequence's and the replay's framing

    import pinneck.apps.viz.loads  # noqa: F401
    if not replay:
        return
    try:
        import meshcat  # noqa: F401
    except ImportError:
        return
    import pinneck.apps.viz.controls  # noqa: F401
    import pinneck.apps.viz.replay  # noqa: F401
    import pinneck.apps.viz.scene  # noqa: F401
    import pinneck.apps.viz.static  # noqa: F401
    import pinneck.apps.viz.tracking  # noqa: F401


class Drawers:
    """Two forked drawing processes (see the module text).

    Args:
        plots: Whether figures will be drawn (the plotting stack is imported early).
        replay: Whether the replay will be written (meshcat's stack is imported early).
    """

    def __init__(self, *, plots: bool, replay: bool) -> None:
        self.plots, self.replay = plots, replay
        here_a, there_a = connection.Pipe()
        here_b, there_b = connection.Pipe()
        sys.stdout.flush()
        sys.stderr.flush()
        pid = os.fork()
        if pid == 0:  # pragma: no cover - the child's coverage is not collected
            code = 0
            try:
                here_a.close()
                here_b.close()
                if plots:
                    _prepare_plots()
                sys.stdout.flush()
                sys.stderr.flush()
                sibling = os.fork()
                if sibling == 0:
                    there_a.close()
                    _serve(there_b, 1)
                else:
                    there_b.close()
                    _prepare_first(replay)
                    _serve(there_a, 0)
                    os.waitpid(sibling, 0)
            except BaseException:  # noqa: BLE001
                traceback.print_exc()
                code = 1
            finally:
                sys.stdout.flush()
                sys.stderr.flush()
                os._exit(code)
        self._pid = pid
        self._drawn = False
        there_a.close()
        there_b.close()
        self._conns = [here_a, here_b]

    def draw(self, result: Result) -> tuple[list[Path], dict[str, Any], Path | None,
                                            list[str]]:
        """Send the saved result and draw.

        Returns:
            The figure files, the time axes by figure stem, the replay file (or None) and the
            figure stems in report order (:data:`pinneck.apps.viz.plots.FIGURES`).
        """
        message = _dumps((result, self.plots, self.replay))
        self._drawn = True
        # One thread a pipe: the message is larger than a pipe's buffer, so a send returns only
        # when its process reads it, and the sibling (ready 0.5 s sooner: it imports neither
        # SciPy's spatial nor meshcat) must not wait for the first process's imports.
        senders = [threading.Thread(target=_send_quietly, args=(conn, message), daemon=True)
                   for conn in self._conns]
        for sender in senders:
            sender.start()
        for sender in senders:
            sender.join()
        files: list[Path] = []
        cursors: dict[str, Any] = {}
        order: list[str] = []
        html = None
        error: BaseException | None = None
        for conn in self._conns:
            try:
                kind, payload = conn.recv()
            except (EOFError, OSError):
                error = error or RuntimeError("a drawing process ended unexpectedly")
                continue
            if kind == "error":
                error = error or pickle.loads(payload)
                continue
            files += payload["files"]
            cursors.update(payload["cursors"])
            order = payload["order"]
            html = html or payload["replay"]
        self.close()
        if error is not None:
            raise error
        return files, cursors, html, order

    def close(self) -> None:
        """End the processes and reap the first.

        After :meth:`draw` they have exited or are exiting; before it (the run failed) the
        first is stopped at once, in the middle of its imports, and its sibling, if forked,
        exits when its pipe closes.
        """
        unused = bool(self._conns) and not self._drawn
        for conn in self._conns:
            conn.close()
        self._conns = []
        if self._pid and unused:
            try:
                os.kill(self._pid, signal.SIGTERM)
            except ProcessLookupError:  # pragma: no cover - it had exited
                pass
        if self._pid:
            try:
                os.waitpid(self._pid, 0)
            except ChildProcessError:  # pragma: no cover
                pass
            self._pid = 0
