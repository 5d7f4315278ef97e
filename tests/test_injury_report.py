"""Tests of pinneck.analysis.injury.report and ``pinneck injury``, on synthetic folders."""

from __future__ import annotations

import argparse
import json
import math
from collections.abc import Iterable
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from pinneck.analysis.injury import evaluate_results_dir as evaluate_folder
from pinneck.analysis.injury import hic
from pinneck.analysis.signals import SignalWarning, cfc_filter
from pinneck.apps.commands import injury as command
from pinneck.exceptions import InputError, NotFoundError
from pinneck.io.results import write_json
from pinneck.occupant.seed_tables import STANDARD_GRAVITY


def make_results(folder: Path, *, fs: float = 20_000.0, drop: Iterable[str] = (),
                 meta: str | None = '{"model": {"name": "test"}}') -> pd.DataFrame:
    """A results folder with analytic channels.

    Head: half-sine of 80 g, 10 ms, along x (HIC15 = 0.414646 * 80^2.5 * 0.01 = 237.4), angular
    velocity 20 rad/s half-sine about y. Neck channels give the load ON the head, the negative of
    the J211 load-cell convention: c1_head.force.z = -3403 N is 3403 N of tension, moment.y =
    +67.5 N·m is 67.5 N·m of extension, so Nij = NTE = 3403/6806 + 67.5/135 = 1.0; force.x =
    -422.5 N is 422.5 N anterior shear, so Nkm = Nea = 0.5 + 67.5/47.5.
    NIC: T1 moves forward at 1 m/s from 50 ms, the head stays: NIC = 1 m²/s² (a_rel = 0).
    """
    t = np.arange(0.0, 0.3, 1.0 / fs)
    phase = np.clip(t - 0.05, 0.0, 0.01) / 0.01
    pulse = np.sin(np.pi * phase)
    d: dict[str, np.ndarray] = {"time_s": t}
    for axis in "xyz":
        d[f"head.acc.{axis}"] = (80.0 * STANDARD_GRAVITY * pulse) if axis == "x" else 0.0 * t
        d[f"head.angvel.{axis}"] = 20.0 * pulse if axis == "y" else 0.0 * t
        d[f"head.rot.{axis}"] = 0.0 * t
    d["c1_head.force.z"] = np.full(t.size, -3403.0)
    d["c1_head.force.x"] = np.full(t.size, -422.5)
    d["c1_head.moment.y"] = np.full(t.size, 67.5)
    d["t1.vel.x"] = np.where(t >= 0.05, 1.0, 0.0)
    d["oc.vel.x"] = 0.0 * t
    d["t1.acc.x"] = 0.0 * t
    d["oc.acc.x"] = 0.0 * t
    frame = pd.DataFrame({k: v for k, v in d.items() if k not in set(drop)})
    folder.mkdir(parents=True, exist_ok=True)
    frame.to_csv(folder / "channels.csv", index=False)
    if meta is not None:
        (folder / "meta.json").write_text(meta, encoding="utf-8")
    return frame


def evaluate_results_dir(folder: Path, **options: object) -> dict:
    """The report of a folder as injury.json holds it."""
    return evaluate_folder(folder, **options).to_dict()


def run_cli(argv: list[str]) -> int:
    parser = argparse.ArgumentParser(prog="pinneck")
    command.add_parser(parser.add_subparsers(dest="command", required=True))
    args = parser.parse_args(argv)
    return args.func(args)


def test_cli_writes_json_and_prints_the_table(tmp_path: Path,
                                              capsys: pytest.CaptureFixture) -> None:
    make_results(tmp_path)
    assert run_cli(["injury", str(tmp_path), "--no-filter"]) == 0
    out = capsys.readouterr().out
    assert "HIC15" in out and "NTE" in out and f"wrote {tmp_path / 'injury.json'}" in out
    report = json.loads((tmp_path / "injury.json").read_text())
    c = report["criteria"]
    assert c["HIC15"]["value"] == pytest.approx(0.414646 * 80**2.5 * 0.010, rel=1e-3)
    assert c["HIC15"]["window_s"][1] - c["HIC15"]["window_s"][0] == pytest.approx(0.0067, abs=1e-4)
    assert (c["Nij"]["value"], c["Nij"]["mode"]) == (pytest.approx(1.0), "NTE")
    assert c["Nij"]["intercepts"] == {"tension_n": 6806.0, "compression_n": 6160.0,
                                      "flexion_nm": 310.0, "extension_nm": 135.0}
    assert c["Nkm"]["value"] == pytest.approx(0.5 + 67.5 / 47.5) and c["Nkm"]["mode"] == "Nea"
    assert c["NIC"]["value"] == pytest.approx(1.0) and c["NIC"]["threshold"] == 15.0
    assert c["BrIC"]["value"] == pytest.approx(20.0 / 56.45, rel=1e-9)
    for name, entry in c.items():
        assert entry["validation"] == "computed only", name
        assert entry["filter"] == "none (filtering disabled)"
        assert entry["channels"] and entry["points"] and entry["citation"]
    assert c["HIC15"]["uses"] == "head kinematics" and c["Nij"]["uses"] == "joint loads"
    assert report["schema"] == 2 and report["run"] == str(tmp_path)
    margins = {(m["component"], m["direction"]): m for m in report["joint_load_margins"]
               if m["joint"] == "c1_head"}
    # 3403 N of tension against FMVSS 208's 4170 N
    assert margins[("force_z", "tension")]["margin"] == pytest.approx(3403.0 / 4170.0)
    assert margins[("moment_y", "extension")]["margin"] == pytest.approx(67.5 / 57.0)
    assert not list(tmp_path.glob(".injury.json.*"))  # the temporary file was renamed


def test_filtered_report_uses_the_usual_classes(tmp_path: Path) -> None:
    frame = make_results(tmp_path)
    report = evaluate_results_dir(tmp_path)
    c = report["criteria"]
    assert c["HIC15"]["filter"] == "CFC 1000 (SAE J211/1)"
    assert c["Nij"]["filter"] == "CFC 600 (SAE J211/1)"
    assert c["BrIC"]["filter"] == "CFC 60 (SAE J211/1)"
    assert c["NIC"]["filter"] == "CFC 60 (SAE J211/1)"
    t = frame["time_s"].to_numpy()
    acc = cfc_filter(t, frame[[f"head.acc.{a}" for a in "xyz"]].to_numpy(), 1000)
    assert c["HIC15"]["value"] == pytest.approx(hic(t, acc, units="m/s^2").value, rel=1e-12)
    assert c["Nij"]["value"] == pytest.approx(1.0, rel=1e-9)  # constants pass the filter
    assert report["warnings"] == []


def test_low_sample_rate_skips_the_filter_with_a_warning(tmp_path: Path) -> None:
    make_results(tmp_path, fs=2000.0)  # 10 x CFC: 10 kHz for CFC 1000, 6 kHz for 600, 600 Hz for 60
    with pytest.warns(SignalWarning) as caught:
        report = evaluate_results_dir(tmp_path)
    assert [str(w.message) for w in caught] == report["warnings"]
    c = report["criteria"]
    assert c["HIC15"]["filter"] == "none (sample rate 2000 Hz < 10 x CFC 1000)"
    assert c["Nij"]["filter"] == "none (sample rate 2000 Hz < 10 x CFC 600)"
    assert c["BrIC"]["filter"] == "CFC 60 (SAE J211/1)"
    assert report["warnings"] == [  # one per group of channels, CFC 60 passes at 2 kHz
        "sample rate 2000 Hz is below 10 x CFC 1000 = 10000 Hz (SAE J211/1): head acceleration "
        "not filtered",
        "sample rate 2000 Hz is below 10 x CFC 600 = 6000 Hz (SAE J211/1): joint forces and "
        "moments not filtered"]


def test_missing_channels_are_reported_not_computed(tmp_path: Path,
                                                    capsys: pytest.CaptureFixture) -> None:
    make_results(tmp_path, drop=["head.angvel.x", "head.angvel.y", "head.angvel.z",
                                 "c1_head.force.z", "head.rot.z"])
    run_cli(["injury", str(tmp_path)])
    report = json.loads((tmp_path / "injury.json").read_text())
    c = report["criteria"]
    assert c["BrIC"]["status"] == ("not computed: missing channel head.angvel.x, head.angvel.y, "
                                   "head.angvel.z")
    assert c["Nij"]["status"] == "not computed: missing channel c1_head.force.z"
    assert c["Nkm"]["status"] == "computed"  # uses force.x and moment.y only
    tension = [m for m in report["joint_load_margins"]
               if m["component"] == "force_z" and m["joint"] == "c1_head"]
    assert tension
    assert all(m["status"] == "not computed: missing channel c1_head.force.z" for m in tension)
    assert "not computed: missing channel c1_head.force.z" in capsys.readouterr().out


def test_a_resting_head_loads_the_neck_in_compression(tmp_path: Path) -> None:
    # A head resting on the neck: the neck pushes it up with its weight, c1_head.force.z = +m g
    # (43 N in the bundled model at t = 0 of examples/nbdl_15g_frontal.toml). That is upper-neck
    # compression in the J211 convention (Fz = -43 N): Nij mode NCF/NCE, no tension margin.
    frame = make_results(tmp_path)
    frame["c1_head.force.z"] = 43.0
    frame["c1_head.moment.y"] = 0.0
    frame.to_csv(tmp_path / "channels.csv", index=False)
    report = evaluate_results_dir(tmp_path, apply_filter=False)
    assert report["criteria"]["Nij"]["mode"] == "NCF"  # My = 0 counts as flexion
    assert report["criteria"]["Nij"]["value"] == pytest.approx(43.0 / 6160.0)
    margins = {m["direction"]: m for m in report["joint_load_margins"]
               if m["component"] == "force_z" and m["joint"] == "c1_head"}
    assert margins["compression"]["peak"] == pytest.approx(43.0)
    assert margins["tension"]["peak"] == 0.0


def test_bric_without_head_rotation_stays_in_world_axes(tmp_path: Path) -> None:
    make_results(tmp_path, drop=["head.rot.z"])
    c = evaluate_results_dir(tmp_path, apply_filter=False)["criteria"]["BrIC"]
    assert c["frame"].startswith("world axes") and "head.rot.x" not in c["channels"]


def test_size_tolerances_and_json_path(tmp_path: Path) -> None:
    make_results(tmp_path / "run")
    tol = tmp_path / "tol.toml"
    tol.write_text("[c1_head.force_z]\ntension = 3403.0\nsource = 'test'\n", encoding="utf-8")
    out = tmp_path / "elsewhere.json"
    assert run_cli(["injury", str(tmp_path / "run"), "--size", "3yo", "--tolerances", str(tol),
                    "--json", str(out), "--no-filter"]) == 0
    report = json.loads(out.read_text())
    assert not (tmp_path / "run" / "injury.json").exists()
    # 49 CFR 571.208 3-year-old: HIC15 limit 570, Nij intercepts 2120 N and 27 N·m extension
    assert report["criteria"]["HIC15"]["threshold"] == 570.0
    assert report["criteria"]["Nij"]["value"] == pytest.approx(3403 / 2120 + 67.5 / 27)
    (margin,) = report["joint_load_margins"]
    assert margin["margin"] == pytest.approx(1.0) and margin["source"] == "test"


def test_help_lists_every_option() -> None:
    parser = argparse.ArgumentParser(prog="pinneck")
    sub = parser.add_subparsers()
    text = command.add_parser(sub).format_help()
    for option in ("DIR", "--no-filter", "--tolerances FILE", "--size", "--json PATH",
                   "50th_male", "12mo", "CFC 1000", "computed only"):
        assert option in text, option


def test_bad_folders_and_channels(tmp_path: Path) -> None:
    with pytest.raises(NotFoundError, match="no results folder named .*nowhere"):
        evaluate_results_dir(tmp_path / "nowhere")
    with pytest.raises(NotFoundError, match=r"no file in results folder .* named 'channels.csv'"):
        evaluate_results_dir(tmp_path)
    (tmp_path / "channels.csv").write_text("t,a\n0,1\n", encoding="utf-8")
    with pytest.raises(InputError, match=r"channels.csv: time_s: found 'missing column'; "
                       r"allowed: a time_s column \[s\] .*columns found: t, a"):
        evaluate_results_dir(tmp_path)
    frame = make_results(tmp_path)
    frame.loc[5, "time_s"] = 0.0
    frame.to_csv(tmp_path / "channels.csv", index=False)
    with pytest.raises(InputError, match=r"channels.csv: time_s \(sample 5\): found 0.0; "
                       r"allowed: strictly increasing times"):
        evaluate_results_dir(tmp_path)
    frame = make_results(tmp_path)
    frame.loc[7, "c1_head.moment.y"] = math.nan
    frame.to_csv(tmp_path / "channels.csv", index=False)
    with pytest.raises(InputError, match=r"channels.csv: c1_head.moment.y \(row 7\): found nan; "
                       r"allowed: finite values"):
        evaluate_results_dir(tmp_path)
    make_results(tmp_path)
    with pytest.raises(InputError, match="size: found 'giant'"):
        evaluate_results_dir(tmp_path, size="giant")


def test_unreadable_meta_is_an_error_naming_the_file(tmp_path: Path) -> None:
    make_results(tmp_path, meta="{not json")
    with pytest.raises(InputError, match=r"meta.json: line 1: column 2: found 'invalid JSON'; "
                       r"allowed: JSON \(Expecting property name"):
        evaluate_results_dir(tmp_path, apply_filter=False)


def test_json_path_in_a_missing_folder_is_an_input_error(tmp_path: Path) -> None:
    with pytest.raises(InputError, match=r"injury.json: found 'No such file or directory'; "
                       r"allowed: a path in an existing, writable folder"):
        write_json(tmp_path / "missing" / "injury.json", {"ok": 1})


def test_failed_write_leaves_the_old_report_and_no_temporary_file(tmp_path: Path) -> None:
    target = tmp_path / "injury.json"
    write_json(target, {"ok": 1})
    with pytest.raises(ValueError, match="Out of range float values"):
        write_json(target, {"bad": float("nan")})  # JSON has no NaN: refused
    assert json.loads(target.read_text()) == {"ok": 1}
    assert sorted(p.name for p in tmp_path.iterdir()) == ["injury.json"]


def test_evaluate_works_in_memory(tmp_path: Path) -> None:
    """injury.evaluate(result) needs no folder: the same report as the folder's."""
    from pinneck.analysis.injury import evaluate
    from pinneck.io.results import Result

    frame = make_results(tmp_path)
    t = frame["time_s"].to_numpy()
    result = Result(t, {c: frame[c].to_numpy() for c in frame.columns if c != "time_s"})
    memory = evaluate(result).to_dict()
    folder = evaluate_results_dir(tmp_path)
    assert memory["run"] == "run" and folder["run"] == str(tmp_path)
    assert memory["criteria"] == folder["criteria"]
    assert memory["criteria"]["Nij"]["value"] == pytest.approx(1.0, rel=1e-9)
