"""Real-browser tests of the offline replay and the report (headless Chromium).

Chromium is driven over the DevTools protocol on a pipe (:mod:`pinneck.apps.viz.browser`), so no
Python package and no browser download is needed. Skipped when no Chromium is installed, unless
the environment variable CI is set (then absence fails). Set PINNECK_SCREENSHOT_DIR to keep the
screenshots. The acceptance tests of issue 16 open the main job's own ``replay.html`` (the
session fixture ``main_job``) in an 800 x 600 view.
"""

from __future__ import annotations

import base64
import io
import os
import time
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("meshcat")
Image = pytest.importorskip("PIL.Image")

from pinneck.apps.viz.browser import Browser, find_chromium  # noqa: E402
from pinneck.apps.viz.demo import write_demo_run  # noqa: E402
from pinneck.apps.viz.replay import write_replay_html  # noqa: E402
from pinneck.apps.viz.report import write_report  # noqa: E402
from pinneck.io.results import read_injury  # noqa: E402


def _chromium() -> str:
    found = find_chromium()
    if found:
        return found
    if os.environ.get("CI", "").strip().lower() not in ("", "0", "false", "no"):
        pytest.fail("CI is set but no Chromium was found (apt-get install -y chromium)")
    pytest.skip("no Chromium installed (apt-get install -y chromium); set CI to make this fail")


def _changed(a: np.ndarray, b: np.ndarray, tol: int = 30) -> float:
    """Fraction of pixels whose RGB differs by more than ``tol`` (sum of channel differences)."""
    return float(np.mean(np.abs(a - b).sum(axis=2) > tol))


def _data_url_pixels(url: str) -> np.ndarray:
    data = base64.b64decode(url.split(",", 1)[1])
    return np.asarray(Image.open(io.BytesIO(data)).convert("RGB"), dtype=int)


@pytest.fixture(scope="module")
def browser(tmp_path_factory):
    exe = _chromium()
    b = Browser(exe, tmp_path_factory.mktemp("chromium-profile"))
    yield b
    b.close()


@pytest.fixture(scope="module")
def shots(tmp_path_factory) -> Path:
    keep = os.environ.get("PINNECK_SCREENSHOT_DIR")
    folder = Path(keep) if keep else tmp_path_factory.mktemp("screenshots")
    folder.mkdir(parents=True, exist_ok=True)
    return folder


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory) -> Path:
    return write_demo_run(tmp_path_factory.mktemp("results") / "run", injury=True,
                          nbdl_subject="1635")


def test_harness_sees_console_errors(browser):
    browser.errors.clear()
    browser.open("data:text/html,<script>console.error('boom'); undefined_function();</script>")
    browser.drain()
    assert len(browser.errors) == 2
    browser.errors.clear()


HIDE = 'viewer.scene_tree.find(["meshcat", "pinneck"]).object.visible = {}; viewer.set_dirty();'


def test_static_replay_renders_and_animates(browser, run_dir, shots):
    page = write_replay_html(run_dir, run_dir / "replay.html", speed=0.1, repetitions=1)
    browser.open(page.resolve().as_uri())
    browser.wait_js("typeof viewer !== 'undefined' && viewer.animator.duration > 2.9")
    assert browser.js("!!viewer.renderer.getContext()"), "no WebGL context"
    time.sleep(0.3)
    first = browser.screenshot(shots / "replay_1.png")
    t1 = browser.js("viewer.animator.time")
    time.sleep(0.8)
    second = browser.screenshot(shots / "replay_2.png")
    t2 = browser.js("viewer.animator.time")
    assert t2 > t1, "animation clock did not advance"
    assert _changed(first, second) > 0.001, "two screenshots 0.8 s apart are identical"
    browser.js("viewer.animator.pause();" + HIDE.format("false"))
    time.sleep(0.2)
    background = browser.screenshot(shots / "replay_background.png")
    browser.js(HIDE.format("true"))
    time.sleep(0.2)
    drawn = browser.screenshot(shots / "replay_paused.png")
    assert _changed(background, drawn) > 0.01, "the model draws nothing over the background"
    browser.drain()
    assert browser.errors == []


def test_report_opens_offline(browser, run_dir, shots):
    report = write_report(run_dir, speed=0.1, repetitions=1)
    browser.errors.clear()
    browser.viewport(1280, 900)
    browser.open(report.resolve().as_uri())
    n_images = browser.js("Array.from(document.images).filter("
                          "i => i.complete && i.naturalWidth > 0).length")
    assert n_images == browser.js("document.images.length") == 8  # pose sequence first
    assert browser.js("document.images[0].alt") == "pose_sequence"
    assert browser.js("document.querySelectorAll('table').length") >= 3
    frame = "document.querySelector('iframe.replay').contentWindow"
    browser.wait_js(f"{frame}.viewer !== undefined && {frame}.viewer.animator.duration > 0")
    browser.js("document.querySelector('iframe.replay').scrollIntoView()")
    time.sleep(0.5)
    browser.screenshot(shots / "report_replay.png")
    drawn = browser.js(f"{frame}.viewer.animator.pause(); {frame}.viewer.capture_image()")
    browser.js(f"{frame}." + HIDE.format("false").replace("viewer.set_dirty", f"{frame}.viewer"
                                                          ".set_dirty"))
    hidden = browser.js(f"{frame}.viewer.capture_image()")
    assert _changed(_data_url_pixels(drawn), _data_url_pixels(hidden)) > 0.01
    browser.drain()
    assert browser.errors == []


# ------------------------------------------------ issue 16: the main job's replay.html

READY = ("typeof viewer !== 'undefined' && viewer.animator.actions.length > 0 && "
         "document.getElementById('pinneck-time').textContent !== ''")
TIME = "parseFloat(document.getElementById('pinneck-time').textContent)"


@pytest.fixture(scope="module")
def main_replay(main_job) -> Path:
    page = main_job.folder / "replay.html"
    assert page.is_file(), "pinneck run wrote no replay.html"
    return page


def _open_main(browser, page: Path) -> None:
    browser.errors.clear()
    browser.viewport(800, 600)
    browser.open(page.resolve().as_uri())
    browser.wait_js(READY)
    browser.wait_js(f"{TIME} > 0")  # the page's own clock has started


def test_main_replay_is_small(main_replay):
    size = main_replay.stat().st_size
    print(f"main job replay.html: {size / 1e6:.2f} MB")
    assert size < 3e6


#: The head's projected box in page pixels [[left, top], [right, bottom]], from every vertex of
#: the head's mesh as the page's camera projects it, and how many of them fall in the page
#: element ELEMENT (the legend, the run's label).
HEAD_BOX = """(function (key) {
  var D = JSON.parse(document.getElementById('pinneck-data').textContent);
  var c = D.coloured.find(c => c[1].endsWith(':head'));
  var o = viewer.scene_tree.find(['meshcat'].concat(c[0].split('/')).concat(['<object>'])).object;
  viewer.scene.updateMatrixWorld(true);
  var p = o.geometry.attributes.position, v = o.position.clone();
  var w = window.innerWidth, h = window.innerHeight, lo = [1e9, 1e9], hi = [-1e9, -1e9];
  var under = 0, r = key.getBoundingClientRect();
  for (var i = 0; i < p.count; i++) {
    v.fromBufferAttribute(p, i).applyMatrix4(o.matrixWorld).project(viewer.camera);
    var x = (v.x + 1) / 2 * w, y = (1 - v.y) / 2 * h;
    lo = [Math.min(lo[0], x), Math.min(lo[1], y)]; hi = [Math.max(hi[0], x), Math.max(hi[1], y)];
    if (x > r.left && x < r.right && y > r.top && y < r.bottom) under++;
  }
  return [lo, hi, under];
})(document.getElementById('ELEMENT'))"""
RECT = ("(function (e) {{ var r = e.getBoundingClientRect(); return [r.left, r.top, r.right, "
        "r.bottom]; }})(document.getElementById('{}'))")


def test_main_replay_fills_the_view(browser, main_replay, shots):
    """The model's share of the 800 x 600 view over the event, and the head always in view.

    Issue 16 asks for at least 30 %. The view (orthographic, following T1's translation) is a
    window as tall as the model is at its tallest instant (upright: the head's top to 35 mm
    below T1, 340 mm with the margins in the main job), not the head's whole 383 mm sweep; it
    dips with the chin at full flexion (:mod:`pinneck.apps.viz.tracking`). Measured in Chromium:
    30.6 % (upright, before and as the head starts to move) to 34.9 % (full flexion), mean
    32.7 % at 10 ms steps; the fixed view of the whole sweep it replaces gave 27.0 to 28.9 %
    (12 % before the issue). A pixel is the model's where the same view with the model hidden
    differs, so the legend and the bar count only where the model shows through them. At every
    sampled time the head (every vertex as the page's camera projects it) is inside the view,
    above the control bar and clear of the legend.
    """
    _open_main(browser, main_replay)
    browser.js("viewer.animator.pause()")
    time.sleep(0.3)
    shares = {}
    bar = browser.js(RECT.format("pinneck-bar"))
    key = browser.js(RECT.format("pinneck-key"))
    for ms in (None, *np.arange(0.0, 300.0, 20.0), 295.0):
        if ms is not None:
            browser.js(f"var s = document.getElementById('pinneck-scrub'); s.value = {ms}; "
                       "s.dispatchEvent(new Event('input')); s.dispatchEvent(new Event('change'));")
            time.sleep(0.3)
        now = browser.js(TIME)
        drawn = browser.screenshot(shots / f"main_replay_{now:.0f}ms.png")
        (left, top), (right, bottom), under = browser.js(HEAD_BOX.replace("ELEMENT",
                                                                          "pinneck-key"))
        under_label = browser.js(HEAD_BOX.replace("ELEMENT", "pinneck-legend"))[2]
        assert left >= 0 and top >= 0 and right <= 800 and bottom <= bar[1], (
            f"the head leaves the view at {now} ms: {left:.0f}-{right:.0f} x "
            f"{top:.0f}-{bottom:.0f} px (bar from {bar[1]:.0f} px)")
        assert under == 0, f"{under} head vertices under the legend {key} at {now} ms"
        assert under_label == 0, f"{under_label} head vertices under the run's label at {now} ms"
        browser.js(HIDE.format("false"))
        time.sleep(0.3)
        empty = browser.screenshot(shots / f"main_replay_{now:.0f}ms_background.png")
        browser.js(HIDE.format("true"))
        time.sleep(0.2)
        assert drawn.shape[:2] == (600, 800)
        shares[f"{now:.0f} ms"] = _changed(drawn, empty)
    values = np.array(list(shares.values()))
    print(f"the model covers of the 800x600 view: min {values.min():.1%}, mean "
          f"{values.mean():.1%}; " + ", ".join(f"{k} {v:.1%}" for k, v in shares.items()))
    assert values.min() >= 0.30, shares
    browser.drain()
    assert browser.errors == []


def test_main_replay_plays_slowly_and_loops(browser, main_replay, shots):
    _open_main(browser, main_replay)
    browser.js("viewer.animator.seek(0.1 / 0.05); viewer.animator.play()")  # 100 ms, mid-event
    first = browser.screenshot(shots / "main_replay_a.png")
    t_first = browser.js(TIME)
    time.sleep(0.5)
    second = browser.screenshot(shots / "main_replay_b.png")
    t_second = browser.js(TIME)
    assert _changed(first, second) > 0.005, "two screenshots 0.5 s apart are the same"
    # 0.05x: 0.5 s of wall time (plus the screenshots' time) is some 25 to 60 ms simulated.
    assert 15.0 < t_second - t_first < 120.0
    assert browser.js("viewer.animator.actions[0].loop") == 2201  # THREE.LoopRepeat
    browser.js("viewer.animator.seek(viewer.animator.duration - 0.05)")
    time.sleep(0.6)
    assert browser.js("viewer.animator.playing") and browser.js(TIME) < 100.0, "no loop"
    browser.drain()
    assert browser.errors == []


def test_main_replay_controls_and_load_colours(browser, main_replay, main_job):
    _open_main(browser, main_replay)
    browser.js("document.getElementById('pinneck-play').click()")
    time.sleep(0.3)
    assert not browser.js("viewer.animator.playing")
    paused = browser.js(TIME)
    time.sleep(0.4)
    assert browser.js(TIME) == paused
    colour_of = ("(function () {{ var c = JSON.parse(document.getElementById('pinneck-data')"
                 ".textContent).coloured.find(c => c[1].endsWith(':{}')); return viewer"
                 ".scene_tree.find(['meshcat'].concat(c[0].split('/')).concat(['<object>']))"
                 ".object.material.color.toArray(); }})()")
    condyle, disc = colour_of.format("c1_head"), colour_of.format("c2_c1")

    def scrub(ms: float) -> None:
        browser.js(f"var s = document.getElementById('pinneck-scrub'); s.value = {ms}; "
                   "s.dispatchEvent(new Event('input')); s.dispatchEvent(new Event('change'));")
        time.sleep(0.3)

    scrub(10.0)
    assert browser.js(TIME) == pytest.approx(10.0, abs=1.1)
    quiet, quiet_disc = browser.js(condyle), browser.js(disc)
    # the largest C1-head margin of pinneck injury on the main job (about 0.41 of a tolerance
    # on the validated NBDL 1635 case)
    peak = max((m for m in read_injury(main_job.folder).joint_load_margins
                if m["joint"] == "c1_head" and m["margin"] is not None),
               key=lambda m: m["margin"])
    assert peak["margin"] > 0.3
    scrub(1e3 * peak["time_s"])
    assert browser.js(TIME) == pytest.approx(1e3 * peak["time_s"], abs=1.1)
    loaded = browser.js(condyle)
    assert loaded[2] < quiet[2] - 0.3, f"condyles not coloured by load: {quiet} -> {loaded}"
    # the C1-C2 disc at its peak tension: about 0.26 of the whole neck's 3373 N (Yoganandan
    # 1996, the bundled table) in the main job, a third of the way from grey to red
    tension = next(m for m in read_injury(main_job.folder).joint_load_margins
                   if m["joint"] == "c2_c1" and m["direction"] == "tension")
    assert tension["margin"] > 0.2
    scrub(1e3 * tension["time_s"])
    loaded_disc = browser.js(disc)
    assert loaded_disc[2] < quiet_disc[2] - 0.2, f"disc not coloured: {quiet_disc} -> {loaded_disc}"
    browser.js("var s = document.getElementById('pinneck-speed'); s.value = '0.1'; "
               "s.dispatchEvent(new Event('change'));")
    assert browser.js("viewer.animator.mixer.timeScale") == pytest.approx(2.0)
    legend = browser.js("document.getElementById('pinneck-key').textContent")
    assert "condyles C0-C1" in legend and "Head acceleration" in legend
    # every joint drawn has a tolerance of the bundled table (axial force below C1), so no
    # joint is said to be grey; below C1 the table has axial-force limits only
    assert "no tolerance" not in legend
    assert "limits of force_z at C1-C2, C2-C3, C3-C4, C4-C5, C5-C6, C6-C7, C7-T1" in legend
    browser.drain()
    assert browser.errors == []


def test_report_cursor_follows_the_replay(browser, main_job, tmp_path):
    report = write_report(main_job.folder, tmp_path / "report.html")
    browser.errors.clear()
    browser.viewport(1280, 900)
    browser.open(report.resolve().as_uri())
    assert browser.js("document.images[0].alt") == "pose_sequence"
    frame = "document.querySelector('iframe.replay').contentWindow"
    browser.wait_js(f"{frame}.viewer !== undefined && {frame}.viewer.animator.actions.length > 0")
    cursor = "document.querySelector('.cursor').style.left"
    browser.wait_js(f"{frame}.document.getElementById('pinneck-time').textContent !== ''")
    browser.js(f"{frame}.viewer.animator.pause()")
    positions = []
    for ms in (50.0, 250.0):
        browser.js(f"var s = {frame}.document.getElementById('pinneck-scrub'); s.value = {ms}; "
                   f"s.dispatchEvent(new Event('input'));")
        time.sleep(0.4)
        positions.append(float(browser.js(cursor).rstrip("%")))
    assert positions[1] > positions[0] + 20.0  # percent of the figure's width
    browser.drain()
    assert browser.errors == []


# ------------------------------------------------ the live viewer (pinneck replay DIR)

COLOUR_OF = ("(function () {{ var c = JSON.parse('{coloured}')"
             ".find(c => c[1].endsWith(':{joint}')); return viewer.scene_tree"
             ".find(['meshcat'].concat(c[0].split('/'))"
             ".concat(['<object>'])).object.material.color.toArray(); }})()")


def _seek(browser, ms: float, speed: float = 0.05) -> None:
    clip = ms / 1e3 / speed
    browser.js(f"viewer.animator.pause(); viewer.animator.seek({clip}); "
               f"viewer.animator.display_progress({clip});")
    time.sleep(0.4)


def test_colour_tracks_colour_meshcats_own_page(browser, main_job, tmp_path):
    """The load colours carried by the animation (a meshcat server the user runs, whose page
    has no pinneck script): meshcat's own animation controls play them with the motion."""
    import json

    from pinneck.apps.viz.replay import LOOP, ReplayOptions, _prepare
    from pinneck.apps.viz.scene import build_scene
    from pinneck.apps.viz.static import static_visualizer

    placed, times = _prepare([main_job.folder], ReplayOptions())
    vis = static_visualizer("meshcat's page")
    info = build_scene(vis, placed, times, speed=0.05, repetitions=LOOP, colour_tracks=True)
    page = tmp_path / "tracks.html"
    page.write_text(vis.static_html(), encoding="utf-8")  # no pinneck-data, no page script
    browser.errors.clear()
    browser.viewport(800, 600)
    browser.open(page.resolve().as_uri())
    browser.wait_js("typeof viewer !== 'undefined' && viewer.animator.actions.length > 0")
    assert browser.js("document.getElementById('pinneck-data') === null")
    condyle = COLOUR_OF.format(coloured=json.dumps(info.coloured), joint="c1_head")
    peak = max((m for m in read_injury(main_job.folder).joint_load_margins
                if m["joint"] == "c1_head" and m["margin"] is not None), key=lambda m: m["margin"])
    _seek(browser, 10.0)
    quiet = browser.js(condyle)
    _seek(browser, 1e3 * peak["time_s"])
    loaded = browser.js(condyle)
    assert loaded[2] < quiet[2] - 0.3, f"condyles not coloured by the animation: {quiet} {loaded}"
    browser.drain()
    assert browser.errors == []


def test_live_viewer_serves_the_page_controls_and_colours(browser, main_job, shots):
    """``pinneck replay DIR`` (the server it starts) serves meshcat's viewer with the replay
    page's legend, control bar and load colours."""
    import signal
    import subprocess
    import sys

    src = Path(__file__).resolve().parents[1] / "src"
    proc = subprocess.Popen([sys.executable, "-m", "pinneck", "replay", str(main_job.folder)],
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                            env={**os.environ, "PYTHONPATH": str(src)})
    try:
        url = None
        deadline = time.monotonic() + 120.0
        assert proc.stdout is not None
        while url is None and time.monotonic() < deadline:
            line = proc.stdout.readline().decode()
            if "press Ctrl-C to stop" in line:
                url = line.split("viewer at ", 1)[1].split(" - press", 1)[0].strip()
            elif not line and proc.poll() is not None:
                break
        assert url, "pinneck replay did not print its viewer's URL"
        browser.errors.clear()
        browser.viewport(800, 600)
        browser.open(url)
        browser.wait_js(READY)
        browser.wait_js(f"{TIME} > 0")
        key = browser.js("document.getElementById('pinneck-key').textContent")
        assert "Load / tolerance" in key and "Head acceleration" in key
        browser.js("document.getElementById('pinneck-play').click()")
        time.sleep(0.3)
        assert not browser.js("viewer.animator.playing")
        coloured = browser.js("document.getElementById('pinneck-data').textContent")
        import json

        condyle = COLOUR_OF.format(coloured=json.dumps(json.loads(coloured)["coloured"]),
                                   joint="c1_head")
        peak = max((m for m in read_injury(main_job.folder).joint_load_margins
                    if m["joint"] == "c1_head" and m["margin"] is not None),
                   key=lambda m: m["margin"])
        for ms, name in ((10.0, "quiet"), (1e3 * peak["time_s"], "loaded")):
            browser.js(f"var s = document.getElementById('pinneck-scrub'); s.value = {ms}; "
                       "s.dispatchEvent(new Event('input')); s.dispatchEvent(new Event('change'));")
            time.sleep(0.4)
            assert browser.js(TIME) == pytest.approx(ms, abs=1.1)
            if name == "quiet":
                quiet = browser.js(condyle)
        loaded = browser.js(condyle)
        assert loaded[2] < quiet[2] - 0.3, f"condyles not coloured: {quiet} -> {loaded}"
        browser.screenshot(shots / "live_viewer.png")
        browser.drain()
        assert browser.errors == []
    finally:
        if proc.poll() is None:
            proc.send_signal(signal.SIGTERM)
            proc.wait(timeout=30)
        if proc.stdout is not None:
            proc.stdout.close()
