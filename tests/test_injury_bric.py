"""Tests of pinneck.analysis.injury.bric."""

from __future__ import annotations

import math

import numpy as np
import pytest

from pinneck.analysis.injury import BRIC_CRITICAL, bric
from pinneck.analysis.injury.bric import BricCritical
from pinneck.exceptions import InputError

T = np.arange(0.0, 0.2, 1e-4)


def test_critical_values_of_takhounts_2013() -> None:
    # Takhounts et al. 2013 (tabulated by Elemance's BrIC page): CSDM 66.20/59.10/44.25,
    # MPS 66.30/53.80/41.50 rad/s; BrIC uses their average 66.25/56.45/42.87 (42.875 rounded)
    csdm, mps, avg = BRIC_CRITICAL["csdm"], BRIC_CRITICAL["mps"], BRIC_CRITICAL["average"]
    assert (avg.x, avg.y, avg.z) == (66.25, 56.45, 42.87)
    for axis in "xyz":
        mean = (getattr(csdm, axis) + getattr(mps, axis)) / 2
        assert getattr(avg, axis) == pytest.approx(mean, abs=0.0051)


def test_bric_from_peak_components() -> None:
    # peaks |wx| = 10 (negative), |wy| = 20, |wz| = 5 rad/s at different times
    w = np.zeros((T.size, 3))
    w[500, 0], w[800, 1], w[1200, 2] = -10.0, 20.0, 5.0
    r = bric(T, w)
    expected = math.sqrt((10 / 66.25) ** 2 + (20 / 56.45) ** 2 + (5 / 42.87) ** 2)
    assert r.value == pytest.approx(expected, rel=1e-12)
    assert r.peaks_rad_s == (10.0, 20.0, 5.0)
    assert r.peak_times_s == pytest.approx((0.05, 0.08, 0.12))
    mps = bric(T, w, critical="mps").value
    assert mps == pytest.approx(math.sqrt((10 / 66.3) ** 2 + (20 / 53.8) ** 2 + (5 / 41.5) ** 2))


def test_world_angular_velocity_is_turned_into_head_axes() -> None:
    # head turned +90 deg about world z: its x axis points along world +y, so a world-frame
    # angular velocity of 10 rad/s about +y is 10 rad/s about the head's +x
    w_world = np.tile([0.0, 10.0, 0.0], (T.size, 1))
    rot = np.tile([0.0, 0.0, math.pi / 2], (T.size, 1))
    r = bric(T, w_world, world_rotation_vector=rot)
    assert r.peaks_rad_s == pytest.approx((10.0, 0.0, 0.0), abs=1e-12)
    assert r.value == pytest.approx(10.0 / 66.25)
    assert bric(T, w_world).value == pytest.approx(10.0 / 56.45)  # without the rotation


def test_bric_bad_input() -> None:
    with pytest.raises(InputError, match="critical: found 'max'; allowed: one of average, csdm, "
                       "mps"):
        bric(T, np.zeros((T.size, 3)), critical="max")
    with pytest.raises(InputError, match="critical: y: found 0.0; allowed: a positive"):
        bric(T, np.zeros((T.size, 3)), critical=BricCritical(1.0, 0.0, 1.0, "bad"))
    with pytest.raises(InputError, match=r"angular_velocity_rad_s: found 'array of shape "
                       r"\(2000,\)'; allowed: shape \(2000, 3\)"):
        bric(T, np.zeros(T.size))
