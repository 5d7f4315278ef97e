"""Demo of pinneck.apps.viz: two synthetic runs (with and without a helmet) replayed side by side.

    python viz/replay_demo.py --html     # writes DIR/replay.html and DIR/no_helmet/report.html
    python viz/replay_demo.py            # starts a meshcat viewer (Ctrl-C to stop)

The runs are kinematic (pinneck.apps.viz.demo), not simulations: they exist to show the viewer.
"""

from __future__ import annotations

import argparse
import tempfile
from pathlib import Path

from pinneck.apps.viz import serve_replay, write_demo_run, write_replay_html, write_report


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, help="folder for the demo runs (default: temporary)")
    parser.add_argument("--html", action="store_true",
                        help="write replay.html and a report instead of starting a viewer")
    parser.add_argument("--overlay", action="store_true", help="overlay the runs, not side by side")
    parser.add_argument("--speed", type=float, default=0.1, help="playback speed (default 0.1)")
    args = parser.parse_args(argv)
    out = args.out or Path(tempfile.mkdtemp(prefix="pinneck-demo-"))
    bare = write_demo_run(out / "no_helmet", nbdl_subject="1635", injury=True)
    helmet = write_demo_run(out / "helmet", helmet=True, flexion_deg=70.0)
    layout = "overlay" if args.overlay else "side"
    if args.html:
        page = write_replay_html(bare, out / "replay.html", compare=[helmet], speed=args.speed,
                                 layout=layout)
        report = write_report(bare, speed=args.speed)
        print(f"wrote {page} ({page.stat().st_size / 1e6:.2f} MB) and {report}")
        return 0
    serve_replay(bare, compare=[helmet], speed=args.speed, layout=layout, repetitions=1000)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
