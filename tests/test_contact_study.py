"""The whiplash study's trends on short, loose runs (examples/study_whiplash.py's functions)."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from pinneck.io.tomlfile import read_toml
from pinneck.physics.contact.whiplash import case, measures, run_case

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
BASE = EXAMPLES / "rear_16kmh_head_restraint.toml"


@pytest.fixture(scope="module")
def rows() -> dict[str, dict]:
    base = read_toml(BASE, source="scenario", key="file")
    base["integration"] = {**base["integration"], "t_end": 0.15, "rtol": 1e-3, "atol": 1e-5}
    out = {}
    for label, kw in (("none", {"restraint": False}), ("0", {"backset": 0.0}),
                      ("60", {"backset": 0.06})):
        out[label] = measures(run_case(case(base, **kw), source=str(BASE), base=EXAMPLES))
    return out


def test_the_pulse_is_the_16_kmh_triangle() -> None:
    # 10 g triangle, rise = fall: delta-V = 1/2 a_peak T (the example's comment)
    table = read_toml(BASE, source="scenario", key="file")["excitation"]["x"]
    dv = 0.5 * table["peak_g"] * 9.80665 * (table["rise"] + table["fall"])
    assert dv * 3.6 == pytest.approx(16.0, abs=0.01)
    assert table["plateau"] == 0.0


def test_a_closer_head_restraint_limits_extension_retraction_and_nkm(rows: dict) -> None:
    for key in ("extension_deg", "retraction_mm", "nkm"):
        assert rows["0"][key] < rows["60"][key] < rows["none"][key]
    assert rows["none"]["contact_force_peak_n"] == 0.0
    assert math.isnan(rows["none"]["contact_time_ms"])
    assert rows["60"]["contact_time_ms"] > rows["0"]["contact_time_ms"]
    # believable: extension without a restraint of tens of degrees at 16 km/h, not 90
    assert 10.0 < rows["none"]["extension_deg"] < 60.0
