"""Meshcat's static HTML export without a server (imports meshcat: load through :mod:`.replay`).

:class:`StaticWindow` stands in for meshcat's ``ViewerWindow``: it records the commands a
:class:`meshcat.Visualizer` sends into the same scene tree the meshcat server keeps, and
``vis.static_html()`` then returns the page the server's ``get_scene`` would build: the
three.js bundle (``main.min.js``) inlined and every recorded command embedded as a base64
msgpack blob replayed by ``viewer.handle_command_bytearray``. No process, no port, no network:
the page plays offline from ``file://``.
"""

from __future__ import annotations

import base64
import html
from pathlib import Path

import meshcat
import meshcat.visualizer
import umsgpack
from meshcat.servers.tree import SceneTree, find_node, walk

#: The viewer bundle that meshcat's own static export inlines.
MAIN_JS = Path(meshcat.__file__).parent / "viewer" / "dist" / "main.min.js"

_PAGE = """<!DOCTYPE html>
<html>
<head><meta charset="utf-8"><title>{title}</title>
<style>
body {{ margin: 0; }}
#meshcat-pane {{ width: 100vw; height: 100vh; overflow: hidden; }}
#pinneck-legend {{ position: absolute; left: 8px; bottom: 8px; padding: 4px 8px;
  font: 12px sans-serif; color: #fff; background: rgba(0, 0, 0, 0.45); border-radius: 4px; }}
</style></head>
<body>
<div id="meshcat-pane"></div>
{legend}
<script>
{main_js}
</script>
<script>
var viewer = new MeshCat.Viewer(document.getElementById("meshcat-pane"));
{commands}
</script>
{extra}
<script id="embedded-json"></script>
</body>
</html>
"""

_COMMAND = """fetch("data:application/octet-binary;base64,{}")
    .then(res => res.arrayBuffer())
    .then(buffer => viewer.handle_command_bytearray(new Uint8Array(buffer)));
"""


class StaticWindow:
    """A meshcat window that records commands instead of sending them to a server.

    Attributes:
        title: Page title.
        legend: Text shown in the lower-left corner (plain text; escaped).
        extra: HTML put after the viewer's script (the page's own controls), or ``""``.
        web_url: Always ``None`` (nothing is served).
    """

    def __init__(self, title: str = "pinneck replay", legend: str = "") -> None:
        self.tree = SceneTree()
        self.title = title
        self.legend = legend
        self.extra = ""
        self.web_url = None

    def send(self, command: object) -> None:
        """Record one lowered meshcat command, as the meshcat server does."""
        data = command.lower()  # type: ignore[attr-defined]
        kind = data["type"]
        path = [p for p in data.get("path", "").split("/") if p]
        packed = umsgpack.packb(data)
        node = find_node(self.tree, path)
        if kind == "set_transform":
            node.transform = packed
        elif kind == "set_object":
            node.object = packed
            node.properties = []
        elif kind == "set_property":
            node.properties.append(packed)
        elif kind == "set_animation":
            node.animation = packed
        elif kind == "delete":
            if path:
                parent = find_node(self.tree, path[:-1])
                parent.pop(path[-1], None)
            else:
                self.tree = SceneTree()

    def commands(self) -> list[bytes]:
        """The recorded commands in replay order (packed msgpack), the animations last.

        An animation binds its tracks to the objects at its paths when it arrives, so it comes
        after every object: a track on a mesh (the load colours of
        :mod:`pinneck.apps.viz.colour_tracks`) sent before the mesh would bind to a placeholder.
        """
        out: list[bytes] = []
        animations: list[bytes] = []
        for node in walk(self.tree):
            if node.object is not None:
                out.append(node.object)
            out.extend(node.properties)
            if node.transform is not None:
                out.append(node.transform)
            if node.animation is not None:
                animations.append(node.animation)
        return out + animations

    def get_scene(self) -> str:
        """The self-contained HTML page of the recorded scene."""
        blobs = "".join(_COMMAND.format(base64.b64encode(c).decode("ascii"))
                        for c in self.commands())
        legend = (f'<div id="pinneck-legend">{html.escape(self.legend)}</div>'
                  if self.legend else "")
        return _PAGE.format(title=html.escape(self.title), legend=legend,
                            main_js=MAIN_JS.read_text(encoding="utf-8"), commands=blobs,
                            extra=self.extra)

    def close(self) -> None:
        """Nothing to close."""


def static_visualizer(title: str = "pinneck replay", legend: str = "") -> meshcat.Visualizer:
    """A :class:`meshcat.Visualizer` recording into a :class:`StaticWindow`."""
    return meshcat.visualizer.Visualizer(window=StaticWindow(title, legend))


def decode_commands(page: str) -> list[dict]:
    """Decode the commands embedded in a static page (for tests and inspection)."""
    import re

    blobs = re.findall(r'fetch\("data:application/octet-binary;base64,([A-Za-z0-9+/=]+)"\)', page)
    return [umsgpack.unpackb(base64.b64decode(b)) for b in blobs]
