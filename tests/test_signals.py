"""Tests of pinneck.analysis.signals: time checks and the SAE J211/1 CFC filter."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy import signal as sp_signal

from pinneck.analysis.signals import (
    SignalWarning,
    cfc_coefficients,
    cfc_filter,
    cfc_padding_s,
    check_signal,
    check_time,
    resultant,
    sample_rate,
)
from pinneck.exceptions import InputError

FS = 20_000.0  # [Hz], at least 10 x CFC for every class (SAE J211/1)
T = np.arange(0.0, 1.0, 1.0 / FS)
MIDDLE = slice(T.size // 4, 3 * T.size // 4)  # far from both ends: steady state
# The corridor is checked at 100 kHz: at 20 kHz the bilinear warping of the J211 filter makes
# CFC 1000 fall faster than the corridor's lower limit beyond about 3.5 F_N (-55.9 dB against
# -52 dB at 6.6 kHz); at 100 kHz the digital response is close to the analog one up to 4 F_N.
FS_CORRIDOR = 100_000.0
T_CORRIDOR = np.arange(0.0, 0.5, 1.0 / FS_CORRIDOR)

# J211 response corridor. Source: SAE J211/1 (MAR95) Figure 1, same corridor in ISO 6487.
# F_H = CFC, F_N = 1650, 1000, 300, 100 Hz for CFC 1000, 600, 180, 60 (FlexPro CFC docs,
# weisang.com, list the same F_N as the -3 dB frequencies and the stop-band levels -40/-30 dB).
# Bands: a = +/-0.5 dB from F_L to F_H; b = +0.5/-1 dB at F_H (also checked by a published
# independent J211 test suite, "J211 corridor at the CFC: +0.5 / -1 dB"); c = +0.5/-4 dB at F_N;
# beyond F_N the upper limit falls 9 dB/octave (d) down to the stop-band level, the lower limit
# 24 dB/octave (e). The figure itself could not be retrieved by the search tool in this
# session, so the breakpoints are as the standard states them. Checked up to 4 F_N here.
F_N = {60: 100.0, 180: 300.0, 600: 1000.0, 1000: 1650.0}
STOP_DB = {60: -30.0, 180: -30.0, 600: -40.0, 1000: -40.0}


def corridor_db(f: float, cfc: int) -> tuple[float, float]:
    """(lower, upper) limit [dB] of the J211/1 Figure 1 corridor at frequency f [Hz]."""
    fh, fn = float(cfc), F_N[cfc]
    if f <= fh:
        return -0.5, 0.5  # a (stricter than J211's -1 dB at F_H itself)
    if f <= fn:  # b to c: lower limit straight on a log-frequency axis from -1 dB to -4 dB
        return -1.0 - 3.0 * math.log(f / fh) / math.log(fn / fh), 0.5
    octaves = math.log2(f / fn)
    return -4.0 - 24.0 * octaves, max(0.5 - 9.0 * octaves, STOP_DB[cfc])


def exact_gain(f: float, cfc: float, fs: float) -> float:
    """Amplitude gain of the J211 filter run forward and backward (bilinear, pre-warped at f_d).

    Derivation: the Appendix C equation is the bilinear transform of a 2-pole Butterworth with
    wa = tan(wd T / 2), so one pass has |H|^2 = 1 / (1 + (tan(pi f T) / wa)^4); forward plus
    backward multiplies the two passes' amplitudes: |H|^2.
    """
    return 1.0 / (1.0 + (math.tan(math.pi * f / fs) / math.tan(math.pi * 2.0775 * cfc / fs)) ** 4)


def sine_response(f: float, cfc: int, t: np.ndarray = T) -> tuple[float, float]:
    """(gain, phase [rad]) of the filtered unit sine, least-squares fitted in the middle."""
    mid = slice(t.size // 4, 3 * t.size // 4)
    y = cfc_filter(t, np.sin(2 * np.pi * f * t), cfc)[mid]
    basis = np.column_stack([np.sin(2 * np.pi * f * t[mid]), np.cos(2 * np.pi * f * t[mid])])
    (s, c), *_ = np.linalg.lstsq(basis, y, rcond=None)
    return math.hypot(s, c), math.atan2(c, s)


@pytest.mark.parametrize("cfc", [60, 180, 600, 1000])
def test_frequency_response_lies_in_the_j211_corridor(cfc: int) -> None:
    freqs = cfc * np.array([0.05, 0.25, 0.5, 0.8, 1.0, 1.2, 1.4, 1.6])
    freqs = np.concatenate([freqs, F_N[cfc] * np.array([1.0, 1.5, 2.0, 3.0, 4.0])])
    for f in freqs:
        gain, phase = sine_response(float(f), cfc, T_CORRIDOR)
        db = 20 * math.log10(gain)
        lower, upper = corridor_db(float(f), cfc)
        assert lower <= db <= upper, (cfc, f, db, lower, upper)
        assert gain == pytest.approx(exact_gain(float(f), cfc, FS_CORRIDOR), rel=1e-6)
        if db > -60:  # zero phase shift wherever the output is measurable
            assert abs(phase) < 1e-6, (cfc, f, phase)
    # F_L = 0.1 Hz and a dense grid up to 4 F_N, on the exact response checked above
    for f in np.geomspace(0.1, 4 * F_N[cfc], 400):
        lower, upper = corridor_db(float(f), cfc)
        assert lower <= 20 * math.log10(exact_gain(float(f), cfc, FS_CORRIDOR)) <= upper


@pytest.mark.parametrize("cfc", [60, 180, 600, 1000])
def test_minus_3_db_at_five_thirds_of_the_class(cfc: int) -> None:
    # one pass is -3 dB at f_d = 2.0775 CFC, forward + backward -3 dB where r^4 = sqrt(2) - 1,
    # r = 0.8022: f = 0.8022 * 2.0775 CFC = 1.667 CFC (J211's F_N = 5/3 CFC)
    f = 5.0 / 3.0 * cfc
    assert 20 * math.log10(sine_response(f, cfc)[0]) == pytest.approx(-3.0, abs=0.15)


def test_low_frequency_sine_passes_unchanged_and_high_frequency_is_attenuated() -> None:
    slow = np.sin(2 * np.pi * 5.0 * T)  # 5 Hz through CFC 180: expected gain 1 - 5e-8
    assert np.max(np.abs(cfc_filter(T, slow, 180) - slow)) < 1e-4  # ends included (padding)
    fast = np.sin(2 * np.pi * 1800.0 * T)  # 10 x CFC: exact_gain = 1.68e-3 (-55.5 dB)
    assert np.max(np.abs(cfc_filter(T, fast, 180)[MIDDLE])) == pytest.approx(
        exact_gain(1800.0, 180, FS), rel=1e-3)
    assert exact_gain(1800.0, 180, FS) < 2e-3


def test_zero_phase_peak_of_a_pulse_does_not_move() -> None:
    pulse = np.exp(-(((T - 0.5) / 0.004) ** 2))  # 4 ms Gaussian at 0.5 s
    filtered = cfc_filter(T, pulse, 60)
    assert T[np.argmax(filtered)] == pytest.approx(0.5, abs=1.0 / FS)  # causal would lag
    assert filtered.max() < pulse.max()  # and it is smoothed


def test_constant_and_straight_line_pass_unchanged() -> None:
    # point-reflection padding keeps the end value and slope, so a line is a steady state
    for cfc in (60, 1000):
        assert np.allclose(cfc_filter(T, np.full(T.size, 3.0), cfc), 3.0, rtol=0, atol=1e-12)
        ramp = 2.0 - 40.0 * T
        assert np.allclose(cfc_filter(T, ramp, cfc), ramp, rtol=0, atol=1e-4)


@pytest.mark.parametrize("cfc", [60, 180, 600, 1000])
def test_coefficients_are_the_bilinear_butterworth_at_the_design_frequency(cfc: int) -> None:
    # independent reference: scipy designs the 2-pole Butterworth by the bilinear transform,
    # pre-warped at its cut-off, which is what J211 Appendix C writes out with wd = 2.0775 CFC
    k = cfc_coefficients(cfc, 1.0 / FS)
    b, a = sp_signal.butter(2, 2.0775 * cfc, fs=FS)
    assert np.allclose([k.a0, k.a1, k.a2], b, rtol=1e-12)
    assert np.allclose([k.b1, k.b2], -a[1:], rtol=1e-12)  # J211 adds the feedback terms


def test_columns_are_filtered_independently() -> None:
    x = np.column_stack([np.sin(2 * np.pi * 30 * T), np.cos(2 * np.pi * 400 * T)])
    both = cfc_filter(T, x, 180)
    assert np.array_equal(both[:, 1], cfc_filter(T, x[:, 1], 180))


def test_padding_length() -> None:
    # 10 analog time constants, tau = sqrt(2) / (2 pi 2.0775 CFC): 18.0 ms for CFC 60
    assert cfc_padding_s(60) == pytest.approx(10 * math.sqrt(2) / (2 * math.pi * 2.0775 * 60))
    assert cfc_padding_s(1000) == 0.010  # the 10 ms floor


def test_short_record_warns() -> None:
    t = np.arange(50) / FS  # 2.5 ms, shorter than the 10 ms pad
    with pytest.warns(SignalWarning, match="shorter than the 200-sample pad"):
        cfc_filter(t, np.ones(50), 1000)


def test_sample_rate_below_ten_times_the_class_is_refused() -> None:
    t = np.arange(0, 0.1, 1 / 5000.0)  # 5 kHz < 10 x 1000 Hz
    with pytest.raises(InputError, match=r"sample rate: found 5000.0; allowed: at least 10 x "
                       r"CFC = 10000 Hz for CFC 1000 \(SAE J211/1\)"):
        cfc_filter(t, np.zeros(t.size), 1000)
    assert cfc_filter(t, np.ones(t.size), 1000, strict_rate=False) == pytest.approx(1.0)
    t = np.arange(0, 0.1, 1 / 4000.0)  # design frequency 2077.5 Hz > Nyquist 2000 Hz
    with pytest.raises(InputError, match="below the Nyquist frequency 2000 Hz"):
        cfc_filter(t, np.zeros(t.size), 1000, strict_rate=False)


@pytest.mark.parametrize(("time", "message"), [
    ([0.0, 0.2, 0.1, 0.3], "time_s: sample 2: found 0.1; allowed: strictly increasing times"),
    ([0.0, 0.1, 0.1, 0.2], "time_s: sample 2: found 0.1; allowed: strictly increasing"),
    ([0.0, 0.25, 0.75, 1.0], r"time_s: sample 2: found 0.75; allowed: uniform time steps of "
     r"0.25 s \(±0.1%\); the step from sample 1 is 0.5 s: resample the record first"),
    ([0.0, float("nan"), 0.2], "time_s: sample 1: found nan; allowed: finite times"),
    ([[0.0, 0.1]], r"time_s: found 'array of shape \(1, 2\)'; allowed: a 1-D array"),
    ([0.0], "time_s: found '1 samples'; allowed: at least 2 samples"),
    (["a", "b"], "time_s: found 'list'; allowed: an array of numbers"),
])
def test_bad_time_vectors(time: list, message: str) -> None:
    with pytest.raises(InputError, match=message):
        check_time(time)


def test_uneven_time_allowed_when_not_required() -> None:
    assert check_time([0.0, 0.1, 0.3], uniform=False).tolist() == [0.0, 0.1, 0.3]


def test_check_signal_shapes_and_values() -> None:
    with pytest.raises(InputError, match=r"acc: found 'array of shape \(3,\)'; allowed: shape "
                       r"\(4,\)"):
        check_signal([1.0, 2.0, 3.0], 4, name="acc")
    with pytest.raises(InputError, match=r"acc: sample 1, column 2: found inf"):
        check_signal([[0, 0, 0], [0, 0, np.inf]], 2, name="acc", columns=3)


def test_resultant_and_sample_rate() -> None:
    assert resultant([[3.0, 4.0, 12.0]]).tolist() == [13.0]  # 3-4-12-13 Pythagorean quadruple
    with pytest.raises(InputError, match=r"shape \(n, 3\)"):
        resultant([[1.0, 2.0]])
    assert sample_rate(T) == pytest.approx(FS)
