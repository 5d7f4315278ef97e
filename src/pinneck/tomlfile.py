"""Reading the project's TOML input files (scenarios, sweeps, tissue sets, segment factors).

One place for the two errors every reader gives: a missing file (named by the caller's
``source`` and ``key``, e.g. the command-line option) and a file that is not valid TOML (named
by its path, with the parser's message).
"""

from __future__ import annotations

import tomllib
from pathlib import Path
from typing import Any

from pinneck.exceptions import InputError


def parse_toml_file(path: Path) -> dict[str, Any]:
    """The parsed contents of an existing TOML file.

    Raises:
        InputError: The file is not valid TOML (names the file and the parser's message).
    """
    try:
        return tomllib.loads(path.read_text())
    except tomllib.TOMLDecodeError as exc:
        raise InputError(path, None, "invalid TOML", str(exc)) from None


def read_toml(path: str | Path, *, source: str, key: str | None) -> dict[str, Any]:
    """The parsed contents of the TOML file ``path``.

    Args:
        path: The file.
        source: What named the file, for the error (``"scenario"``, ``"--tissue"``...).
        key: The key or field that named it, or None.

    Raises:
        InputError: The file does not exist (names ``source`` and ``key``) or is not valid
            TOML (names the file).
    """
    p = Path(path)
    if not p.is_file():
        raise InputError(source, key, str(p), "an existing TOML file")
    return parse_toml_file(p)
