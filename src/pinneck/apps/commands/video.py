"""``pinneck video DIR --out run.mp4``: the replay's view rendered offline to MP4 or GIF."""

from __future__ import annotations

import argparse
import time

from pinneck.apps.commands import options

NAME = "video"


def _size(text: str) -> tuple[int, int]:
    try:
        width, height = (int(v) for v in text.lower().split("x"))
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not WIDTHxHEIGHT, e.g. 800x600") from None
    return width, height


#: One-line help of the sub-command (``pinneck --help`` lists it without importing
#: the sub-command's dependencies).
HELP = "render the replay's view of a run to an MP4 or GIF file (for slides)"


def add_parser(subparsers: argparse._SubParsersAction) -> argparse.ArgumentParser:
    """Register ``pinneck video``."""
    p = subparsers.add_parser(
        NAME,
        help=HELP,
        description=(
            "Draw the anatomical model as the replay shows it (sagittal view for frontal and "
            "rear pulses, frontal for side pulses, following the event; the condyles and discs "
            "coloured by load / tolerance and the head by its resultant acceleration; the head "
            "mass-centre path; the time in ms) from when the head starts to move to the end of "
            "the run, in slow motion, and encode it: MP4 (H.264) with the ffmpeg that the "
            "imageio-ffmpeg package ships, GIF with Pillow. No browser or system ffmpeg needed."
        ),
    )
    options.add_results_dir(p, "results folder (channels.csv, meta.json, model.urdf)")
    options.add_out(p, "video file to write: .mp4 or .gif", metavar="FILE")
    options.add_speed(p, default=0.05, help="playback speed relative to real time (default: "
                                             "0.05, twenty times slower)")
    options.add_fps(p, default=25.0, help="video frames per second (default: 25)")
    p.add_argument("--size", type=_size, default=(800, 600), metavar="WxH",
                   help="frame size in pixels (default: 800x600)")
    options.add_view(p, "auto: sagittal for frontal and rear pulses, frontal for side pulses "
                        "(default: auto)")
    p.add_argument("--whole", action="store_true",
                   help="start at the run's first sample, not when the head starts to move")
    p.set_defaults(func=_run)
    return p


def _run(args: argparse.Namespace) -> int:
    from pinneck.apps.viz.video import write_video

    start = time.perf_counter()
    out = write_video(args.directory, args.out, speed=args.speed, fps=args.fps,
                      width=args.size[0], height=args.size[1], view=args.view, whole=args.whole,
                      progress=True)
    print(f"pinneck video: wrote {out} ({out.stat().st_size / 1e6:.2f} MB) in "
          f"{time.perf_counter() - start:.1f} s")
    return 0
