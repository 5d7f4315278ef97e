"""Tests of pinneck.analysis.injury.neck: Nij, Nkm and NIC."""

from __future__ import annotations

import numpy as np
import pytest

from pinneck.analysis.injury import NIJ_INTERCEPTS, NKM_INTERCEPTS, NijIntercepts, nic, nij, nkm
from pinneck.exceptions import InputError

T = np.arange(0.0, 0.4, 1e-4)  # 10 kHz, 0.4 s


def piecewise(values: list[float]) -> np.ndarray:
    """Four 0.1 s segments of constant value."""
    return np.repeat(values, T.size // 4).astype(float)


def test_nij_intercepts_of_fmvss_208_for_the_50th_male() -> None:
    # 49 CFR 571.208 S6.6(a): 6806 N tension, 6160 N compression, 310 N·m flexion, 135 N·m ext.
    c = NIJ_INTERCEPTS["50th_male"]
    assert (c.tension_n, c.compression_n, c.flexion_nm, c.extension_nm) == (6806, 6160, 310, 135)


def test_nij_four_modes_by_hand() -> None:
    # segment: (Fz, My) -> mode = Fz/Fzc + My/Myc, 50th male intercepts
    # 1: (+3403, -67.5)  NTE = 3403/6806 + 67.5/135 = 0.5 + 0.5 = 1.0
    # 2: (+1361.2, +155) NTF = 0.2 + 0.5 = 0.7
    # 3: (-3080, -40.5)  NCE = 0.5 + 0.3 = 0.8
    # 4: (-616, +31)     NCF = 0.1 + 0.1 = 0.2
    fz = piecewise([3403.0, 1361.2, -3080.0, -616.0])
    my = piecewise([-67.5, 155.0, -40.5, 31.0])
    r = nij(T, fz, my)
    expected = {"NTE": 1.0, "NTF": 0.7, "NCE": 0.8, "NCF": 0.2}
    for mode, value in expected.items():
        assert r.peaks[mode].value == pytest.approx(value, rel=1e-12)
    assert (r.mode, r.value) == ("NTE", pytest.approx(1.0))
    assert r.peaks["NCE"].time_s == pytest.approx(0.2)  # first sample of segment 3
    # exactly one mode is non-zero at each time, and it is the total
    stacked = np.vstack([r.histories[m] for m in expected])
    assert np.all(np.count_nonzero(stacked, axis=0) == 1)


def test_nij_size_and_explicit_intercepts() -> None:
    # 5th female, 49 CFR 571.208 S15.3.6: Fzc 4287 N in tension -> pure tension 4287 N gives 1.0
    r = nij(T, np.full(T.size, 4287.0), np.zeros(T.size), size="5th_female")
    assert (r.mode, r.value) == ("NTF", pytest.approx(1.0))  # My = 0 counts as flexion
    own = NijIntercepts(tension_n=1000.0, compression_n=1000.0, flexion_nm=100.0,
                        extension_nm=100.0, source="test")
    assert nij(T, np.full(T.size, -500.0), np.full(T.size, -20.0), intercepts=own).value == \
        pytest.approx(0.7)  # 500/1000 + 20/100
    with pytest.raises(InputError, match="size: found 'adult'; allowed: one of 50th_male, "
                       "5th_female, 95th_male, 6yo, 3yo, 12mo"):
        nij(T, np.zeros(T.size), np.zeros(T.size), size="adult")


def test_nij_bad_input_names_the_argument() -> None:
    with pytest.raises(InputError, match=r"my_nm: found 'array of shape \(3,\)'; allowed: shape "
                       r"\(4000,\)"):
        nij(T, np.zeros(T.size), np.zeros(3))
    with pytest.raises(InputError, match="fz_n: sample 5: found nan"):
        nij(T, np.r_[np.zeros(5), np.nan, np.zeros(T.size - 6)], np.zeros(T.size))
    with pytest.raises(InputError, match="intercepts: force negative: found 0.0; allowed: a "
                       "positive intercept"):
        nij(T, np.zeros(T.size), np.zeros(T.size),
            intercepts=NijIntercepts(tension_n=1.0, compression_n=0.0, flexion_nm=1.0,
                                     extension_nm=1.0, source="bad"))


def test_nkm_intercepts_and_modes_by_hand() -> None:
    # Schmitt et al. 2001: 845 N shear, 88.1 N·m flexion, 47.5 N·m extension; the moments are
    # Mertz & Patrick's 65 and 35 ft·lbf (x 1.355818 N·m per ft·lbf = 88.13 and 47.45 N·m)
    assert NKM_INTERCEPTS.flexion_nm == pytest.approx(65 * 1.355818, abs=0.05)
    assert NKM_INTERCEPTS.extension_nm == pytest.approx(35 * 1.355818, abs=0.05)
    # 1: (+422.5, +44.05) Nfa = 0.5 + 0.5 = 1.0     2: (-169, +17.62)  Nfp = 0.2 + 0.2 = 0.4
    # 3: (+84.5, -28.5)   Nea = 0.1 + 0.6 = 0.7     4: (-676, -4.75)   Nep = 0.8 + 0.1 = 0.9
    fx = piecewise([422.5, -169.0, 84.5, -676.0])
    my = piecewise([44.05, 17.62, -28.5, -4.75])
    r = nkm(T, fx, my)
    for mode, value in {"Nfa": 1.0, "Nfp": 0.4, "Nea": 0.7, "Nep": 0.9}.items():
        assert r.peaks[mode].value == pytest.approx(value, rel=1e-12)
    assert (r.mode, r.time_s) == ("Nfa", 0.0)


def test_nic_constant_relative_acceleration() -> None:
    # T1 accelerates forward at A = 50 m/s² from t0 = 20 ms, the head not at all:
    # a_rel = A, v_rel = A (t - t0). Onset where v_rel >= 0.01 m/s: t_on = t0 + 0.2 ms.
    # NIC grows with time, so NICmax is at t_on + 150 ms: 0.2 A + (A * 0.1502)^2 = 66.4001
    t = np.arange(0.0, 0.3, 1e-4)
    acc = np.where(t >= 0.02 - 1e-12, 50.0, 0.0)
    vel = 50.0 * np.clip(t - 0.02, 0.0, None)
    r = nic(t, acc, np.zeros(t.size), t1_vel_x=vel, oc_vel_x=np.zeros(t.size))
    assert r.onset_found and r.window_start_s == pytest.approx(0.0202)
    assert r.value == pytest.approx(0.2 * 50.0 + (50.0 * 0.1502) ** 2, rel=1e-9)
    assert r.time_s == pytest.approx(0.1702)
    assert r.window_end_s == pytest.approx(0.1702)


def test_nic_from_accelerations_only() -> None:
    # a_rel = k (t - t0) ramp, k = 1000 m/s³: the trapezoid integral is exact for a ramp, so
    # v_rel = k (t - t0)^2 / 2. Onset at the first sample with v_rel >= 0.01: (t - t0) >= 4.47 ms
    # -> 4.5 ms; NICmax at 4.5 + 150 ms: 0.2 k tau + k^2 tau^4 / 4 with tau = 0.1545 s
    t = np.arange(0.0, 0.3, 1e-4)
    ramp = 1000.0 * np.clip(t - 0.01, 0.0, None)
    r = nic(t, ramp, np.zeros(t.size))
    tau = 0.1545
    assert r.window_start_s == pytest.approx(0.0145)
    assert r.value == pytest.approx(0.2 * 1000.0 * tau + 1000.0**2 * tau**4 / 4, rel=1e-9)


def test_nic_ignores_what_comes_after_the_window() -> None:
    t = np.arange(0.0, 0.4, 1e-4)
    vel = np.where(t >= 0.05, 1.0, 0.0)  # rearward relative motion from 50 ms at 1 m/s
    vel[t >= 0.30] = 10.0  # far larger, but after 50 + 150 ms
    r = nic(t, np.zeros(t.size), np.zeros(t.size), t1_vel_x=vel, oc_vel_x=np.zeros(t.size))
    assert r.value == pytest.approx(1.0)  # 0.2 * 0 + 1^2
    assert r.history.max() == pytest.approx(100.0)  # the history holds it, NICmax does not


def test_nic_without_rearward_motion_starts_at_the_first_sample() -> None:
    t = np.arange(0.0, 0.3, 1e-4)
    r = nic(t, np.zeros(t.size), np.full(t.size, 5.0))  # head pulls ahead: v_rel = -5 t < 0
    assert not r.onset_found and r.window_start_s == 0.0
    # NIC = 0.2 * (-5) + (5 t)^2 grows to the end of the window [0, 150 ms]: -1 + 0.75^2
    assert r.value == pytest.approx(-0.4375)
    assert r.time_s == pytest.approx(0.15)


def test_nic_bad_input() -> None:
    t = np.arange(0.0, 0.1, 1e-3)
    z = np.zeros(t.size)
    with pytest.raises(InputError, match="t1_vel_x/oc_vel_x: found 'only one given'; allowed: "
                       "both velocities or neither"):
        nic(t, z, z, t1_vel_x=z)
    with pytest.raises(InputError, match="window_s: found -0.15; allowed: a positive number"):
        nic(t, z, z, window_s=-0.15)
    with pytest.raises(InputError, match=r"oc_acc_x: found 'array of shape \(2,\)'"):
        nic(t, z, z[:2])
