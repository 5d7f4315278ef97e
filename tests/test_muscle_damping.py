"""The muscles' joint damping (pinneck.physics.muscle_damping): where it acts, when, and errors."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

import pinneck
from pinneck.apps.calibration.parameters import start_point, tissue_dict
from pinneck.physics.excitation import HalfSine, TorsoMotion, ZeroProfile
from pinneck.physics.muscle_damping import head_path
from pinneck.physics.muscles import MuscleParams, muscles_from_dict
from pinneck.physics.simulate import NeckSystem
from pinneck.physics.tissue import ComponentParams, tissue_from_dict
from references import assert_error_names

#: A muscle set that damps every joint by 3 N·m·s/rad about y (and pulls only weakly).
DAMPING = 3.0
MUSCLES = MuscleParams(kp=20.0, kd=1.0, max_moment=5.0, axes=("y",), joint_damping=DAMPING)
FRONTAL = TorsoMotion(translation=(HalfSine(-100.0, 0.1), ZeroProfile(), ZeroProfile()))


def _c0(system: NeckSystem) -> dict[str, float]:
    return dict(zip(system.neck.coordinate_names(), system.params.c0, strict=True))


def test_it_adds_to_the_muscles_axes_of_the_joints_torso_to_head(
        head_neck_jaw: pinneck.NeckModel, tissue: pinneck.TissueSet) -> None:
    """ry of every joint from T1 to the skull gains joint_damping; rx, the translations and
    the jaw's hinge (no neck muscle crosses it) keep the tissue's c0."""
    live = NeckSystem(head_neck_jaw, replace(tissue, muscles=MUSCLES), FRONTAL)
    passive = NeckSystem(head_neck_jaw, replace(tissue, muscles=MUSCLES), FRONTAL,
                         muscles=False)
    on, off = _c0(live), _c0(passive)
    path = head_path(head_neck_jaw)
    assert path == ["c1_head", "c2_c1", "c3_c2", "c4_c3", "c5_c4", "c6_c5", "c7_c6", "torso_c7"]
    for name in on:
        joint, comp = name.split(".")
        expected = off[name] + (DAMPING if comp == "ry" and joint in path else 0.0)
        assert on[name] == pytest.approx(expected, abs=1e-12), name
    assert on["head_jaw.ry"] == off["head_jaw.ry"] == tissue.params("head_jaw", "ry").c0
    assert off["c3_c2.ry"] == tissue.params("c3_c2", "ry").c0


def test_a_run_equals_the_tissue_with_that_damping(tissue: pinneck.TissueSet) -> None:
    """Two formulations: joint_damping D with the tissue's c0, and D = 0 with every ry c0
    raised by D in the file, integrate to the same motion; the passive run (muscles off)
    differs (it is the tissue without D)."""
    neck = pinneck.load_model("head_neck", lock="plane")
    opts = pinneck.IntegrationOptions(t_end=0.12, rtol=1e-7, atol=1e-9)
    damped = pinneck.simulate(neck, replace(tissue, muscles=MUSCLES), FRONTAL, options=opts)
    joints = {j: dict(comps) for j, comps in tissue.joints.items()}
    for j in head_path(neck):  # the set's ry may come from its [defaults]: write each joint's
        p = tissue.params(j, "ry")
        joints.setdefault(j, {})["ry"] = replace(p, c0=p.c0 + DAMPING)
    raised = replace(tissue, joints=joints, muscles=replace(MUSCLES, joint_damping=0.0))
    same = pinneck.simulate(neck, raised, FRONTAL, options=opts)
    np.testing.assert_allclose(damped["head.rot.y"], same["head.rot.y"], rtol=0, atol=1e-7)
    passive = pinneck.simulate(neck, replace(tissue, muscles=MUSCLES), FRONTAL, options=opts,
                               muscles=False)
    assert np.abs(passive["head.rot.y"] - damped["head.rot.y"]).max() > 1e-3  # [rad]


@pytest.mark.parametrize("value", [-1.0, True, "3", float("nan"), 2e3])
def test_bad_joint_damping_names_the_key(value: object) -> None:
    table = {"kp": 1.0, "kd": 1.0, "max_moment": 5.0, "joint_damping": value}
    assert_error_names(lambda: muscles_from_dict(table, "my_tissue.toml"),
                       key="muscles.joint_damping", allowed="N·m·s/rad",
                       file="my_tissue.toml")


def test_round_trip_and_absent_key(tmp_path) -> None:
    """joint_damping survives the file format; a table without it has none (0)."""
    tissue = replace(pinneck.load_tissue("placeholder"), muscles=MUSCLES)
    path = tmp_path / "t.toml"
    path.write_text(tissue.to_toml())
    assert pinneck.load_tissue(path).muscles == MUSCLES
    assert muscles_from_dict({"kp": 1.0, "kd": 1.0, "max_moment": 5.0}, "x").joint_damping == 0
    assert "joint_damping" not in "\n".join(replace(MUSCLES, joint_damping=0.0).to_toml())


def test_calibration_parameters_split_the_damping() -> None:
    """muscle_c0 goes to [muscles] joint_damping, ry_c0 stays the tissue's (passive) ry c0,
    lateral_c0 is rx's and rz's; without the two the set is as before (rx, rz as ry)."""
    x = {k: v for k, v in start_point().items() if k not in ("muscle_c0", "lateral_c0")}
    before = tissue_from_dict(tissue_dict(x))
    assert before.muscles is not None and before.muscles.joint_damping == 0.0
    rx: ComponentParams = before.params("c5_c4", "rx")
    assert rx.c0 == before.params("c5_c4", "ry").c0 == x["ry_c0"]
    split = tissue_from_dict(tissue_dict({**x, "muscle_c0": 4.0, "lateral_c0": 6.0}))
    assert split.muscles is not None and split.muscles.joint_damping == 4.0
    assert split.params("c5_c4", "ry").c0 == x["ry_c0"]
    assert split.params("c1_head", "ry").c0 == x["upper_c0"]
    assert split.params("c5_c4", "rx").c0 == split.params("torso_c7", "rz").c0 == 6.0
    live = tissue_from_dict(tissue_dict({**x, "muscle_c0": 4.0}))  # rx: ry's live damping
    assert live.params("c5_c4", "rx").c0 == pytest.approx(x["ry_c0"] + 4.0)
