"""Newton's check of a reference (pinneck.analysis.validation.newton).

The positive control is the model itself: its runs obey Newton exactly (Pinocchio's ABA), so
the check, reading the model's channels through the case's mapping (frames, signs, units,
head axes), must give the model's own neck acceleration, Σ m_i a_i / m_neck over C1-C7. The
Kang 2018 references are then checked against facts of their digitised data.
"""

from __future__ import annotations

from importlib.resources import files

import numpy as np
import pytest

from pinneck.analysis.validation.case import load_case
from pinneck.analysis.validation.newton import NECK_BODIES, head_and_neck_masses, newton_check
from pinneck.analysis.validation.run_case import case_scenario
from pinneck.exceptions import InputError
from pinneck.occupant.seed_tables import STANDARD_GRAVITY
from references import needs_core

CASES = files("pinneck") / "data" / "cases"
AXIS = {"kang2018_front": "x", "kang2018_side": "y"}


def masses(model) -> tuple[float, float, list[str]]:
    """Head mass, neck mass [kg] and the neck's bodies of the bundled model."""
    return (*head_and_neck_masses(model), list(NECK_BODIES))


def test_masses_are_the_bundled_models():
    """Head 4.38 kg and seven vertebrae of 0.25 kg (urdf/head_neck.urdf), the check's masses."""
    from pinneck.occupant.model import load_model

    head, neck = head_and_neck_masses(load_model("head_neck"))
    assert head == pytest.approx(4.38) and neck == pytest.approx(7 * 0.25)


@pytest.fixture(scope="module")
def runs():
    """The two Kang cases run with the shipped set (as `pinneck validate` runs them)."""
    return {name: case_scenario(load_case(CASES / f"{name}.toml")).run() for name in AXIS}


@needs_core
@pytest.mark.parametrize(("name", "tol_g"), [
    ("kang2018_front", 1e-6),  # planar motion: the one rotation is the whole rotation
    ("kang2018_side", 0.5),    # lateral bending couples twist: one rotation, 0.13 g off
])
def test_model_run_gives_its_own_neck(runs, head_neck, name, tol_g):
    result = runs[name]
    m_head, m_neck, neck = masses(head_neck)
    check = newton_check(load_case(CASES / f"{name}.toml"), axis=AXIS[name],
                         head_mass_kg=m_head, neck_mass_kg=m_neck, result=result)
    a = sum(b.mass * np.asarray(result[f"{b.name}.acc.{AXIS[name]}"])
            for b in head_neck.bodies if b.name in neck) / m_neck
    own_g = np.interp(check.time_s, result.time_s, a) / STANDARD_GRAVITY
    assert np.max(np.abs(check.neck_acceleration_g - own_g)) < tol_g
    # and the model's neck is a neck: it follows the ~11 g sled pulse, never 20 g
    assert np.max(np.abs(own_g)) < 16.0
    assert check.base_band_n is None and check.head_band_n is None


def test_kang_front_reference_breaks_newton(head_neck):
    """From 60 to 94 ms no values inside the corridors balance the head: docs/validation.md.

    The numbers are the digitised corridors' (src/pinneck/data/kang2018/front.csv) with the
    bundled model's masses (head 4.38 kg, neck 1.75 kg): even the most favourable corners need
    the neck alone to take 5.5 N·s, a 3.1 m/s change of its speed, against the head.
    """
    m_head, m_neck, _ = masses(head_neck)
    check = newton_check(load_case(CASES / "kang2018_front.toml"), axis="x",
                         head_mass_kg=m_head, neck_mass_kg=m_neck)
    t0, t1, impulse = check.worst_span()
    assert 0.055 < t0 < 0.065 and 0.09 < t1 < 0.10
    assert impulse / m_neck > 3.0  # [m/s]
    assert np.max(check.least_neck_force_n) / (m_neck * STANDARD_GRAVITY) > 10.0
    # at the pulse's peak the corridors do balance: the head band meets the base band
    i = int(np.argmin(np.abs(check.time_s - 0.040)))
    assert check.least_neck_force_n[i] == 0.0


def test_kang_side_reference_breaks_newton_after_its_window(head_neck):
    """The side specimens' mean does the same from 74 to 137 ms, after the rating window."""
    m_head, m_neck, _ = masses(head_neck)
    case = load_case(CASES / "kang2018_side.toml")
    check = newton_check(case, axis="y", head_mass_kg=m_head, neck_mass_kg=m_neck)
    t0, t1, impulse = check.worst_span()
    assert 0.07 < t0 < 0.08 and 0.13 < t1 < 0.14
    assert abs(impulse) / m_neck > 3.0


@pytest.mark.parametrize(("kwargs", "field", "allowed"), [
    ({"axis": "z"}, "axis", "x (sagittal) or y (lateral)"),
    ({"head_mass_kg": 0.0}, "head_mass_kg", "a mass > 0 [kg]"),
    ({"neck_mass_kg": float("nan")}, "neck_mass_kg", "a mass > 0 [kg]"),
])
def test_bad_arguments_are_named(kwargs, field, allowed):
    args = {"axis": "x", "head_mass_kg": 4.4, "neck_mass_kg": 1.75, **kwargs}
    with pytest.raises(InputError) as err:
        newton_check(load_case(CASES / "kang2018_front.toml"), **args)
    assert err.value.key == field and allowed in str(err.value)


def test_a_case_without_the_channels_says_which():
    with pytest.raises(InputError) as err:
        newton_check(load_case(CASES / "stemper2004_rear_1.8mps.toml"), axis="x",
                     head_mass_kg=4.4, neck_mass_kg=1.75)
    assert "base.force.x" in str(err.value) and "head.acc.x (axes = head)" in str(err.value)


def _example(name: str):
    """Import one of examples/*.py as a module."""
    import importlib.util
    from pathlib import Path

    path = Path(__file__).resolve().parents[1] / "examples" / f"{name}.py"
    spec = importlib.util.spec_from_file_location(name, path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@needs_core
def test_newton_example_writes_its_figure_and_table(tmp_path, capsys):
    _example("reference_newton_check").main(["--docs", str(tmp_path)])
    table = (tmp_path / "reference_newton.md").read_text()
    assert "| kang2018_front | x | 4.38 / 1.75 | 60-94 |" in table
    assert "| kang2018_side | y |" in table
    assert (tmp_path / "reference_newton.png").stat().st_size > 20_000
    assert "wrote" in capsys.readouterr().out


def test_a_signal_rated_against_its_own_reference_scores_one():
    """ISO/TS 18571 of a curve against itself is 1 (every sub-score), inside the band always."""
    from pinneck.analysis.validation.run_case import rate_signal, reference_curve

    case = load_case(CASES / "kang2018_front.toml")
    for ch in case.channels:
        ref = reference_curve(case, ch)
        row = rate_signal(case, ch, ref.time_s, ref.values)[0]
        assert row["overall"] == pytest.approx(1.0) and row["inside_band"] == 1.0
    with pytest.raises(InputError) as err:
        rate_signal(case, case.channels[0], ref.time_s[:50], ref.values[:50], key="curves.csv")
    assert err.value.key == "curves.csv" and "rating window's end" in str(err.value)


@needs_core
def test_safer_hbm_misses_the_frontal_fx_corridor_too(tmp_path, capsys):
    """SAFER HBM v11's own frontal run (bundled from its catalogue) is inside the Fx corridor
    less than half the time as well: the miss is the data's, not one model's."""
    module = _example("rate_other_model")
    module.main(["--docs", str(tmp_path)])
    rows = module.rate_curves(module.DEFAULT_CASE, module.DEFAULT_CURVES, module.SAFER_COLUMNS)
    assert rows["Fx"]["inside_band"] < 0.5
    assert "| Fx |" in (tmp_path / "other_model_kang2018_front.md").read_text()
