"""Tests of pinneck.analysis.injury.hic: known answers, exactness, properties and bad input."""

from __future__ import annotations

import math
import os

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.optimize import minimize_scalar

from pinneck.analysis.injury import hic, hic15, hic36
from pinneck.analysis.injury.hic_search import (
    compiled_finder,
    window_search,
    window_search_pairwise,
)
from pinneck.exceptions import InputError

FS = 100_000.0  # [Hz]
T_REC = np.arange(0.0, 0.040 + 0.5 / FS, 1.0 / FS)


def half_sine(peak_g: float, duration_s: float, start_s: float = 0.01) -> np.ndarray:
    phase = np.clip(T_REC - start_s, 0.0, duration_s) / duration_s
    return peak_g * np.sin(np.pi * phase)


def test_half_sine_constant_derivation() -> None:
    # For a(t) = A sin(pi t / T) the best window is centred (symmetry); with width w = x T the
    # integral is (2 A T / pi) sin(pi x / 2), so HIC = A^2.5 T (2/pi)^2.5 x^-1.5 sin^2.5(pi x/2).
    # Maximising over x: x = 0.67023, constant 0.414646 (the values quoted in the tests below).
    res = minimize_scalar(lambda x: -(2 / math.pi) ** 2.5 * x**-1.5 * math.sin(math.pi * x / 2)
                          ** 2.5, bounds=(0.1, 1.0), method="bounded", options={"xatol": 1e-12})
    assert res.x == pytest.approx(0.67023, abs=1e-5)
    assert -res.fun == pytest.approx(0.414646, abs=1e-6)


@pytest.mark.parametrize("duration_s", [0.005, 0.010, 0.015])
@pytest.mark.parametrize("peak_g", [40.0, 120.0])
def test_half_sine_known_answer(peak_g: float, duration_s: float) -> None:
    # HIC = 0.414646 A^2.5 T, window 0.67023 T, for T <= the window limit (derivation above).
    # Measured relative error at 100 kHz: 1.7e-5 (T = 5 ms) to 2e-6 (T = 15 ms).
    r = hic(T_REC, half_sine(peak_g, duration_s), 0.015)
    assert r.value == pytest.approx(0.414646 * peak_g**2.5 * duration_s, rel=5e-5)
    assert r.window_s == pytest.approx(0.67023 * duration_s, abs=1.5 / FS)
    assert (r.t1 + r.t2) / 2 == pytest.approx(0.01 + duration_s / 2, abs=1.0 / FS)  # centred


def test_rectangle_known_answer() -> None:
    # A rectangle of A g for T <= limit: the window that is the pulse gives A^2.5 T; widening it
    # dilutes the mean, shrinking it shortens T, so A^2.5 T is the maximum (exact on samples).
    a = np.where((T_REC >= 0.01 - 1e-9) & (T_REC <= 0.02 + 1e-9), 60.0, 0.0)
    r = hic15(T_REC, a)
    assert r.value == pytest.approx(60.0**2.5 * 0.010, rel=1e-9)
    assert (r.t1, r.t2) == pytest.approx((0.01, 0.02), abs=1e-12)
    assert r.mean_acceleration_g == pytest.approx(60.0, rel=1e-9)


def test_long_rectangle_is_limited_by_the_window() -> None:
    # a 30 ms rectangle: HIC15 = A^2.5 * 0.015, HIC36 = A^2.5 * 0.030 (the whole pulse)
    a = np.where((T_REC >= 0.005 - 1e-9) & (T_REC <= 0.035 + 1e-9), 50.0, 0.0)
    assert hic15(T_REC, a).value == pytest.approx(50.0**2.5 * 0.015, rel=1e-9)
    assert hic36(T_REC, a).value == pytest.approx(50.0**2.5 * 0.030, rel=1e-9)


def brute_force_hic(t: np.ndarray, a: np.ndarray, limit: float) -> float:
    """Independent double loop over every pair of samples, trapezoid integral."""
    best = 0.0
    for i in range(t.size):
        area = 0.0
        for j in range(i + 1, t.size):
            area += 0.5 * (a[j] + a[j - 1]) * (t[j] - t[j - 1])
            if t[j] - t[i] > limit * (1 + 1e-9):
                break
            best = max(best, (t[j] - t[i]) * (area / (t[j] - t[i])) ** 2.5)
    return best


def test_search_is_exact_against_a_brute_force_double_loop() -> None:
    rng = np.random.default_rng(7)
    t = np.arange(120) * 1e-3
    a = rng.uniform(0.0, 80.0, t.size)
    for limit in (0.003, 0.015, 0.036):
        assert hic(t, a, limit).value == pytest.approx(brute_force_hic(t, a, limit), rel=1e-12)


def test_components_and_units() -> None:
    a = half_sine(80.0, 0.01)
    comps = np.column_stack([0.6 * a, 0.0 * a, 0.8 * a])  # resultant = a (0.6^2 + 0.8^2 = 1)
    assert hic(T_REC, comps).value == pytest.approx(hic(T_REC, a).value, rel=1e-12)
    in_si = hic(T_REC, a * 9.80665, units="m/s^2")  # standard gravity
    assert in_si.value == pytest.approx(hic(T_REC, a).value, rel=1e-12)


def test_zero_signal_gives_zero() -> None:
    r = hic(T_REC, np.zeros(T_REC.size))
    assert (r.value, r.t1, r.t2) == (0.0, 0.0, T_REC[1])


def test_implausible_peak_is_refused_unless_units_are_given() -> None:
    a = half_sine(80.0 * 9.80665, 0.01)  # 785 "g": plausible
    hic(T_REC, a)
    a = half_sine(150.0 * 9.80665, 0.01)  # 1471 "g": a 150 g pulse written in m/s²
    with pytest.raises(InputError, match=r"acceleration_g: peak: found 1470\.99\d+; allowed: at "
                       r"most 1000 g for a head: this looks like m/s²"):
        hic(T_REC, a)
    assert hic(T_REC, a, units="g").value > 0  # explicit units: accepted as given


@pytest.mark.parametrize(("kwargs", "message"), [
    ({"acceleration_g": np.full(3, 1.0)}, r"acceleration_g: found 'array of shape \(3,\)'; "
     r"allowed: shape \(4001,\)"),
    ({"acceleration_g": np.ones((4001, 2))}, r"acceleration_g: found 'array of shape "
     r"\(4001, 2\)'; allowed: shape \(4001, 3\)"),
    ({"acceleration_g": -np.ones(4001)}, r"acceleration_g: sample 0: found -1.0; allowed: a "
     r"non-negative resultant"),
    ({"acceleration_g": np.r_[np.ones(4000), np.nan]}, "acceleration_g: sample 4000: found nan"),
    ({"max_window_s": 1e-6}, r"max_window_s: found 1e-06; allowed: a window of at least one "
     r"sample period"),
    ({"units": "G"}, "units: found 'G'; allowed: one of g, m/s\\^2 or None"),
])
def test_bad_input_names_the_argument(kwargs: dict, message: str) -> None:
    args = {"time_s": T_REC, "acceleration_g": np.ones(T_REC.size), **kwargs}
    with pytest.raises(InputError, match=message):
        hic(**args)


def test_unsorted_and_uneven_time_are_refused() -> None:
    with pytest.raises(InputError, match="time_s: sample 2: found 0.0; allowed: strictly"):
        hic([0.0, 0.001, 0.0], [1.0, 1.0, 1.0])
    with pytest.raises(InputError, match=r"time_s: sample 2: .*uniform time steps of 0\.001 s"):
        hic([0.0, 0.001, 0.003, 0.004], [1.0, 1.0, 1.0, 1.0])


signals = st.lists(st.floats(0.0, 200.0), min_size=3, max_size=60)


@settings(max_examples=60, deadline=None)
@given(a=signals, w1=st.integers(1, 40), extra=st.integers(0, 40))
def test_hic_never_decreases_as_the_window_limit_grows(a: list, w1: int, extra: int) -> None:
    t = np.arange(len(a)) * 1e-3
    small, large = w1 * 1e-3, (w1 + extra) * 1e-3
    assert hic(t, a, large).value >= hic(t, a, small).value


@settings(max_examples=60, deadline=None)
@given(a=signals, shift=st.floats(-5.0, 5.0), window=st.integers(1, 40))
def test_hic_is_invariant_to_a_time_shift(a: list, shift: float, window: int) -> None:
    t = np.arange(len(a)) * 1e-3
    base, moved = hic(t, a, window * 1e-3), hic(t + shift, a, window * 1e-3)
    assert moved.value == pytest.approx(base.value, rel=1e-6, abs=1e-12)
    if base.value > 0:
        assert moved.t1 - shift == pytest.approx(base.t1, abs=1e-9)


# ---------------------------------------------------------------------------------------
# the search with the compiled core's candidates against the pairwise one (its twin)


def _signals(rng: np.random.Generator) -> list[tuple[np.ndarray, np.ndarray, float]]:
    """Times, accelerations [g] and window limits where ties and flat stretches are common."""
    from scipy.integrate import cumulative_trapezoid

    out = []
    for trial in range(300):
        n = int(rng.integers(2, 400))
        step = float(rng.choice([1e-4, 1e-3, 2.5e-4, 1e-3 / 3]))
        t = np.arange(n) * step + float(rng.choice([0.0, 0.1, -0.05, 1e3]))
        kind = trial % 6
        if kind == 0:
            a = rng.random(n) * 100
        elif kind == 1:
            a = np.round(rng.random(n) * 3) * 10  # equal windows: ties
        elif kind == 2:
            a = np.zeros(n)
            a[rng.integers(0, n)] = 5.0
        elif kind == 3:
            a = np.abs(np.sin(np.arange(n) / 7.0)) * 50
        elif kind == 4:
            a = np.where(rng.random(n) < 0.5, 0.0, 20.0)
        else:
            a = np.zeros(n)  # every window 0
        limit = float(rng.choice([step, 0.015, 0.036, 0.005, 10 * step])) + 1e-6 * step
        out.append((t, cumulative_trapezoid(a, t, initial=0.0), limit))
    return out


def test_candidate_search_is_the_pairwise_search() -> None:
    """The same value and window, to the last bit, on 300 signals with ties and zeros (with
    the core: its candidates; without: the pairwise search itself)."""
    if os.environ.get("PINNECK_REQUIRE_CORE") == "1":
        assert compiled_finder() is not None
    for t, v, limit in _signals(np.random.default_rng(11)):
        assert window_search(t, v, limit) == window_search_pairwise(t, v, limit)


def test_candidate_search_on_a_sled_pulse_and_its_main_grid() -> None:
    """A half-sine head pulse at 10 kHz with noise, HIC15 and HIC36 (a sweep run's case)."""
    from scipy.integrate import cumulative_trapezoid

    rng = np.random.default_rng(3)
    t = np.arange(1501) * 1e-4
    a = 15 * np.sin(np.pi * np.clip(t / 0.1, 0, 1)) ** 2 + rng.random(t.size) * 0.1
    v = cumulative_trapezoid(a, t, initial=0.0)
    for window in (0.015, 0.036):
        limit = window + 1e-10
        assert window_search(t, v, limit) == window_search_pairwise(t, v, limit)
