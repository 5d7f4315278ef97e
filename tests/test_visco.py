"""The stops' viscoelastic arm (pinneck.physics.tissue.visco) in both twins.

Independent truths: the case-by-case scalar twin of the vectorised arm; the closed-form
relaxation of a held stop (F_arm = -g1 P exp(-t / tau1)) reproduced by integrating the
system's own state rates; the energy dissipated per cycle by a small oscillation beyond a
stop against the closed form of the linearised Maxwell element (pi A² g1 K w tau1 /
(1 + (w tau1)²), K = dP/dx); the compiled core's right-hand side, Jacobian and Newton solve
against the Python twin (1e-12, as tests/test_core.py), and whole runs of both (CORE against
scipy's BDF on the Python twin) within the tolerances. The shipped set has no arm: its state
keeps 2n entries.
"""

from __future__ import annotations

import os
from dataclasses import replace

import numpy as np
import pytest
from scipy.integrate import solve_ivp

import pinneck
from pinneck.exceptions import InputError
from pinneck.occupant.seed_tables import STANDARD_GRAVITY
from pinneck.physics import core
from pinneck.physics.excitation import HalfSine, TorsoMotion, ZeroProfile
from pinneck.physics.simulate import IntegrationOptions, NeckSystem
from pinneck.physics.tissue import TissueSet, tissue_from_dict
from pinneck.physics.tissue.visco import (
    ViscoArrays,
    arm_force,
    arm_rate,
    arm_scalar,
    relaxation,
    stop_moment,
)
from references import needs_core

SLED = TorsoMotion(translation=(HalfSine(-120.0, 0.06), ZeroProfile(), ZeroProfile()))


def with_arms(tissue: TissueSet, g1: float, tau1: float, comps: tuple[str, ...] = ("ry",)
              ) -> TissueSet:
    """The set with a viscoelastic arm on every joint's ``comps``."""
    joints = {j: {c: (replace(p, g1=g1, tau1=tau1) if c in comps else p)
                  for c, p in cc.items()} for j, cc in tissue.joints.items()}
    return replace(tissue, joints=joints)


@pytest.fixture(scope="module")
def plane() -> pinneck.NeckModel:
    return pinneck.load_model("head_neck", lock="plane")


@pytest.fixture(scope="module")
def armed() -> TissueSet:
    return with_arms(pinneck.load_tissue("nbdl_calibrated"), 2.0, 0.03)


def _arrays(m: int, rng: np.random.Generator) -> ViscoArrays:
    lo = -rng.uniform(0.05, 0.3, m)
    return ViscoArrays(np.arange(m), rng.uniform(0.5, 5.0, m), rng.uniform(0.01, 0.1, m),
                       rng.uniform(100.0, 3000.0, m), lo, lo + rng.uniform(0.05, 0.4, m))


def test_vectorised_arm_equals_its_scalar_twin(rng: np.random.Generator) -> None:
    va = _arrays(40, rng)
    x = rng.uniform(-0.6, 0.6, 40)
    w = rng.normal(0.0, 20.0, 40)
    force, rate = arm_force(x, w, va), arm_rate(x, w, va)
    for i in range(40):
        f, r = arm_scalar(float(x[i]), float(w[i]), float(va.k1[i]), float(va.xmin[i]),
                          float(va.xmax[i]), float(va.g1[i]), float(va.tau1[i]))
        assert force[i] == pytest.approx(f, rel=1e-14, abs=1e-12)
        assert rate[i] == pytest.approx(r, rel=1e-14, abs=1e-12)
    # dP/dx against central differences (away from the stops, where P is smooth)
    p, dp = stop_moment(x, va)
    h = 1e-7
    fd = (stop_moment(x + h, va)[0] - stop_moment(x - h, va)[0]) / (2 * h)
    smooth = np.minimum(np.abs(x - va.xmax), np.abs(x - va.xmin)) > 1e-5
    np.testing.assert_allclose(dp[smooth], fd[smooth], rtol=1e-6, atol=1e-6)
    inside = (x >= va.xmin) & (x <= va.xmax)
    assert np.all(p[inside] == 0.0) and np.all(dp[inside] == 0.0)


def test_held_stop_relaxes_in_closed_form(plane: pinneck.NeckModel, armed: TissueSet) -> None:
    """A coordinate held beyond its stop after a step (w = 0, the arm unrelaxed): the system's
    own state rates, integrated, give F_arm(t) = -g1 P exp(-t / tau1) (Fung's reduced
    relaxation G(t) = 1 + g1 exp(-t / tau1) of the stop's moment)."""
    system = NeckSystem(plane, armed, SLED, gravity=False)
    n, va = system.n, system.visco
    assert va is not None and va.m == 8  # the eight ry stops of the plane model
    k = 3  # an arm: hold its coordinate 0.05 rad beyond the flexion stop
    i = int(va.index[k])
    q = np.zeros(n)
    q[i] = va.xmax[k] + 0.05
    y0 = np.concatenate([q, np.zeros(n), np.zeros(va.m)])

    def rates(t: float, w: np.ndarray) -> np.ndarray:
        return system(t, np.concatenate([y0[:2 * n], w]))[2 * n:]

    times = np.linspace(0.0, 0.15, 31)
    sol = solve_ivp(rates, (0.0, 0.15), y0[2 * n:], t_eval=times, rtol=1e-11, atol=1e-12)
    relaxed = system.tissue_forces(q, np.zeros(n))
    arm = np.array([system.tissue_forces(q, np.zeros(n), w)[i] for w in sol.y.T]) - relaxed[i]
    ref = relaxation(float(q[i]), times, float(va.k1[k]), float(va.xmin[k]),
                     float(va.xmax[k]), float(va.g1[k]), float(va.tau1[k]))
    np.testing.assert_allclose(arm, ref, rtol=1e-8, atol=1e-9 * abs(ref[0]))
    assert ref[0] == pytest.approx(-2.0 * va.k1[k] * 0.05 * q[i])  # -g1 P at the step


def test_cycle_dissipation_equals_the_maxwell_closed_form(rng: np.random.Generator) -> None:
    """A small oscillation x = xc + A sin(w t) beyond a stop: the work of the arm over a
    cycle (after the start transient) is -pi A² g1 K w tau1 / (1 + (w tau1)²), K = dP/dx
    at xc, the loss of a spring g1 K in series with a dashpot g1 K tau1; never positive."""
    va = _arrays(1, rng)
    xc, amp = float(va.xmax[0]) + 0.1, 1e-4
    for omega in (5.0, 30.0, 200.0):
        period = 2 * np.pi / omega
        tau = float(va.tau1[0])
        t_end = 12 * tau + 3 * period

        def rhs(t: float, s: np.ndarray, omega: float = omega) -> np.ndarray:
            x = xc + amp * np.sin(omega * t)
            xd = amp * omega * np.cos(omega * t)
            f = arm_force(np.array([x]), s[:1], va)[0]
            return np.array([arm_rate(np.array([x]), s[:1], va)[0], f * xd])

        w0 = stop_moment(np.array([xc]), va)[0]  # relaxed at xc
        t0 = t_end - period
        s = solve_ivp(rhs, (0.0, t_end), [w0[0], 0.0], dense_output=True, rtol=1e-11,
                      atol=1e-14)
        work = s.sol(t_end)[1] - s.sol(t0)[1]
        k = stop_moment(np.array([xc]), va)[1][0]
        g1 = float(va.g1[0])
        ref = -np.pi * amp**2 * g1 * k * omega * tau / (1 + (omega * tau) ** 2)
        assert work < 0.0
        assert work == pytest.approx(ref, rel=2e-3)  # the O(A) nonlinearity of P


def test_shipped_set_has_no_arm(plane: pinneck.NeckModel) -> None:
    system = NeckSystem(plane, pinneck.load_tissue("nbdl_calibrated"), SLED)
    assert system.visco is None and system.m == 0
    assert system(0.01, np.zeros(2 * system.n)).shape == (2 * system.n,)


def test_arm_state_grows_the_state_and_starts_relaxed(plane: pinneck.NeckModel,
                                                      armed: TissueSet) -> None:
    res = pinneck.simulate(plane, armed, SLED, options=IntegrationOptions(
        t_end=0.03, method="BDF", dt_out=0.01))
    system = NeckSystem(plane, armed, SLED)
    assert system.m == 8
    f = system(0.0, np.zeros(2 * system.n + system.m))
    assert f.shape == (2 * system.n + 8,) and np.all(f[2 * system.n:] == 0.0)
    assert np.all(np.isfinite(res["head.rot.y"]))


def test_python_jacobian_equals_finite_differences(plane: pinneck.NeckModel,
                                                   armed: TissueSet,
                                                   rng: np.random.Generator) -> None:
    system = NeckSystem(plane, armed, SLED)
    n, m = system.n, system.m
    y = np.concatenate([rng.uniform(system.params.xmin, system.params.xmax) * 1.6,
                        rng.normal(0.0, 1.0, n), rng.normal(0.0, 5.0, m)])
    jac = system.jacobian(0.03, y)
    fd = np.zeros_like(jac)
    for k in range(y.size):
        h = 1e-7 * max(1.0, abs(y[k]))
        yp, ym = y.copy(), y.copy()
        yp[k] += h
        ym[k] -= h
        fd[:, k] = (system(0.03, yp) - system(0.03, ym)) / (2 * h)
    assert np.max(np.abs(jac - fd)) <= 1e-6 * np.max(np.abs(fd))


@needs_core
def test_core_rhs_jacobian_and_newton_solve_equal_the_python_twin(
        plane: pinneck.NeckModel, armed: TissueSet, rng: np.random.Generator) -> None:
    """With arms: the state [q; v; w], the right-hand side to 1e-12 (tests/test_core.py),
    the Jacobian (2n + m square) and the Newton solve with the arms eliminated against a
    dense solve of (I - cJ) x = b."""
    for tissue, model in ((armed, plane), (with_arms(armed, 1.5, 0.01, ("rx", "ry", "rz",
                                                                          "x", "z")),
                                          pinneck.load_model("head_neck"))):
        system = NeckSystem(model, tissue, SLED)
        compiled = core.build(system, t_end=0.2)
        n, m = system.n, system.m
        assert compiled.m == m > 0
        for t in (0.0, 0.02, 0.07):
            for scale in (0.3, 1.6):
                y = np.concatenate([rng.uniform(system.params.xmin, system.params.xmax) * scale,
                                    rng.normal(0.0, scale, n), rng.normal(0.0, 10.0, m)])
                f_py, f_c = system(t, y), compiled.rhs(t, y)
                scale_f = np.max(np.abs(f_py)) + STANDARD_GRAVITY
                assert np.max(np.abs(f_c - f_py)) <= 1e-12 * scale_f
                j_py, j_c = system.jacobian(t, y), compiled.jacobian(t, y)
                assert np.max(np.abs(j_c - j_py)) <= 1e-9 * np.max(np.abs(j_py))
                for c in (1e-5, 1e-3):
                    b = rng.normal(size=2 * n + m)
                    x = compiled.newton_solve(t, y, c, b)
                    ref = np.linalg.solve(np.eye(2 * n + m) - c * j_py, b)
                    assert np.max(np.abs(x - ref)) <= 1e-9 * np.max(np.abs(ref))
                np.testing.assert_allclose(compiled.tissue_forces(y),
                                           system.tissue_forces(y[:n], y[n:2 * n], y[2 * n:]),
                                           rtol=1e-12, atol=1e-9)


@needs_core
def test_core_run_with_arms_agrees_with_python_bdf(plane: pinneck.NeckModel,
                                                   armed: TissueSet) -> None:
    """Whole runs with arms, CORE against scipy's BDF on the Python twin (rtol 1e-6): the
    channels within 3e-5 of each one's peak (as without arms, tests/test_core.py)."""
    runs = {m: pinneck.simulate(plane, armed, SLED, options=IntegrationOptions(
        t_end=0.12, rtol=1e-6, atol=1e-8, method=m, dt_out=0.002)) for m in ("CORE", "BDF")}
    a, b = runs["CORE"], runs["BDF"]
    assert a.meta["integration"]["engine"] == "compiled"
    assert b.meta["integration"]["engine"] == "python"
    for key in ("head.rot.y", "head.acc.x", "head.angacc.y", "c1_head.moment.y",
                "c4_c3.q.ry"):
        scale = np.max(np.abs(b[key]))
        np.testing.assert_allclose(a[key], b[key], rtol=0, atol=3e-5 * scale, err_msg=key)
    # the arms change the run: the same set without them turns the head otherwise
    plain = pinneck.simulate(plane, pinneck.load_tissue("nbdl_calibrated"), SLED,
                             options=IntegrationOptions(t_end=0.12, method="CORE",
                                                        dt_out=0.002))
    assert np.max(np.abs(plain["head.rot.y"] - a["head.rot.y"])) > 1e-3


def _doc(**ry: object) -> dict:
    return {"tissue": {"name": "t"}, "defaults": {
        c: {"k0": 1.0, "k1": 1.0, "c0": 1.0, "c1": 1.0, "xmin": -0.1, "xmax": 0.1, **(
            ry if c == "ry" else {})} for c in ("x", "y", "z", "rx", "ry", "rz")}}


@pytest.mark.parametrize("ry, key, needle", [
    ({"g1": -1.0}, "defaults.ry.g1", "non-negative"),
    ({"g1": 2.0}, "defaults.ry.tau1", "relaxation time > 0 s"),
    ({"g1": 2.0, "tau1": 0.0}, "defaults.ry.tau1", "relaxation time > 0 s"),
    ({"g1": 500.0, "tau1": 0.1}, "defaults.ry.g1", "[0, 100]"),
    ({"g1": 1.0, "tau1": "fast"}, "defaults.ry.tau1", "finite number in s"),
    ({"g2": 1.0}, "defaults.ry.g2", "g1, tau1"),
])
def test_bad_arm_values_are_refused(ry: dict, key: str, needle: str) -> None:
    with pytest.raises(InputError) as err:
        tissue_from_dict(_doc(**ry), source="arms.toml")
    assert err.value.key == key and needle in str(err.value) and "arms.toml" in str(err.value)


def test_arms_round_trip_through_toml() -> None:
    import tomllib

    tissue = tissue_from_dict(_doc(g1=2.5, tau1=0.04))
    back = tissue_from_dict(tomllib.loads(tissue.to_toml()))
    assert back.defaults["ry"].g1 == 2.5 and back.defaults["ry"].tau1 == 0.04
    assert "\ng1 = " not in pinneck.load_tissue("nbdl_calibrated").to_toml()  # none: not written


def test_arms_with_contacts_are_refused(plane: pinneck.NeckModel, armed: TissueSet) -> None:
    from pinneck.physics.scenario import load_scenario

    scenarios = sorted(p for p in os.listdir("examples") if "restraint" in p or "airbag" in p)
    sc = next((load_scenario(f"examples/{p}") for p in scenarios
               if p.endswith(".toml") and load_scenario(f"examples/{p}").contacts), None)
    if sc is None:
        pytest.skip("no example scenario with contacts")
    with pytest.raises(InputError, match="viscoelastic arms"):
        pinneck.simulate(sc.model, with_arms(sc.tissue, 2.0, 0.03), sc.motion,
                         options=IntegrationOptions(t_end=0.01), contacts=sc.contacts)
