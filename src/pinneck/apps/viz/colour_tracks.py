"""The load colours as meshcat animation tracks, for viewers without the replay page's script.

The ``--html`` page colours the parts from one byte per frame and part (:mod:`.controls`); a
viewer served by a meshcat server the user runs (``pinneck replay --zmq-url``) gets only
meshcat's own commands, so there the colours travel in the animation itself: one
``material.color`` track per coloured part, keyed at every frame, on the part's mesh (the
``<object>`` node of its scene path). meshcat's own controls (play, pause, time, speed) then
play colours and motion together.
"""

from __future__ import annotations

import numpy as np
from meshcat.animation import Animation

from pinneck.apps.viz.loads import HEAD_STOPS, RATIO_MAX, RATIO_STOPS, colormap


def colour_rgb(key: str, values: np.ndarray, head_scale_g: float) -> np.ndarray:
    """RGB (n, 3) of a coloured part's series: head acceleration [g] or load / tolerance [-]."""
    if key.endswith(":head"):
        return colormap(HEAD_STOPS, values, head_scale_g)
    return colormap(RATIO_STOPS, values, RATIO_MAX)


def add_colour_tracks(animation: Animation, vis: object, coloured: list[tuple[str, str]],
                      series: dict[str, np.ndarray], head_scale_g: float) -> int:
    """Key every coloured part's colour at every frame of ``animation``.

    Args:
        animation: The animation the scene's motion is in (its frames are the series' samples).
        vis: The root :class:`meshcat.Visualizer` the animation's paths are relative to.
        coloured: (scene path, series key) of each coloured part.
        series: Series key -> values at the frame times.
        head_scale_g: Top of the head colour scale [g].

    Returns:
        The number of parts given a colour track.
    """
    count = 0
    for path, key in coloured:
        values = series.get(key)
        if values is None:
            continue
        rgb = np.round(colour_rgb(key, values, head_scale_g), 4)
        for i, colour in enumerate(rgb.tolist()):
            with animation.at_frame(vis, i) as at:
                at[f"{path}/<object>"].set_property("material.color", "color", colour)
        count += 1
    return count
