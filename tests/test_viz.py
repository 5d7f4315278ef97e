"""Tests of pinneck.apps.viz without a browser: results, motion, plots, replay HTML, report."""

from __future__ import annotations

import argparse
import builtins
import json
import shutil
import sys

import numpy as np
import pandas as pd
import pytest

from pinneck.apps.commands import plot as plot_cmd
from pinneck.apps.commands import replay as replay_cmd
from pinneck.apps.commands import report as report_cmd
from pinneck.apps.viz.demo import write_demo_run
from pinneck.apps.viz.motion import frame_times, link_poses
from pinneck.apps.viz.plots import FIGURES, head_angular, joint_coordinates, make_plots
from pinneck.apps.viz.results import load_run
from pinneck.apps.viz.subject import load_subject
from pinneck.apps.viz.urdf_visuals import load_visuals
from pinneck.exceptions import InputError, NotFoundError, PinneckError

MESSAGE = "pinneck replay needs meshcat: pip install 'pinneck[viz]'"


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    base = tmp_path_factory.mktemp("runs")
    return {
        "nbdl": write_demo_run(base / "nbdl", injury=True, nbdl_subject="1635"),
        "helmet": write_demo_run(base / "helmet", helmet=True, flexion_deg=60),
        "jaw": write_demo_run(base / "jaw", model="head_neck_jaw"),
    }


@pytest.fixture(scope="module")
def plotted(runs):
    return make_plots(runs["nbdl"])


def _parser(module) -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="pinneck")
    module.add_parser(parser.add_subparsers(dest="command"))
    return parser


def _no_meshcat(monkeypatch):
    real_import = builtins.__import__

    def fake(name, *args, **kwargs):
        if name == "meshcat" or name.startswith("meshcat."):
            raise ImportError("No module named 'meshcat'")
        return real_import(name, *args, **kwargs)

    for mod in [m for m in sys.modules if m == "meshcat" or m.startswith("meshcat.")]:
        monkeypatch.delitem(sys.modules, mod)
    monkeypatch.setattr(builtins, "__import__", fake)


# ---------------------------------------------------------------- results folder, motion


def test_missing_channels_names_the_folder(tmp_path):
    (tmp_path / "meta.json").write_text("{}")
    with pytest.raises(NotFoundError) as err:
        load_run(tmp_path)
    assert str(tmp_path) in str(err.value) and "channels.csv" in str(err.value)
    assert "meta.json" in err.value.available
    with pytest.raises(NotFoundError):
        load_run(tmp_path / "nope")


def test_channels_without_time_column(tmp_path):
    (tmp_path / "channels.csv").write_text("t,head.pos.x\n0,1\n1,2\n")
    with pytest.raises(InputError) as err:
        load_run(tmp_path)
    assert err.value.key == "time_s"


def test_run_discovers_bodies_and_joints(runs):
    run = load_run(runs["jaw"])
    assert run.bodies == ["torso", "c7", "c6", "c5", "c4", "c3", "c2", "c1", "head", "jaw"]
    assert run.joints[-2:] == ["c1_head", "head_jaw"]
    assert run.meta["model"]["name"] == "head_neck_jaw"


def test_body_frames_follow_channels(runs):
    """Head frame origin = pos - R com_local; it coincides with the occipital-condyle point."""
    run = load_run(runs["nbdl"])
    model = load_visuals(run.urdf_path)
    poses = link_poses(run, model, run.time)
    np.testing.assert_allclose(poses["head"][:, :3, 3], run.vector("oc", "pos"), atol=1e-9)
    assert abs(np.degrees(np.arccos(poses["head"][-120, 2, 2]))) > 30  # really flexed


def test_follow_keeps_the_reference_in_place(runs):
    run = load_run(runs["nbdl"])
    model = load_visuals(run.urdf_path)
    world = link_poses(run, model, run.time)
    assert np.ptp(world["torso"][:, 0, 3]) > 0.05  # the demo torso moves 60 mm forward
    poses = link_poses(run, model, run.time, follow="torso")
    com = np.einsum("nij,j->ni", poses["torso"][:, :3, :3], model.com_local["torso"])
    com += poses["torso"][:, :3, 3]
    np.testing.assert_allclose(com, np.tile(com[0], (len(com), 1)), atol=1e-9)
    with pytest.raises(InputError):
        link_poses(run, model, run.time, follow="sled")


def test_subject_found_from_the_scenario(runs, tmp_path):
    folder = tmp_path / "scenario_run"
    shutil.copytree(runs["helmet"], folder)
    meta = json.loads((folder / "meta.json").read_text())
    meta["scenario"] = {"input": {"excitation": {"x": {"file": "pinneck:nbdl/subject-1637.csv"}}}}
    (folder / "meta.json").write_text(json.dumps(meta))
    subject = load_subject(load_run(folder))
    assert subject is not None and subject.label == "NBDL subject-1637"
    assert subject.time[1] == pytest.approx(0.0005)


def test_link_without_channels_follows_its_ancestor(runs, tmp_path):
    run = load_run(runs["helmet"])
    model = load_visuals(run.urdf_path)
    assert "helmet" in model.links and model.visuals[-1].kind == "sphere"
    run.result.channels = {k: v for k, v in run.result.channels.items()
                           if not k.startswith("helmet.")}
    poses = link_poses(run, model, run.time[::50])
    np.testing.assert_allclose(poses["helmet"], poses["head"], atol=1e-12)  # fixed, zero offset


def test_frame_times_decimate(runs):
    run = load_run(runs["nbdl"])
    assert len(frame_times([run], None)) == 301
    assert len(frame_times([run], 100.0)) == 31
    with pytest.raises(InputError):
        frame_times([run], 0.0)


# ---------------------------------------------------------------- plots


def test_plot_command_writes_every_figure(runs, plotted, capsys):
    folder = runs["nbdl"] / "plots"
    expected = {folder / f"{stem}.{fmt}" for stem in FIGURES for fmt in ("png", "svg")}
    assert set(plotted) == expected
    for path in expected:
        head = path.read_bytes()[:200]
        assert head.startswith(b"\x89PNG") if path.suffix == ".png" else b"<svg" in head or (
            b"<?xml" in head)
    assert not list(folder.glob(".*tmp"))  # atomic writes leave no temp files


def test_plot_command(tmp_path, capsys):
    t = np.linspace(0, 0.1, 101)
    frame = {"time_s": t, "torso.acc.x": -150 * np.sin(30 * t), "torso.rot.y": 0.2 * t}
    pd.DataFrame(frame).to_csv(tmp_path / "channels.csv", index=False)
    out_dir = tmp_path / "figs"
    args = _parser(plot_cmd).parse_args(
        ["plot", str(tmp_path), "--out-dir", str(out_dir), "--format", "png", "pdf"])
    assert args.func(args) == 0
    printed = capsys.readouterr().out.split()
    assert printed == [str(out_dir / "torso_pulse.png"), str(out_dir / "torso_pulse.pdf")]
    assert (out_dir / "torso_pulse.pdf").read_bytes().startswith(b"%PDF")


def test_jaw_joint_is_plotted(runs):
    fig = joint_coordinates(load_run(runs["jaw"]), None)
    titles = [ax.get_title() for ax in fig.axes]
    assert "head_jaw: rotations" in titles and len(titles) == 2 * 9


def test_plots_units_and_subject_overlay(runs):
    run = load_run(runs["nbdl"])
    subject = load_subject(run)
    assert subject is not None and subject.label == "NBDL subject-1635"
    fig = head_angular(run, subject)
    labels = [line.get_label() for line in fig.axes[0].lines]
    assert "NBDL subject-1635 y" in labels
    rot = fig.axes[2].lines[1].get_ydata()  # head rot y [deg]
    assert 80 < rot.max() < 100
    translation = joint_coordinates(run, None).axes[0].lines[0].get_ydata()  # torso_c7 x [mm]
    assert translation.max() == pytest.approx(2.0, rel=1e-3)


def test_plots_tolerate_missing_channels(tmp_path):
    t = np.linspace(0, 0.1, 11)
    frame = {"time_s": t, "head.acc.x": np.sin(t), "head.acc.z": np.cos(t)}
    pd.DataFrame(frame).to_csv(tmp_path / "channels.csv", index=False)
    files = make_plots(tmp_path, formats=("png",))
    assert [p.name for p in files] == ["head_linear_acceleration.png"]
    assert load_subject(load_run(tmp_path)) is None


# ---------------------------------------------------------------- replay HTML


@pytest.fixture(scope="module")
def replay_page(runs):
    pytest.importorskip("meshcat")
    from pinneck.apps.viz.replay import write_replay_html

    path = write_replay_html(runs["nbdl"], runs["nbdl"] / "replay.html", speed=0.1)
    return path


def test_replay_html_sends_geometry_once(runs, replay_page):
    from pinneck.apps.viz.anatomy import anatomy
    from pinneck.apps.viz.static import decode_commands

    page = replay_page.read_text()
    commands = decode_commands(page)
    objects = [c for c in commands if c["type"] == "set_object" and "geometries" in c["object"]]
    meshes = [c for c in objects if c["object"]["object"]["type"] == "Mesh"]
    parts, _ = anatomy(load_visuals(runs["nbdl"] / "model.urdf"))
    assert len(meshes) == len(parts)  # each anatomical part once, not once per frame
    assert len({c["path"] for c in meshes}) == len(parts)
    assert all(c["object"]["geometries"][0]["type"] == "BufferGeometry" for c in meshes)
    (animation,) = [c for c in commands if c["type"] == "set_animation"]
    clips = animation["animations"]
    # 9 links, the NBDL subject's head axis and the view's window (the scene root moves so
    # that the window follows the event, pinneck.apps.viz.tracking)
    assert len(clips) == 11
    assert clips[-2]["path"].endswith("/reference_head")
    assert clips[-1]["path"] == "/meshcat/pinneck"
    for clip in clips:
        assert clip["clip"]["fps"] == pytest.approx(0.1 / 0.001)
        tracks = {t["name"]: t for t in clip["clip"]["tracks"]}
        assert set(tracks) == {".position", ".quaternion"}
        assert len(tracks[".position"]["keys"]) == 301
    assert "<script>" in page and "MeshCat.Viewer" in page and "http" not in page.split(
        "MeshCat.Viewer")[1][:200]
    size = replay_page.stat().st_size
    print(f"replay.html, 0.3 s at 1 ms frames: {size / 1e6:.2f} MB")
    assert size < 2.0e6


def test_replay_decimation_and_compare(runs):
    pytest.importorskip("meshcat")
    from pinneck.apps.viz.replay import replay_html
    from pinneck.apps.viz.static import decode_commands

    small = decode_commands(replay_html(runs["nbdl"], fps=100))
    anim = next(c for c in small if c["type"] == "set_animation")
    assert len(anim["animations"][0]["clip"]["tracks"][0]["keys"]) == 31
    side = decode_commands(replay_html(runs["nbdl"], compare=[runs["helmet"]], fps=100,
                                       layout="side"))
    roots = {c["path"]: c["matrix"] for c in side if c["type"] == "set_transform"
             and c["path"].count("/") == 3}
    assert roots["/meshcat/pinneck/1_helmet"][13] == pytest.approx(0.45)  # Y offset
    over = decode_commands(replay_html(runs["nbdl"], compare=[runs["helmet"]], fps=100))
    mats = {c["path"]: c["object"]["materials"][0] for c in over if c["type"] == "set_object"
            and "materials" in c["object"]}
    ghost = [m for p, m in mats.items() if p.startswith("/meshcat/pinneck/1_helmet/head/")]
    solid = [m for p, m in mats.items() if p.startswith("/meshcat/pinneck/0_nbdl/head/")]
    assert ghost and all(m["opacity"] == pytest.approx(0.35) for m in ghost)  # grey ghost
    assert len({m["color"] for m in ghost}) == 1
    assert any(m["opacity"] == 1.0 for m in solid)
    assert any(p.startswith("/meshcat/pinneck/1_helmet/helmet/") for p in mats)  # its shell
    with pytest.raises(InputError, match="--speed: found 0; allowed: a positive playback"):
        replay_html(runs["nbdl"], speed=0)
    with pytest.raises(InputError, match=r"replay option: spead: found 0\.1; allowed: fps, "
                       r"speed, layout"):
        replay_html(runs["nbdl"], spead=0.1)


def test_replay_command_writes_html(runs, tmp_path, capsys):
    pytest.importorskip("meshcat")
    out = tmp_path / "r.html"
    args = _parser(replay_cmd).parse_args(
        ["replay", str(runs["jaw"]), "--html", str(out), "--fps", "200", "--speed", "0.1"])
    assert args.func(args) == 0
    assert out.stat().st_size > 800_000 and "wrote" in capsys.readouterr().out


def _strip_ids(value):
    """A decoded command without its random uuids (and the references to them)."""
    if isinstance(value, dict):
        return {k: _strip_ids(v) for k, v in value.items()
                if not (k in ("uuid", "geometry", "material") and isinstance(v, str))}
    if isinstance(value, list):
        return [_strip_ids(v) for v in value]
    return value


def test_static_export_matches_meshcat_server(runs):
    """The serverless recorder yields the commands a real meshcat server's static_html() has.

    In the same order, except that the recorder puts the animation last (meshcat's server puts
    the root's animation first), after the objects its tracks bind to.
    """
    meshcat = pytest.importorskip("meshcat")
    from pinneck.apps.viz.replay import ReplayOptions, _prepare
    from pinneck.apps.viz.scene import build_scene
    from pinneck.apps.viz.static import decode_commands, static_visualizer

    placed, times = _prepare([runs["nbdl"]], ReplayOptions(
        layout="side", offset=0.45, opacity=0.4, fps=50.0, speed=1.0, repetitions=1))
    try:
        live = meshcat.Visualizer()
    except Exception as exc:  # no free port, no loopback...
        pytest.skip(f"cannot start a meshcat server: {exc}")
    try:
        build_scene(live, placed, times)
        theirs = decode_commands(live.static_html())
    finally:
        live.window.server_proc.kill()
        live.window.server_proc.wait()
    mine = static_visualizer()
    build_scene(mine, placed, times)
    ours = decode_commands(mine.static_html())
    theirs = ([c for c in theirs if c["type"] != "set_animation"]
              + [c for c in theirs if c["type"] == "set_animation"])
    assert ours[-1]["type"] == "set_animation"
    assert [_strip_ids(c) for c in ours] == [_strip_ids(c) for c in theirs]


def test_replay_without_meshcat_says_how_to_install(runs, monkeypatch):
    _no_meshcat(monkeypatch)
    from pinneck.apps.viz.replay import MeshcatMissingError, replay_html

    args = _parser(replay_cmd).parse_args(["replay", str(runs["nbdl"])])
    with pytest.raises(MeshcatMissingError) as err:
        args.func(args)
    assert str(err.value) == MESSAGE and isinstance(err.value, PinneckError)
    with pytest.raises(PinneckError, match=r"pip install 'pinneck\[viz\]'"):
        replay_html(runs["nbdl"])


# ---------------------------------------------------------------- report


def test_report_is_one_offline_file(runs, plotted, capsys):
    pytest.importorskip("meshcat")
    args = _parser(report_cmd).parse_args(["report", str(runs["nbdl"])])
    assert args.func(args) == 0
    page = (runs["nbdl"] / "report.html").read_text()
    assert page.count('src="data:image/png;base64,') == len(FIGURES)
    assert "<td>HIC15</td>" in page  # computed from the synthetic channels
    assert "subject-1635.csv" in page and "head_neck" in page
    assert 'srcdoc="' in page and "MeshCat.Viewer" in page
    assert not any(f'{attr}="http' in page for attr in ("src", "href"))  # nothing fetched online
    assert "wrote" in capsys.readouterr().out


def test_report_link_and_without_meshcat(runs, plotted, tmp_path, monkeypatch):
    pytest.importorskip("meshcat")
    from pinneck.apps.viz.report import write_report

    out = write_report(runs["nbdl"], tmp_path / "rep.html", replay="link", fps=50)
    assert (tmp_path / "replay.html").is_file() and 'src="replay.html"' in out.read_text()
    other = tmp_path / "other"
    shutil.copytree(runs["nbdl"], other)  # keeps the plots' times: no redrawing
    (other / "injury.json").write_text(json.dumps({"Nij": 0.3, "HIC": {"time_s": 1}}))
    _no_meshcat(monkeypatch)
    page = write_report(other, tmp_path / "rep2.html").read_text()
    assert MESSAGE in page.replace("&#x27;", "'")
    assert "injury.json not read" in page and "criteria: found &#x27;missing&#x27;" in page
    with pytest.raises(InputError):
        write_report(other, replay="maybe")


def test_report_survives_a_missing_mesh(runs, plotted, tmp_path):
    from pinneck.apps.viz.report import write_report

    broken = tmp_path / "broken"
    shutil.copytree(runs["nbdl"], broken)
    (broken / "meshes" / "head.obj").unlink()
    page = write_report(broken, replay="embed").read_text()
    assert "Replay not included" in page and "head.obj" in page
    with pytest.raises(NotFoundError, match="head.obj"):
        load_visuals(broken / "model.urdf")
    with pytest.raises(InputError):
        write_report(broken, speed=-1.0)


def test_commands_have_complete_help():
    for module in (plot_cmd, replay_cmd, report_cmd):
        parser = _parser(module)
        sub = parser._subparsers._group_actions[0].choices[module.NAME]  # type: ignore[union-attr]
        assert sub.description
        for action in sub._actions:
            assert action.help, f"{module.NAME}: {action.dest} has no help"


def test_main_job_pictures_name_the_published_folder(main_job):
    """The replay and figures are written while the folder is staged (.out.partial-XXXX)."""
    from pinneck.io.staging import published_name

    assert published_name(main_job.folder.parent / ".out.partial-ab_12") == "out"
    assert published_name(main_job.folder) == main_job.folder.name
    page = (main_job.folder / "replay.html").read_text(encoding="utf-8")
    assert ".partial-" not in page
    assert f"{main_job.folder.name} (origin, solid)" in page
