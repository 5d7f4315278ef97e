"""A progress bar over simulated time (tqdm), shown only when asked for."""

from __future__ import annotations

import sys

from tqdm import tqdm


class ProgressBar:
    """Progress of a run in simulated milliseconds.

    Args:
        total: Simulated end time [s].
        enabled: Show the bar (on stderr); when False every call is a no-op.
        desc: Label.
    """

    def __init__(self, total: float, *, enabled: bool, desc: str) -> None:
        self._bar = (tqdm(total=round(total * 1e3, 3), unit="ms", desc=desc, file=sys.stderr,
                          bar_format="{l_bar}{bar}| {n:.1f}/{total:.1f} ms [{elapsed}]",
                          leave=False, mininterval=0.25) if enabled and sys.stderr.isatty()
                     else None)
        self._done = 0.0

    def update(self, t: float) -> None:
        """Advance to simulated time t [s] (never backwards)."""
        if self._bar is None:
            return
        ms = round(t * 1e3, 3)
        if ms > self._done + 0.5:
            self._bar.update(ms - self._done)
            self._done = ms

    def close(self) -> None:
        """Remove the bar."""
        if self._bar is not None:
            self._bar.close()
