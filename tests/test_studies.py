"""The seed's study trends (sections 11.1.2, 11.2.3, 11.3.3) hold in ours: short, loose runs.

The trends are the seed's statements, not its numbers (its pulses exist only as plots and its
tissue constants are unpublished): helmet mass raises peak head rotation (11.1.2: "markedly
increases the peak head angular rotation"; 11.3.3: "the angular rotation of head increase with
the increase in helmet mass"); jaw peaks rise with delta-V (11.2.3); the jaw stays within its
0-30 deg range (11.2.2).
"""

from __future__ import annotations

import runpy
import sys
from pathlib import Path

import numpy as np
import pytest

from pinneck.apps.studies import pulse_table, run_helmet_study, run_jaw_study
from pinneck.occupant.seed_tables import JAW_OPENING_RANGE_DEG

RTOL = 1e-3  # loose: trends only (the examples use 1e-4)
#: Allowed penetration of the jaw stops [deg]: the stop law (Eqs 11.1.1-11.1.4) is compliant,
#: a stiffness that only acts past the limit, so the jaw must pass the limit a little before
#: the stop can hold it; 3 deg (a tenth of the 30 deg range) is the most we still call a limit.
JAW_STOP_TOLERANCE_DEG = 3.0
EXAMPLES = Path(__file__).resolve().parents[1] / "examples"


@pytest.fixture(scope="module")
def jaw_rows() -> list[dict]:
    return run_jaw_study([4.2, 9.6], rtol=RTOL)[0]


def test_pulse_tables_match_their_readme() -> None:
    # data/pulses/README.md: half-sines of peak 100 m/s² (0-120 ms) and 65 m/s² (0-150 ms).
    for name, peak, end in (("fig_11_1_7", 100.0, 0.12), ("fig_11_3_3", 65.0, 0.15)):
        t, decel = pulse_table(name)
        assert decel.max() == pytest.approx(peak, rel=1e-3)
        assert np.all(decel[t >= end] == 0.0)
        assert np.all(decel >= 0.0)


@pytest.mark.parametrize(("pulse", "light", "heavy", "t_end"),
                         [("fig_11_1_7", 0.0, 2.150, 0.2), ("fig_11_3_3", 0.8, 1.6, 0.2)])
def test_helmet_mass_raises_peak_head_rotation(pulse: str, light: float, heavy: float,
                                               t_end: float) -> None:
    rows, _ = run_helmet_study([light, heavy], pulse, t_end=t_end, rtol=RTOL)
    assert rows[1]["head_rot_peak_deg"] > rows[0]["head_rot_peak_deg"]
    assert rows[1]["head_rel_chest_peak_deg"] > rows[0]["head_rel_chest_peak_deg"]


@pytest.mark.parametrize("key", ["jaw_angacc_peak_rad_s2", "jaw_acc_peak_g",
                                 "tmj_torque_peak_n_m", "tmj_force_joint_peak_n",
                                 "jaw_opening_max_deg"])
def test_jaw_peaks_rise_with_delta_v(jaw_rows: list[dict], key: str) -> None:
    assert jaw_rows[1][key] > jaw_rows[0][key]


def test_jaw_stays_within_its_range(jaw_rows: list[dict]) -> None:
    lo, hi = JAW_OPENING_RANGE_DEG
    for row in jaw_rows:
        assert row["jaw_opening_min_deg"] >= lo - JAW_STOP_TOLERANCE_DEG, row
        assert row["jaw_opening_max_deg"] <= hi + JAW_STOP_TOLERANCE_DEG, row


def test_example_script_writes_figures_and_peaks(tmp_path: Path,
                                                 monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(sys, "argv", ["study_jaw_11_2.py", "--out", str(tmp_path),
                                      "--rtol", str(RTOL)])
    with pytest.raises(SystemExit) as stop:
        runpy.run_path(str(EXAMPLES / "study_jaw_11_2.py"), run_name="__main__")
    assert stop.value.code == 0
    assert (tmp_path / "peaks.csv").read_text().count("\n") == 4  # header + 3 delta-V
    assert len(list(tmp_path.glob("study_jaw_11_2_fig_*.png"))) == 4


def test_pulse_tables_work_in_a_scenario() -> None:
    from pinneck.physics.scenario import scenario_from_dict

    sc = scenario_from_dict({"excitation": {"x": {
        "kind": "table", "file": "pinneck:pulses/fig_11_1_7.csv", "time_column": "time_ms",
        "time_unit": "ms", "column": "acc_x_m_s2"}}, "integration": {"t_end": 0.01}})
    # README: acc_x = -decel; the half-sine peaks (100 m/s²) at 60 ms.
    assert sc.motion.state(0.06).a[0] == pytest.approx(-100.0, rel=1e-6)
