"""``plots/time_axes.json``: where each figure's time axes are (the report's cursor reads it).

Its own light module (no matplotlib) so that a process that did not draw the figures, the
parent of :mod:`pinneck.apps.drawers`' drawing processes, can write it from their answers.
"""

from __future__ import annotations

import json
from collections.abc import Iterable
from pathlib import Path

from pinneck.io.fileio import atomic_write_bytes

#: Where the time axes of each figure are (read by the report's cursor).
CURSOR_FILE = "time_axes.json"


def write_time_axes(target: Path, cursors: dict[str, list[list[float]]],
                    order: Iterable[str]) -> Path:
    """Write :data:`CURSOR_FILE` into ``target``: each figure's time axes, in ``order``.

    Args:
        target: The plots folder.
        cursors: Figure stem -> its time axes ([x0, x1, y0, y1, t0, t1] each).
        order: The figure stems in report order (:data:`pinneck.apps.viz.plots.FIGURES`).
    """
    ordered = {stem: cursors[stem] for stem in order if stem in cursors}
    return atomic_write_bytes(target / CURSOR_FILE, json.dumps(ordered).encode("utf-8"),
                              parents=True)
