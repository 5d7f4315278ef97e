"""Validation cases as files: parsing, reference reduction, derived channels, posture, CLI.

The regression test re-runs one case of each kind (an NBDL volunteer curve, the Kang 2018
two-specimen mean, the Stemper 2004 corridors with the 25-deg posture, the Nightingale 2007
segment bounds) and fails if any channel's rating drops below the shipped one
(``pinneck/data/cases/ratings.json``, written by ``pinneck validate --all --summary``), less
5e-4 (the ratings are printed to full precision; 5e-4 allows the integrator's round-off across
platforms, a change of the fit moves them by 1e-2 or more).
"""

from __future__ import annotations

import argparse
import json
from importlib.resources import files
from pathlib import Path

import numpy as np
import pytest

from pinneck.analysis.validation.case import bundled_cases, load_case
from pinneck.analysis.validation.derived import base_load, model_signal
from pinneck.analysis.validation.rating import CaseRating, read_case_rating
from pinneck.analysis.validation.reference import RawCurve, reduce
from pinneck.analysis.validation.run_case import case_scenario, rate_case
from pinneck.apps.commands import validate as validate_cmd
from pinneck.exceptions import InputError
from pinneck.io.records import SCHEMA
from pinneck.io.results import Result
from pinneck.occupant.seed_tables import STANDARD_GRAVITY
from pinneck.physics.scenario import load_scenario
from references import needs_core

CASES = Path(str(files("pinneck") / "data" / "cases"))
SHIPPED = json.loads((CASES / "ratings.json").read_text())
#: One case of each kind (reference kind: curve, mean, corridor + posture, segments).
ONE_OF_EACH = ("nbdl_8g_1595", "kang2018_side", "stemper2004_rear_1.8mps",
               "nightingale2007_segments")
TOL = 5e-4


def _write(tmp_path: Path, text: str) -> Path:
    p = tmp_path / "case.toml"
    p.write_text(text)
    return p


def test_catalogue_has_every_kind():
    names = {p.stem for p in bundled_cases()}
    assert set(ONE_OF_EACH) <= names
    assert sum(n.startswith("nbdl_8g_") for n in names) == 10
    assert set(SHIPPED["cases"]) == names


@pytest.mark.parametrize("name", ONE_OF_EACH)
def test_ratings_do_not_drop_below_shipped(name):
    rows = rate_case(load_case(CASES / f"{name}.toml"))
    shipped = SHIPPED["cases"][name]["channels"]
    assert set(rows) == set(shipped)
    low = {k: (round(r["overall"], 4), shipped[k]) for k, r in rows.items()
           if r["overall"] < shipped[k] - TOL}
    assert not low, f"{name}: ratings below the shipped ones (now, shipped): {low}"


def test_nbdl_case_is_pinneck_nbdl(tmp_path):
    """The NBDL case rates exactly as `pinneck nbdl` (the same drive, filter and rating)."""
    from pinneck.analysis.nbdl import rate_response, response, run_nbdl
    from pinneck.analysis.validation import load_nbdl
    from pinneck.occupant.model import load_model
    from pinneck.physics.tissue import load_tissue

    case = load_case(CASES / "nbdl_15g_1636.toml")
    rows = rate_case(case)
    test = load_nbdl("1636")
    result = run_nbdl(test, load_model("head_neck", lock="plane"),
                      load_tissue("nbdl_calibrated"))
    direct = rate_response(test, response(test, result), tuple(rows))
    for k, r in direct.items():
        assert rows[k]["overall"] == pytest.approx(r.overall, abs=1e-9)


def test_missing_validation_table(tmp_path):
    p = _write(tmp_path, 'name = "x"\n')
    with pytest.raises(InputError, match=r"validation.*not a case"):
        load_case(p)


def test_bad_reference_kind_names_key(tmp_path):
    text = (CASES / "kang2018_side.toml").read_text().replace(
        'reference_kind = "mean"', 'reference_kind = "median"')
    p = _write(tmp_path, text.replace("pinneck:kang2018", str(CASES.parent / "kang2018")))
    with pytest.raises(InputError, match=r"validation.reference_kind.*median.*curve, mean"):
        load_case(p)


def test_unknown_channel_key_names_it(tmp_path):
    text = (CASES / "stemper2004_rear_1.8mps.toml").read_text().replace(
        'label = "C2-C3"', 'label = "C2-C3"\nscale = 2')
    with pytest.raises(InputError, match=r"validation.channels\[0\].scale"):
        load_case(_write(tmp_path, text))


def test_missing_reference_file(tmp_path):
    text = (CASES / "kang2018_side.toml").read_text().replace(
        "pinneck:kang2018/side.csv", "nowhere.csv")
    with pytest.raises(InputError, match=r"validation.reference.*nowhere.csv"):
        load_case(_write(tmp_path, text))


def test_corridor_midline_and_mean():
    t = np.linspace(0.0, 100.0, 11)
    # a closed outline: out along 2t, back along t (the corridor between t and 2t)
    outline = RawCurve(np.concatenate([t, t[::-1]]), np.concatenate([2 * t, t[::-1]]))
    grid = np.arange(0.0, 100.0 + 1e-9, 5.0)
    ref = reduce("corridor", [outline], grid, "test")
    np.testing.assert_allclose(ref.values, 1.5 * grid)
    np.testing.assert_allclose(ref.lower, grid)
    np.testing.assert_allclose(ref.upper, 2 * grid)
    mean = reduce("mean", [RawCurve(t, t), RawCurve(t, 3 * t)], grid, "test")
    np.testing.assert_allclose(mean.values, 2 * grid)
    with pytest.raises(InputError, match="one corridor outline"):
        reduce("corridor", [outline, outline], grid, "test")


@pytest.fixture(scope="module")
def rest_run(tmp_path_factory) -> Result:
    """The Stemper case's model at rest: posture held, gravity on, no pulse (50 ms)."""
    text = (CASES / "stemper2004_rear_1.8mps.toml").read_text()
    start = text.index("[excitation.x]")
    text = text[:start] + text[text.index("[integration]"):]
    text = text.replace("t_end = 0.13", "t_end = 0.05")
    return load_scenario(_write(tmp_path_factory.mktemp("rest"), text)).run()


def test_posture_is_a_static_equilibrium(rest_run):
    """T1 at 25 deg, head level, no pulse: nothing moves (the preload holds the posture)."""
    for name, values in rest_run.channels.items():
        if name.endswith((".q.ry", ".q.x", ".q.z")):
            assert np.ptp(values) < 1e-7, name
    # head level: the neck's extension angles sum to -25 deg (the torso's pitch)
    total = sum(rest_run[n][0] for n in rest_run.names if n.endswith(".q.ry")
                and not n.startswith("head_jaw"))
    assert total == pytest.approx(-np.radians(25.0), abs=1e-12)
    assert rest_run.meta["posture"]["torso_pitch_deg"] == pytest.approx(25.0)


def test_base_load_at_rest_is_the_weight(rest_run):
    """At rest the base carries the weight of every body above T1 (the URDF masses)."""
    from pinneck.occupant.model import load_model

    neck = load_model("head_neck", lock="plane")
    mass = sum(neck.model.inertias[c.joint_id].mass for c in neck.connections)
    force = base_load(rest_run, "force", (0.0, 0.0, 0.0))
    # torso axes: the torso is pitched 25 deg, so the weight has x and z parts
    th = np.radians(25.0)
    np.testing.assert_allclose(force[0], mass * STANDARD_GRAVITY * np.array(
        [-np.sin(th), 0.0, np.cos(th)]), atol=1e-6)
    sae = model_signal(rest_run, {"model": "base.force.z", "frame": "sae_j211", "unit": "N"},
                       source="test")
    assert sae[0] == pytest.approx(-force[0, 2])  # z down in SAE J211


def _validate(argv: list[str]) -> int:
    parser = argparse.ArgumentParser(prog="pinneck")
    validate_cmd.add_parser(parser.add_subparsers(dest="command"))
    args = parser.parse_args(["validate", *argv])
    return args.func(args)


def test_validate_cli_writes_ratings_figures_and_page(tmp_path):
    cases = [str(CASES / "nightingale2007_segments.toml"),
             str(CASES / "stemper2004_rear_1.8mps.toml")]
    assert _validate([*cases, "--out", str(tmp_path), "--quiet"]) == 0
    for name in ("nightingale2007_segments", "stemper2004_rear_1.8mps"):
        assert json.loads((tmp_path / name / "rating.json").read_text())["schema"] == SCHEMA
        rating = read_case_rating(tmp_path / name)  # the typed record
        assert rating.case == name and (tmp_path / name / rating.figure).is_file()
        for row in rating.channels.values():
            assert 0.0 <= row["overall"] <= 1.0
    sub = read_case_rating(tmp_path / "stemper2004_rear_1.8mps")
    assert set(sub.channels["retraction"]) >= {"overall", "corridor", "phase", "magnitude",
                                                "slope", "inside_band"}
    assert sub.kind == "time_history" and sub.wall_time_s is not None and sub.wall_time_s > 0
    assert read_case_rating(tmp_path / "nightingale2007_segments").score.startswith("fraction")
    # round trip; an older file (no schema) is read, a newer one or a broken one refused
    path = tmp_path / "stemper2004_rear_1.8mps" / "rating.json"
    data = json.loads(path.read_text())
    assert CaseRating.from_dict(data).to_dict() == data
    old = {k: v for k, v in data.items() if k != "schema"}
    assert CaseRating.from_dict(old).schema == 1
    with pytest.raises(InputError, match=r"rating.json.*schema.*3.*upgrade"):
        CaseRating.from_dict({**data, "schema": SCHEMA + 1}, path)
    with pytest.raises(InputError, match=r"rating.json.*groups.*missing.*pinneck validate"):
        CaseRating.from_dict({k: v for k, v in data.items() if k != "groups"}, path)
    with pytest.raises(InputError, match=r"channels.*an object of objects"):
        CaseRating.from_dict({**data, "channels": [1, 2]}, path)
    path.write_text("{ not json")
    with pytest.raises(InputError, match=r"rating.json"):
        read_case_rating(path)
    assert (tmp_path / "stemper2004_rear_1.8mps" / "run" / "channels.csv").is_file()
    page = (tmp_path / "index.html").read_text()
    assert "data:image/png;base64," in page and "retraction" in page and "OC-C2 ext" in page
    assert "nbdl_calibrated" in page


def test_validate_cli_needs_cases(tmp_path):
    with pytest.raises(InputError, match="case files, or --all"):
        _validate(["--out", str(tmp_path)])


@needs_core
def test_another_direction_is_the_same_pulse_turned():
    """kang2018_oblique is kang2018_side with the pulse turned 45 deg (issue 15: a case in another
    direction is the same file with its excitation changed): the torso's acceleration is the
    side's, times 0.7071 along -X and along -Y (the SAFER catalogue's BC_oblique.key)."""
    side = case_scenario(load_case(CASES / "kang2018_side.toml")).run()
    oblique = case_scenario(load_case(CASES / "kang2018_oblique.toml")).run()
    t = np.linspace(0.0, 0.19, 200)
    a_side = np.interp(t, side.time_s, side["torso.acc.y"])
    assert np.max(np.abs(np.interp(t, side.time_s, side["torso.acc.x"]))) < 1e-9
    assert np.max(np.abs(a_side)) > 10 * STANDARD_GRAVITY  # the 11.5 g pulse
    for axis in ("x", "y"):
        a = np.interp(t, oblique.time_s, oblique[f"torso.acc.{axis}"])
        np.testing.assert_allclose(a, 0.7071 * a_side, atol=1e-6 * STANDARD_GRAVITY)
