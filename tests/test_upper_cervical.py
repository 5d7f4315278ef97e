"""The upper cervical joints' own stiffening and extension (pinneck.apps.calibration.upper).

Old parameter sets keep their meaning bit for bit; the new parameters act on C0-C1 and C1-C2
alone and do what their names say to the Panjabi fits; the segment case's rotations are the
closed form of the stop law (independent of how tissue_dict places the stops).
"""

from __future__ import annotations

import math
import tomllib
from pathlib import Path

import numpy as np
import pytest

import pinneck
from pinneck.analysis.panjabi import TOLERANCE, panjabi_fits, quasi_static_rotation, virtual_test
from pinneck.analysis.validation.case import bundled_cases, load_case
from pinneck.analysis.validation.segments import segment_rows
from pinneck.apps.calibration import DYNAMIC, UPPER, build_tissue, start_point, tissue_dict

SHIPPED = Path(pinneck.__file__).parent / "data" / "tissue" / "nbdl_calibrated.toml"
NUMBERS = ("k0", "k1", "c0", "c1", "xmin", "xmax")
#: The quasi-static part of issue 15's Nightingale probe point (docs/validation.md,
#: "Nightingale 2007 at every moment"): the upper joints' extension and neutral zone, the
#: subaxial discs' neutral zone and stiffening; the other parameters at their start values.
POINT = {"upper_stiffen": 2.912, "upper_ext": 1.0, "upper_ext_rot": 0.77, "upper_k0": 3.2,
         "ry_k0": 7.2, "ry_stiffen": 2.912}


def _shipped() -> dict:
    with open(SHIPPED, "rb") as fh:
        return tomllib.load(fh)


def _numbers(data: dict) -> dict[tuple[str, str], tuple[float, ...]]:
    return {(j, c): tuple(e[k] for k in NUMBERS) for j, comps in data["joints"].items()
            if j != "head_jaw" for c, e in comps.items()}


def test_a_set_without_the_new_parameters_is_reproduced_bit_for_bit() -> None:
    shipped = _shipped()
    x = dict(shipped["provenance"]["parameters"])
    assert _numbers(tissue_dict(x)) == _numbers(shipped)  # the provenance rebuilds the set
    # Without the two parameters (a set written before them), and with them at their neutral
    # values (upper_stiffen = ry_stiffen, upper_ext_rot = 1), the same set, bit for bit.
    old = {k: v for k, v in x.items() if k not in ("upper_stiffen", "upper_ext_rot")}
    same = tissue_dict({**old, "upper_stiffen": old["ry_stiffen"], "upper_ext_rot": 1.0})
    assert _numbers(same) == _numbers(tissue_dict(old))


def test_new_parameters_are_dynamic_with_bounds_and_units() -> None:
    params = {p.name: p for p in DYNAMIC}
    assert params["upper_stiffen"].unit == "-" and params["upper_stiffen"].log
    # upper_ext_rot's bounds are Panjabi's acceptance at -1 N·m (within 25 %).
    assert (params["upper_ext_rot"].lower, params["upper_ext_rot"].upper) == (0.75, 1.0)
    for name, p in params.items():
        assert p.lower <= p.start <= p.upper, name


def test_upper_stiffen_acts_on_the_upper_joints_alone() -> None:
    x = start_point()
    base = build_tissue(x)
    stiff = build_tissue({**x, "upper_stiffen": 2.0 * x["ry_stiffen"]})
    for (joint, comp), (fit, _) in panjabi_fits().items():
        a, b = base.params(joint, comp), stiff.params(joint, comp)
        if joint in UPPER and comp == "ry":
            assert b.k1 == pytest.approx(fit["k1"] * 2.0 * x["ry_stiffen"], rel=1e-12)
            for m in (1.0, -1.0):  # the stops moved to keep the ±1 N·m rotations
                assert quasi_static_rotation(b, m) == pytest.approx(
                    quasi_static_rotation(a, m), rel=1e-9)
            assert b.xmax > a.xmax  # a stiffer stop engages later
        else:
            assert a == b, (joint, comp)
    assert "upper_stiffen = " in stiff.params("c1_head", "ry").source


@pytest.mark.parametrize("factor", [0.75, 0.9])
def test_upper_ext_rot_takes_the_same_fraction_of_both_rotations(factor: float) -> None:
    # upper_k0 2.408 N·m/rad (run 21's): -1 N·m beyond both joints' stops, where the factor
    # applies (with a k0 above 1 / rotation the joint holds -1 N·m inside its free range).
    x = {**start_point(), "upper_ext": 1.0, "upper_ext_rot": 1.0, "upper_k0": 2.408}
    base = build_tissue(x)
    moved = build_tissue({**x, "upper_ext_rot": factor})
    for joint in UPPER:
        a, b = base.params(joint, "ry"), moved.params(joint, "ry")
        assert quasi_static_rotation(b, -1.0) == pytest.approx(
            factor * quasi_static_rotation(a, -1.0), rel=1e-9)
        assert quasi_static_rotation(b, 1.0) == pytest.approx(
            quasi_static_rotation(a, 1.0), rel=1e-12)
    assert base.params("c5_c4", "ry") == moved.params("c5_c4", "ry")
    # Panjabi's error at -1 N·m of both levels moves by the factor (what upper_ext alone does
    # not: it moves C0-C1's rotation more than C1-C2's); to 0.2 %, the data's extreme moments
    # being -1.013 and -1.010 N·m, not -1 (beyond the stop, where the curve's slope changed).
    rows = {r.level: r for r in virtual_test(moved, ("flexion-extension",))}
    rows0 = {r.level: r for r in virtual_test(base, ("flexion-extension",))}
    for level in ("C0C1", "C1C2"):
        assert 1.0 + rows[level].error_at(-1.0) == pytest.approx(
            factor * (1.0 + rows0[level].error_at(-1.0)), rel=2e-3)


def _closed_form(fit: dict, factor: float, k0: float, theta: float, moment: float) -> float:
    """|rotation| [rad] of a stiffened level at |moment| (issue 3's law, k0·x + k1·e·x = M).

    With the rotation θ at 1 N·m kept, the law beyond the stop is k1 x² + (1/θ − k1 θ) x = M
    whatever k0 (the stop s = θ − (1 − k0 θ)/(k1 θ) absorbs it); inside, x = M / k0.
    """
    k1 = fit["k1"] * factor
    stop = theta - (1.0 - k0 * theta) / (k1 * theta)
    if moment <= k0 * stop:
        return moment / k0
    b = 1.0 / theta - k1 * theta
    return (-b + math.sqrt(b * b + 4.0 * k1 * moment)) / (2.0 * k1)


def _fit_theta(fit: dict, sign: float) -> float:
    from pinneck.physics.tissue import ComponentParams

    law = ComponentParams(fit["k0"], fit["k1"], 0.0, 0.0, fit["xmin"], fit["xmax"])
    return abs(quasi_static_rotation(law, sign))


@pytest.mark.parametrize("upper", [POINT["upper_stiffen"], 2.0])
def test_segment_case_at_the_point_is_the_closed_form_of_the_law(upper: float) -> None:
    point = {**POINT, "upper_stiffen": upper}  # 2.0: the upper joints' own factor
    x = {**start_point(), **point}
    case = load_case(next(p for p in bundled_cases() if "nightingale" in str(p)))
    rows = segment_rows(case, tissue=build_tissue(x))
    fits = panjabi_fits()
    levels = {"OC-C2": [("c1_head", upper, POINT["upper_k0"]),
                        ("c2_c1", upper, POINT["upper_k0"])],
              "C4-C5": [("c5_c4", POINT["ry_stiffen"], POINT["ry_k0"])]}
    for label, joints in levels.items():
        for direction, sign in (("flex", 1.0), ("ext", -1.0)):
            row = rows[f"{label} {direction}"]
            for m, model in zip(row["moments_nm"], row["model_deg"], strict=True):
                want = 0.0
                for joint, factor, k0 in joints:
                    fit = fits[(joint, "ry")][0]
                    rot = POINT["upper_ext_rot"] if joint in UPPER and sign < 0 else 1.0
                    want += _closed_form(fit, factor, k0, rot * _fit_theta(fit, sign), abs(m))
                assert model == pytest.approx(sign * math.degrees(want), rel=1e-9), (label, m)
    # The point's claim: Nightingale inside at every moment, Panjabi within 25 % at ±1 N·m.
    inside = [r["inside_every_moment"] for r in rows.values()]
    assert len(inside) == 6 and all(inside), {k: r["inside_band"] for k, r in rows.items()}
    errors = [abs(r.error_at(s)) for r in virtual_test(build_tissue(x)) for s in (1.0, -1.0)]
    assert max(errors) <= TOLERANCE
    # ... narrowly: OC-C2 extension at -0.98 N·m within 0.5 deg of its bound (Nightingale's
    # lower bound -25.0 deg against Panjabi's 0.75 x 31.9 = 23.9 deg at -1 N·m).
    ext = rows["OC-C2 ext"]
    assert 0.0 < ext["model_deg"][1] - ext["lower_deg"][1] < 0.5
    assert np.all(np.diff(np.abs(ext["model_deg"])) > 0)
