"""Virtual Panjabi test: quasi-static solution of the stop law, dynamic check, acceptance."""

from __future__ import annotations

import math

import numpy as np
import pytest

from pinneck.analysis.panjabi import (
    TOLERANCE,
    dynamic_rotation,
    fit_level,
    loaded_points,
    quasi_static_rotation,
    virtual_test,
)
from pinneck.analysis.validation import PANJABI_PLANES, load_panjabi
from pinneck.apps.viz.charts import plot_virtual_test
from pinneck.physics.tissue import ComponentParams, Unloading, load_tissue
from pinneck.physics.tissue.law import stop_force_scalar

# Hand-made stop: inside +-0.05 rad at 2 N·m/rad, k1 = 400 N·m/rad² beyond.
P = ComponentParams(k0=2.0, k1=400.0, c0=0.1, c1=1.0, xmin=-0.08, xmax=0.05)


def test_inside_the_range_is_linear() -> None:
    # M = k0 x while x <= xmax: 0.05 N·m -> 0.025 rad (k0 xmax = 0.1 N·m is the limit).
    assert quasi_static_rotation(P, 0.05) == pytest.approx(0.025)
    assert quasi_static_rotation(P, -0.1) == pytest.approx(-0.05)
    assert quasi_static_rotation(P, 0.0) == 0.0


@pytest.mark.parametrize("moment", [0.3, 1.0, -0.5, -1.0, 25.0])
def test_beyond_the_stop_balances_the_law(moment: float) -> None:
    # The returned angle must make the seed's law (loading branch) equal -moment.
    x = quasi_static_rotation(P, moment)
    force = stop_force_scalar(x, 0.0, P.k0, P.k1, P.c0, P.c1, P.xmin, P.xmax,
                              Unloading.ELASTIC)
    assert force == pytest.approx(-moment, rel=1e-9)
    assert abs(x) > (P.xmax if moment > 0 else -P.xmin)


def test_dynamic_two_body_test_agrees_with_quasi_static() -> None:
    # A 5 s ramp is ~100 periods of the 1-DOF joint: inertia and damping are negligible.
    for moment in (1.0, -1.0):
        qs = quasi_static_rotation(P, moment)
        assert dynamic_rotation(P, moment) == pytest.approx(qs, rel=0.01)


def test_fit_reproduces_a_curve_made_by_the_law() -> None:
    level = load_panjabi("flexion-extension").levels["C4C5"]
    fit = fit_level(level)
    p = ComponentParams(fit["k0"], fit["k1"], 0, 0, fit["xmin"], fit["xmax"])
    m, r = loaded_points(level)
    model = np.array([quasi_static_rotation(p, x) for x in m])
    # Panjabi C4C5 flexion-extension: every loaded point within 10 % after the fit.
    assert np.all(np.abs(model - r) / np.abs(r) < 0.10)


def test_default_tissue_meets_panjabi_at_one_newton_metre(tmp_path) -> None:
    rows = virtual_test(load_tissue())
    # Every level of every plane of the bundled data: 3 planes x 7 levels (C0C1..C6C7).
    assert len(rows) == len(PANJABI_PLANES) * 7
    for row in rows:
        for sign in (1.0, -1.0):
            err = row.error_at(sign)
            assert abs(err) <= TOLERANCE, (row.plane, row.level, sign, err)
    png = plot_virtual_test(rows, tmp_path / "panjabi.png")
    assert png.stat().st_size > 10_000


def test_sign_convention_flexion_positive() -> None:
    # Flexion (positive moment about +Y) gives a positive ry in the default set.
    rows = {r.level: r for r in virtual_test(load_tissue(), ("flexion-extension",))}
    c0c1 = rows["C0C1"]
    assert c0c1.model_rad[np.argmax(c0c1.moment_nm)] > 0
    assert math.degrees(c0c1.model_rad[np.argmin(c0c1.moment_nm)]) < -10  # extension ~-20 deg



def test_tolerance_shortfalls_measure_the_excess_beyond_twenty_five_percent() -> None:
    """Zero for the shipped set (within 25 % everywhere); with C4-C5's flexion stop moved out
    so that its +1 N·m rotation is 1.4 x Panjabi's, that level reads 0.4 - 0.25 = 0.15."""
    import tomllib
    from importlib.resources import files

    from pinneck.analysis.panjabi import tolerance_shortfalls
    from pinneck.physics.tissue import tissue_from_dict

    assert tolerance_shortfalls(load_tissue()) == [0.0] * (len(PANJABI_PLANES) * 7 * 2)
    shipped = files("pinneck") / "data" / "tissue" / "nbdl_calibrated.toml"
    data = tomllib.loads(shipped.read_text())
    ry = data["joints"]["c5_c4"]["ry"]
    p = ComponentParams(ry["k0"], ry["k1"], 0.0, 0.0, ry["xmin"], ry["xmax"])
    level = load_panjabi("flexion-extension").levels["C4C5"]
    m, r = loaded_points(level)
    i = int(np.argmax(m))
    # Beyond the stop the rotation at 1 N·m grows one for one with xmax (k1 (x - s) x = 1 - k0 x
    # is solved again below, so the 1.4 need not be exact here).
    ry["xmax"] = ry["xmax"] + 0.4 * float(r[i]) + (float(r[i]) - quasi_static_rotation(p, m[i]))
    lax = tissue_from_dict(data, source="<test>")
    row = next(row for row in virtual_test(lax, ("flexion-extension",)) if row.level == "C4C5")
    got = tolerance_shortfalls(lax)
    assert max(got) == pytest.approx(abs(row.error_at(1.0)) - TOLERANCE)
    assert 0.1 < max(got) < 0.2 and sum(g > 0 for g in got) == 1
