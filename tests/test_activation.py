"""The muscles' reflex activation (pinneck.physics.activation): ODE solution, runs, input errors."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest
from scipy.integrate import solve_ivp

import pinneck
from pinneck.physics import core
from pinneck.physics.activation import Activation, ActivationParams, activation_from_dict
from pinneck.physics.excitation import HalfSine, TorsoMotion, ZeroProfile
from pinneck.physics.muscles import MuscleParams
from pinneck.physics.simulate import NeckSystem
from references import assert_error_names

PARAMS = ActivationParams(tone=0.3, reference_acceleration=100.0, delay=0.07,
                          time_constant=0.02)


def _pulse(peak: float, *, duration: float = 0.1, start: float = 0.01) -> TorsoMotion:
    """A frontal half-sine pulse of ``peak`` [m/s²] along -X."""
    return TorsoMotion(translation=(HalfSine(-peak, duration, start), ZeroProfile(),
                                    ZeroProfile()))


def test_activation_solves_its_ode() -> None:
    """a(t) equals an independent integration of tau a' = u(t - delay) - a (RK45, rtol 1e-10)
    to 2e-5 (the grid's interpolation error; the activation spans 0.3-1)."""
    act = Activation(_pulse(150.0), PARAMS)
    p = PARAMS
    sol = solve_ivp(lambda t, a: (act.excitation(t - p.delay) - a) / p.time_constant,
                    (0.0, 0.3), [p.tone], rtol=1e-10, atol=1e-12, max_step=2e-4,
                    dense_output=True)
    ts = np.linspace(0.0, 0.3, 301)
    ours = np.array([act(t) for t in ts])
    np.testing.assert_allclose(ours, sol.sol(ts)[0], rtol=0, atol=2e-5)
    assert ours.max() > 0.8  # the pulse did excite the reflex


def test_tone_until_the_delay_and_after_the_pulse() -> None:
    """Before the pulse's start plus the delay the activation is the tone, exactly; long
    after the pulse it has decayed back to it (exp(-t/tau) with t = 10 tau: 5e-5)."""
    act = Activation(_pulse(150.0), PARAMS)
    assert all(act(t) == PARAMS.tone for t in np.linspace(0.0, 0.01 + PARAMS.delay, 40))
    assert act(0.11 + PARAMS.delay + 10 * PARAMS.time_constant) == pytest.approx(
        PARAMS.tone, abs=1e-4)


def test_activation_grows_with_the_severity() -> None:
    """The reflex responds to the pulse: a harder pulse gives a higher peak activation; and
    under a slowly rising pulse the activation is the excitation delayed by the reflex delay
    plus the time constant (a first-order lag follows a ramp tau behind it)."""
    peaks = [max(Activation(_pulse(g * 9.81), PARAMS)(t) for t in np.linspace(0, 0.3, 301))
             for g in (4.0, 8.0, 15.0)]
    assert peaks[0] < peaks[1] < peaks[2]
    slow = TorsoMotion(translation=(HalfSine(-50.0, 20.0, 0.0), ZeroProfile(), ZeroProfile()))
    act = Activation(slow, PARAMS)
    t = 0.5  # 21 time constants after the delay: the start's transient is gone (e^-21)
    lag = t - PARAMS.delay - PARAMS.time_constant
    u = PARAMS.tone + (1 - PARAMS.tone) * math.tanh(50.0 * math.sin(math.pi * lag / 20.0)
                                                    / 100.0)
    assert act(t) == pytest.approx(u, abs=1e-6)


def _tissue(activation: ActivationParams | None) -> pinneck.TissueSet:
    return replace(pinneck.load_tissue("placeholder"),
                   muscles=MuscleParams(kp=300.0, kd=10.0, max_moment=20.0,
                                        activation=activation))


def test_full_tone_is_the_muscle_without_activation() -> None:
    """tone = 1: a(t) = 1 at all times, and the run equals the run without activation."""
    neck = pinneck.load_model("head_neck", lock="plane")
    opts = pinneck.IntegrationOptions(t_end=0.15, rtol=1e-6, atol=1e-8)
    full = replace(PARAMS, tone=1.0)
    a = pinneck.simulate(neck, _tissue(None), _pulse(100.0), options=opts)
    b = pinneck.simulate(neck, _tissue(full), _pulse(100.0), options=opts)
    np.testing.assert_allclose(b["head.rot.y"], a["head.rot.y"], rtol=1e-12, atol=1e-15)


def test_the_run_scales_the_muscle_moment_by_the_activation() -> None:
    """The muscles' moment is a(t) x the fully active one: in a run it never exceeds
    a(t) x max_moment and goes beyond the tone's share of it once the reflex is on; the
    hot path (NeckSystem.__call__) equals accelerations() with the activation."""
    neck = pinneck.load_model("head_neck", lock="plane")
    tissue = _tissue(replace(PARAMS, tone=0.5))  # (the placeholder set's head at tone 0.3
    motion = _pulse(100.0)  # flexes 84 deg, where BDF fails in the stops)
    opts = pinneck.IntegrationOptions(t_end=0.15, rtol=1e-6, atol=1e-8)
    res = pinneck.simulate(neck, tissue, motion, options=opts)
    system = NeckSystem(neck, tissue, motion)
    assert system.activation is not None
    cap = np.array([system.activation(t) for t in res.time_s]) * 20.0
    moment = np.abs(res["muscles.moment.y"])
    assert np.all(moment <= cap * (1 + 1e-12))
    assert moment.max() > 0.6 * 20.0  # beyond the tone's 10 N·m: the reflex acted
    rng = np.random.default_rng(3)
    n = system.n
    y = np.concatenate([rng.normal(size=n) * 0.02, rng.normal(size=n)])
    t = 0.12
    st = motion.state(t)
    full = system.muscles.forces(st.q, st.v, y[:n], y[n:])
    np.testing.assert_allclose(system.muscle_forces(t, y[:n], y[n:]),
                               system.activation(t) * full, rtol=1e-12)
    ref = system.accelerations(t, y[:n], y[n:])
    np.testing.assert_allclose(system(t, y)[n:], ref, rtol=0, atol=1e-10 * np.abs(ref).max())


def test_the_core_takes_the_activation() -> None:
    """The compiled core has the activation (its twin tests: tests/test_core.py)."""
    neck = pinneck.load_model("head_neck", lock="plane")
    system = NeckSystem(neck, _tissue(PARAMS), _pulse(100.0))
    assert core.unsupported(system) == ""


@pytest.mark.parametrize(("table", "key", "allowed"), [
    ({"reference_acceleration": 10.0}, "muscles.activation.tone", "(missing)"),
    ({"tone": 0.0, "reference_acceleration": 10.0}, "muscles.activation.tone", "in (0, 1]"),
    ({"tone": 0.5, "reference_acceleration": -1.0}, "muscles.activation.reference_acceleration",
     "in [0.001, 10000] m/s²"),
    ({"tone": 0.5, "reference_acceleration": 10.0, "delay": 2.0}, "muscles.activation.delay",
     "in [0, 0.5] s"),
    ({"tone": 0.5, "reference_acceleration": 10.0, "gain": 1.0}, "muscles.activation.gain",
     "keys tone, reference_acceleration, delay, time_constant, source"),
])
def test_bad_activation_tables_name_the_key(table: dict, key: str, allowed: str) -> None:
    assert_error_names(lambda: activation_from_dict(table, "my_tissue.toml"), key=key,
                       allowed=allowed, file="my_tissue.toml")


def test_tissue_file_round_trip_keeps_the_activation(tmp_path) -> None:
    tissue = _tissue(replace(PARAMS, source='a "quoted" source'))
    path = tmp_path / "t.toml"
    path.write_text(tissue.to_toml())
    assert pinneck.load_tissue(path).muscles == tissue.muscles
