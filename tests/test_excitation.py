"""Prescribed torso motion: closed-form pulses, tables and the torso's free-flyer state."""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin
import pytest

from pinneck import AngleProfile, HalfSine, TorsoMotion, ZeroProfile  # the package's names
from pinneck.exceptions import InputError
from pinneck.physics.excitation import acceleration_table, delta_v_pulse, trapezoid


def test_half_sine_integrals_are_closed_form() -> None:
    p = HalfSine(peak=-150.0, duration=0.1, start=0.02)
    w = math.pi / 0.1
    for t in (0.0, 0.03, 0.07, 0.12, 0.3):
        tau = min(max(t - 0.02, 0.0), 0.1)
        assert p.acc(t) == pytest.approx(-150.0 * math.sin(w * tau) if 0 < tau < 0.1 else 0.0)
        assert p.vel(t) == pytest.approx(-150.0 / w * (1 - math.cos(w * tau)))
    # Velocity change of a half sine: 2 A T / pi.
    assert p.vel(1.0) == pytest.approx(-2 * 150.0 * 0.1 / math.pi)


def test_profiles_integrate_consistently() -> None:
    # vel is the integral of acc and pos that of vel, checked by quadrature.
    from scipy.integrate import quad

    tt = np.linspace(0.0, 0.2, 41)
    profiles = [HalfSine(80.0, 0.08, 0.01), trapezoid(-100.0, rise=0.02, plateau=0.03,
                                                      fall=0.04, start=0.005),
                acceleration_table(tt, 50.0 * np.sin(30.0 * tt) ** 2)]
    for p in profiles:
        for t in (0.03, 0.11, 0.25):
            v = quad(p.acc, 0.0, t, limit=200, points=[0.005, 0.01, 0.025, 0.055, 0.095])[0]
            x = quad(p.vel, 0.0, t, limit=200)[0]
            assert p.vel(t) == pytest.approx(v, rel=1e-7, abs=1e-10)
            assert p.pos(t) == pytest.approx(x, rel=1e-7, abs=1e-10)


def test_delta_v_pulse_has_the_requested_area() -> None:
    p = delta_v_pulse(9.6, duration=0.1)
    assert p.vel(0.1) == pytest.approx(9.6)
    assert p.peak == pytest.approx(math.pi * 9.6 / 0.2)


def test_trapezoid_shape() -> None:
    p = trapezoid(-60.0, rise=0.01, plateau=0.05, fall=0.02)
    assert p.acc(0.005) == pytest.approx(-30.0)
    assert p.acc(0.03) == pytest.approx(-60.0)
    assert p.acc(0.07) == pytest.approx(-30.0)
    assert p.vel(1.0) == pytest.approx(-60.0 * (0.005 + 0.05 + 0.01))  # trapezoid's area


def test_acceleration_table_passes_through_its_samples_and_is_zero_outside() -> None:
    t = np.array([0.01, 0.02, 0.03, 0.04, 0.05])
    a = np.array([0.0, -10.0, -30.0, -10.0, 0.0])
    p = acceleration_table(t, a)
    for ti, ai in zip(t[1:-1], a[1:-1], strict=True):
        assert p.acc(float(ti)) == pytest.approx(ai)
    assert p.acc(0.005) == 0.0 and p.acc(0.06) == 0.0


@pytest.mark.parametrize("t, a, words", [
    ([0.0, 0.1, 0.05, 0.2], [0, 1, 2, 3], "strictly increasing"),
    ([0.0, 0.1, 0.2, 0.3], [0, np.nan, 2, 3], "non-finite value at index 1"),
    ([0.0, 0.1], [0, 1], "at least 4 samples"),
    ([0.0, 0.1, 0.2, 0.3], [0, 1, 2], "same length"),
    ([-0.1, 0.1, 0.2, 0.3], [0, 1, 2, 3], "times >= 0"),
])
def test_bad_tables_are_refused(t: list, a: list, words: str) -> None:
    with pytest.raises(InputError, match=words) as info:
        acceleration_table(np.array(t), np.array(a), source="pulse.csv", key="excitation.x")
    assert info.value.source == "pulse.csv"
    assert info.value.key == "excitation.x"


@pytest.mark.parametrize("kwargs, key", [
    (dict(peak=1.0, duration=0.0), "duration"),
    (dict(peak=float("nan"), duration=0.1), "peak"),
])
def test_bad_pulses_name_the_argument(kwargs: dict, key: str) -> None:
    with pytest.raises(InputError) as info:
        HalfSine(**kwargs)
    assert info.value.key == key


def test_zero_axis_is_refused() -> None:
    with pytest.raises(InputError, match="rotation.axis"):
        TorsoMotion(axis=(0.0, 0.0, 0.0))


def _motion() -> TorsoMotion:
    tt = np.linspace(0.0, 0.3, 61)
    return TorsoMotion(
        translation=(HalfSine(-120.0, 0.1), ZeroProfile(), trapezoid(20.0, rise=0.02, plateau=0.0,
                                                                     fall=0.03)),
        rotation=AngleProfile(tt, 0.5 * np.sin(8.0 * tt) ** 2),
        axis=(0.2, 1.0, 0.1), driven_point=(0.0, 0.0, 0.2))


def test_torso_state_is_consistent_with_its_pose_history() -> None:
    """v is the body-frame twist of the pose, a its derivative (central differences)."""
    motion = _motion()
    h = 1e-5
    for t in (0.033, 0.071, 0.15):
        st = motion.state(t)
        pose = [pin.XYZQUATToSE3(motion.state(t + s).q) for s in (-h, h)]
        twist = pin.log6(pose[0].inverse() * pose[1]).vector / (2 * h)
        np.testing.assert_allclose(st.v, twist, rtol=1e-6, atol=1e-6)
        dv = (motion.state(t + h).v - motion.state(t - h).v) / (2 * h)
        np.testing.assert_allclose(st.a, dv, rtol=1e-5, atol=1e-4)


def test_driven_point_follows_the_translation_profiles() -> None:
    motion = _motion()
    for t in (0.02, 0.09):
        st = motion.state(t)
        pose = pin.XYZQUATToSE3(st.q)
        point = pose.act(np.array(motion.driven_point))
        expected = [p.pos(t) for p in motion.translation]
        np.testing.assert_allclose(point, expected, atol=1e-12)


def test_angle_table_outside_its_range_holds_the_end_value() -> None:
    tt = np.linspace(0.0, 0.1, 11)
    prof = AngleProfile(tt, tt)
    assert prof(0.2) == (pytest.approx(0.1), 0.0, 0.0)


def test_angle_table_without_angles_names_the_key() -> None:
    with pytest.raises(InputError) as err:
        AngleProfile(np.array([0.0, 0.1]), None, source="pulse.csv", key="angle_deg")
    assert err.value.key == "angle_deg" and "pulse.csv" in str(err.value)
