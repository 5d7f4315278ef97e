"""The stop law (seed Eqs 11.1.1-11.1.4) and tissue files."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import pinneck
from pinneck.exceptions import InputError, NotFoundError
from pinneck.physics.tissue import (
    StopLawArrays,
    Unloading,
    load_tissue,
    stop_force,
    stop_force_derivatives,
    stop_force_scalar,
    tissue_from_dict,
)

P = dict(k0=10.0, k1=1000.0, c0=0.5, c1=20.0, xmin=-0.1, xmax=0.2)
#: Rate band of the SMOOTH_ZERO branch in these tests [1/s of the coordinate's unit].
BAND = 2.0


def arrays(n: int = 1, **over: float) -> StopLawArrays:
    p = {**P, **over}
    return StopLawArrays(*(np.full(n, p[k]) for k in ("k0", "k1", "c0", "c1", "xmin", "xmax")),
                         band=np.full(n, BAND))


def f(x: float, xd: float, mode: Unloading = Unloading.ELASTIC) -> float:
    return float(stop_force(np.array([x]), np.array([xd]), arrays(), mode)[0])


@pytest.mark.parametrize("mode", list(Unloading))
def test_inside_the_range_is_linear(mode: Unloading) -> None:
    # Eq 11.1.3 first line: k = k0, c = c0 for xmin <= x <= xmax, whatever the direction.
    for x, xd in [(0.0, 0.0), (0.15, -2.0), (-0.05, 3.0), (0.2, 1.0), (-0.1, -1.0)]:
        assert f(x, xd, mode) == pytest.approx(-(10.0 * x + 0.5 * xd))


def test_loading_beyond_the_stops() -> None:
    # x = 0.25 > xmax, moving out: k = 10 + 1000 * 0.05 = 60, c = 0.5 + 20 * 0.05 = 1.5.
    assert f(0.25, 2.0) == pytest.approx(-(60.0 * 0.25 + 1.5 * 2.0))
    # x = -0.3 < xmin, moving out: k = 10 + 1000 * 0.2 = 210, c = 0.5 + 20 * 0.2 = 4.5.
    assert f(-0.3, -1.0) == pytest.approx(-(210.0 * -0.3 + 4.5 * -1.0))


def test_the_stop_is_continuous_at_its_limits() -> None:
    eps = 1e-9
    for limit in (P["xmax"], P["xmin"]):
        for xd in (-1.0, 0.0, 1.0):
            assert f(limit - eps, xd) == pytest.approx(f(limit + eps, xd), abs=1e-6)


def test_unloading_branches_differ_only_beyond_a_stop_moving_back() -> None:
    # Beyond xmax moving back (x' < 0): the seed's literal text gives k = c = 0.
    assert f(0.25, -2.0, Unloading.ZERO) == 0.0
    assert f(0.25, -2.0, Unloading.ELASTIC) == pytest.approx(-(60.0 * 0.25 + 1.5 * -2.0))
    assert f(-0.3, 1.0, Unloading.ZERO) == 0.0
    # Moving out, both branches load.
    assert f(0.25, 2.0, Unloading.ZERO) == f(0.25, 2.0, Unloading.ELASTIC)
    # At rest beyond a stop counts as loading, so a stop can hold a static load.
    assert f(0.25, 0.0, Unloading.ZERO) == pytest.approx(-60.0 * 0.25)


@pytest.mark.parametrize("mode", list(Unloading))
def test_array_result_equals_a_scalar_loop(mode: Unloading, rng: np.random.Generator) -> None:
    n = 500
    x = rng.uniform(-0.5, 0.5, n)
    xd = rng.normal(size=n)
    x[:6] = [P["xmax"], P["xmin"], P["xmax"] + 1e-12, P["xmin"] - 1e-12, 0.0, 0.3]
    xd[:6] = [0.0, 0.0, -1.0, 1.0, 0.0, 0.0]
    vec = stop_force(x, xd, arrays(n), mode)
    loop = [stop_force_scalar(a, b, **P, unloading=mode, band=BAND)
            for a, b in zip(x, xd, strict=True)]
    # SMOOTH_ZERO's weight is applied to k and c separately in the array form and to the
    # product in the loop: rounding differs at the 1e-13 level.
    tol = 1e-12 if mode is Unloading.SMOOTH_ZERO else 1e-14
    np.testing.assert_allclose(vec, loop, rtol=tol, atol=tol)


@pytest.mark.parametrize("mode", list(Unloading))
def test_dampers_are_passive(mode: Unloading, rng: np.random.Generator) -> None:
    # The damping part -c x' never does positive work: -c x'^2 <= 0 for c >= 0.
    n = 1000
    x = rng.uniform(-0.5, 0.5, n)
    xd = rng.normal(size=n)
    damping_only = stop_force(x, xd, arrays(n, k0=0.0, k1=0.0), mode)
    assert np.all(damping_only * xd <= 0.0)


@pytest.mark.parametrize("mode", [Unloading.ELASTIC, Unloading.SMOOTH_ZERO])
def test_derivatives_match_finite_differences(mode: Unloading, rng: np.random.Generator) -> None:
    # Central differences, step 1e-7; the rates are drawn wide (normal, sd 2 = the band) so
    # that many SMOOTH_ZERO points sit inside the band, where dw/dx' matters.
    n = 200
    x = rng.uniform(-0.5, 0.5, n)
    xd = rng.normal(size=n) * BAND
    p = arrays(n)
    dfx, dfv = stop_force_derivatives(x, xd, p, mode)
    h = 1e-7
    fdx = (stop_force(x + h, xd, p, mode) - stop_force(x - h, xd, p, mode)) / (2 * h)
    fdv = (stop_force(x, xd + h, p, mode) - stop_force(x, xd - h, p, mode)) / (2 * h)
    np.testing.assert_allclose(dfx, fdx, rtol=1e-6, atol=1e-6)
    np.testing.assert_allclose(dfv, fdv, rtol=1e-6, atol=1e-6)


def test_smooth_zero_is_continuous_and_tends_to_zero() -> None:
    """SMOOTH_ZERO beyond xmax: the elastic value at rest and moving out, 0 from a rate of
    -BAND back in, continuous in between (no jump at x' = 0, unlike ZERO), and it equals ZERO
    outside the band."""
    x = 0.25  # beyond xmax
    elastic_at_rest = f(x, 0.0, Unloading.ELASTIC)
    assert f(x, 0.0, Unloading.SMOOTH_ZERO) == pytest.approx(elastic_at_rest)
    assert f(x, 1.0, Unloading.SMOOTH_ZERO) == f(x, 1.0, Unloading.ELASTIC)
    assert f(x, -BAND, Unloading.SMOOTH_ZERO) == 0.0
    assert f(x, -3 * BAND, Unloading.SMOOTH_ZERO) == f(x, -3 * BAND, Unloading.ZERO) == 0.0
    rates = np.linspace(-1.5 * BAND, 0.5 * BAND, 2001)
    vals = np.array([f(x, r, Unloading.SMOOTH_ZERO) for r in rates])
    assert np.max(np.abs(np.diff(vals))) < 0.01 * abs(elastic_at_rest)  # no jump
    # Halfway through the band the smoothstep weight is exactly 1/2.
    half = -(60.0 * x + 1.5 * -BAND / 2) * 0.5
    assert f(x, -BAND / 2, Unloading.SMOOTH_ZERO) == pytest.approx(half)


def test_smooth_zero_needs_the_band() -> None:
    p = StopLawArrays(*(np.full(1, P[k]) for k in ("k0", "k1", "c0", "c1", "xmin", "xmax")))
    with pytest.raises(ValueError, match="band"):
        stop_force(np.array([0.3]), np.array([-1.0]), p, Unloading.SMOOTH_ZERO)


def test_bundled_tissue_covers_both_models(tissue: pinneck.TissueSet,
                                           head_neck_jaw: pinneck.NeckModel) -> None:
    arr = tissue.arrays_for(head_neck_jaw)
    assert arr.k0.shape == (49,)
    assert np.all(arr.xmin <= arr.xmax)
    assert tissue.status in ("placeholder", "literature", "calibrated")


def test_tissue_toml_round_trip(tissue: pinneck.TissueSet, tmp_path: Path,
                                head_neck_jaw: pinneck.NeckModel) -> None:
    path = tmp_path / "t.toml"
    path.write_text(tissue.to_toml())
    again = load_tissue(path)
    a, b = tissue.arrays_for(head_neck_jaw), again.arrays_for(head_neck_jaw)
    for name in ("k0", "k1", "c0", "c1", "xmin", "xmax"):
        np.testing.assert_array_equal(getattr(a, name), getattr(b, name))
    assert again.unloading == tissue.unloading


BASE = {"tissue": {"name": "t"}, "defaults": {c: dict(P) for c in
                                              ("x", "y", "z", "rx", "ry", "rz")}}


@pytest.mark.parametrize("patch, key, words", [
    ({"defaults": {"ry": {**P, "k0": -1.0}}}, "defaults.ry.k0", "non-negative"),
    ({"defaults": {"ry": {**P, "k0": "stiff"}}}, "defaults.ry.k0", "finite number in N·m/rad"),
    ({"defaults": {"z": {**P, "xmin": 0.3}}}, "defaults.z.xmin", "xmin <= xmax"),
    ({"defaults": {"ry": {**P, "kk": 1.0}}}, "defaults.ry.kk", "keys k0"),
    ({"defaults": {"qx": dict(P)}}, "defaults.qx", "component among"),
    ({"tissue": {"unloading": "plastic"}}, "tissue.unloading", "elastic"),
    ({"tissue": {"status": "great"}}, "tissue.status", "calibrated"),
    ({"joints": {"c1_head": {"ry": {"k0": 1e400}}}}, "joints.c1_head.ry.k0", "finite"),
])
def test_bad_tissue_values_name_the_key(patch: dict, key: str, words: str) -> None:
    data = {**BASE, **{k: {**BASE.get(k, {}), **v} for k, v in patch.items()}}
    with pytest.raises(InputError) as info:
        tissue_from_dict(data, source="my_tissue.toml")
    assert info.value.key == key
    assert words in str(info.value)
    assert "my_tissue.toml" in str(info.value)


def test_missing_parameter_without_default() -> None:
    with pytest.raises(InputError, match=r"joints\.c1_head\.ry\.c1.*missing"):
        tissue_from_dict({"joints": {"c1_head": {"ry": {k: v for k, v in P.items()
                                                        if k != "c1"}}}}, source="t.toml")


def test_unknown_joint_in_tissue_lists_model_joints(head_neck: pinneck.NeckModel) -> None:
    t = tissue_from_dict({**BASE, "joints": {"c1_hed": {"ry": dict(P)}}}, source="t.toml")
    with pytest.raises(NotFoundError) as info:
        t.arrays_for(head_neck)
    assert "c1_head" in info.value.available


def test_component_without_parameters_is_reported(head_neck: pinneck.NeckModel) -> None:
    t = tissue_from_dict({"defaults": {c: dict(P) for c in ("x", "y", "z", "rx", "ry")}},
                         source="t.toml")
    with pytest.raises(InputError, match=r"joints\.torso_c7\.rz"):
        t.arrays_for(head_neck)


def test_unknown_bundled_tissue_lists_bundled() -> None:
    with pytest.raises(NotFoundError) as info:
        load_tissue("no_such_set")
    assert "placeholder" in info.value.available


def test_invalid_toml_names_the_file(tmp_path: Path) -> None:
    path = tmp_path / "bad.toml"
    path.write_text("[tissue\nname = 1")
    with pytest.raises(InputError, match="bad.toml"):
        load_tissue(path)
