"""NBDL validation: subjects re-run through `pinneck nbdl`, ratings against the thresholds.

Thresholds are the acceptance criteria of issue 3: ISO/TS 18571 overall rating >= 0.80 for
head_roty_deg and >= 0.65 for head_alphay_rad_s2 and head_ax_g; the peak head rotation within
the bundled subjects' measured range (computed from the data: 80.8 to 92.4 deg). Two subjects
are re-run: 1637 (the passive set's worst head rotation) and 1635 (the muscle set's one miss,
its head angular acceleration under run 19; docs/validation.md). Both must meet every threshold
but the known misses (KNOWN_MISSES, KNOWN_PEAK_MISSES: 1637's head rotation and its peak
under the all-case fit of run 20), and their
ratings must not drop below the shipped ones (the validation catalogue's ratings.json, rounded
down to 3 decimals): the code must still reproduce what the shipped set was rated.
"""

from __future__ import annotations

import argparse
import json
import math

import numpy as np
import pandas as pd
import pytest

from pinneck.analysis.nbdl import RESPONSE_COLUMNS
from pinneck.analysis.validation import bundled_nbdl_subjects, load_nbdl
from pinneck.apps.commands import nbdl as nbdl_cmd
from pinneck.exceptions import InputError
from pinneck.io.results import Result
from pinneck.physics import cvode

THRESHOLDS = {"head_roty_deg": 0.80, "head_alphay_rad_s2": 0.65, "head_ax_g": 0.65}
SUBJECT = "1637"
#: Subjects re-run against the thresholds.
RERUN = ("1637", "1635")


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="pinneck")
    nbdl_cmd.add_parser(parser.add_subparsers(dest="command"))
    return parser


def _run(out, subject: str):
    args = _parser().parse_args(["nbdl", subject, "--out", str(out), "--quiet"])
    assert args.func(args) == 0
    return out


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory):
    return _run(tmp_path_factory.mktemp("nbdl"), SUBJECT)


@pytest.fixture(scope="module", params=RERUN)
def rerun(request, tmp_path_factory):
    """(subject, rating.json of its re-run); 1637's is the run_dir run."""
    if request.param == SUBJECT:
        out = request.getfixturevalue("run_dir")
    else:
        out = _run(tmp_path_factory.mktemp(f"nbdl{request.param}"), request.param)
    return request.param, json.loads((out / "rating.json").read_text())


def test_files_written(run_dir) -> None:
    for name in ("response.csv", "rating.json", "nbdl_response.png", "channels.csv",
                 "meta.json", "nbdl_subject.csv"):
        assert (run_dir / name).is_file(), name


def test_response_columns_and_units(run_dir) -> None:
    resp = pd.read_csv(run_dir / "response.csv")
    assert list(resp.columns) == ["time_ms", *RESPONSE_COLUMNS]
    test = load_nbdl(SUBJECT)
    # The input's time base, in ms.
    np.testing.assert_allclose(resp["time_ms"], test.time_s * 1e3)
    res = Result.load(run_dir)
    on = {c: np.interp(test.time_s, res.time_s, res[c]) for c in
          ("head.rot.y", "head.acc.x", "head.angacc.y")}
    # deg, g (9.80665 m/s²) and rad/s² of the model's head mass-centre channels.
    np.testing.assert_allclose(resp["head_roty_deg"], np.degrees(on["head.rot.y"]), atol=1e-5)
    np.testing.assert_allclose(resp["head_ax_g"], on["head.acc.x"] / 9.80665, atol=1e-5)
    np.testing.assert_allclose(resp["head_alphay_rad_s2"], on["head.angacc.y"], rtol=1e-6,
                               atol=1e-3)
    # Sign conventions of the data: flexion positive, head goes forward and down.
    assert resp["head_roty_deg"].max() > 45
    assert resp["head_x_mm"].max() > 50 and resp["head_z_mm"].min() < -50


#: Issue-3 thresholds the shipped set no longer meets, with the rating it gets: the set is
#: fitted to every validation case at once (issue 15, docs/validation.md, "Calibration over
#: the catalogue"; runs 20 to 22), and this one 15 g subject's head rotation went from 0.850
#: (run 19) to 0.784 (run 20), 0.791 (run 21) and 0.787 (run 22; 1635's angular acceleration,
#: run 19's miss at 0.598, is 0.682).
KNOWN_MISSES = {("1637", "head_roty_deg"): 0.787}
#: Subjects whose peak head rotation the shipped set puts outside the four subjects' range
#: (the acceptance asks for most subjects inside), with how far outside [deg]: none since run
#: 21 (run 20's 1637 peaked at 92.7 deg, 0.3 deg above the range's top, 92.4; run 21's at
#: 92.3 deg, run 22's at 92.2, docs/validation.md).
KNOWN_PEAK_MISSES: dict[str, float] = {}


def test_ratings_meet_the_thresholds(rerun) -> None:
    subject, report = rerun
    for channel, threshold in THRESHOLDS.items():
        r = report["ratings"][channel]
        assert set(r) == {"overall", "corridor", "phase", "magnitude", "slope"}
        miss = KNOWN_MISSES.get((subject, channel))
        if miss is not None:  # still a miss, and no worse than documented
            assert miss - 1e-3 <= r["overall"] < threshold, (subject, channel, r)
            continue
        assert r["overall"] >= threshold, (subject, channel, r)


def test_peak_rotation_in_the_measured_range(rerun) -> None:
    subject, report = rerun
    peaks = [np.degrees(load_nbdl(s).head_rot_y.max()) for s in bundled_nbdl_subjects()]
    slack = KNOWN_PEAK_MISSES.get(subject, 0.0) + 0.05  # the known miss, rounded up
    assert min(peaks) - slack <= report["peak_head_roty_deg"]["model"] <= max(peaks) + slack, \
        subject


def test_ratings_do_not_drop_below_the_shipped_ones(rerun) -> None:
    """The shipped ratings: the catalogue's (pinneck/data/cases/ratings.json, `pinneck
    validate --all --summary`), whose NBDL cases are these runs (tests/test_validation_cases.py
    checks that a case rates exactly as `pinneck nbdl`)."""
    from importlib.resources import files

    subject, report = rerun
    summary = json.loads((files("pinneck") / "data" / "cases" / "ratings.json").read_text())
    shipped = summary["cases"][f"nbdl_15g_{subject}"]["channels"]
    for channel in THRESHOLDS:
        floor = math.floor(shipped[channel] * 1000) / 1000
        assert report["ratings"][channel]["overall"] >= floor, (subject, channel)


def test_no_muscles_flag_runs_the_passive_tissue(tmp_path, run_dir) -> None:
    """--no-muscles drops the set's [muscles] (and --unloading keeps them): the passive head
    flexes further (docs/figures/nbdl_muscles_off.csv, run 21's set: 101.5 against 92.3 deg for
    1637; by more than 3 deg here)."""
    args = _parser().parse_args(["nbdl", SUBJECT, "--out", str(tmp_path), "-q",
                                 "--no-muscles", "--unloading", "elastic"])
    assert args.func(args) == 0
    passive = json.loads((tmp_path / "rating.json").read_text())
    default = json.loads((run_dir / "rating.json").read_text())
    assert passive["muscles"] is False and default["muscles"] is True
    assert passive["peak_head_roty_deg"]["model"] > default["peak_head_roty_deg"]["model"] + 3
    kept = _parser().parse_args(["nbdl", SUBJECT, "--out", str(tmp_path / "u"), "-q",
                                 "--unloading", "elastic"])
    assert kept.func(kept) == 0
    report = json.loads((tmp_path / "u" / "rating.json").read_text())
    assert report["muscles"] is True
    assert report["peak_head_roty_deg"]["model"] == pytest.approx(
        default["peak_head_roty_deg"]["model"], abs=1e-9)


@pytest.mark.skipif(not cvode.available(), reason="scikit-sundae not installed")
def test_method_flag_reaches_the_integrator(tmp_path, run_dir) -> None:
    """--method CVODE integrates with CVODE (meta.json says so) and rates like BDF: the two
    solutions differ within the NBDL tolerance (rtol 1e-4), measured 1e-4 on the ratings."""
    args = _parser().parse_args(["nbdl", SUBJECT, "--out", str(tmp_path), "-q",
                                 "--method", "CVODE"])
    assert args.func(args) == 0
    meta = json.loads((tmp_path / "meta.json").read_text())
    assert meta["integration"]["method"] == "CVODE"
    other = json.loads((tmp_path / "rating.json").read_text())["ratings"]
    default = json.loads((run_dir / "rating.json").read_text())["ratings"]
    for channel in THRESHOLDS:
        assert other[channel]["overall"] == pytest.approx(default[channel]["overall"],
                                                          abs=2e-3), channel


def test_t1_frame_reading_rotates_the_drive() -> None:
    """t1_frame="t1" turns the T1 accelerations by the measured T1 angle: the same magnitude
    at every sample (unfiltered, so the PCHIP table passes through the samples), the lab
    values where T1 has not turned, different ones where it has; a bad name is refused."""
    from pinneck import load_model
    from pinneck.analysis.nbdl import nbdl_motion

    test = load_nbdl(SUBJECT)
    model = load_model("head_neck", lock="plane")
    t = test.time_s
    lab = nbdl_motion(test, model, cfc=None)
    turned = nbdl_motion(test, model, cfc=None, t1_frame="t1")

    def acc(motion):
        return np.array([[motion.translation[0].acc(x), motion.translation[2].acc(x)]
                         for x in t])

    a_lab, a_t1 = acc(lab), acc(turned)
    np.testing.assert_allclose(np.hypot(*a_t1.T), np.hypot(*a_lab.T), rtol=1e-9, atol=1e-9)
    still = np.abs(test.t1_rot_y) < 1e-12
    assert still.any() and (~still).any()
    np.testing.assert_allclose(a_t1[still], a_lab[still], rtol=0, atol=1e-12)
    assert np.abs(a_t1 - a_lab).max() > 10.0  # [m/s²]: T1 turns by ~24 deg
    with pytest.raises(InputError, match="t1_frame"):
        nbdl_motion(test, model, t1_frame="sensor")


def test_missing_column_names_file_and_column(tmp_path) -> None:
    src = load_nbdl(SUBJECT).source
    frame = pd.read_csv(src).drop(columns=["t1_az_g"])
    bad = tmp_path / "subject-bad.csv"
    frame.to_csv(bad, index=False)
    args = _parser().parse_args(["nbdl", str(bad), "--out", str(tmp_path / "o"), "-q"])
    with pytest.raises(InputError) as err:
        args.func(args)
    assert str(bad) in str(err.value) and "t1_az_g" in str(err.value)


def test_missing_file_is_an_input_error(tmp_path) -> None:
    args = _parser().parse_args(["nbdl", str(tmp_path / "nope.csv"), "--out",
                                 str(tmp_path / "o"), "-q"])
    with pytest.raises(InputError, match="nope.csv"):
        args.func(args)
