"""The pictures of a run without a browser: anatomical shapes, view, loads, pose sequence, video.

Figures and videos are made from the main job (the session fixture ``main_job``: the README's
``pinneck run examples/nbdl_15g_frontal.toml``), as a user makes them.
"""

from __future__ import annotations

import os
import re
import shutil
import time
from collections import Counter

import numpy as np
import pandas as pd
import pytest
from scipy.spatial.transform import Rotation

from pinneck.analysis.injury import evaluate_results_dir
from pinneck.apps.cli import main
from pinneck.apps.viz.anatomy import anatomy, head_semi_axes
from pinneck.apps.viz.framing import choose_view
from pinneck.apps.viz.loads import run_loads
from pinneck.apps.viz.poses import panel_times
from pinneck.apps.viz.results import load_run
from pinneck.apps.viz.urdf_visuals import load_visuals
from pinneck.exceptions import InputError
from pinneck.occupant.model import resolve_urdf
from pinneck.occupant.scaling import factors_for, scale_urdf
from pinneck.occupant.seed_tables import SEGMENTS

HEAD = next(s for s in SEGMENTS if s.name == "head")


def _part(parts, name):
    return next(p for p in parts if p.name == name)


def test_head_is_the_solid_ellipsoid_of_the_seed_head():
    model = load_visuals(resolve_urdf("head_neck"))
    parts, drawn = anatomy(model)
    assert {"torso", "c7", "c6", "c5", "c4", "c3", "c2", "c1", "head"} <= drawn
    # Uniform solid ellipsoid: Ixx = m (b² + c²) / 5 ... (seed Table 11.1.4, 11.1.1).
    a, b, c = head_semi_axes(HEAD.mass, np.diag(HEAD.inertia))
    m = HEAD.mass
    assert m * (b**2 + c**2) / 5 == pytest.approx(HEAD.inertia[0])
    assert m * (a**2 + c**2) / 5 == pytest.approx(HEAD.inertia[1])
    # 200 mm long, 157 mm wide, 240 mm tall: an adult head (glabella-opisthocranion ~195 mm).
    assert 2 * a == pytest.approx(0.200, abs=0.002) and 2 * c == pytest.approx(0.240, abs=0.002)
    skull = _part(parts, "skull").mesh.vertices
    com = np.array(HEAD.com)
    assert skull[:, 0].min() == pytest.approx(com[0] - a, abs=1e-3)  # the back of the skull
    assert skull[:, 2].max() == pytest.approx(com[2] + c, abs=1e-3)  # the vertex
    assert skull[:, 1].max() == pytest.approx(b, abs=1e-3)
    assert skull[:, 0].max() > com[0] + a + 0.01  # the nose stands out of the ellipsoid
    # The skull base is level with the occipital condyles at the head's reference point.
    above = skull[np.abs(skull[:, 0]) < 0.02]
    assert 0.003 < above[:, 2].min() < 0.008
    condyles = [p for p in parts if p.name.startswith("condyle")]
    assert len(condyles) == 2 and all(p.joint == "c1_head" for p in condyles)


def test_shapes_scale_with_the_occupant(tmp_path):
    seed = load_visuals(resolve_urdf("head_neck"))
    factors = factors_for(preset="5F")
    small = load_visuals(scale_urdf(resolve_urdf("head_neck"), tmp_path / "5f.urdf", factors))
    big, little = anatomy(seed)[0], anatomy(small)[0]
    for name in ("skull", "body", "trunk", "spinous"):
        extent = np.ptp(_part(big, name).mesh.vertices, axis=0)
        scaled = np.ptp(_part(little, name).mesh.vertices, axis=0)
        np.testing.assert_allclose(scaled / extent, factors.length, rtol=0.01, err_msg=name)


def test_meshes_are_closed_and_outward():
    for urdf in ("head_neck", "head_neck_jaw"):
        for part in anatomy(load_visuals(resolve_urdf(urdf)))[0]:
            faces = part.mesh.faces
            edges = Counter(tuple(sorted(e)) for f in faces for e in ((f[0], f[1]), (f[1], f[2]),
                                                                       (f[2], f[0])))
            assert set(edges.values()) == {2}, f"{part.link} {part.name} is not closed"
            assert part.mesh.volume() > 0, part.name
            # Smooth normals: shared vertices, and the vertex normals agree with the faces.
            smooth = part.mesh.vertex_normals()[faces].mean(axis=1)
            normals = part.mesh.face_normals()
            real = np.linalg.norm(normals, axis=1) > 1e-9  # not collapsed onto a flat cut
            agree = np.einsum("ij,ij->i", smooth[real], normals[real])
            assert np.mean(agree > 0) > 0.97, part.name


def test_mandible_opens_on_the_jaw_model():
    model = load_visuals(resolve_urdf("head_neck_jaw"))
    parts, drawn = anatomy(model)
    assert "jaw" in drawn
    mandible = _part(parts, "mandible")
    hinge_to_chin = mandible.mesh.vertices  # in the jaw frame: origin at the hinge
    opened = hinge_to_chin @ Rotation.from_euler("y", 20, degrees=True).as_matrix().T
    front = np.argmax(hinge_to_chin[:, 0])  # the chin's front, ~0.09 m ahead of the hinge
    drop = hinge_to_chin[front, 2] - opened[front, 2]
    # Rotating (x, z) by 20 deg about y lowers z by x sin 20 + z (1 - cos 20): > 20 mm here.
    x, z = hinge_to_chin[front, [0, 2]]
    assert drop == pytest.approx(x * np.sin(np.radians(20)) + z * (1 - np.cos(np.radians(20))))
    assert drop > 0.02
    head = [p for p in parts if p.link == "head"]
    assert not any(p.name == "mandible" for p in head)


def test_view_follows_the_pulse(main_job, tmp_path):
    run = load_run(main_job.folder)
    assert choose_view([run]).name == "sagittal"
    side = tmp_path / "side"
    shutil.copytree(main_job.folder, side)
    table = pd.read_csv(side / "channels.csv")
    swap = {c: c.replace(".x", ".Y").replace(".y", ".x").replace(".Y", ".y")
            for c in table.columns if c.endswith((".x", ".y"))}
    table.rename(columns=swap).to_csv(side / "channels.csv", index=False)
    assert choose_view([load_run(side)]).name == "frontal"
    with pytest.raises(InputError, match="--view"):
        choose_view([run], "oblique")


def test_load_colours_reach_the_margins_of_pinneck_injury(main_job):
    loads = run_loads(load_run(main_job.folder))
    report = evaluate_results_dir(main_job.folder)
    margins = [m for m in report.joint_load_margins if m["margin"] is not None]
    for joint in {m["joint"] for m in margins}:
        best = max(m["margin"] for m in margins if m["joint"] == joint)
        assert loads.peaks[joint][0] == pytest.approx(best, rel=1e-9)
        assert loads.ratios[joint].max() == pytest.approx(best, rel=1e-9)
    # the head channels pinneck injury filters: the 10 kHz ones (CFC 1000 takes a little off)
    fine = load_run(main_job.folder).result.finest([f"head.acc.{a}" for a in "xyz"])
    head = np.linalg.norm(np.column_stack(list(fine.channels.values())), axis=1) / 9.80665
    assert loads.time.size == fine.time_s.size
    # the phaseless CFC 1000 filter may lift a smooth peak by parts per million, not more
    assert loads.head_g.max() <= head.max() * (1 + 1e-5)


def test_pose_sequence_figure(main_job, tmp_path, capsys):
    from PIL import Image

    assert main(["plot", str(main_job.folder), "--out-dir", str(tmp_path)]) == 0
    png, svg = tmp_path / "pose_sequence.png", tmp_path / "pose_sequence.svg"
    assert png.is_file() and svg.is_file()
    assert capsys.readouterr().out.splitlines()[0].endswith("pose_sequence.png")
    times = panel_times(load_run(main_job.folder))
    step = np.diff(times)
    assert 0.020 - 1e-9 <= step.min() and step.max() <= 0.025 + 1e-9
    text = svg.read_text()
    labels = re.findall(r"<!-- (\d+) ms -->", text)
    assert [int(x) for x in labels] == [round(t * 1e3) for t in times]
    assert text.count("<image") == len(times)  # each panel's model, rasterized
    assert "NBDL subject-1635 head" in text  # the reference drawn over the model
    pixels = np.asarray(Image.open(png).convert("L"), dtype=float)
    assert pixels.shape[1] > 1200 and np.mean(pixels < 200) > 0.1  # drawn, not blank
    assert svg.stat().st_size < 3e6


def test_video_mp4_decodes(main_job, tmp_path, capsys):
    imageio_ffmpeg = pytest.importorskip("imageio_ffmpeg")
    out = tmp_path / "run.mp4"
    cpu0, children0, wall0 = time.process_time(), os.times(), time.perf_counter()
    assert main(["video", str(main_job.folder), "--out", str(out)]) == 0
    children = os.times()
    cpu = (time.process_time() - cpu0 + children.children_user - children0.children_user
           + children.children_system - children0.children_system)
    print(f"pinneck video: {cpu:.1f} s CPU, {time.perf_counter() - wall0:.1f} s wall")
    assert cpu < 30.0  # acceptance of issue 16 (CPU time: the machine may be shared)
    assert "wrote" in capsys.readouterr().out
    reader = imageio_ffmpeg.read_frames(str(out))
    meta = next(reader)
    frames = [np.frombuffer(f, np.uint8).reshape(600, 800, 3) for f in reader]
    assert meta["size"] == (800, 600) and meta["fps"] == 25
    run = load_run(main_job.folder)
    expected = (run.time[-1] - panel_times(run)[0]) / 0.05 * 25  # slow motion from the start
    assert len(frames) == pytest.approx(expected, abs=2)
    first, last = frames[0].astype(int), frames[-1].astype(int)
    for frame in (first, last):
        assert np.mean(frame.sum(axis=2) < 600) > 0.05  # the model, not a white frame
    assert np.mean(np.abs(first - last).sum(axis=2) > 60) > 0.01  # it moved


def test_video_gif_and_bad_input(main_job, tmp_path):
    from PIL import Image

    out = tmp_path / "run.gif"
    assert main(["video", str(main_job.folder), "--out", str(out), "--size", "320x240",
                 "--fps", "5"]) == 0
    with Image.open(out) as gif:
        assert gif.size == (320, 240) and gif.n_frames > 10
    from pinneck.apps.viz.video import write_video

    with pytest.raises(InputError, match=r"\.mp4 or \.gif"):
        write_video(main_job.folder, tmp_path / "run.avi")
    with pytest.raises(InputError, match="--speed"):
        write_video(main_job.folder, out, speed=0)
