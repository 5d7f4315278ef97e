"""Tests of the ISO/TS 18571 rating (pinneck.analysis.validation.iso18571).

Expected numbers come from the definitions of the standard (as written in the module
docstring), worked out by hand for curves built so that the answer is exact, or computed by
literal pure-Python transcriptions of the definitions below (corridor, DTW). Where the PyPI
package objective-rating-metrics 1.3 is installed, ordinary cases are checked against it and
the cases where it errs are shown.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from pinneck.analysis.validation import load_nbdl, rate
from pinneck.analysis.validation.iso18571 import Rating
from pinneck.exceptions import InputError
from references import dtw_path_cell_by_cell

DT = 1e-4
N = 1000  # 0.1 s at 10 kHz: the phase window is 0.2 N = 200 samples exactly
T10 = np.arange(N) / 1e4  # [s]; k / 1e4 prints as the decimal it stands for


def pulse(t: np.ndarray, centre: float = 0.05, width: float = 0.008) -> np.ndarray:
    return np.exp(-0.5 * ((t - centre) / width) ** 2)


def damped(t: np.ndarray) -> np.ndarray:
    return np.sin(2 * np.pi * t / 0.06) * np.exp(-t / 0.05)


def shifted(values: np.ndarray, m: int) -> np.ndarray:
    """Values delayed by m samples (advanced if m < 0), zeros filling in."""
    out = np.zeros_like(values)
    if m >= 0:
        out[m:] = values[: values.size - m]
    else:
        out[:m] = values[-m:]
    return out


def weighted(z: float, p: float, m: float, s: float) -> float:
    """Overall rating: ISO/TS 18571 weights 0.4, 0.2, 0.2, 0.2."""
    return 0.4 * z + 0.2 * p + 0.2 * m + 0.2 * s


def corridor_by_definition(ref, cand) -> float:
    """Corridor score written out sample by sample: a0 = 0.05, b0 = 0.5, kz = 2."""
    t_norm = max(abs(float(v)) for v in ref)
    inner, outer = 0.05 * t_norm, 0.5 * t_norm
    total = 0.0
    for r, c in zip(ref, cand, strict=True):
        d = abs(float(c) - float(r))
        total += 1.0 if d < inner else 0.0 if d > outer else ((outer - d) / (outer - inner)) ** 2
    return total / len(ref)


def magnitude_by_definition(ref, cand) -> float:
    """EEARTH magnitude score by a literal full-table DTW (i: candidate, j: reference).

    D(i, j) = (c_i - r_j)² + min(D(i-1, j), D(i, j-1), D(i-1, j-1)) inside |i - j| < ceil(0.1 n),
    first of equal predecessors in that order; error = sum|c - r| / sum|r| along the path;
    score = (0.5 - error) / 0.5, 0 above 0.5.
    """
    n = len(ref)
    path_i, path_j = dtw_path_cell_by_cell(cand, ref, min(n, max(1, math.ceil(0.1 * n))))
    error = size = 0.0
    for i, j in zip(path_i[::-1], path_j[::-1], strict=True):  # from the end, as the annex
        error += abs(float(cand[i]) - float(ref[j]))
        size += abs(float(ref[j]))
    ratio = error / size
    return 0.0 if ratio > 0.5 else (0.5 - ratio) / 0.5


# --------------------------------------------------------------------------- exact cases


@pytest.mark.parametrize("curve", [pulse(T10), damped(T10), -3.0 * pulse(T10) + 0.2])
def test_identical_curves_rate_one(curve):
    assert rate(T10, curve, curve) == Rating(1.0, 1.0, 1.0, 1.0, 1.0)


def test_identical_measured_curve_rates_one():
    test = load_nbdl("1635")  # 2 kHz: interpolated to 10 kHz, alike for both curves
    assert rate(test.time_s, test.head_rot_y, test.head_rot_y.copy()) == Rating(1, 1, 1, 1, 1)


@pytest.mark.parametrize("m", [25, 50, -50, 199])
def test_pure_time_shift_lowers_phase_and_corridor_only(m):
    ref = pulse(T10)
    cand = shifted(ref, m)  # the overlap after shifting back by m samples is exact
    rating = rate(T10, ref, cand)
    phase = (200 - abs(m)) / 200  # (ε_p N - n_ε) / (ε_p N), ε_p N = 0.2 * 1000
    corridor = corridor_by_definition(ref, cand)  # on the unshifted curves
    assert rating.phase == pytest.approx(phase, abs=1e-15)
    assert rating.magnitude == pytest.approx(1.0, abs=1e-12)
    assert rating.slope == pytest.approx(1.0, abs=1e-12)
    assert rating.corridor == pytest.approx(corridor, rel=1e-12)
    assert rating.corridor < 1.0
    assert rating.overall == pytest.approx(weighted(corridor, phase, 1.0, 1.0), rel=1e-12)


def test_shift_outside_the_window_scores_zero_phase():
    ref = pulse(T10, width=0.005)
    rating = rate(T10, ref, shifted(ref, 300))  # 300 > 0.2 N = 200: best shift is 200
    assert rating.phase == 0.0


def test_pure_scale():
    ref = pulse(T10)
    rating = rate(T10, ref, 1.2 * ref)
    assert rating.phase == 1.0  # correlation is scale-free: no shift beats 0
    # Derivatives and their smoothing are linear: slope error |1.2 - 1| = 0.2, (2 - 0.2) / 2.
    assert rating.slope == pytest.approx(0.9, abs=1e-14)
    assert rating.corridor == pytest.approx(corridor_by_definition(ref, 1.2 * ref), rel=1e-12)
    # DTW warps flank onto flank: the magnitude error is far below 0.2 (score 0.909).
    assert 0.6 < rating.magnitude < 1.0


@pytest.mark.parametrize(
    ("offset", "corridor"),
    [
        (0.04, 1.0),  # |C - T| = 0.04 < a0 T_norm = 0.05 everywhere
        (0.1, ((0.5 - 0.1) / 0.45) ** 2),  # between the corridors everywhere
        (0.6, 0.0),  # beyond b0 T_norm = 0.5 everywhere
    ],
)
def test_constant_offset(offset, corridor):
    ref = pulse(T10)  # T_norm = 1
    rating = rate(T10, ref, ref + offset)
    assert rating.corridor == pytest.approx(corridor, abs=1e-12)
    assert rating.phase == 1.0  # correlation ignores offsets
    assert rating.slope == pytest.approx(1.0, abs=1e-12)  # same derivative


def test_alternating_curve_every_score_derivable():
    # ref = ±1 alternating, cand = 1.2 ref.
    # Z: |C - T| = 0.2 everywhere: ((0.5 - 0.2) / 0.45)² = 4/9.
    # E_P: the correlation is 1 at shift 0 (and, exactly, at every even shift): shift 0, 1.
    # E_M: any warping step other than diagonal pairs samples of opposite sign, so the DTW
    #      path is the diagonal and the error is 0.2: (0.5 - 0.2) / 0.5 = 0.6.
    # E_S: central differences vanish inside, the one-sided end ones scale by 1.2: 0.9.
    ref = np.where(np.arange(N) % 2 == 0, 1.0, -1.0)
    rating = rate(T10, ref, 1.2 * ref)
    assert rating.corridor == pytest.approx(4 / 9, rel=1e-12)
    assert rating.phase == 1.0
    assert rating.magnitude == pytest.approx(0.6, rel=1e-12)
    assert rating.slope == pytest.approx(0.9, rel=1e-12)
    assert rating.overall == pytest.approx(weighted(4 / 9, 1.0, 0.6, 0.9), rel=1e-12)


def test_constant_candidate():
    # A flat candidate correlates with nothing: no shift, phase 1. Its derivative is 0, so
    # the slope error is sum|0 - T'| / sum|T'| = 1: (2 - 1) / 2 = 0.5.
    ref = pulse(T10)
    rating = rate(T10, ref, np.full(N, 0.3))
    assert rating.phase == 1.0
    assert rating.slope == pytest.approx(0.5, abs=1e-15)
    assert rating.corridor == pytest.approx(corridor_by_definition(ref, np.full(N, 0.3)))


@pytest.mark.parametrize("m", [0, 9, -14])
def test_magnitude_matches_literal_dtw(m):
    # 160 samples: window 32 shifts, DTW band 16. A scaled, offset, shifted copy with a
    # wiggle: the shift is found exactly (correlation 1 is kept under the wiggle's size).
    t = np.arange(160) * DT
    ref = pulse(t, centre=0.008, width=0.002) + 0.3 * pulse(t, centre=0.011, width=0.001)
    cand = shifted(0.8 * ref, m) + 0.05 * np.sin(2 * np.pi * t / 0.003) * pulse(t, 0.008, 0.003)
    rating = rate(t, ref, cand)
    expected_phase = (0.2 * 160 - abs(m)) / (0.2 * 160)
    assert rating.phase == pytest.approx(expected_phase)
    k = abs(m)
    ref_s, cand_s = (ref[: 160 - k], cand[k:]) if m >= 0 else (ref[k:], cand[: 160 - k])
    assert rating.magnitude == pytest.approx(magnitude_by_definition(ref_s, cand_s), rel=1e-12)


def test_short_curve_has_full_dtw_band():
    # 12 samples (the least accepted): band ceil(1.2) = 2; on 10 samples after a shift, 1.
    t = np.arange(12) * DT
    ref = np.array([0, 1, 3, 6, 8, 9, 8, 6, 3, 1, 0, 0], dtype=float)
    cand = np.array([0, 0, 1, 3, 6, 8, 9, 8, 6, 3, 1, 0], dtype=float)
    rating = rate(t, ref, cand)
    assert rating.phase == pytest.approx((2.4 - 1) / 2.4)
    assert rating.magnitude == pytest.approx(1.0)


# ------------------------------------------------------------------------------ symmetry


CASES = {
    "shift+scale+noise": (
        pulse(T10),
        1.1 * pulse(T10, 0.053, 0.009) + 0.02 * np.random.default_rng(1).standard_normal(N),
    ),
    "two-sided": (
        pulse(T10, 0.03, 0.004) - 0.5 * pulse(T10, 0.06, 0.01),
        0.9 * pulse(T10, 0.032, 0.005) - 0.6 * pulse(T10, 0.058, 0.012),
    ),
    "damped": (damped(T10), 0.8 * damped(T10 - 0.002) + 0.05),
}


@pytest.mark.parametrize("name", CASES)
def test_invariances_that_hold(name):
    ref, cand = CASES[name]
    base = rate(T10, ref, cand)
    # Both curves negated, or both scaled by 9.80665 (g -> m/s²), or the clock moved.
    for other in (
        rate(T10, -ref, -cand),
        rate(T10, 9.80665 * ref, 9.80665 * cand),
        rate(T10 + 0.0417, ref, cand),
    ):
        for f in dataclasses.fields(Rating):
            assert getattr(other, f.name) == pytest.approx(getattr(base, f.name), abs=1e-9)


@pytest.mark.parametrize("name", CASES)
def test_swapping_curves_keeps_phase_only(name):
    ref, cand = CASES[name]
    forward, backward = rate(T10, ref, cand), rate(T10, cand, ref)
    assert forward.phase == pytest.approx(backward.phase, abs=1e-15)
    assert forward.corridor != pytest.approx(backward.corridor, abs=1e-6)


def test_swapping_curves_exact_slope_example():
    # Slope error for cand = k ref is |k - 1|: ref T, cand 2T -> 1 -> score 0.5;
    # ref 2T, cand T -> 1/2 -> score 0.75. The reference defines the normalisation.
    ref = pulse(T10)
    assert rate(T10, ref, 2 * ref).slope == pytest.approx(0.5, abs=1e-14)
    assert rate(T10, 2 * ref, ref).slope == pytest.approx(0.75, abs=1e-14)
    # Corridor: the reference 2T has a corridor twice as wide as the reference T.
    assert rate(T10, 2 * ref, ref).corridor > rate(T10, ref, 2 * ref).corridor


# --------------------------------------------------------------------------- monotonicity


def test_more_noise_lowers_the_overall_rating():
    ref = damped(T10)
    noise = np.random.default_rng(7).standard_normal(N)
    levels = [0.0, 0.005, 0.01, 0.02, 0.05, 0.1, 0.2]
    overall = [rate(T10, ref, ref + a * noise).overall for a in levels]
    assert overall[0] == 1.0
    assert all(a > b for a, b in zip(overall, overall[1:], strict=False)), overall


def test_larger_shift_lowers_phase():
    ref = pulse(T10)
    phases = [rate(T10, ref, shifted(ref, m)).phase for m in (0, 10, 40, 80, 160)]
    assert phases == sorted(phases, reverse=True)


# ----------------------------------------------------------------------- sampling, window


def test_sampling_rate_barely_matters():
    # The same smooth curves at 2 kHz (interpolated to 10 kHz) and at 10 kHz: the slope,
    # from derivatives of the interpolated curve, moves most; every score within 0.01.
    t2 = np.arange(200) * 5e-4
    ref_fn = damped
    cand_fn = lambda t: 0.9 * damped(t - 0.0015) + 0.02  # noqa: E731
    fine = rate(T10, ref_fn(T10), cand_fn(T10), t_end=0.0995)
    coarse = rate(t2, ref_fn(t2), cand_fn(t2))
    for f in dataclasses.fields(Rating):
        assert getattr(coarse, f.name) == pytest.approx(getattr(fine, f.name), abs=0.01)


def test_interval_equals_slicing():
    ref, cand = CASES["two-sided"]
    windowed = rate(T10, ref, cand, t_start=0.01, t_end=0.08)
    sliced = rate(T10[100:801], ref[100:801], cand[100:801])
    assert windowed == sliced


def test_ratings_lie_in_the_unit_interval():
    rng = np.random.default_rng(3)
    for _ in range(20):
        ref = np.cumsum(rng.standard_normal(300))
        cand = rng.uniform(-2, 2) * ref + rng.standard_normal(300) * rng.uniform(0, 20)
        rating = rate(np.arange(300) * DT, ref, cand)
        values = dataclasses.astuple(rating)
        assert all(0.0 <= v <= 1.0 for v in values), rating
        assert rating.overall == pytest.approx(weighted(*values[1:]), abs=1e-15)


def test_rating_is_frozen():
    rating = rate(T10, pulse(T10), pulse(T10))
    with pytest.raises(dataclasses.FrozenInstanceError):
        rating.overall = 0.5  # type: ignore[misc]


def test_nbdl_subjects_against_each_other():
    # Real curves: subject 1636's head rotation rated against 1635's. Expected values were
    # measured with this implementation (objective-rating-metrics 1.3 gives the same to 1e-9
    # on the same 10 kHz curves, see the parity tests): time 0 is not sled onset, and the
    # best shift is 84 samples (8.4 ms) of 2991: phase (598.2 - 84) / 598.2.
    ref, cand = load_nbdl("1635"), load_nbdl("1636")
    rating = rate(ref.time_s, ref.head_rot_y, cand.head_rot_y)
    assert rating.phase == pytest.approx((0.2 * 2991 - 84) / (0.2 * 2991), abs=1e-12)
    assert rating.overall == pytest.approx(0.89574, abs=1e-5)
    assert rating.corridor == pytest.approx(0.88413, abs=1e-5)
    assert rating.magnitude == pytest.approx(0.97508, abs=1e-5)
    assert rating.slope == pytest.approx(0.87576, abs=1e-5)


# ---------------------------------------------------------------------------------- errors


def message(excinfo) -> str:
    return str(excinfo.value)


def test_shape_mismatch_names_the_argument():
    with pytest.raises(InputError) as info:
        rate(T10, pulse(T10), pulse(T10)[:-1])
    assert message(info) == "candidate: shape: found (999,); allowed: the shape of time, (1000,)"
    assert info.value.source == "candidate"
    with pytest.raises(InputError) as info:
        rate(T10, np.stack([pulse(T10)] * 2), pulse(T10))
    assert message(info) == (
        "reference: shape: found (2, 1000); allowed: a 1-D sequence of real numbers"
    )


def test_non_numeric_input():
    with pytest.raises(InputError) as info:
        rate(["a", "b"], [1, 2], [1, 2])
    assert message(info) == "time: found ['a', 'b']; allowed: a 1-D sequence of real numbers"


@pytest.mark.parametrize("name", ["time", "reference", "candidate"])
def test_nan_names_the_argument_and_index(name):
    args = {"time": T10.copy(), "reference": pulse(T10), "candidate": pulse(T10)}
    args[name][17] = np.nan
    with pytest.raises(InputError) as info:
        rate(args["time"], args["reference"], args["candidate"])
    assert message(info) == f"{name}: index 17: found nan; allowed: finite numbers"


def test_unsorted_time():
    t = T10.copy()
    t[5], t[6] = t[6], t[5]
    with pytest.raises(InputError) as info:
        rate(t, pulse(T10), pulse(T10))
    assert message(info) == (
        "time: index 6: found 0.0005; allowed: strictly increasing times (index 5: 0.0006 s)"
    )


def test_uneven_time():
    t = T10.copy()
    t[400:] += 0.5 * DT
    with pytest.raises(InputError) as info:
        rate(t, pulse(T10), pulse(T10))
    assert message(info) == (  # 1 step + the 0.5 step added
        "time: index 400: found 0.04005; allowed: uniform time steps of 0.0001 s (±0.1%); the "
        "step from index 399 is 0.00015 s: resample the record first")


def test_too_few_samples():
    t = np.arange(9) * 1e-3
    with pytest.raises(InputError) as info:
        rate(t, np.arange(9.0), np.arange(9.0))
    assert message(info) == "time: length: found 9; allowed: at least 10 samples"
    t = np.arange(10) * 1e-5  # 10 samples over 0.09 ms: fewer than 12 at 10 kHz
    with pytest.raises(InputError) as info:
        rate(t, np.arange(10.0), np.arange(10.0))
    assert message(info) == (
        "time: found 9e-05; allowed: an evaluation interval of at least 1.1 ms (12 samples at "
        "10 kHz); [0.0, 9e-05] s is shorter"
    )
    with pytest.raises(InputError) as info:
        rate(T10, pulse(T10), pulse(T10), t_start=0.05, t_end=0.0505)
    assert message(info) == (
        "t_end: found 0.0505; allowed: an evaluation interval holding at least 10 samples of "
        "time (it holds 6)"
    )
    with pytest.raises(InputError) as info:
        rate(T10, pulse(T10), pulse(T10), t_start=0.0995)  # 0.0995 to 0.0999 s: 5 samples
    assert message(info) == (
        "t_start: found 0.0995; allowed: an evaluation interval holding at least 10 samples "
        "of time (it holds 5)"
    )


def test_too_long_interval():
    t = np.arange(400) * 0.01  # time in ms given as s: 4 s
    with pytest.raises(InputError) as info:
        rate(t, np.sin(t), np.sin(t))
    assert message(info) == (
        "time: found 3.99; allowed: an evaluation interval of at most 2.9999 s (30000 samples "
        "at 10 kHz); [0.0, 3.99] s is longer (is time in seconds?)"
    )


def test_bad_interval():
    ref = pulse(T10)
    with pytest.raises(InputError) as info:
        rate(T10, ref, ref, t_start=-0.01)
    assert message(info) == "t_start: found -0.01; allowed: a time in [0.0, 0.0999] s"
    with pytest.raises(InputError) as info:
        rate(T10, ref, ref, t_end=0.2)
    assert message(info) == "t_end: found 0.2; allowed: a time in [0.0, 0.0999] s"
    with pytest.raises(InputError) as info:
        rate(T10, ref, ref, t_start=0.05, t_end=0.04)
    assert message(info) == "t_end: found 0.04; allowed: a time after t_start = 0.05 s"
    with pytest.raises(InputError) as info:
        rate(T10, ref, ref, t_start=float("nan"))
    assert message(info) == "t_start: found nan; allowed: a finite time [s] or None"


def test_constant_reference_is_refused():
    with pytest.raises(InputError) as info:
        rate(T10, np.zeros(N), pulse(T10))
    assert message(info) == (
        "reference: found 'constant 0.0 on [0.0, 0.0999] s'; allowed: a reference that varies "
        "on the evaluation interval (the corridor, magnitude and slope scores are relative to "
        "it)"
    )


# ------------------------------------------------------- objective-rating-metrics 1.3


def package_rating(ref: np.ndarray, cand: np.ndarray) -> Rating:
    rating = pytest.importorskip("objective_rating_metrics.rating")
    t = np.arange(ref.size) * DT
    iso = rating.ISO18571(np.c_[t, ref], np.c_[t, cand])
    return Rating(
        overall=float(iso.overall_rating(-1)),
        corridor=float(iso.corridor_rating(-1)),
        phase=float(iso.phase_rating(-1)),
        magnitude=float(iso.magnitude_rating(-1)),
        slope=float(iso.slope_rating(-1)),
    )


def nbdl_pair(ref_id: str, cand_id: str, channel: str) -> tuple[np.ndarray, np.ndarray]:
    """Two subjects' channel on the 10 kHz grid (as rate() interpolates it)."""
    a, b = load_nbdl(ref_id), load_nbdl(cand_id)
    grid = np.arange(int(round(a.time_s[-1] / DT)) + 1) * DT
    return (
        np.interp(grid, a.time_s, a.channel(channel)),
        np.interp(grid, b.time_s, b.channel(channel)),
    )


PARITY = {
    **CASES,
    "shift": (pulse(T10), shifted(pulse(T10), 50)),
    "scale": (pulse(T10), 1.2 * pulse(T10)),
    "offset": (pulse(T10), pulse(T10) + 0.1),
    "noise": (pulse(T10), pulse(T10) + 0.1 * np.random.default_rng(2).standard_normal(N)),
    "nbdl head_rot_y": nbdl_pair("1635", "1636", "head_rot_y"),
    "nbdl head_acc_x": nbdl_pair("1637", "1638", "head_acc_x"),
    "nbdl t1_acc_x": nbdl_pair("1636", "1635", "t1_acc_x"),
}


@pytest.mark.parametrize("name", PARITY)
def test_agrees_with_objective_rating_metrics(name):
    ref, cand = PARITY[name]
    expected = package_rating(ref, cand)
    got = rate(np.arange(ref.size) * DT, ref, cand)
    for f in dataclasses.fields(Rating):
        assert getattr(got, f.name) == pytest.approx(getattr(expected, f.name), abs=1e-9)


def test_objective_rating_metrics_breaks_ties_by_round_off():
    # Documented in the module: the package's phase search on the alternating curve above
    # lands on a far even shift through round-off (phase 0.24, not 1), and a constant
    # candidate gets a shift from noise (0.585, not 1).
    ref = np.where(np.arange(N) % 2 == 0, 1.0, -1.0)
    assert package_rating(ref, 1.2 * ref).phase < 0.5
    assert rate(T10, ref, 1.2 * ref).phase == 1.0
    with np.errstate(all="ignore"):
        assert package_rating(pulse(T10), np.full(N, 0.3)).phase < 1.0
