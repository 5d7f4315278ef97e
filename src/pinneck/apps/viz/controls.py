"""The replay page's own controls and legend: play/pause, speed, time in ms, scrubber, load colours.

They drive meshcat's animator (``viewer.animator``): the clip's time is in playback seconds
(simulated time = clip time x the speed the page was written with) and the speed menu sets the
mixer's time scale. Every frame the script colours the load-coloured parts from the series
embedded in the page (one byte per frame and part: an index into the colour table) and posts the
simulated time to the parent window (the report's cursor listens to it).
"""

from __future__ import annotations

import base64
import html
import json

import numpy as np

from pinneck.apps.viz.loads import HEAD_STOPS, RATIO_MAX, RATIO_STOPS, lut

SPEEDS = (0.01, 0.02, 0.05, 0.1, 0.25, 0.5, 1.0)

_CSS = """
#pinneck-bar { position: absolute; left: 0; right: 0; bottom: 0; display: flex; gap: 10px;
  align-items: center; padding: 6px 10px; font: 13px sans-serif; color: #222;
  background: rgba(255, 255, 255, 0.82); border-top: 1px solid #ccc; }
#pinneck-bar input[type=range] { flex: 1; }
#pinneck-bar button { width: 64px; }
#pinneck-time { font-variant-numeric: tabular-nums; width: 78px; text-align: right; }
#pinneck-key { position: absolute; right: 8px; top: 26px; padding: 5px 7px;
  font: 11px sans-serif; color: #222; background: rgba(255, 255, 255, 0.8);
  border: 1px solid #ccc; border-radius: 4px; width: 150px; max-height: 540px;
  overflow-y: auto; }
#pinneck-key .bar { height: 8px; width: 146px; border: 1px solid #999; }
#pinneck-key .ticks { display: flex; justify-content: space-between; width: 148px;
  font-size: 10px; }
#pinneck-key p { margin: 3px 0; }
#pinneck-key details { margin: 3px 0; }
#pinneck-key table { border-collapse: collapse; font-size: 10px; }
#pinneck-key td { padding: 0 3px 0 0; }
#pinneck-legend { bottom: 44px !important; left: auto !important; right: 8px; width: 150px;
  font-size: 11px !important; }  /* in the strip before the face, not over the torso */
"""

_SCRIPT = """
(function () {
  var D = JSON.parse(document.getElementById("pinneck-data").textContent);
  var bytes = {};
  Object.keys(D.series).forEach(function (k) {
    var s = atob(D.series[k]), b = new Uint8Array(s.length);
    for (var i = 0; i < s.length; i++) b[i] = s.charCodeAt(i);
    bytes[k] = b;
  });
  var play = document.getElementById("pinneck-play");
  var speed = document.getElementById("pinneck-speed");
  var scrub = document.getElementById("pinneck-scrub");
  var readout = document.getElementById("pinneck-time");
  var nodes = null, last = -1, dragging = false, started = false;
  function find(path) {
    return viewer.scene_tree.find(["meshcat"].concat(path.split("/")).concat(["<object>"])).object;
  }
  function ready() {
    if (typeof viewer === "undefined" || viewer.animator.actions.length === 0) return false;
    var found = D.coloured.map(function (c) { return [find(c[0]), c[1]]; });
    if (!found.every(function (f) { return f[0] && f[0].material; })) return false;
    nodes = found;
    return true;
  }
  function simMs() { return D.t0_ms + viewer.animator.time * D.speed * 1000.0; }
  function seekMs(ms) {
    var c = (ms - D.t0_ms) / 1000.0 / D.speed;
    viewer.animator.seek(c);
    viewer.animator.display_progress(c);
  }
  function colour(i) {
    nodes.forEach(function (n) {
      var table = n[1].endsWith(":head") ? D.head_lut : D.ratio_lut, k = 3 * bytes[n[1]][i];
      n[0].material.color.setRGB(table[k], table[k + 1], table[k + 2]);
    });
    viewer.set_dirty();
  }
  var S = 32, K = 4, necks = [];
  function protoMesh() {
    var m = null;
    viewer.scene.traverse(function (o) { if (!m && o.isMesh && o.geometry.index) m = o; });
    return m;
  }
  function makeNeck(n) {  // a tube lofted through rings carried by the vertebrae
    var proto = protoMesh(), root = viewer.scene_tree.find(["meshcat", "pinneck"]).object;
    var links = n.rings.map(function (r) {
      return viewer.scene_tree.find(["meshcat"].concat(r[0].split("/"))).object;
    });
    var rings = (n.rings.length - 1) * K + 1, geom = proto.geometry.clone(), idx = [];
    Object.keys(geom.attributes).forEach(function (k) { geom.deleteAttribute(k); });
    var Attr = proto.geometry.attributes.position.constructor;
    geom.setAttribute("position", new Attr(new Float32Array(rings * S * 3), 3));
    for (var j = 0; j < rings - 1; j++) {
      for (var k = 0; k < S; k++) {
        var a = j * S + k, b = j * S + (k + 1) % S, c = b + S, d = a + S;
        idx.push(a, b, c, a, c, d);
      }
    }
    geom.setIndex(idx);
    var mat = proto.material.clone();
    mat.color.setRGB(n.rgba[0], n.rgba[1], n.rgba[2]);
    mat.opacity = n.rgba[3]; mat.transparent = true; mat.depthWrite = false;
    var mesh = new proto.constructor(geom, mat);
    root.add(mesh);
    return {links: links, rings: n.rings, mesh: mesh, root: root};
  }
  function loft(nk) {
    viewer.scene.updateMatrixWorld(true);
    var t = nk.root.matrixWorld.elements, pos = nk.mesh.geometry.attributes.position.array;
    var keys = nk.rings.map(function (r, i) {
      var e = nk.links[i].matrixWorld.elements, pts = [];
      for (var k = 0; k < S; k++) {
        var a = 2 * Math.PI * k / S, x = r[2] + r[1] * Math.cos(a), y = r[1] * Math.sin(a);
        var z = r[3];
        var d0 = e[0] * x + e[4] * y + e[8] * z + e[12] - t[12];
        var d1 = e[1] * x + e[5] * y + e[9] * z + e[13] - t[13];
        var d2 = e[2] * x + e[6] * y + e[10] * z + e[14] - t[14];
        pts.push([t[0] * d0 + t[1] * d1 + t[2] * d2, t[4] * d0 + t[5] * d1 + t[6] * d2,
                  t[8] * d0 + t[9] * d1 + t[10] * d2]);  // into the root's frame
      }
      return pts;
    });
    var v = 0;
    for (var i = 0; i < keys.length; i++) {
      var subs = i < keys.length - 1 ? K : 1;
      for (var s = 0; s < subs; s++) {
        for (var k = 0; k < S; k++) {
          var p = keys[i][k], q = i < keys.length - 1 ? keys[i + 1][k] : p, f = s / K;
          pos[v++] = p[0] + f * (q[0] - p[0]);
          pos[v++] = p[1] + f * (q[1] - p[1]);
          pos[v++] = p[2] + f * (q[2] - p[2]);
        }
      }
    }
    nk.mesh.geometry.attributes.position.needsUpdate = true;
    nk.mesh.geometry.computeVertexNormals();
    nk.mesh.geometry.computeBoundingSphere();
  }
  function tick() {
    if (nodes === null && !ready()) { requestAnimationFrame(tick); return; }
    if (!started) {
      started = true;
      necks = D.necks.map(makeNeck);
      viewer.animator.mixer.timeScale = parseFloat(speed.value) / D.speed;
      seekMs(D.start_ms);
    }
    var ms = simMs(), i = Math.max(0, Math.min(D.n - 1, Math.round((ms - D.t0_ms) / D.dt_ms)));
    if (i !== last) { colour(i); last = i; }
    necks.forEach(loft);
    readout.textContent = ms.toFixed(1) + " ms";
    if (!dragging) scrub.value = ms;
    play.textContent = viewer.animator.playing ? "pause" : "play";
    if (window.parent !== window) window.parent.postMessage({pinneck_time_ms: ms}, "*");
    requestAnimationFrame(tick);
  }
  play.onclick = function () {
    if (viewer.animator.playing) viewer.animator.pause(); else viewer.animator.play();
  };
  speed.onchange = function () {
    viewer.animator.mixer.timeScale = parseFloat(speed.value) / D.speed;
  };
  scrub.oninput = function () { dragging = true; seekMs(parseFloat(scrub.value)); };
  scrub.onchange = function () { dragging = false; };
  document.addEventListener("keydown", function (e) {
    if (e.code === "Space") { e.preventDefault(); play.onclick(); }
  });
  requestAnimationFrame(tick);
})();
"""


def joint_label(joint: str) -> str:
    """A joint's level as anatomists name it: ``c7_c6`` -> ``C6-C7``, ``c1_head`` -> ``C0-C1``."""
    lower, _, upper = joint.partition("_")
    names = {"head": "C0", "torso": "T1"}
    a, b = (names.get(n, n.upper()) for n in (upper, lower))
    return f"{a}-{b}"


def load_key(loads: object, coloured: list[str]) -> tuple[list[str], str]:
    """Legend lines of the load colours: the largest ratio; and, folded, every joint's peak.

    Args:
        loads: The main run's :class:`pinneck.apps.viz.loads.Loads`.
        coloured: Series keys of the coloured parts (``"0:c7_c6"``); those of joints without a
            tolerance are named as drawn in grey.

    Returns:
        The lines shown and the HTML folded under "more" (every joint's peak, the limits
        tabulated, the table's file).
    """
    peaks = loads.peaks  # type: ignore[attr-defined]
    components = loads.components  # type: ignore[attr-defined]
    out = []
    if peaks:
        joint, (peak, when, what) = max(peaks.items(), key=lambda kv: kv[1][0])
        where = "condyles" if joint.endswith("_head") else "disc"
        out.append(f"<p>peak {peak:.2f}: {where} {joint_label(joint)}<br>{html.escape(what)}, "
                   f"{when * 1e3:.0f} ms</p>")
    joints = dict.fromkeys(k.split(":", 1)[1] for k in coloured if not k.endswith(":head"))
    missing = [joint_label(j) for j in joints if j not in components]
    if missing:
        out.append(f"<p>grey, no tolerance: {html.escape(', '.join(missing))}</p>")
    groups: dict[tuple[str, ...], list[str]] = {}
    for j, comps in components.items():
        groups.setdefault(tuple(comps), []).append(joint_label(j))
    rows = "".join(f"<tr><td>{joint_label(j)}</td><td>{p:.2f}</td><td>{html.escape(w)}</td>"
                   f"<td>{t * 1e3:.0f}&nbsp;ms</td></tr>" for j, (p, t, w) in peaks.items())
    tabulated = "".join(f"<p>limits of {html.escape(', '.join(c))} at "
                        f"{html.escape(', '.join(js))}</p>" for c, js in groups.items())
    source = html.escape(loads.source)  # type: ignore[attr-defined]
    folded = (f"<p>every joint's peak / tolerance:</p><table>{rows}</table>{tabulated}"
              f"<p>sources in {source}</p>")
    return out, folded


def _note(text: str) -> str:
    colour, _, rest = text.partition(" ")
    if len(colour) == 7 and colour.startswith("#") and rest:
        swatch = f'<span style="color: {html.escape(colour)}">&#9644;&#9644;</span> '
        return f"<p>{swatch}{html.escape(rest)}</p>"
    return f"<p>{html.escape(text)}</p>"


def _bar(stops: tuple, n: int = 12) -> str:
    colors = lut(stops, n)
    css = ", ".join(f"rgb({int(r * 255)},{int(g * 255)},{int(b * 255)})" for r, g, b in colors)
    return f'<div class="bar" style="background: linear-gradient(to right, {css})"></div>'


def _ticks(values: list[str]) -> str:
    return '<div class="ticks">' + "".join(f"<span>{v}</span>" for v in values) + "</div>"


def _quantize(values: np.ndarray, top: float) -> str:
    q = np.clip(np.round(np.asarray(values, float) / top * 255.0), 0, 255).astype(np.uint8)
    return base64.b64encode(q.tobytes()).decode("ascii")


def controls_html(info: object, *, speed: float, notes: list[str]) -> str:
    """The control bar, the legend and the script of a replay page.

    Args:
        info: The :class:`pinneck.apps.viz.scene.SceneInfo` of the page.
        speed: Playback speed the animation was written with (relative to real time).
        notes: Lines for the legend (what the lines and ghosts are), plain text; one that
            starts with a colour ``"#rrggbb "`` gets a swatch of it.

    Returns:
        HTML to put after the viewer's script.
    """
    times = info.times  # type: ignore[attr-defined]
    series = info.series  # type: ignore[attr-defined]
    scale = float(info.head_scale_g)  # type: ignore[attr-defined]
    loads = info.loads  # type: ignore[attr-defined]
    t0, t1 = float(times[0]) * 1e3, float(times[-1]) * 1e3
    dt = float(times[1] - times[0]) * 1e3 if len(times) > 1 else 1.0
    start = t0
    if loads is not None and loads.head_g is not None:  # start where the head begins to move
        moving = np.flatnonzero(loads.head_g > 1.5)
        start = max(t0, float(loads.time[moving[0]]) * 1e3 - 15.0) if len(moving) else t0
    encoded = {k: _quantize(v, scale if k.endswith(":head") else RATIO_MAX)
               for k, v in series.items()}
    data = {"t0_ms": t0, "dt_ms": dt, "n": len(times), "speed": speed, "start_ms": start,
            "coloured": [c for c in info.coloured if c[1] in series],  # type: ignore[attr-defined]
            "series": encoded, "necks": info.necks or [],  # type: ignore[attr-defined]
            "ratio_lut": np.round(lut(RATIO_STOPS), 4).ravel().tolist(),
            "head_lut": np.round(lut(HEAD_STOPS), 4).ravel().tolist()}
    default = min(SPEEDS, key=lambda s: abs(s - speed))
    options = "".join(f'<option value="{s:g}"{" selected" if s == default else ""}>{s:g}x</option>'
                      for s in SPEEDS)
    key = ["<p><b>Load / tolerance</b></p>", _bar(RATIO_STOPS),
           _ticks(["0", "0.5", "1", "&ge;1.5"])]
    folded = ""
    if loads is not None:
        shown, folded = load_key(loads, [j for _, j in info.coloured])  # type: ignore[attr-defined]
        key += shown
    key += ["<p><b>Head acceleration</b> [g]</p>", _bar(HEAD_STOPS),
            _ticks(["0", f"{scale / 2:g}", f"{scale:g}"])]
    key += [_note(n) for n in notes if n.startswith("#")]
    key.append("<details><summary>more</summary>" + "".join(_note(n) for n in notes
                                                           if not n.startswith("#"))
               + folded + "</details>")
    return (f"<style>{_CSS}</style>\n"
            f'<div id="pinneck-key">{"".join(key)}</div>\n'
            '<div id="pinneck-bar"><button id="pinneck-play">pause</button>'
            f'<select id="pinneck-speed" title="playback speed">{options}</select>'
            f'<input id="pinneck-scrub" type="range" min="{t0:g}" max="{t1:g}" step="{dt:g}" '
            f'value="{start:g}" title="simulated time [ms]"><span id="pinneck-time">'
            f"{start:.1f} ms</span></div>\n"
            f'<script id="pinneck-data" type="application/json">{json.dumps(data)}</script>\n'
            f"<script>{_SCRIPT}</script>\n")
