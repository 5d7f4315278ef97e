"""``pinneck video``: the replay's view rendered offline to an MP4 (H.264) or a GIF, for slides.

Frames are drawn from :mod:`pinneck.apps.viz.render2d`'s shaded triangles (the replay's anatomical
shapes, view, load colours, head path and time readout, orthographic) with Pillow, twice as large
and shrunk for antialiasing, and encoded by the ffmpeg that the
``imageio-ffmpeg`` package ships (no system ffmpeg needed); GIFs are written by Pillow.
"""

from __future__ import annotations

import os
import sys
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import numpy as np
from PIL import Image, ImageDraw

from pinneck.apps.viz.anatomy import anatomy
from pinneck.apps.viz.framing import choose_view
from pinneck.apps.viz.loads import (
    HEAD_STOPS,
    RATIO_MAX,
    RATIO_STOPS,
    colormap,
    head_scale_g,
    run_loads,
)
from pinneck.apps.viz.motion import frame_times, head_path, link_poses
from pinneck.apps.viz.poses import motion_start
from pinneck.apps.viz.render2d import Drawable
from pinneck.apps.viz.results import load_run
from pinneck.apps.viz.tracking import Track, event_track
from pinneck.apps.viz.urdf_visuals import load_visuals
from pinneck.exceptions import InputError, PinneckError

FORMATS = (".mp4", ".gif")
DETAIL = 5
#: Frames are drawn this many times larger and shrunk (antialiasing).
SUPERSAMPLE = 2


class EncoderMissingError(PinneckError, ImportError):
    """imageio-ffmpeg is not installed; the message gives the install command."""

    def __init__(self) -> None:
        super().__init__("pinneck video needs imageio-ffmpeg for MP4: pip install "
                         "'pinneck[viz]' (or write a .gif)")


def _check(out: Path, speed: float, fps: float, width: int, height: int) -> None:
    if out.suffix.lower() not in FORMATS:
        raise InputError("--out", None, str(out), "a file name ending in .mp4 or .gif")
    if not speed > 0:
        raise InputError("--speed", None, speed, "a positive playback speed (1: real time)")
    if not 1 <= fps <= 120:
        raise InputError("--fps", None, fps, "video frames per second, 1 to 120")
    if not (64 <= width <= 3840 and 64 <= height <= 2160):
        raise InputError("--size", None, f"{width}x{height}",
                         "WIDTHxHEIGHT from 64x64 to 3840x2160")


def render_frames(directory: str | os.PathLike[str], *, speed: float = 0.05, fps: float = 25.0,
                  width: int = 800, height: int = 600, view: str = "auto",
                  whole: bool = False) -> Iterator[np.ndarray]:
    """Yield the video's frames as RGB arrays (height, width, 3) of ``uint8``.

    Args:
        directory: Results folder.
        speed: Playback speed relative to real time (0.05: twenty times slower).
        fps: Video frames per second.
        width: Frame width [px] (even for MP4).
        height: Frame height [px].
        view: ``"auto"``, ``"sagittal"`` or ``"frontal"``.
        whole: Start at the run's first sample instead of when the head starts to move.
    """
    run = load_run(directory)
    model = load_visuals(run.urdf_path)
    parts, _ = anatomy(model, detail=DETAIL)
    chosen = choose_view([run], view)
    loads = run_loads(run)
    start = float(run.time[0]) if whole else motion_start(run)
    n = int(np.floor((float(run.time[-1]) - start) / speed * fps)) + 1
    times = start + np.arange(n) * speed / fps
    fine = frame_times([run], None)
    track = event_track(parts, link_poses(run, model, fine, "t1"), chosen, fine,
                        aspect=width / height)
    if track is None:  # nothing drawable: a still 0.6 m tall window at the origin
        track = Track(fine, np.zeros((len(fine), 3)), 0.6 * width / height, 0.6, 0.0, ())
    poses = link_poses(run, model, times, "t1")
    drawable = Drawable(parts)
    scale = head_scale_g([loads])
    path = head_path(run, follow="t1")
    w, h = track.width, track.height  # the replay's window (spare width to the right)
    ss = SUPERSAMPLE
    px = ss * width / w  # pixels per metre

    def to_px(screen: np.ndarray, t: float) -> np.ndarray:
        mid = chosen.project(track.centre_at(t))  # the window follows the event
        return np.stack([(screen[..., 0] - mid[0] + w / 2) * px,
                         (mid[1] + h / 2 - screen[..., 1]) * px], axis=-1)

    trail = None if path is None else chosen.project(path)
    font = _font(14 * ss)
    small = _font(10 * ss)
    caption = (f"{run.label}, {chosen.name} view, {speed:g}x real time",
               f"condyles, discs: load / tolerance (red at 1); head: acceleration "
               f"(red at {scale:g} g)")
    coloured = {k: p for k, p in enumerate(parts) if (p.joint in loads.ratios) or p.head}
    for i, t in enumerate(times):
        colors = [p.rgba for p in parts]
        for k, p in coloured.items():
            if p.head and loads.head_g is not None:
                value = np.interp(t, loads.time, loads.head_g)
                colors[k] = (*colormap(HEAD_STOPS, np.array([value]), scale)[0], 1.0)
            elif p.joint in loads.ratios:
                value = np.interp(t, loads.time, loads.ratios[p.joint])
                colors[k] = (*colormap(RATIO_STOPS, np.array([value]), RATIO_MAX)[0], 1.0)
        tris, rgba, depth = drawable.polygons({link: q[i] for link, q in poses.items()},
                                              chosen, colors)
        order = np.argsort(depth)
        pts = to_px(tris[order], t).reshape(-1, 6).tolist()
        fill = [tuple(c) for c in np.round(rgba[order] * 255).astype(int).tolist()]
        image = Image.new("RGB", (ss * width, ss * height), (255, 255, 255))
        pen = ImageDraw.Draw(image, "RGBA")  # blends the translucent neck
        for tri, colour in zip(pts, fill, strict=True):
            pen.polygon(tri, fill=colour)
        if trail is not None:
            pen.line([tuple(p) for p in to_px(trail, t)], fill=(214, 39, 40), width=2 * ss)
        pen.text((ss * (width - 10), ss * 8), f"{t * 1e3:6.1f} ms", fill=(0, 0, 0), font=font,
                 anchor="ra")
        for row, text in enumerate(caption):
            pen.text((ss * (width - 10), ss * (30 + 14 * row)), text, fill=(80, 80, 80),
                     font=small, anchor="ra")
        yield np.asarray(image.resize((width, height), Image.Resampling.BOX))


def _with_progress(frames: Iterator[np.ndarray], enabled: bool) -> Iterator[np.ndarray]:
    if not (enabled and sys.stderr.isatty()):
        yield from frames
        return
    from tqdm import tqdm

    yield from tqdm(frames, desc="pinneck video", unit="frame", file=sys.stderr, leave=False)


def _font(size: int) -> Any:  # noqa: ANN401 (a Pillow font of either kind)
    """Pillow's default font at ``size`` pixels (a scalable one with Pillow >= 10.1)."""
    from PIL import ImageFont

    try:
        return ImageFont.load_default(size)
    except TypeError:  # older Pillow: fixed size
        return ImageFont.load_default()


def write_video(directory: str | os.PathLike[str], out: str | os.PathLike[str], *,
                speed: float = 0.05, fps: float = 25.0, width: int = 800, height: int = 600,
                view: str = "auto", whole: bool = False, progress: bool = False) -> Path:
    """Write the replay's view of a run as an MP4 (H.264) or GIF file (see :func:`render_frames`).

    The file is written to a temporary name beside ``out`` and renamed when complete;
    ``progress`` shows a bar of frames on a terminal.

    Returns:
        The file written.

    Raises:
        InputError: A bad option.
        EncoderMissingError: An MP4 is asked for and imageio-ffmpeg is not installed.
    """
    target = Path(out)
    _check(target, speed, fps, width, height)
    width -= width % 2  # H.264 with yuv420p wants even sizes
    height -= height % 2
    target.parent.mkdir(parents=True, exist_ok=True)
    tmp = target.with_name(f".{target.stem}.partial{target.suffix}")
    frames = _with_progress(render_frames(directory, speed=speed, fps=fps, width=width,
                                          height=height, view=view, whole=whole), progress)
    try:
        if target.suffix.lower() == ".gif":
            from PIL import Image

            images = [Image.fromarray(f).convert("P", palette=Image.Palette.ADAPTIVE)
                      for f in frames]
            images[0].save(tmp, format="GIF", save_all=True, append_images=images[1:],
                           duration=int(round(1000.0 / fps)), loop=0, optimize=False)
        else:
            try:
                import imageio_ffmpeg
            except ImportError as exc:
                raise EncoderMissingError() from exc
            writer = imageio_ffmpeg.write_frames(str(tmp), (width, height), fps=fps,
                                                 codec="libx264", pix_fmt_out="yuv420p",
                                                 quality=7, macro_block_size=2,
                                                 output_params=["-movflags", "+faststart"])
            writer.send(None)
            for f in frames:
                writer.send(np.ascontiguousarray(f))
            writer.close()
        os.replace(tmp, target)
    finally:
        if tmp.exists():
            tmp.unlink()
    return target
