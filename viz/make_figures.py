"""Regenerate the replay screenshots and the pose-sequence figure of the README and docs/replay.md.

    python viz/make_figures.py            # needs Chromium (apt-get install -y chromium)

Runs the main job (``pinneck run examples/nbdl_15g_frontal.toml``) and the same job with a 1.2 kg
helmet into ``--out`` (default: a temporary folder), then writes into ``docs/figures/``:

* ``pose_sequence_nbdl_run.png``: the main job's ``plots/pose_sequence.png`` (``pinneck plot``);
* ``replay_nbdl_run.png``: the main job's ``replay.html`` in headless Chromium, 800 x 600, paused at
  ``--at`` ms (default 130 ms, mid-flexion);
* ``replay_compare_helmet.png``: ``pinneck replay`` of the main job with ``--compare`` the helmet
  run (a grey ghost), at the same time.
"""

from __future__ import annotations

import argparse
import contextlib
import io
import shutil
import sys
import tempfile
import time
from pathlib import Path

from pinneck.apps.cli import main as pinneck
from pinneck.apps.viz.browser import Browser, find_chromium
from pinneck.apps.viz.replay import write_replay_html

ROOT = Path(__file__).resolve().parents[1]
FIGURES = ROOT / "docs" / "figures"
SCENARIO = ROOT / "examples" / "nbdl_15g_frontal.toml"
READY = ("typeof viewer !== 'undefined' && viewer.animator.actions.length > 0 && "
         "document.getElementById('pinneck-time').textContent !== ''")


def _run(scenario: Path, out: Path) -> Path:
    with contextlib.redirect_stdout(io.StringIO()):
        if pinneck(["run", str(scenario), "--out", str(out), "--quiet"]) != 0:
            raise SystemExit(f"pinneck run {scenario} failed")
    return out


def _screenshot(browser: Browser, page: Path, at_ms: float, png: Path) -> None:
    browser.viewport(800, 600)
    browser.open(page.resolve().as_uri())
    browser.wait_js(READY)
    time.sleep(0.3)
    browser.js("viewer.animator.pause(); var s = document.getElementById('pinneck-scrub'); "
               f"s.value = {at_ms}; s.dispatchEvent(new Event('input'));")
    time.sleep(0.5)
    browser.screenshot(png)
    browser.drain()
    if browser.errors:
        raise SystemExit(f"console errors in {page}: {browser.errors}")
    print(f"wrote {png}")


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, help="folder for the runs (default: temporary)")
    parser.add_argument("--at", type=float, default=130.0, help="time of the screenshots [ms]")
    args = parser.parse_args(argv)
    chromium = find_chromium()
    if chromium is None:
        print("make_figures: no Chromium found (apt-get install -y chromium)", file=sys.stderr)
        return 1
    out = args.out or Path(tempfile.mkdtemp(prefix="pinneck-figures-"))
    main_job = _run(SCENARIO, out / "nbdl_run")
    helmet_toml = out / "nbdl_helmet.toml"
    helmet_toml.write_text(SCENARIO.read_text() + "\n[model.helmet]\nmass = 1.2\n")
    helmet = _run(helmet_toml, out / "nbdl_helmet")
    FIGURES.mkdir(parents=True, exist_ok=True)
    shutil.copyfile(main_job / "plots" / "pose_sequence.png",
                    FIGURES / "pose_sequence_nbdl_run.png")
    print(f"wrote {FIGURES / 'pose_sequence_nbdl_run.png'}")
    compare = write_replay_html(main_job, out / "compare.html", compare=[helmet])
    browser = Browser(chromium, Path(tempfile.mkdtemp(prefix="pinneck-chromium-")))
    try:
        _screenshot(browser, main_job / "replay.html", args.at, FIGURES / "replay_nbdl_run.png")
        _screenshot(browser, compare, args.at, FIGURES / "replay_compare_helmet.png")
    finally:
        browser.close()
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
