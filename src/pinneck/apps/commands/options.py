"""Options several ``pinneck`` sub-commands share: one definition of each flag's form.

Each function adds one option with its flags, type, metavar and choices fixed here, so that
the commands that take it agree; the help text (and, where the commands differ, the default)
stays the command's own, so every ``--help`` reads as it did. Not a sub-command: it is not in
:data:`pinneck.apps.cli.COMMANDS`, and it imports nothing heavy (``pinneck --help`` imports
every command module).
"""

from __future__ import annotations

import argparse
from pathlib import Path

#: ``--follow`` of the replay and the report: the point whose translation the view removes
#: (the values of :data:`pinneck.apps.viz.motion.FOLLOW`; tests/test_cli_options.py checks).
FOLLOW_CHOICES: tuple[str, ...] = ("t1", "torso", "none")
#: ``--view`` of the replay and the video (:data:`pinneck.apps.viz.framing.VIEW_CHOICES`).
VIEW_CHOICES: tuple[str, ...] = ("auto", "sagittal", "frontal")


def add_quiet(p: argparse.ArgumentParser) -> None:
    """``--quiet``, ``-q``: no progress bar or summary."""
    p.add_argument("--quiet", "-q", action="store_true", help="no progress bar or summary")


def add_out(p: argparse.ArgumentParser, help: str, *, metavar: str | None = None) -> None:
    """``--out``, ``-o`` (required): the file or folder the command writes."""
    p.add_argument("--out", "-o", type=Path, required=True, metavar=metavar, help=help)


def add_results_dir(p: argparse.ArgumentParser, help: str) -> None:
    """The positional ``DIR``: a results folder to read."""
    p.add_argument("directory", metavar="DIR", type=Path, help=help)


def add_unloading(p: argparse.ArgumentParser, *, default: str | None, help: str) -> None:
    """``--unloading``: a stop's unloading branch (:class:`pinneck.physics.tissue.Unloading`)."""
    from pinneck.physics.tissue import Unloading  # imported by the command's own parser only

    values = [u.value for u in Unloading]
    values.sort(key=lambda v: v != Unloading.ELASTIC.value)  # the files' default first
    p.add_argument("--unloading", choices=tuple(values), default=default, help=help)


def add_speed(p: argparse.ArgumentParser, *, default: float, help: str) -> None:
    """``--speed S``: playback speed relative to real time."""
    p.add_argument("--speed", type=float, default=default, metavar="S", help=help)


def add_fps(p: argparse.ArgumentParser, *, help: str, default: float | None = None) -> None:
    """``--fps F``: frames per second (of the animation or of the video)."""
    p.add_argument("--fps", type=float, default=default, metavar="F", help=help)


def add_repeat(p: argparse.ArgumentParser, *, default: int | None, help: str) -> None:
    """``--repeat N``: how many times an animation plays."""
    p.add_argument("--repeat", type=int, default=default, metavar="N", help=help)


def add_follow(p: argparse.ArgumentParser, help: str) -> None:
    """``--follow``: the point whose translation the view removes (default t1)."""
    p.add_argument("--follow", choices=FOLLOW_CHOICES, default="t1", help=help)


def add_view(p: argparse.ArgumentParser, help: str) -> None:
    """``--view``: the side or front view, or the one the pulse calls for (default auto)."""
    p.add_argument("--view", choices=VIEW_CHOICES, default="auto", help=help)
