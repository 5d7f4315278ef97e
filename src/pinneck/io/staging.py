"""Results folders written atomically: staged in a hidden sibling folder, then renamed.

A command that writes a results folder (``pinneck run``, ``pinneck nbdl``) writes everything
into ``.<name>.partial-XXXX`` next to it and renames that folder to ``<name>`` only when every
file is written. An error or an interrupt on the way removes the staging folder, so the
results folder is either the complete new one or (if it existed) the complete old one, never
half-written. A previous results folder is replaced by a rename swap; a folder with other
files is refused before any work is done (:func:`check_target`).
"""

from __future__ import annotations

import os
import shutil
import tempfile
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

from pinneck.checks.files import output_folder
from pinneck.exceptions import InputError

#: Files that mark a folder as a pinneck results folder (one of them is enough).
RESULT_MARKERS: tuple[str, ...] = ("meta.json", "channels.csv")
#: Middle of a staging folder's name: ``.<name>.partial-XXXX``.
PARTIAL = ".partial-"


def published_name(folder: str | Path) -> str:
    """The name ``folder`` has once published: ``"run"`` for ``.run.partial-x1y2``, else its own.

    Files written while the folder is staged (the replay, the figures) name the run by this.
    """
    name = Path(folder).name
    if name.startswith(".") and PARTIAL in name:
        return name[1:name.rindex(PARTIAL)]
    return name


def check_target(source: str, out: object) -> Path:
    """Check a results folder before the work starts; return it as a Path.

    Allowed: a new folder, an empty folder, or a previous results folder (one holding
    ``meta.json`` or ``channels.csv``), which is replaced as a whole.

    Raises:
        InputError: Not a valid folder path, or an existing folder with other files.
    """
    p = output_folder(source, out)
    try:
        if p.is_dir() and any(p.iterdir()) and not any(
                (p / m).is_file() for m in RESULT_MARKERS):
            raise InputError(source, None, str(p), "a new or empty folder, or a previous "
                             "results folder (this one holds other files, which the results "
                             "would replace)")
    except OSError as exc:
        raise InputError(source, None, str(p), f"a readable folder ({exc.strerror})") from None
    return p


@contextmanager
def staged_folder(out: str | Path, *, source: str = "--out") -> Iterator[Path]:
    """Yield a staging folder; on success it becomes ``out`` in one rename.

    Args:
        out: The results folder.
        source: Name of the option that gave it, for messages.
    """
    target = check_target(source, out)
    parent = target.absolute().parent
    parent.mkdir(parents=True, exist_ok=True)
    stage = Path(tempfile.mkdtemp(prefix=f".{target.name}{PARTIAL}", dir=parent))
    umask = os.umask(0o022)
    os.umask(umask)
    stage.chmod(0o777 & ~umask)  # mkdtemp makes 0700; a results folder is an ordinary one
    try:
        yield stage
    except BaseException:
        shutil.rmtree(stage, ignore_errors=True)
        raise
    publish(stage, target)


def publish(stage: Path, target: Path) -> None:
    """Rename the complete folder ``stage`` to ``target`` (swapping out an old one)."""
    target = target.absolute()
    if not target.exists():
        os.replace(stage, target)
        return
    if target.is_dir() and not any(target.iterdir()):
        target.rmdir()
        os.replace(stage, target)
        return
    old = Path(tempfile.mkdtemp(prefix=f".{target.name}.old-", dir=target.parent))
    old.rmdir()
    os.replace(target, old)
    try:
        os.replace(stage, target)
    except OSError:
        os.replace(old, target)  # put the old results back
        raise
    shutil.rmtree(old, ignore_errors=True)
