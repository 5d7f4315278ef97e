"""The stops' unloading damping (pinneck.physics.tissue.recoil) and the muscles' growth damping.

Independent truths: the case-by-case scalar twin of the vectorised law and of the hot-path
evaluator; finite differences of the law's derivatives; a one-coordinate closed form (with
c0 = 0 and k1 = 0, a stop that keeps no damping while it unloads returns its stored elastic
energy: the speed at the stop is sqrt(k0 (x0² - xmax²) / m)); the compiled core's right-hand
side, Jacobian and whole runs against the Python twin. Without the new keys a set is today's
bit for bit (the calibration's dict, the stop arrays and the core's table).
"""

from __future__ import annotations

import math
import tomllib
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from scipy.integrate import solve_ivp

import pinneck
from pinneck.apps.calibration.parameters import start_point, tissue_dict
from pinneck.occupant.seed_tables import STANDARD_GRAVITY
from pinneck.physics import core
from pinneck.physics.excitation import HalfSine, TorsoMotion, ZeroProfile
from pinneck.physics.muscle_damping import head_path
from pinneck.physics.muscles import MuscleParams, muscles_from_dict
from pinneck.physics.simulate import IntegrationOptions, NeckSystem
from pinneck.physics.tissue import (
    StopLawArrays,
    Unloading,
    stop_force,
    stop_force_derivatives,
    stop_force_scalar,
    tissue_from_dict,
)
from pinneck.physics.tissue.law import StopLawEvaluator
from references import assert_error_names, needs_core

SLED = TorsoMotion(translation=(HalfSine(-120.0, 0.06), ZeroProfile(), ZeroProfile()))
SHIPPED = Path(pinneck.__file__).parent / "data" / "tissue" / "nbdl_calibrated.toml"


def _shipped_point() -> dict[str, float]:
    x = start_point()
    x.update(tomllib.loads(SHIPPED.read_text())["provenance"]["parameters"])
    return x


def _arrays(n: int, rng: np.random.Generator, beta: float | None) -> StopLawArrays:
    lo = -rng.uniform(0.02, 0.2, n)
    c1 = rng.uniform(10.0, 2000.0, n)
    return StopLawArrays(rng.uniform(0.1, 50.0, n), rng.uniform(100.0, 5000.0, n),
                         rng.uniform(0.1, 5.0, n), c1, lo, lo + rng.uniform(0.01, 0.3, n),
                         c1_back=None if beta is None else beta * c1)


@pytest.mark.parametrize("beta", [None, 0.0, 0.3, 1.0])
def test_vectorised_law_and_evaluator_equal_the_scalar_twin(rng: np.random.Generator,
                                                            beta: float | None) -> None:
    n = 400
    p = _arrays(n, rng, beta)
    x = rng.uniform(p.xmin - 0.2, p.xmax + 0.2)
    xd = rng.normal(0.0, 3.0, n)
    want = np.array([stop_force_scalar(x[i], xd[i], p.k0[i], p.k1[i], p.c0[i], p.c1[i],
                                       p.xmin[i], p.xmax[i], Unloading.ELASTIC,
                                       c1_back=None if p.c1_back is None else p.c1_back[i])
                     for i in range(n)])
    np.testing.assert_allclose(stop_force(x, xd, p, Unloading.ELASTIC), want, rtol=1e-13,
                               atol=1e-12)
    ev = StopLawEvaluator(p, Unloading.ELASTIC)
    np.testing.assert_allclose(ev(np.concatenate([x, xd])), want, rtol=1e-13, atol=1e-12)
    np.testing.assert_array_equal(ev._table[7], p.c1 if beta is None else p.c1_back)
    if beta not in (None, 1.0):  # it changes the unloading points, only them
        plain = stop_force(x, xd, replace(p, c1_back=None), Unloading.ELASTIC)
        back = ((x > p.xmax) & (xd < 0)) | ((x < p.xmin) & (xd > 0))
        assert np.all(plain[~back] == want[~back]) and np.all(plain[back] != want[back])


def test_force_is_continuous_across_the_switch(rng: np.random.Generator) -> None:
    """At x' = 0 the damping force vanishes on both sides: F(x, ±eps) -> F(x, 0)."""
    p = _arrays(50, rng, 0.0)
    x = p.xmax + rng.uniform(0.001, 0.1, 50)
    f0 = stop_force(x, np.zeros(50), p, Unloading.ELASTIC)
    for eps in (1e-6, -1e-6):
        f = stop_force(x, np.full(50, eps), p, Unloading.ELASTIC)
        assert np.max(np.abs(f - f0)) <= 1e-6 * np.max(p.c0 + p.c1 * 0.1)


def test_derivatives_equal_finite_differences(rng: np.random.Generator) -> None:
    n = 300
    p = _arrays(n, rng, 0.25)
    x = rng.uniform(p.xmin - 0.2, p.xmax + 0.2)
    xd = rng.normal(0.0, 3.0, n)
    xd[np.abs(xd) < 1e-3] = 1e-3  # away from the switch at x' = 0 (a kink)
    dq, dv = stop_force_derivatives(x, xd, p, Unloading.ELASTIC)
    h = 1e-7
    fq = (stop_force(x + h, xd, p, Unloading.ELASTIC)
          - stop_force(x - h, xd, p, Unloading.ELASTIC)) / (2 * h)
    fv = (stop_force(x, xd + h, p, Unloading.ELASTIC)
          - stop_force(x, xd - h, p, Unloading.ELASTIC)) / (2 * h)
    far = (np.abs(x - p.xmax) > 1e-5) & (np.abs(x - p.xmin) > 1e-5)
    np.testing.assert_allclose(dq[far], fq[far], rtol=1e-6, atol=1e-4)
    np.testing.assert_allclose(dv[far], fv[far], rtol=1e-6, atol=1e-4)


def _release(beta: float) -> float:
    """Speed [rad/s] at the stop of a unit inertia released at rest 0.3 rad beyond it."""
    p = StopLawArrays(*(np.array([v]) for v in (40.0, 0.0, 0.0, 800.0, -0.1, 0.1)),
                      c1_back=np.array([beta * 800.0]))

    def rhs(_t: float, y: np.ndarray) -> list[float]:
        return [y[1], float(stop_force(y[:1], y[1:], p, Unloading.ELASTIC)[0])]

    def at_stop(_t: float, y: np.ndarray) -> float:
        return y[0] - 0.1

    at_stop.terminal = True  # type: ignore[attr-defined]
    sol = solve_ivp(rhs, (0.0, 5.0), [0.4, 0.0], events=at_stop, rtol=1e-10, atol=1e-12)
    return float(abs(sol.y_events[0][0][1]))


def test_a_stop_without_unloading_damping_returns_its_elastic_energy() -> None:
    """k1 = 0, c0 = 0: with beta = 0 the way back is undamped, so at the stop the inertia
    has k0 (x0² - xmax²) of kinetic energy (x0 = 0.4, xmax = 0.1 rad, k0 = 40 N·m/rad,
    I = 1 kg·m²: sqrt(40 x 0.15) = 2.449 rad/s); with the seed's c1 both ways it arrives
    slower, and slower still with more of c1 kept."""
    closed = math.sqrt(40.0 * (0.4**2 - 0.1**2))
    assert _release(0.0) == pytest.approx(closed, rel=1e-6)
    assert _release(0.5) < _release(0.1) < closed
    assert _release(1.0) < 0.5 * closed


def test_absent_keys_reproduce_todays_set() -> None:
    """The calibration's dict, the arrays and the core's table without muscle_c1 and
    unloading_damping equal those with them at 0 and 1: today's set bit for bit."""
    x = _shipped_point()
    today = {k: v for k, v in x.items() if k not in ("muscle_c1", "unloading_damping")}
    assert tissue_dict(today) == tissue_dict({**today, "muscle_c1": 0.0,
                                              "unloading_damping": 1.0})
    assert "unloading_damping" not in tissue_dict(today)["tissue"]
    # a set written without the keys (run 21's and before) reads as beta = 1, no growth
    older = tissue_from_dict(tissue_dict(today))
    assert older.unloading_damping == 1.0
    assert older.muscles is not None and older.muscles.joint_damping_growth == 0.0
    neck = pinneck.load_model("head_neck")
    arrays = older.arrays_for(neck)
    assert arrays.c1_back is None
    ev = StopLawEvaluator(arrays, Unloading.ELASTIC)
    np.testing.assert_array_equal(ev._table[7], ev._table[3])


def test_calibration_parameters_split_c1_and_set_beta() -> None:
    """ry_c1 stays the tissue's c1; muscle_c1 goes to [muscles] joint_damping_growth;
    unloading_damping to [tissue]; live (muscles acting) the joints' ry c1 is the sum."""
    x = _shipped_point()
    split = tissue_from_dict(tissue_dict({**x, "ry_c1": 500.0, "muscle_c1": 661.0,
                                          "unloading_damping": 0.0}))
    assert split.unloading_damping == 0.0
    assert split.params("c5_c4", "ry").c1 == split.params("c5_c4", "rx").c1 == 500.0
    assert split.muscles is not None and split.muscles.joint_damping_growth == 661.0
    neck = pinneck.load_model("head_neck")
    live = NeckSystem(neck, split, SLED)
    passive = NeckSystem(neck, split, SLED, muscles=False)
    names = neck.coordinate_names()
    for i, name in enumerate(names):
        joint, comp = name.split(".")
        on_path = comp == "ry" and joint in head_path(neck)
        assert live.params.c1[i] == passive.params.c1[i] + (661.0 if on_path else 0.0), name
        assert passive.params.c1_back[i] == 0.0 and live.params.c1_back[i] == (
            661.0 if on_path else 0.0), name


def test_the_split_leaves_a_live_run_unchanged() -> None:
    """With beta = 1, tissue c1 = a and muscles' growth b equal tissue c1 = a + b for a run
    with the muscles acting (the NBDL cases): two formulations, one motion."""
    x = {**_shipped_point(), "unloading_damping": 1.0}
    neck = pinneck.load_model("head_neck", lock="plane")
    opts = IntegrationOptions(t_end=0.12, rtol=1e-7, atol=1e-9, method="BDF")
    whole = tissue_from_dict(tissue_dict(x))
    moved = 0.5 * x["ry_c1"]  # half the tissue's growth damping given to the muscles
    split = tissue_from_dict(tissue_dict({**x, "ry_c1": x["ry_c1"] - moved,
                                          "muscle_c1": x.get("muscle_c1", 0.0) + moved}))
    a = pinneck.simulate(neck, whole, SLED, options=opts)
    b = pinneck.simulate(neck, split, SLED, options=opts)
    np.testing.assert_allclose(a["head.rot.y"], b["head.rot.y"], rtol=0, atol=1e-7)
    # the passive run sees the tissue's c1 only
    pa = pinneck.simulate(neck, whole, SLED, options=opts, muscles=False)
    pb = pinneck.simulate(neck, split, SLED, options=opts, muscles=False)
    assert np.max(np.abs(pa["head.rot.y"] - pb["head.rot.y"])) > 1e-3  # [rad]


@needs_core
def test_core_rhs_jacobian_and_runs_equal_the_python_twin(rng: np.random.Generator) -> None:
    """With beta = 0.3 and the muscles' growth damping: the core's right-hand side to 1e-12
    and Jacobian to 1e-9 of the Python twin (as tests/test_core.py), its whole run within
    3e-5 of each channel's peak of scipy's BDF on the Python twin, and different from the
    seed law's run."""
    x = _shipped_point()
    tissue = tissue_from_dict(tissue_dict({**x, "ry_c1": 400.0, "muscle_c1": 500.0,
                                           "unloading_damping": 0.3}))
    neck = pinneck.load_model("head_neck")
    system = NeckSystem(neck, tissue, SLED)
    assert system.params.c1_back is not None
    compiled = core.build(system, t_end=0.2)
    n = system.n
    for t in (0.0, 0.03, 0.07):
        for scale in (0.5, 1.8):
            y = np.concatenate([rng.uniform(system.params.xmin, system.params.xmax) * scale,
                                rng.normal(0.0, scale, n)])
            f_py, f_c = system(t, y), compiled.rhs(t, y)
            assert np.max(np.abs(f_c - f_py)) <= 1e-12 * (np.max(np.abs(f_py))
                                                          + STANDARD_GRAVITY)
            j_py, j_c = system.jacobian(t, y), compiled.jacobian(t, y)
            assert np.max(np.abs(j_c - j_py)) <= 1e-9 * np.max(np.abs(j_py))
    plane = pinneck.load_model("head_neck", lock="plane")
    runs = {m: pinneck.simulate(plane, tissue, SLED, options=IntegrationOptions(
        t_end=0.15, rtol=1e-6, atol=1e-8, method=m, dt_out=0.002)) for m in ("CORE", "BDF")}
    assert runs["CORE"].meta["integration"]["engine"] == "compiled"
    for key in ("head.rot.y", "head.acc.x", "c7_c6.moment.y", "c4_c3.q.ry"):
        scale = np.max(np.abs(runs["BDF"][key]))
        np.testing.assert_allclose(runs["CORE"][key], runs["BDF"][key], rtol=0,
                                   atol=3e-5 * scale, err_msg=key)
    seed = pinneck.simulate(plane, replace(tissue, unloading_damping=1.0), SLED,
                            options=IntegrationOptions(t_end=0.15, method="CORE",
                                                       dt_out=0.002), muscles=False)
    passive = pinneck.simulate(plane, tissue, SLED, options=IntegrationOptions(
        t_end=0.15, method="CORE", dt_out=0.002), muscles=False)
    assert np.max(np.abs(seed["head.rot.y"] - passive["head.rot.y"])) > 1e-3


@pytest.mark.parametrize("value", [-0.1, 1.5, "0.5", True, float("nan")])
def test_bad_unloading_damping_names_the_key(value: object) -> None:
    doc = tomllib.loads(SHIPPED.read_text())
    doc["tissue"]["unloading_damping"] = value
    assert_error_names(lambda: tissue_from_dict(doc, source="my_tissue.toml"),
                       key="tissue.unloading_damping", allowed="from 0 to 1",
                       file="my_tissue.toml")


@pytest.mark.parametrize("value", [-1.0, True, "3", float("nan"), 2e5])
def test_bad_joint_damping_growth_names_the_key(value: object) -> None:
    table = {"kp": 1.0, "kd": 1.0, "max_moment": 5.0, "joint_damping_growth": value}
    assert_error_names(lambda: muscles_from_dict(table, "my_tissue.toml"),
                       key="muscles.joint_damping_growth", allowed="N·m·s/rad²",
                       file="my_tissue.toml")


def test_both_keys_round_trip_through_toml(tmp_path: Path) -> None:
    base = pinneck.load_tissue("placeholder")
    tissue = replace(base, unloading_damping=0.25, muscles=MuscleParams(
        kp=20.0, kd=1.0, max_moment=5.0, joint_damping_growth=300.0))
    path = tmp_path / "t.toml"
    path.write_text(tissue.to_toml())
    back = pinneck.load_tissue(path)
    assert back.unloading_damping == 0.25
    assert back.muscles is not None and back.muscles.joint_damping_growth == 300.0
    assert "unloading_damping" not in base.to_toml()
    assert "joint_damping_growth" not in "\n".join(MuscleParams(1.0, 1.0, 5.0).to_toml())
