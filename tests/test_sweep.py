"""Sweeps: grid and Monte Carlo runs, resumability, failure records, pools and Dask."""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from pinneck.apps.sweep import (
    DONE_FILE,
    FAILED_FILE,
    Sweep,
    apply_parameters,
    grid,
    load_sweep,
    monte_carlo,
    run_sweep,
    sweep_from_dict,
    sweep_tissue,
)
from pinneck.exceptions import InputError
from references import tiny_scenario

ROOT = Path(__file__).resolve().parents[1]

#: A very cheap scenario (30 ms).
BASE = tiny_scenario("BDF", 0.03)


def tiny_sweep(runs: list[dict], injury: bool = False) -> Sweep:
    return Sweep("tiny", BASE, ROOT, tuple(runs), injury=injury)


def six_runs() -> list[dict]:
    return grid({"excitation.x.peak_g": [-5.0, -10.0],
                 "excitation.x.duration": [0.04, 0.05, 0.06]})


def test_grid_and_monte_carlo_are_deterministic():
    runs = six_runs()
    assert len(runs) == 6 and runs[1] == {"excitation.x.peak_g": -5.0,
                                          "excitation.x.duration": 0.05}
    spec = {"a": {"uniform": [1.0, 2.0]}, "b": {"choice": ["x", "y"]},
            "c": {"loguniform": [1e-4, 1e-2]}, "d": 3.0}
    one, two = monte_carlo(spec, 50, seed=7), monte_carlo(spec, 50, seed=7)
    assert one == two and one != monte_carlo(spec, 50, seed=8)
    a = np.array([r["a"] for r in one])
    c = np.array([r["c"] for r in one])
    assert a.min() >= 1.0 and a.max() <= 2.0 and c.min() >= 1e-4 and c.max() <= 1e-2
    assert {r["b"] for r in one} == {"x", "y"} and all(r["d"] == 3.0 for r in one)
    with pytest.raises(InputError, match="uniform"):
        monte_carlo({"a": {"uniform": [2.0, 1.0]}}, 3, seed=0)
    with pytest.raises(InputError, match="samples"):
        monte_carlo(spec, 0, seed=0)


def test_apply_parameters_sets_dotted_keys_and_collects_tissue_scales():
    data, scales = apply_parameters(BASE, {"excitation.x.peak_g": -20.0,
                                           "integration.rtol": 1e-4,
                                           "tissue_scale.*.ry.k0": 2.0})
    assert data["excitation"]["x"]["peak_g"] == -20.0 and data["integration"]["rtol"] == 1e-4
    assert BASE["excitation"]["x"]["peak_g"] == -10.0  # base untouched
    assert scales == {"*.ry.k0": 2.0}
    with pytest.raises(InputError):
        apply_parameters(BASE, {"tissue_scale.c1_head.k0": 2.0})
    with pytest.raises(InputError):
        apply_parameters(BASE, {"model.lock.x": 1.0})  # model.lock is a string, not a table


def test_muscle_parameters_can_be_scaled():
    """tissue_scale.muscles.<kp|kd|max_moment> multiplies the default set's muscle constants
    and leaves the joints alone; a set without muscles, or an unknown name, is an error."""
    import pinneck

    tissue = pinneck.load_tissue()
    model = pinneck.load_model("head_neck", lock="plane")
    _, scales = apply_parameters(BASE, {"tissue_scale.muscles.max_moment": 1.5,
                                        "tissue_scale.muscles.kd": 0.5})
    scaled = sweep_tissue(tissue, model, scales)
    assert scaled.muscles.max_moment == pytest.approx(1.5 * tissue.muscles.max_moment)
    assert scaled.muscles.kd == pytest.approx(0.5 * tissue.muscles.kd)
    assert scaled.muscles.kp == pytest.approx(tissue.muscles.kp)
    assert scaled.params("c1_head", "ry") == tissue.params("c1_head", "ry")
    with pytest.raises(InputError, match="muscle parameter among kp, kd, max_moment"):
        sweep_tissue(tissue, model, {"muscles.gain": 2.0})
    with pytest.raises(InputError, match="has none"):
        sweep_tissue(pinneck.load_tissue("placeholder"), model, {"muscles.kp": 2.0})


def test_spec_file_parsing(tmp_path):
    spec = load_sweep(ROOT / "examples" / "sweep_helmet_pulse.toml")
    assert len(spec.runs) == 36 and spec.base["model"]["lock"] == "plane"
    assert spec.base["excitation"]["x"] == {"kind": "half_sine", "peak_g": -15.0,
                                            "duration": 0.1}  # quoted key: replaced
    mc = sweep_from_dict({"sweep": {"scenario": str(ROOT / "examples/nbdl_15g_frontal.toml"),
                                    "mode": "monte_carlo", "samples": 5, "seed": 3},
                          "parameters": {"integration": {"rtol": {"uniform": [1e-4, 1e-3]}}}})
    assert len(mc.runs) == 5 and all(1e-4 <= r["integration.rtol"] <= 1e-3 for r in mc.runs)
    with pytest.raises(InputError, match="sweep.mode"):
        sweep_from_dict({"sweep": {"scenario": str(ROOT / "examples/nbdl_15g_frontal.toml"),
                                   "mode": "latin"}})
    with pytest.raises(InputError, match="sweep.scenario"):
        sweep_from_dict({"sweep": {"scenario": "nope.toml"}}, base_dir=tmp_path)


def test_resume_skips_finished_runs(tmp_path):
    sweep = tiny_sweep(six_runs())
    first = run_sweep(sweep, tmp_path, select=[0, 1, 2], progress=False)  # "killed" after 3
    assert (first.ran, first.skipped, first.failed) == (3, 0, [])
    ids = sweep.run_ids()
    stamps = {i: (tmp_path / "runs" / i / DONE_FILE).stat().st_mtime_ns for i in ids[:3]}
    # a run killed mid-way: its folder exists, without the completion marker
    partial = tmp_path / "runs" / ids[3]
    partial.mkdir(parents=True)
    (partial / "channels.csv").write_text("time_s\n0\n")
    second = run_sweep(sweep, tmp_path, progress=False)
    assert (second.total, second.ran, second.skipped) == (6, 3, 3)
    assert {i: (tmp_path / "runs" / i / DONE_FILE).stat().st_mtime_ns for i in ids[:3]} == stamps
    summary = pd.read_csv(second.summary_csv, dtype={"run_id": str})
    assert len(summary) == 6 and (summary["status"] == "ok").all()
    assert list(summary["run_id"]) == ids
    assert np.allclose(summary["excitation.x.peak_g"], [r["excitation.x.peak_g"]
                                                        for r in sweep.runs])
    assert (summary["head_rot_peak_rad"] > 0).all() and (summary["head_acc_peak_g"] > 0).all()
    # bigger pulse, bigger response (same duration)
    assert summary.loc[3, "head_acc_peak_g"] > summary.loc[0, "head_acc_peak_g"]
    assert pd.read_parquet(second.summary_parquet).shape == summary.shape
    third = run_sweep(sweep, tmp_path, progress=False)
    assert (third.ran, third.skipped) == (0, 6)
    # a changed spec under the same ids is not mistaken for finished work
    changed = tiny_sweep([{**r, "excitation.x.peak_g": -7.0} for r in six_runs()][:2])
    assert run_sweep(changed, tmp_path, progress=False).ran == 2


def test_failed_run_is_recorded_and_others_complete(tmp_path):
    runs = [{"integration.rotation_limit": 1.4}, {"integration.rotation_limit": 1e-5},
            {"integration.rtol": -1.0}, {"tissue_scale.c1_head.ry.k": 2.0}]
    sweep = tiny_sweep(runs)
    report = run_sweep(sweep, tmp_path, progress=False)
    ids = sweep.run_ids()
    assert report.failed == [ids[1], ids[2]]
    rec = json.loads((tmp_path / "runs" / ids[1] / FAILED_FILE).read_text())
    assert rec["status"] == "failed" and "IntegrationError" in rec["error"]
    assert "InputError" in json.loads((tmp_path / "runs" / ids[2] / FAILED_FILE).read_text()
                                      )["error"]
    scaled = (tmp_path / "runs" / ids[3] / "tissue.toml").read_text()
    assert "[joints.c1_head.ry]" in scaled
    summary = pd.read_csv(report.summary_csv)
    assert list(summary["status"]) == ["ok", "failed", "failed", "ok"]
    assert summary.loc[1, "error"].startswith("IntegrationError")
    assert run_sweep(sweep, tmp_path, progress=False).ran == 0  # failures are finished
    assert run_sweep(sweep, tmp_path, progress=False, retry_failed=True).ran == 2


def test_process_pool(tmp_path):
    sweep = tiny_sweep(six_runs()[:2])
    report = run_sweep(sweep, tmp_path, workers=2, progress=False)
    assert report.ran == 2 and not report.failed
    assert len(pd.read_csv(report.summary_csv)) == 2


def test_dask_local_cluster(tmp_path):
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(n_workers=1, threads_per_worker=1, processes=False,
                                  protocol="tcp", host="127.0.0.1",
                                  dashboard_address=None) as cluster:
        assert cluster.scheduler_address.startswith("tcp://127.0.0.1:")
        sweep = tiny_sweep(six_runs()[:2])
        report = run_sweep(sweep, tmp_path, scheduler=cluster.scheduler_address,
                           progress=False)
        assert report.ran == 2 and not report.failed
        with distributed.Client(cluster) as client:
            again = run_sweep(tiny_sweep(six_runs()[:3]), tmp_path, client=client,
                              progress=False)
        assert (again.ran, again.skipped) == (1, 2)


def test_command_line(tmp_path, capsys):
    from pinneck.apps.commands import sweep as command

    spec = tmp_path / "spec.toml"
    spec.write_text(f"""
[sweep]
name = "cli"
scenario = "{(ROOT / 'examples' / 'nbdl_15g_frontal.toml').as_posix()}"
mode = "list"
injury = false

[overrides]
"model.lock" = "plane"
"integration" = {{ t_end = 0.02, rtol = 1e-3, atol = 1e-5, method = "BDF", dt_out = 0.002 }}
"excitation.x" = {{ kind = "half_sine", peak_g = -10.0, duration = 0.05 }}
"excitation.z" = {{ kind = "none" }}
"excitation.rotation" = {{ kind = "none" }}

[[runs]]
"excitation.x.peak_g" = -5.0

[[runs]]
"excitation.x.peak_g" = -15.0
""")
    parser = argparse.ArgumentParser()
    command.add_parser(parser.add_subparsers())
    args = parser.parse_args(["sweep", str(spec), "--out", str(tmp_path / "out"), "-q"])
    assert args.func(args) == 0
    assert len(pd.read_csv(tmp_path / "out" / "summary.csv")) == 2
    args = parser.parse_args(["sweep", str(spec), "--out", str(tmp_path / "out"), "--dry-run"])
    assert args.func(args) == 0 and "00001" in capsys.readouterr().out
