"""Reading the project's TOML input files (scenarios, sweeps, tissue sets, segment factors).

One place for the two errors every reader gives: a missing file (named by the caller's
``source`` and ``key``, e.g. the command-line option) and a file that is not valid TOML (named
by its path, with the parser's message).
"""

from __future__ import annotations

import re
import tomllib
from pathlib import Path
from typing import Any

from pinneck.checks.files import existing_file, read_text
from pinneck.exceptions import InputError


def parse_toml_file(path: Path) -> dict[str, Any]:
    """The parsed contents of an existing TOML file.

    Raises:
        InputError: The file is not UTF-8 text or not valid TOML (names the file, the line
            and the parser's message).
    """
    text = read_text(path)
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        where = re.search(r"\(at line (\d+), column (\d+)\)", str(exc))
        line = int(where.group(1)) if where else text.count("\n") + 1  # at end of document
        raise InputError(path, f"column {where.group(2)}" if where else None, "invalid TOML",
                         re.sub(r"\s*\(at line.*\)$", "", str(exc)) + " (TOML syntax)",
                         line=line) from None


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
    p = existing_file(source, key, path, "an existing TOML file")
    return parse_toml_file(p)
