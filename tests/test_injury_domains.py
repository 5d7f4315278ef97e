"""Domains of the injury criteria (pinneck.analysis.injury.domains), and why NIC and Nkm are outside
theirs on the main job (NBDL 15 g frontal): the model's upper-neck loads are the head's own
Newton-Euler wrench, and the volunteer's head kinematics give the same Nkm above 1."""

from __future__ import annotations

import re
import shutil

import numpy as np
import pytest

import pinneck
from pinneck.analysis.injury import evaluate, nkm
from pinneck.analysis.injury.domains import (
    DIRECTIONS,
    DOMAINS,
    MIN_DELTA_V,
    applicability,
    given_pulse,
    pulse_direction,
)
from pinneck.analysis.validation import load_nbdl
from pinneck.exceptions import InputError
from pinneck.io.results import read_injury
from pinneck.occupant.seed_tables import STANDARD_GRAVITY

T = np.linspace(0.0, 0.2, 2001)


def _half_sine(peak: float, duration: float = 0.1) -> np.ndarray:
    return np.where(T <= duration, peak * np.sin(np.pi * T / duration), 0.0)


@pytest.mark.parametrize(("axis", "sign", "direction"), [
    (0, -1.0, "frontal"), (0, 1.0, "rear"), (1, 1.0, "lateral"), (1, -1.0, "lateral"),
    (2, 1.0, "vertical")])
def test_pulse_direction_of_a_half_sine(axis: int, sign: float, direction: str) -> None:
    acc = [np.zeros_like(T) for _ in range(3)]
    acc[axis] = _half_sine(sign * 15 * STANDARD_GRAVITY)
    pulse = pulse_direction(T, *acc)
    assert pulse.direction == direction
    # a half-sine of peak A and duration D changes the velocity by 2 A D / pi
    expected = sign * 2 * 15 * STANDARD_GRAVITY * 0.1 / np.pi
    assert pulse.delta_v_m_s is not None
    assert pulse.delta_v_m_s[axis] == pytest.approx(expected, rel=1e-5)


def test_no_pulse_below_the_least_velocity_change() -> None:
    small = _half_sine(0.9 * MIN_DELTA_V * np.pi / 0.2)  # 0.9 x MIN_DELTA_V in X
    assert pulse_direction(T, small, 0 * T, 0 * T).direction == "none"


def test_rear_impact_criteria_apply_to_rear_pulses_only() -> None:
    for name in ("NIC", "Nkm"):
        assert DOMAINS[name].pulses == ("rear",)
        assert applicability(name, given_pulse("rear"))[0] is True
        inside, note = applicability(name, given_pulse("frontal"))
        assert inside is False and note.startswith("outside its domain: defined for rear")
    assert DOMAINS["Nij"].pulses == ("frontal",)
    for name in ("HIC15", "HIC36", "BrIC"):
        assert all(applicability(name, given_pulse(d))[0] for d in DIRECTIONS)
    assert applicability("Nkm", given_pulse("none")) == (None, "domain not checked "
                                                         "(no pulse direction)")
    for name, domain in DOMAINS.items():
        assert domain.source and set(domain.pulses) <= set(DIRECTIONS), name


def test_a_bad_pulse_is_refused_with_the_choices() -> None:
    with pytest.raises(InputError, match=r"pulse.*sideways.*one of auto, frontal, rear"):
        given_pulse("sideways")


def test_main_job_marks_nic_and_nkm_outside_their_domain(main_job, tmp_path) -> None:
    report = read_injury(main_job.folder)
    assert report.pulse["direction"] == "frontal"
    assert report.pulse["delta_v_m_s"][0] < -15.0  # NBDL README: about -17 m/s
    for name, c in report.criteria.items():
        expected = False if name in ("NIC", "Nkm") else True
        assert c.in_domain is expected, name
    nkm_row = report.criteria["Nkm"]
    assert nkm_row.value is not None and nkm_row.value > 1 and not nkm_row.exceeds
    assert nkm_row.domain == ("rear",) and "Schmitt" in nkm_row.details["domain_source"]
    assert re.search(r"^Nkm .*outside its domain \(rear impacts\)$", main_job.injury_output,
                     re.M)
    assert re.search(r"^pulse: frontal \(velocity change x -1\d\.\d", main_job.injury_output,
                     re.M)
    from pinneck.apps.viz.report import write_report

    folder = tmp_path / "out"
    shutil.copytree(main_job.folder, folder)
    page = write_report(folder, replay="none").read_text()
    for name in ("NIC", "Nkm"):
        row = re.search(rf'<tr( class="[a-z]+")?><td>{name}</td>.*?</tr>', page)
        assert row is not None and row.group(1) == ' class="outside"', name
        assert "outside its domain (rear impacts)" in row.group(0)
    assert 'class="exceeds"' not in page
    # the check can be stated or turned off; the values stay
    result = pinneck.Result.load(main_job.folder)
    off = evaluate(result, pulse="none")
    assert off.criteria["Nkm"].in_domain is None and off.criteria["Nkm"].exceeds
    assert off.criteria["Nkm"].value == pytest.approx(nkm_row.value)


def _head_wrench(result: pinneck.Result, head: pinneck.occupant.model.Body, iyy: float,
                 frame_angle: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Newton-Euler of the head in the sagittal plane: the force on the head from below in the
    frame turned by ``frame_angle`` about Y [N], and its moment about the head frame's origin
    (the occipital condyle) [N·m]."""
    ax, az = result["head.acc.x"], result["head.acc.z"]
    fx, fz = head.mass * ax, head.mass * (az + STANDARD_GRAVITY)
    c, s = np.cos(frame_angle), np.sin(frame_angle)
    hc, hs = np.cos(result["head.rot.y"]), np.sin(result["head.rot.y"])
    cx, _, cz = head.com_local  # mass centre from the condyle, head frame
    my = iyy * result["head.angacc.y"] + cz * (hc * fx - hs * fz) - cx * (hs * fx + hc * fz)
    return c * fx - s * fz, s * fx + c * fz, my


def test_upper_neck_loads_are_the_heads_newton_euler_wrench(main_job, head_neck) -> None:
    """The c1_head channels equal m (a - g) and I alpha + c x F of the head alone (the head's
    mass, mass centre and inertia from the URDF): the shear follows from the head's
    acceleration, whatever the neck's tissue."""
    result = pinneck.Result.load(main_job.folder)
    head = head_neck.body("head")
    joint = head_neck.connection("c1_head").joint_id
    iyy = float(head_neck.model.inertias[joint].inertia[1, 1])
    fx, fz, my = _head_wrench(result, head, iyy, result["c1.rot.y"])
    scale = float(np.max(np.abs(result["c1_head.force.x"])))
    np.testing.assert_allclose(result["c1_head.force.x"], fx, atol=1e-8 * scale)
    np.testing.assert_allclose(result["c1_head.force.z"], fz, atol=1e-8 * scale)
    np.testing.assert_allclose(result["c1_head.moment.y"], my, atol=1e-8 * scale)


def test_volunteer_head_kinematics_give_nkm_above_one(main_job, head_neck) -> None:
    """The same Newton-Euler on volunteer 1635's measured head kinematics (laboratory-frame
    accelerations at the head mass centre, docs/validation.md; the model's head inertia): the
    volunteer, who took the test unhurt, reaches Nkm 2.0 and 1.25 kN anterior shear, so
    Nkm > 1 on the main job is the criterion's domain, not the model."""
    data = load_nbdl(1635)
    head = head_neck.body("head")
    iyy = float(head_neck.model.inertias[head_neck.connection("c1_head").joint_id].inertia[1, 1])
    volunteer = pinneck.Result(data.time_s, {
        "head.acc.x": data.head_acc_x, "head.acc.z": data.head_acc_z,
        "head.rot.y": data.head_rot_y, "head.angacc.y": data.head_alpha_y})
    fx, _, my = _head_wrench(volunteer, head, iyy, volunteer["head.rot.y"])
    shear = float(np.max(-fx))  # J211: anterior shear of the head on the neck
    assert nkm(data.time_s, -fx, -my).value > 1.5
    model = read_injury(main_job.folder)
    model_shear = next(m["peak"] for m in model.joint_load_margins
                       if m["component"] == "force_x" and m["direction"] == "anterior")
    assert 1 / 1.5 < model_shear / shear < 1.5  # the acceptance band of the head acceleration
