"""The ``pinneck`` command line: one sub-command per module in :mod:`pinneck.apps.commands`."""

from __future__ import annotations

import argparse
import importlib
import sys

from pinneck._version import __version__
from pinneck.exceptions import PinneckError

#: Sub-command modules, in the order ``pinneck --help`` lists them. Each module defines
#: ``add_parser(subparsers)``, which registers its parser and sets ``func`` (args -> exit code).
COMMANDS: tuple[str, ...] = (
    "run", "nbdl", "validate", "calibrate", "injury", "plot", "replay", "video", "report",
    "scale", "sweep",
)


def build_parser(only: str | None = None) -> argparse.ArgumentParser:
    """Build the top-level parser with every sub-command registered.

    Args:
        only: Register this sub-command in full and the others by their one-line help
            (``HELP`` of their module) only, so that a command line imports what its own
            command needs and ``pinneck --help`` nothing heavy. Default: all in full.
    """
    parser = argparse.ArgumentParser(
        prog="pinneck",
        description="Head-neck(-jaw) dynamics in crashes: simulate, rate, judge and replay.",
    )
    parser.add_argument("--version", action="version", version=f"pinneck {__version__}")
    subparsers = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)
    for name in COMMANDS:
        module = importlib.import_module(f"pinneck.apps.commands.{name}")
        if only is None or name == only or not hasattr(module, "HELP"):
            module.add_parser(subparsers)  # (a module without HELP: in full, as before)
        else:
            subparsers.add_parser(name, help=module.HELP, add_help=False)
    return parser


def _command_of(argv: list[str]) -> str:
    """The sub-command named on a command line ("" if none): its first non-option word."""
    for word in argv:
        if not word.startswith("-"):
            return word
    return ""


def main(argv: list[str] | None = None) -> int:
    """Run the command line; return the process exit code.

    Bad input (any :class:`~pinneck.exceptions.PinneckError`, or a file the system refuses)
    prints one line, ``pinneck COMMAND: error: ...``, and returns 2; Ctrl-C returns 130.
    """
    words = sys.argv[1:] if argv is None else argv
    parser = build_parser(_command_of(words))
    args = parser.parse_args(words)
    try:
        return int(args.func(args) or 0)
    except PinneckError as exc:
        _error(args.command, str(exc))
        return 2
    except OSError as exc:  # the file system refused (permissions, disk full...): not a bug
        where = f"{exc.filename}: " if exc.filename else ""
        _error(args.command, f"{where}{exc.strerror or exc}")
        return 2
    except KeyboardInterrupt:
        _error(args.command, "interrupted (no results were written)")
        return 130


def _error(command: str, message: str) -> None:
    """Print one clean line: ``pinneck COMMAND: error: MESSAGE`` (newlines folded)."""
    text = " ".join(message.split())
    print(f"pinneck {command}: error: {text}", file=sys.stderr)


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
