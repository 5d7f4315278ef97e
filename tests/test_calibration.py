"""Calibration: the Panjabi-preserving stiffening, the tissue it writes, reproducibility."""

from __future__ import annotations

import argparse
import tomllib

import numpy as np
import pytest

import pinneck
from pinneck.analysis.panjabi import quasi_static_rotation
from pinneck.analysis.validation import load_nbdl
from pinneck.apps.calibration import (
    DYNAMIC,
    PEAK_SCALE_DEG,
    SHORTFALL_WEIGHT,
    build_tissue,
    calibrate,
    evaluate,
    from_unit,
    panjabi_fits,
    start_point,
    stiffen,
    to_unit,
)
from pinneck.apps.commands import calibrate as calibrate_cmd
from pinneck.exceptions import InputError
from pinneck.physics import core, cvode
from pinneck.physics.tissue import ComponentParams, load_tissue


def _params(fit: dict) -> ComponentParams:
    return ComponentParams(fit["k0"], fit["k1"], 0.0, 0.0, fit["xmin"], fit["xmax"])


@pytest.mark.parametrize("factor,k0", [(1.0, None), (5.0, None), (10.0, 8.0), (0.5, 2.0)])
def test_stiffen_keeps_the_one_newton_metre_rotations(factor: float, k0: float | None) -> None:
    fit = panjabi_fits()[("c5_c4", "ry")][0]
    new = stiffen(fit, factor, k0)
    assert new["k1"] == pytest.approx(fit["k1"] * factor)
    for m in (1.0, -1.0):  # by construction (Eq. in stiffen's docstring)
        assert quasi_static_rotation(_params(new), m) == pytest.approx(
            quasi_static_rotation(_params(fit), m), rel=1e-9)


def test_unit_mapping_round_trips() -> None:
    for p in DYNAMIC:
        assert from_unit(p, to_unit(p, p.start)) == pytest.approx(p.start)
        assert from_unit(p, -1.0) == pytest.approx(p.lower)


def test_built_tissue_is_complete_and_traceable() -> None:
    tissue = build_tissue(start_point())
    for joint in ("torso_c7", "c7_c6", "c1_head", "head_jaw"):
        assert tissue.params(joint, "ry").source
    for comp in ("x", "y", "z"):
        assert "Moroney" in tissue.params("c4_c3", comp).source
    assert "Panjabi" in tissue.params("c2_c1", "rz").source
    assert tissue.muscles is not None and "muscle_kp" in tissue.muscles.source
    assert tissue.muscles.kp == start_point()["muscle_kp"]


def test_acceptance_objective_penalises_a_peak_outside_the_range() -> None:
    """With thresholds, each subject's peak head rotation outside the tests' range of peaks
    adds SHORTFALL_WEIGHT x distance / PEAK_SCALE_DEG (one subject: the range is its peak)."""
    test = load_nbdl("1636")
    model = pinneck.load_model("head_neck", lock="plane")
    res, ev = evaluate(start_point(), [test], ("head_roty_deg",), model, panjabi=False,
                       thresholds={"head_roty_deg": 0.0})
    measured = float(np.max(test.file_columns()["head_roty_deg"]))
    expected = SHORTFALL_WEIGHT * abs(ev.peaks_deg["1636"] - measured) / PEAK_SCALE_DEG
    assert expected > 0.0
    assert res == pytest.approx([1.0 - ev.ratings["1636"]["head_roty_deg"], 0.0, expected])


def test_default_set_is_the_calibrated_one() -> None:
    tissue = load_tissue()
    assert tissue.name == "nbdl_calibrated" and tissue.status == "calibrated"
    for key in ("data", "channels", "objective", "final_ratings", "date", "wall_time_s"):
        assert key in tissue.provenance, key


def test_tiny_calibration_is_reproducible() -> None:
    # Budget 3 (start + 2 Latin-hypercube points), one subject, one channel: ~10 s.
    kw = dict(panjabi=True, seed=3, budget=3, progress=False, initial=3)
    a = calibrate(["1636"], ("head_roty_deg",), **kw)
    b = calibrate(["1636"], ("head_roty_deg",), **kw)
    assert [h.x for h in a.history] == [h.x for h in b.history]
    assert a.best.cost == b.best.cost
    assert len(a.history) == 3
    assert 0.0 <= a.best.ratings["1636"]["head_roty_deg"] <= 1.0


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="pinneck")
    calibrate_cmd.add_parser(parser.add_subparsers(dest="command"))
    return parser


def test_cli_writes_a_loadable_tissue_with_provenance(tmp_path) -> None:
    out = tmp_path / "fit.toml"
    args = _parser().parse_args(["calibrate", "--subjects", "1637", "--channels",
                                 "head_roty_deg", "--panjabi", "--out", str(out), "--seed", "0",
                                 "--budget", "1", "-q"])
    assert args.func(args) == 0
    data = tomllib.loads(out.read_text())
    prov = data["provenance"]
    assert prov["channels"] == ["head_roty_deg"] and prov["subjects"] == ["1637"]
    assert "Panjabi" in prov["data"] and prov["wall_time_s"] > 0
    tissue = load_tissue(out)
    assert tissue.status == "calibrated" and "fit:" in tissue.params("c3_c2", "ry").source
    # the default method: the compiled core where it is built and runs the start tissue
    # (issue 14), else BDF; the provenance names the method that ran
    from pinneck.apps.commands.calibrate import _default_method

    assert prov["integration"] == _default_method(["1637"], "BDF")
    if not core.available():
        assert prov["integration"] == "BDF"


@pytest.mark.skipif(not cvode.available(), reason="scikit-sundae not installed")
def test_cli_method_cvode_is_used_and_recorded(tmp_path) -> None:
    """--method CVODE reaches the NBDL runs: recorded in the provenance, and the start
    point's rating equals BDF's to the integration tolerance (rtol 1e-4)."""
    ratings = {}
    for method in ("BDF", "CVODE"):
        out = tmp_path / f"{method}.toml"
        args = _parser().parse_args(["calibrate", "--subjects", "1637", "--channels",
                                     "head_roty_deg", "--out", str(out), "--budget", "1",
                                     "--method", method, "-q"])
        assert args.func(args) == 0
        prov = tomllib.loads(out.read_text())["provenance"]
        assert prov["integration"] == method
        ratings[method] = prov["final_ratings"]["1637"]["head_roty_deg"]
    assert ratings["CVODE"] == pytest.approx(ratings["BDF"], abs=1e-3)


def test_cli_rejects_a_bad_channel_and_a_bad_csv(tmp_path) -> None:
    args = _parser().parse_args(["calibrate", "--channels", "head_speed", "--out",
                                 str(tmp_path / "x.toml"), "-q"])
    with pytest.raises(InputError, match="head_speed"):
        args.func(args)
    bad = tmp_path / "subject-9.csv"
    bad.write_text("time_ms,t1_ax_g\n0,0\n0.5,0\n")
    args = _parser().parse_args(["calibrate", "--subjects", str(bad), "--out",
                                 str(tmp_path / "x.toml"), "-q"])
    with pytest.raises(InputError) as err:
        args.func(args)
    assert str(bad) in str(err.value) and "t1_az_g" in str(err.value)


def test_calibration_over_cases_records_them(tmp_path) -> None:
    """--cases fits validation cases (here the quasi-static Nightingale case alone: no run):
    the provenance names them and the ratings are keyed by case."""
    from importlib.resources import files

    case = str(files("pinneck") / "data" / "cases" / "nightingale2007_segments.toml")
    out = tmp_path / "fit.toml"
    args = _parser().parse_args(["calibrate", "--cases", case, "--acceptance", "--out",
                                 str(out), "--budget", "1", "-q"])
    assert args.func(args) == 0
    prov = tomllib.loads(out.read_text())["provenance"]
    assert prov["cases"] == ["nightingale2007_segments.toml"] and prov["subjects"] == []
    assert "nightingale2007_segments" in prov["data"]
    ratings = prov["final_ratings"]["nightingale2007_segments"]
    assert set(ratings) == {f"{s} {d}" for s in ("OC-C2", "C4-C5", "C6-C7")
                            for d in ("flex", "ext")}
    assert all(0.0 <= v <= 1.0 for v in ratings.values())


def test_free_parameters_alone_move(tmp_path) -> None:
    """--free: only the named parameters are searched, the others stay at their start values
    (the Nightingale case alone: quasi-static, no run); a name that is no parameter is refused
    with the list of parameters."""
    from importlib.resources import files

    case = str(files("pinneck") / "data" / "cases" / "nightingale2007_segments.toml")
    out = tmp_path / "fit.toml"
    args = _parser().parse_args(["calibrate", "--cases", case, "--out", str(out),
                                 "--budget", "3", "--initial", "1", "--free", "ry_stiffen",
                                 "-q"])
    assert args.func(args) == 0
    prov = tomllib.loads(out.read_text())["provenance"]
    start = start_point()
    moved = {k for k, v in prov["parameters"].items() if v != start[k]}
    assert moved <= {"ry_stiffen"}
    assert "free: ry_stiffen" in prov["method"]
    args = _parser().parse_args(["calibrate", "--cases", case, "--out", str(out),
                                 "--free", "stiffness", "-q"])
    with pytest.raises(InputError) as err:
        args.func(args)
    assert err.value.source == "--free" and err.value.value == "stiffness"
    assert "ry_stiffen" in str(err.value)


def test_acceptance_objective_penalises_time_outside_a_corridor() -> None:
    """A corridor case with inside_threshold (Kang frontal) adds, with acceptance,
    SHORTFALL_WEIGHT x (threshold - time inside) for each channel short of it, and nothing
    for the others (the case alone: a series of one, weight 1)."""
    from importlib.resources import files

    from pinneck.analysis.validation.case import load_case
    from pinneck.analysis.validation.run_case import rate_case
    from pinneck.apps.calibration.cases import SHORTFALL_WEIGHT as W
    from pinneck.apps.calibration.cases import case_residuals

    case = load_case(files("pinneck") / "data" / "cases" / "kang2018_front.toml")
    tissue = load_tissue()
    plain = case_residuals(tissue, [case], acceptance=False)[0]
    full = case_residuals(tissue, [case], acceptance=True)[0]
    thr = float(case.table["inside_threshold"])
    rows = rate_case(case, tissue=tissue)
    expected = [W * max(thr - float(r["inside_band"]), 0.0) for r in rows.values()]
    assert any(e > 0 for e in expected)  # the shipped set misses some channel (Fx)
    assert full[:len(plain)] == plain
    assert full[-len(expected):] == pytest.approx(expected)
