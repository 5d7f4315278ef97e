"""Tests of pinneck.occupant.scaling: identity, dynamic similarity, presets, tissue factors, CLI."""

from __future__ import annotations

import argparse
import math
from dataclasses import replace
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

import pinneck
from pinneck.apps.commands import scale as scale_command
from pinneck.exceptions import InputError, NotFoundError
from pinneck.occupant.scaling import (
    PRESETS,
    ScaleFactors,
    factors_for,
    occupant_tissue,
    read_segment_factors,
    write_scaled,
)
from pinneck.physics.excitation import HalfSine, TorsoMotion, ZeroProfile
from pinneck.physics.muscles import MuscleParams
from pinneck.physics.tissue.params import PARAMETERS


def _q(neck: pinneck.NeckModel, seed: int) -> np.ndarray:
    q = pin.neutral(neck.model)
    q[7:] = np.random.default_rng(seed).uniform(-0.2, 0.2, neck.model.nq - 7) * 0.05
    return q


def _run(neck: pinneck.NeckModel, tissue: pinneck.TissueSet, peak: float, duration: float,
         t_end: float, *, gravity: bool) -> pinneck.Result:
    motion = TorsoMotion(translation=(HalfSine(peak, duration), ZeroProfile(), ZeroProfile()))
    opts = pinneck.IntegrationOptions(t_end=t_end, rtol=1e-6, atol=1e-8, method="BDF",
                                      dt_out=t_end / 100)
    return pinneck.simulate(neck, tissue, motion, options=opts, gravity=gravity)


def test_factor_one_gives_back_the_same_model(tmp_path: Path) -> None:
    urdf, tissue_path = write_scaled(tmp_path, ScaleFactors(1.0, 1.0), model="head_neck_jaw")
    ref, new = pinneck.load_model("head_neck_jaw"), pinneck.load_model(urdf)
    for seed in range(3):
        q = _q(ref, seed)
        m_ref = pin.crba(ref.model, ref.model.createData(), q)
        m_new = pin.crba(new.model, new.model.createData(), q)
        assert np.allclose(m_new, m_ref, rtol=1e-12, atol=1e-14)
    base, scaled = pinneck.load_tissue(), pinneck.load_tissue(tissue_path)
    got, want = scaled.arrays_for(new), base.arrays_for(ref)
    for name in PARAMETERS:
        assert np.allclose(getattr(got, name), getattr(want, name), rtol=1e-12, atol=0.0)


@pytest.mark.parametrize("preset", sorted(PRESETS))
def test_every_written_urdf_loads(tmp_path: Path, preset: str) -> None:
    for model in ("head_neck", "head_neck_jaw"):
        urdf, tissue = write_scaled(tmp_path / model, factors_for(preset=preset), model=model)
        neck = pinneck.load_model(urdf)  # runs the inertia checks of every link
        ref = pinneck.load_model(model)
        lam_m = PRESETS[preset][1] / PRESETS["50M"][1]
        total = sum(b.mass for b in neck.bodies)
        assert total == pytest.approx(lam_m * sum(b.mass for b in ref.bodies))
        pinneck.load_tissue(tissue).arrays_for(neck)  # complete and valid


def test_tissue_factors_follow_the_stated_law() -> None:
    # docs/scaling.md: rotational stiffness by lambda_E lambda_L^3, damping times lambda_T;
    # translational stiffness by lambda_E lambda_L; stops by lambda_L (angles unchanged).
    f = ScaleFactors(0.9, 0.7, 1.2)
    assert f.time == pytest.approx(math.sqrt(0.7 / (1.2 * 0.9)))
    assert f.acceleration == pytest.approx(0.9 / f.time**2)
    base = pinneck.load_tissue()
    scaled = occupant_tissue(base, f)
    p0, p1 = base.params("c1_head", "ry"), scaled.params("c1_head", "ry")
    assert p1.k0 == pytest.approx(p0.k0 * 1.2 * 0.9**3)
    assert p1.c0 == pytest.approx(p0.c0 * 1.2 * 0.9**3 * f.time)
    assert p1.xmax == pytest.approx(p0.xmax)
    t0, t1 = base.params("c1_head", "x"), scaled.params("c1_head", "x")
    assert t1.k0 == pytest.approx(t0.k0 * 1.2 * 0.9)
    assert t1.k1 == pytest.approx(t0.k1 * 1.2)
    assert t1.xmax == pytest.approx(t0.xmax * 0.9)
    # Muscles: kp and the strength as a rotational stiffness and a moment, kd as a damping.
    with_m = replace(base, muscles=MuscleParams(100.0, 10.0, 20.0))
    m1 = occupant_tissue(with_m, f).muscles
    assert m1.kp == pytest.approx(100.0 * 1.2 * 0.9**3)
    assert m1.max_moment == pytest.approx(20.0 * 1.2 * 0.9**3)
    assert m1.kd == pytest.approx(10.0 * 1.2 * 0.9**3 * f.time)


def test_dynamic_similarity_without_gravity(tmp_path: Path) -> None:
    f = factors_for(preset="5F")
    urdf, tissue_path = write_scaled(tmp_path, f)
    ref = _run(pinneck.load_model("head_neck", lock="plane"), pinneck.load_tissue(), -100.0,
               0.1, 0.2, gravity=False)
    new = _run(pinneck.load_model(urdf, lock="plane"), pinneck.load_tissue(tissue_path),
               -100.0 * f.acceleration, 0.1 * f.time, 0.2 * f.time, gravity=False)
    assert np.allclose(new.time_s, ref.time_s * f.time)
    # Equal head rotation at corresponding times, within the integration tolerance (rtol 1e-6
    # on a peak of about 1.5 rad: 1e-4 rad leaves a margin of ~60x).
    assert np.abs(ref["head.rot.y"]).max() > 0.5
    assert np.allclose(new["head.rot.y"], ref["head.rot.y"], atol=1e-4)
    assert np.allclose(new["head.pos.x"], ref["head.pos.x"] * f.length, atol=1e-5)


def test_dynamic_similarity_with_gravity_when_acceleration_factor_is_one(tmp_path: Path) -> None:
    f = ScaleFactors(1.1, 1.21)  # lambda_a = lambda_E lambda_L^2 / lambda_m = 1
    assert f.acceleration == pytest.approx(1.0)
    urdf, tissue_path = write_scaled(tmp_path, f)
    ref = _run(pinneck.load_model("head_neck", lock="plane"), pinneck.load_tissue(), -80.0,
               0.1, 0.15, gravity=True)
    new = _run(pinneck.load_model(urdf, lock="plane"), pinneck.load_tissue(tissue_path),
               -80.0, 0.1 * f.time, 0.15 * f.time, gravity=True)
    assert np.allclose(new["head.rot.y"], ref["head.rot.y"], atol=1e-4)


def test_segment_factors(tmp_path: Path) -> None:
    path = tmp_path / "seg.toml"
    path.write_text("[head]\nlength = 1.1\nmass = 1.2\n")
    seg = read_segment_factors(path)
    urdf, _ = write_scaled(tmp_path / "out", ScaleFactors(1.0, 1.0), segment_factors=seg)
    neck, ref = pinneck.load_model(urdf), pinneck.load_model("head_neck")
    assert neck.body("head").mass == pytest.approx(1.2 * ref.body("head").mass)
    assert neck.body("c1").mass == pytest.approx(ref.body("c1").mass)
    assert np.allclose(neck.body("head").com_local, np.array(ref.body("head").com_local) * 1.1)
    path.write_text("[nose]\nlength = 1.1\n")
    with pytest.raises(NotFoundError):
        write_scaled(tmp_path / "bad", ScaleFactors(1.0, 1.0),
                     segment_factors=read_segment_factors(path))


def test_factor_inputs() -> None:
    # Hybrid III family (NHTSA pages; Mertz et al. 1989): 5F 59.1 in / 108 lb, 50M 69.0 in /
    # 172.3 lb, 95M 188 cm / 223 lb.
    assert PRESETS["5F"][:2] == pytest.approx((59.1 * 0.0254, 108.0 * 0.45359237), rel=2e-3)
    assert PRESETS["50M"][:2] == pytest.approx((69.0 * 0.0254, 172.3 * 0.45359237), rel=2e-3)
    assert PRESETS["95M"][:2] == pytest.approx((1.88, 223.0 * 0.45359237), rel=2e-3)
    assert factors_for(preset="50M") == ScaleFactors(1.0, 1.0)
    assert factors_for(stature=1.753, mass=78.2) == ScaleFactors(1.0, 1.0)
    with pytest.raises(InputError):
        factors_for(preset="5F", stature=1.6, mass=60.0)
    with pytest.raises(InputError):
        factors_for(stature=1.6)
    with pytest.raises(NotFoundError):
        factors_for(preset="99M")
    with pytest.raises(InputError):
        ScaleFactors(0.0, 1.0)


def test_cli(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    parser = argparse.ArgumentParser(prog="pinneck")
    scale_command.add_parser(parser.add_subparsers(dest="command"))
    args = parser.parse_args(["scale", "--preset", "95M", "--out", str(tmp_path)])
    assert args.func(args) == 0
    assert (tmp_path / "head_neck_scaled.urdf").is_file()
    assert (tmp_path / "tissue_scaled.toml").is_file()
    assert (tmp_path / "meshes" / "head.obj").is_file()
    assert "time" in capsys.readouterr().out
    args = parser.parse_args(["scale", "--stature", "1.6", "--out", str(tmp_path)])
    with pytest.raises(InputError):
        args.func(args)
