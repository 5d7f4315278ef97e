"""The optimised hot path against slow, obviously-correct twins.

* the right-hand side ``NeckSystem.__call__`` (fixed-base single ABA for a non-rotating torso,
  two buffered ABA passes otherwise, compiled stop law, cached torso state) against
  ``HybridDynamics.reference_accelerations`` (mass-matrix partition) with ``stop_force``;
* ``TorsoMotion.state_values`` against a NumPy/Pinocchio twin of the torso kinematics;
* ``StopLawEvaluator`` against the case-by-case ``stop_force_scalar``;
* ``NeckSystem.jacobian`` against central finite differences of the right-hand side;
* a full integration with the fast right-hand side against one with the slow twin.
"""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin
import pytest
from scipy.integrate import solve_ivp

import pinneck
from pinneck.physics.excitation import AngleProfile, HalfSine, TorsoMotion, ZeroProfile, trapezoid
from pinneck.physics.simulate import NeckSystem
from pinneck.physics.tissue import Unloading, stop_force, stop_force_scalar
from pinneck.physics.tissue.law import StopLawArrays, StopLawEvaluator

T_TABLE = np.linspace(0.0, 0.3, 61)


def rotating_motion(point=(0.0, 0.0, 0.1), axis=(0.0, 1.0, 0.0)) -> TorsoMotion:
    angle = 0.4 * np.sin(8.0 * T_TABLE) ** 2
    return TorsoMotion((HalfSine(-150.0, 0.12), ZeroProfile(), HalfSine(20.0, 0.05, 0.01)),
                       AngleProfile(T_TABLE, angle), axis, point)


def held_rotation_motion() -> TorsoMotion:
    """Angle table ending at t = 0.1 s: later the torso holds a tilted attitude (omega = 0)."""
    t = np.linspace(0.0, 0.1, 11)
    return TorsoMotion((trapezoid(-80.0, rise=0.01, plateau=0.02, fall=0.03), ZeroProfile(),
                        ZeroProfile()), AngleProfile(t, 0.3 * t / 0.1), (0.2, 1.0, 0.1),
                       (0.01, 0.0, 0.12))


def translating_motion() -> TorsoMotion:
    return TorsoMotion((HalfSine(-150.0, 0.12), HalfSine(10.0, 0.08), ZeroProfile()),
                       driven_point=(0.0, 0.0, 0.1))


def slow_rhs(system: NeckSystem, t: float, y: np.ndarray) -> np.ndarray:
    """The right-hand side written plainly: torso state, stop law (+ the postural muscles, whose
    mapping test_muscles.py checks against Pinocchio's external forces), mass-matrix
    partition."""
    n = system.n
    qn, vn = y[:n], y[n:]
    torso = system.motion.state(t)
    tau = (stop_force(qn, vn, system.params, system.unloading) + system.preload
           + system.muscle_forces(t, qn, vn))
    return np.concatenate([vn, system.dynamics.reference_accelerations(torso, qn, vn, tau)])


@pytest.fixture(scope="module")
def models():
    return {"full": pinneck.load_model("head_neck"),
            "plane": pinneck.load_model("head_neck", lock="plane"),
            "jaw": pinneck.load_model("head_neck_jaw")}


@pytest.mark.parametrize("model_key", ["full", "plane", "jaw"])
@pytest.mark.parametrize("motion_fn", [rotating_motion, held_rotation_motion,
                                       translating_motion])
def test_rhs_matches_slow_twin(models, model_key, motion_fn):
    neck = models[model_key]
    tissue = pinneck.load_tissue()
    system = NeckSystem(neck, tissue, motion_fn())
    n = system.n
    rng = np.random.default_rng(11)
    for t in (0.0, 0.013, 0.05, 0.05, 0.11, 0.2, 0.013):  # repeated times hit the cache
        y = np.concatenate([rng.normal(0.0, 0.05, n), rng.normal(0.0, 2.0, n)])
        fast = system(t, y)
        slow = slow_rhs(system, t, y)
        assert np.allclose(fast, slow, rtol=1e-9, atol=1e-9 * np.abs(slow).max())
        # the public accelerations() goes the same way
        assert np.allclose(system.accelerations(t, y[:n], y[n:]), slow[n:], rtol=1e-9,
                           atol=1e-9 * np.abs(slow).max())


def test_rhs_follows_replaced_parameters(models):
    neck = models["plane"]
    system = NeckSystem(neck, pinneck.load_tissue(), rotating_motion())
    y = np.full(2 * system.n, 0.02)
    before = system(0.05, y)
    p = system.params
    system.params = StopLawArrays(p.k0 * 3.0, p.k1, p.c0, p.c1, p.xmin, p.xmax)
    after = system(0.05, y)
    assert not np.allclose(before, after)
    assert np.allclose(after, slow_rhs(system, 0.05, y), rtol=1e-9, atol=1e-6)


def twin_state(motion: TorsoMotion, t: float) -> np.ndarray:
    """Torso (q, v, a) with NumPy and pin.exp3 (the original implementation's formulas)."""
    tx, ty, tz = motion.translation
    p = np.array([tx.pos(t), ty.pos(t), tz.pos(t)])
    v_pt = np.array([tx.vel(t), ty.vel(t), tz.vel(t)])
    a_pt = np.array([tx.acc(t), ty.acc(t), tz.acc(t)])
    th, dth, ddth = motion.rotation(t)
    axis = np.asarray(motion.axis)
    rot = pin.exp3(axis * th)
    omega, alpha = axis * dth, axis * ddth
    r = rot @ np.asarray(motion.driven_point)
    v_o = v_pt - np.cross(omega, r)
    a_o = a_pt - np.cross(alpha, r) - np.cross(omega, np.cross(omega, r))
    quat = np.concatenate([axis * math.sin(th / 2), [math.cos(th / 2)]])
    v = np.concatenate([rot.T @ v_o, omega])
    a = np.concatenate([rot.T @ a_o - np.cross(v[3:], v[:3]), alpha])
    return np.concatenate([p - r, quat, v, a])


@pytest.mark.parametrize("motion_fn", [rotating_motion, held_rotation_motion,
                                       translating_motion])
def test_torso_state_values_match_twin(motion_fn):
    motion = motion_fn()
    for t in np.concatenate([np.linspace(-0.01, 0.35, 97), T_TABLE, [0.1, 0.1]]):
        got = np.array(motion.state_values(float(t)))
        want = twin_state(motion, float(t))
        assert np.allclose(got, want, rtol=1e-12, atol=1e-12), t
        st = motion.state(float(t))
        assert np.allclose(np.concatenate([st.q, st.v, st.a]), want, rtol=1e-12, atol=1e-12)


@pytest.mark.parametrize("jit", [False, True])
@pytest.mark.parametrize("unloading", [Unloading.ELASTIC, Unloading.ZERO])
def test_stop_law_evaluator_matches_scalar_law(unloading, jit):
    if jit:
        pytest.importorskip("numba")
    rng = np.random.default_rng(5)
    n = 40
    xmin = -rng.uniform(0.0, 0.5, n)
    p = StopLawArrays(rng.uniform(1, 10, n), rng.uniform(0, 100, n), rng.uniform(0, 1, n),
                      rng.uniform(0, 10, n), xmin, xmin + rng.uniform(0.0, 1.0, n))
    preload = rng.normal(size=n)
    ev = StopLawEvaluator(p, unloading, preload, jit=jit)
    assert (ev._kernel is not None) == jit
    out = np.empty(n)
    for _ in range(50):
        y = rng.normal(0.0, 0.8, 2 * n)
        y[n:][rng.random(n) < 0.1] = 0.0  # zero rates beyond a stop count as loading
        want = np.array([stop_force_scalar(y[i], y[n + i], p.k0[i], p.k1[i], p.c0[i],
                                           p.c1[i], p.xmin[i], p.xmax[i], unloading)
                         for i in range(n)]) + preload
        assert np.allclose(ev(y), want, rtol=1e-13, atol=1e-12)
        assert np.allclose(ev._numpy(y), want, rtol=1e-13, atol=1e-12)  # NumPy fallback
        ev(y, out=out)
        assert np.allclose(out, want, rtol=1e-13, atol=1e-12)


def test_smooth_zero_evaluator_is_the_plain_law_plus_preload():
    """SMOOTH_ZERO is a validation option off the hot path: the evaluator runs the plain
    vectorised law (never the compiled kernel), checked against the scalar twin."""
    rng = np.random.default_rng(6)
    n = 40
    xmin = -rng.uniform(0.0, 0.5, n)
    band = rng.uniform(0.5, 5.0, n)
    p = StopLawArrays(rng.uniform(1, 10, n), rng.uniform(0, 100, n), rng.uniform(0, 1, n),
                      rng.uniform(0, 10, n), xmin, xmin + rng.uniform(0.0, 1.0, n), band)
    preload = rng.normal(size=n)
    ev = StopLawEvaluator(p, Unloading.SMOOTH_ZERO, preload, jit=True)
    assert ev._kernel is None
    for _ in range(20):
        y = rng.normal(0.0, 0.8, 2 * n)
        want = np.array([stop_force_scalar(y[i], y[n + i], p.k0[i], p.k1[i], p.c0[i],
                                           p.c1[i], p.xmin[i], p.xmax[i],
                                           Unloading.SMOOTH_ZERO, band[i])
                         for i in range(n)]) + preload
        assert np.allclose(ev(y), want, rtol=1e-13, atol=1e-12)


@pytest.mark.parametrize("motion_fn", [rotating_motion, translating_motion])
def test_jacobian_matches_finite_differences(models, motion_fn):
    system = NeckSystem(models["plane"], pinneck.load_tissue(), motion_fn())
    n = system.n
    rng = np.random.default_rng(2)
    y = np.concatenate([rng.normal(0.0, 0.03, n), rng.normal(0.0, 0.5, n)])
    lim = np.maximum(np.abs(system.params.xmin), np.abs(system.params.xmax))
    y[:n] = np.where(np.abs(np.abs(y[:n]) - lim) < 1e-3 * lim, 0.5 * y[:n], y[:n])  # no kinks
    t = 0.06
    jac = system.jacobian(t, y)
    fd = np.empty_like(jac)
    for j in range(2 * n):
        h = 1e-7 * max(1.0, abs(y[j]))
        e = np.zeros(2 * n)
        e[j] = h
        fd[:, j] = (system(t, y + e) - system(t, y - e)) / (2 * h)
    scale = np.abs(fd).max(axis=1, keepdims=True) + 1.0
    assert np.all(np.abs(jac - fd) <= 1e-4 * scale)


def test_full_run_matches_slow_twin(models):
    """A whole integration with the fast right-hand side and with the slow one agree."""
    neck = models["plane"]
    system = NeckSystem(neck, pinneck.load_tissue(), rotating_motion())
    n = system.n
    t_eval = np.linspace(0.0, 0.06, 31)
    kw = {"method": "BDF", "rtol": 1e-9, "atol": 1e-11, "t_eval": t_eval}
    fast = solve_ivp(system, (0.0, 0.06), np.zeros(2 * n), jac=system.jacobian, **kw)
    slow = solve_ivp(lambda t, y: slow_rhs(system, t, y), (0.0, 0.06), np.zeros(2 * n),
                     jac=system.jacobian, **kw)
    assert fast.success and slow.success
    atol, rtol = 1e-8, 1e-5
    assert np.all(np.abs(fast.y - slow.y) <= atol + rtol * np.abs(slow.y))
    assert np.abs(fast.y[:n]).max() > 1e-3  # the neck did move
