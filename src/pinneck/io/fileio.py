"""Writing files safely: atomic writes, and values made JSON-ready.

Every file pinneck writes goes through :func:`atomic_write_bytes`: a reader sees the old file
or the new one, never half of one.
"""

from __future__ import annotations

import math
import os
import tempfile
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np


def atomic_write_bytes(path: str | os.PathLike[str], data: bytes, *,
                       parents: bool = False) -> Path:
    """Write ``data`` to ``path`` atomically and return the path.

    A temporary file in the same folder is flushed to disk, then renamed over the target.

    Args:
        path: Destination file.
        data: File contents.
        parents: Create the destination's folder (and its parents) first.

    Raises:
        OSError: The folder does not exist (and ``parents`` is false) or cannot be written;
            no temporary file is left.
    """
    target = Path(path)
    if parents:
        target.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=target.parent, prefix=f".{target.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "wb") as fh:
            fh.write(data)
            fh.flush()
            os.fsync(fh.fileno())
        os.chmod(tmp, 0o644)  # mkstemp creates 0600; results are meant to be shared
        os.replace(tmp, target)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return target


def atomic_write_text(path: str | os.PathLike[str], text: str, *, parents: bool = False) -> Path:
    """Write UTF-8 ``text`` atomically (see :func:`atomic_write_bytes`)."""
    return atomic_write_bytes(path, text.encode("utf-8"), parents=parents)


def jsonable(obj: Any) -> Any:
    """``obj`` with numpy values, tuples, mappings and paths turned into JSON types.

    Non-finite floats become strings (``"nan"``, ``"inf"``): JSON has no such numbers.
    """
    if isinstance(obj, Mapping):
        return {str(k): jsonable(v) for k, v in obj.items()}
    if isinstance(obj, list | tuple):
        return [jsonable(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return jsonable(obj.tolist())
    if isinstance(obj, np.generic):
        return jsonable(obj.item())
    if isinstance(obj, float) and not math.isfinite(obj):
        return str(obj)
    if isinstance(obj, Path):
        return str(obj)
    return obj
