"""``pinneck replay``: show saved runs in a browser (meshcat), live or as one offline HTML file."""

from __future__ import annotations

import argparse
from pathlib import Path

from pinneck.apps.commands import options

NAME = "replay"


#: One-line help of the sub-command (``pinneck --help`` lists it without importing
#: the sub-command's dependencies).
HELP = "replay saved runs in the browser (meshcat): live viewer or offline HTML"


def add_parser(subparsers: argparse._SubParsersAction) -> argparse.ArgumentParser:
    """Register ``pinneck replay``."""
    p = subparsers.add_parser(
        NAME,
        help=HELP,
        description=(
            "Show a results folder's motion in 3D: anatomical shapes at the model's dimensions "
            "follow the saved channels in slow motion, looping, seen from the side for frontal "
            "and rear pulses (from the front for side pulses), following the event, with the head "
            "mass-centre path, the NBDL subject's head path when there is one, and --compare "
            "runs as grey ghosts. --html writes one self-contained file that plays offline, "
            "with play/pause, a speed menu, a scrubber and the time in ms, the occipital "
            "condyles and the discs (every joint with a tolerance) coloured by load / tolerance "
            "and the head by its resultant acceleration, and a legend. Without --html a meshcat "
            "viewer is started and its URL printed (Ctrl-C stops it): the same page, colours "
            "and controls (with --zmq-url, meshcat's own page and controls, the colours in the "
            "animation). "
            "Needs meshcat: pip install 'pinneck[viz]'."
        ),
    )
    options.add_results_dir(p, "results folder (channels.csv, meta.json, model.urdf with its "
                               "meshes/)")
    p.add_argument("--compare", metavar="DIR2", type=Path, action="append", default=[],
                   help="another results folder to show with DIR (repeatable), e.g. with vs "
                        "without helmet; see --layout")
    p.add_argument("--layout", choices=("overlay", "side"), default="overlay",
                   help="overlay: in place, compared runs as grey translucent ghosts; side: "
                        "runs side by side, offset in Y by --offset (default: overlay)")
    p.add_argument("--offset", type=float, default=0.45, metavar="M",
                   help="Y offset between runs side by side [m] (default: 0.45)")
    p.add_argument("--opacity", type=float, default=0.35, metavar="A",
                   help="opacity of the compared runs with --layout overlay, 0 to 1 "
                        "(default: 0.35)")
    options.add_follow(p, "remove this point's translation so the model stays in view: t1 "
                          "(the T1 point, or the torso mass centre without T1 channels), torso "
                          "(mass centre), none (world frame; a sled run travels metres) "
                          "(default: t1)")
    p.add_argument("--html", metavar="FILE", type=Path,
                   help="write one self-contained HTML file (viewer, geometry once, one "
                        "transform per link and frame) that plays offline with no server, "
                        "instead of starting a viewer")
    options.add_fps(p, help="animation frames per simulated second [1/s] (default: the sample "
                            "rate, at most 1000); lower it to make --html files smaller")
    options.add_speed(p, default=0.05,
                      help="playback speed relative to real time: 1 real time, 0.05 twenty "
                           "times slower (default: 0.05; the page's menu changes it)")
    options.add_repeat(p, default=None,
                       help="how many times the animation plays (default: it loops)")
    options.add_view(p, "auto: sagittal (from the right) for frontal and rear pulses, frontal "
                        "for side pulses (default: auto)")
    p.add_argument("--urdf-visuals", action="store_true",
                   help="draw the URDF's own visuals instead of the anatomical shapes")
    p.add_argument("--zmq-url", metavar="URL",
                   help="use a running meshcat-server (e.g. tcp://127.0.0.1:6000) instead of "
                        "starting one")
    p.add_argument("--host", default="127.0.0.1", metavar="ADDR",
                   help="address the viewer started here listens on (default 127.0.0.1: this "
                        "machine only). 0.0.0.0 listens on every interface: anyone who can "
                        "reach this machine can then open the viewer and send it scenes (it "
                        "has no password); use it only on a network you trust")
    p.add_argument("--open", action="store_true",
                   help="open the viewer URL in the default web browser")
    p.add_argument("--no-wait", action="store_true",
                   help="return once the scene is sent instead of waiting for Ctrl-C (a "
                        "viewer started here stops with the command; use with --zmq-url)")
    p.set_defaults(func=_run)
    return p


def _run(args: argparse.Namespace) -> int:
    from pinneck.apps.viz.replay import require_meshcat

    require_meshcat()
    from pinneck.apps.viz.replay import ReplayOptions

    options = ReplayOptions(fps=args.fps, speed=args.speed, layout=args.layout,
                            offset=args.offset, opacity=args.opacity, repetitions=args.repeat,
                            follow=args.follow, view=args.view, anatomy=not args.urdf_visuals)
    if args.html is not None:
        from pinneck.apps.viz.replay import write_replay_html

        out = write_replay_html(args.directory, args.html, compare=args.compare,
                                options=options)
        print(f"pinneck replay: wrote {out} ({out.stat().st_size / 1e6:.2f} MB)")
        return 0
    from pinneck.apps.viz.replay import serve_replay

    serve_replay(args.directory, args.compare, options, zmq_url=args.zmq_url,
                 open_browser=args.open, wait=not args.no_wait, host=args.host)
    return 0
