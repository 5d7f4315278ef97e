"""Visualisation of saved runs: browser replay (meshcat), figures, one-file HTML report.

The code lives in the package (not in the repository's top-level ``viz/`` folder) so that it
works from a non-editable install. Nothing here needs the simulator: only a results folder
(``channels.csv``, ``meta.json``, ``model.urdf`` with ``meshes/``). meshcat is optional
(``pip install 'pinneck[viz]'``) and imported only when a replay is asked for.

Submodules are imported lazily: ``import pinneck.apps.viz`` is cheap.
"""

from __future__ import annotations

import importlib
from typing import Any

_EXPORTS = {
    "load_run": "pinneck.apps.viz.results",
    "Run": "pinneck.apps.viz.results",
    "make_plots": "pinneck.apps.viz.plots",
    "write_report": "pinneck.apps.viz.report",
    "replay_html": "pinneck.apps.viz.replay",
    "write_replay_html": "pinneck.apps.viz.replay",
    "serve_replay": "pinneck.apps.viz.replay",
    "MeshcatMissingError": "pinneck.apps.viz.replay",
    "write_demo_run": "pinneck.apps.viz.demo",
}

__all__ = sorted(_EXPORTS)


def __getattr__(name: str) -> Any:
    """Import the public names on first use."""
    if name not in _EXPORTS:
        raise AttributeError(f"module 'pinneck.apps.viz' has no attribute {name!r}")
    return getattr(importlib.import_module(_EXPORTS[name]), name)
