"""Per-process caches of loaded models and tissue sets, keyed on the file they come from.

A sweep or a fit builds hundreds of scenarios from the same URDF and tissue file; parsing
and checking them again for every run cost about a fifth of a compiled run. The caches
return the same (immutable) object for the same file as long as the file is unchanged:
the key holds the resolved path, its size and modification time, and the options that
change the result (the lock), so an edited file is read again.

:class:`~pinneck.occupant.model.NeckModel` and :class:`~pinneck.physics.tissue.TissueSet` are frozen
dataclasses that nothing modifies after loading (``pinneck.physics.dynamics`` copies the Pinocchio
model before setting its gravity), so sharing one object between runs is safe.
"""

from __future__ import annotations

import os
from collections import OrderedDict
from collections.abc import Callable, Hashable
from pathlib import Path
from typing import TYPE_CHECKING, Any, TypeVar

if TYPE_CHECKING:  # pragma: no cover
    from pinneck.occupant.model import NeckModel
    from pinneck.physics.tissue import TissueSet

#: Entries kept per cache (a sweep varies few files; a helmet study makes one per mass).
MAX_ENTRIES = 16
_T = TypeVar("_T")
_CACHES: dict[str, OrderedDict[Hashable, Any]] = {"model": OrderedDict(),
                                                  "tissue": OrderedDict()}


def _identity(path: Path) -> tuple[str, int, int] | None:
    """(resolved path, size, mtime [ns]) of a file, or None when it cannot be stat'ed."""
    try:
        st = os.stat(path)
    except OSError:
        return None
    return str(Path(path).resolve()), st.st_size, st.st_mtime_ns


def _cached(kind: str, key: Hashable | None, load: Callable[[], _T]) -> _T:
    if key is None:  # not a plain file: load (and let the loader raise its own error)
        return load()
    cache = _CACHES[kind]
    if key in cache:
        cache.move_to_end(key)
        return cache[key]  # type: ignore[no-any-return]
    value = load()
    cache[key] = value
    while len(cache) > MAX_ENTRIES:
        cache.popitem(last=False)
    return value


def cached_model(name_or_path: str | Path, *, lock: Any = None) -> NeckModel:
    """:func:`pinneck.occupant.model.load_model`, loaded once per unchanged file and lock.

    Errors are those of ``load_model`` (nothing is cached for a call that raises).
    """
    from pinneck.occupant.model import load_model, parse_lock, resolve_urdf

    try:
        ident = _identity(resolve_urdf(name_or_path))
        key = None if ident is None else (*ident, parse_lock(lock))
    except Exception:  # a bad name or lock: load_model gives the message
        key = None
    return _cached("model", key, lambda: load_model(name_or_path, lock=lock))


def cached_tissue(name_or_path: str | Path) -> TissueSet:
    """:func:`pinneck.physics.tissue.load_tissue`, loaded once per unchanged file."""
    from importlib.resources import files

    from pinneck.physics.tissue import load_tissue

    path = Path(name_or_path)  # load_tissue's order: a file, else a bundled set's name
    if not path.is_file():
        path = Path(str(files("pinneck") / "data" / "tissue" / f"{name_or_path}.toml"))
    ident = _identity(path) if path.is_file() else None
    key = None if ident is None else (str(name_or_path), *ident)
    return _cached("tissue", key, lambda: load_tissue(name_or_path))


def clear() -> None:
    """Forget every cached model and tissue set."""
    for cache in _CACHES.values():
        cache.clear()
