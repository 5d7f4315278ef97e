"""Tests of pinneck.occupant.helmet: helmet link, the seed's adjusted head, shell inertia, scenario.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest
import yourdfpy

import pinneck
from pinneck.exceptions import ImpossibleInertiaError, InputError, ModelError
from pinneck.occupant.helmet import DEFAULT_RADIUS, add_helmet, adjust_head, shell_inertia
from pinneck.occupant.seed_tables import SEGMENTS
from pinneck.physics.scenario import scenario_from_dict

HEAD = SEGMENTS[-1]  # seed Table 11.1.1-11.1.4: 4.38 kg, mass centre (0.012, 0, 0.07) m


def _mass_matrix(neck: pinneck.NeckModel, q: np.ndarray) -> np.ndarray:
    return pin.crba(neck.model, neck.model.createData(), q)


def test_shell_inertia_formulas() -> None:
    # Thin spherical shell: I = 2/3 m R^2; thick shell 2/5 m (R^5 - r^5)/(R^3 - r^3), which is
    # the solid sphere's 2/5 m R^2 for r = 0 and tends to the thin shell as r -> R.
    assert shell_inertia(1.2, 0.125) == pytest.approx(2.0 / 3.0 * 1.2 * 0.125**2)
    assert shell_inertia(1.2, 0.125, 1e-9) == pytest.approx(0.4 * 1.2 * 0.125**2)
    assert shell_inertia(1.2, 0.125, 0.125 * (1 - 1e-6)) == pytest.approx(
        shell_inertia(1.2, 0.125), rel=1e-5)
    with pytest.raises(InputError):
        shell_inertia(1.2, 0.1, 0.2)
    with pytest.raises(InputError):
        shell_inertia(-1.0)


def test_add_helmet_writes_loadable_urdf_with_meshes(tmp_path: Path) -> None:
    out = add_helmet("head_neck", tmp_path / "sub" / "helmeted.urdf", mass=1.2)
    neck = pinneck.load_model(out)
    helmet = neck.body("helmet")
    assert helmet.mass == pytest.approx(1.2)
    assert helmet.com_local == pytest.approx(HEAD.com)  # default: around the head's centre
    urdf = yourdfpy.URDF.load(str(out), build_scene_graph=False, load_meshes=False)
    assert urdf.joint_map["head_helmet"].type == "fixed"
    assert urdf.link_map["helmet"].visuals[0].geometry.sphere.radius == DEFAULT_RADIUS
    inertia = np.asarray(urdf.link_map["helmet"].inertial.inertia)
    assert np.allclose(inertia, np.eye(3) * 2.0 / 3.0 * 1.2 * DEFAULT_RADIUS**2)
    for link in urdf.robot.links:
        for vis in link.visuals:
            if vis.geometry.mesh is not None:  # relative mesh paths still resolve
                assert not Path(vis.geometry.mesh.filename).is_absolute()
                assert (out.parent / vis.geometry.mesh.filename).is_file()


def test_helmet_link_and_adjusted_head_have_the_same_dynamics(tmp_path: Path) -> None:
    offset = (0.02, 0.0, 0.09)
    a = pinneck.load_model(add_helmet("head_neck", tmp_path / "a.urdf", mass=1.6,
                                      com_offset=offset, inertia=(0.02, 0.025, 0.018)))
    b = pinneck.load_model(adjust_head("head_neck", tmp_path / "b.urdf", added_mass=1.6,
                                       com_offset=offset, inertia=(0.02, 0.025, 0.018)))
    head = b.body("head")
    assert head.mass == pytest.approx(HEAD.mass + 1.6)
    expected_com = (HEAD.mass * np.array(HEAD.com) + 1.6 * np.array(offset)) / (HEAD.mass + 1.6)
    assert np.allclose(head.com_local, expected_com)
    rng = np.random.default_rng(5)
    for _ in range(3):
        q = pin.randomConfiguration(a.model, -0.2 * np.ones(a.model.nq),
                                    0.2 * np.ones(a.model.nq))
        q[3:7] = (0.0, 0.0, 0.0, 1.0)
        q[7:] = rng.uniform(-0.2, 0.2, a.model.nq - 7)
        assert np.allclose(_mass_matrix(a, q), _mass_matrix(b, q), rtol=1e-12, atol=1e-12)


def test_helmet_channels_reported(tmp_path: Path) -> None:
    neck = pinneck.load_model(add_helmet("head_neck", tmp_path / "h.urdf", mass=1.0),
                              lock="plane")
    motion = pinneck.TorsoMotion(translation=(pinneck.HalfSine(-50.0, 0.02),
                                              pinneck.ZeroProfile(), pinneck.ZeroProfile()))
    res = pinneck.simulate(neck, pinneck.load_tissue(), motion, options=pinneck.IntegrationOptions(
        t_end=0.02, rtol=1e-4, atol=1e-6, method="BDF"))
    # Helmet mass centre = head mass centre (default), so the two move together.
    assert np.allclose(res.vector("helmet", "acc"), res.vector("head", "acc"), atol=1e-9)
    assert np.allclose(res["helmet.rot.y"], res["head.rot.y"], atol=1e-12)


def test_bad_helmets_are_refused(tmp_path: Path) -> None:
    with pytest.raises(InputError):
        add_helmet("head_neck", tmp_path / "x.urdf", mass=0.0)
    with pytest.raises(ImpossibleInertiaError):  # violates I1 + I2 >= I3
        add_helmet("head_neck", tmp_path / "x.urdf", mass=1.0, inertia=(0.01, 0.01, 0.03))
    out = add_helmet("head_neck", tmp_path / "x.urdf", mass=1.0)
    with pytest.raises(ModelError):
        add_helmet(out, tmp_path / "y.urdf", mass=1.0)


def _scenario(helmet: dict) -> dict:
    return {"model": {"urdf": "head_neck", "lock": "plane", "helmet": helmet},
            "excitation": {"x": {"kind": "half_sine", "peak": -50.0, "duration": 0.05}},
            "integration": {"t_end": 0.01, "rtol": 1e-4, "atol": 1e-6, "method": "BDF"}}


def test_scenario_helmet_key() -> None:
    sc = scenario_from_dict(_scenario({"mass": 1.2, "radius": 0.13}))
    assert sc.model.body("helmet").mass == pytest.approx(1.2)
    merged = scenario_from_dict(_scenario({"mass": 1.2, "merge": True}))
    assert merged.model.body("head").mass == pytest.approx(HEAD.mass + 1.2)
    assert "helmet" not in [b.name for b in merged.model.bodies]
    with pytest.raises(InputError, match="model.helmet.colour"):
        scenario_from_dict(_scenario({"mass": 1.2, "colour": "red"}))
    with pytest.raises(InputError, match="model.helmet.mass"):
        scenario_from_dict(_scenario({"radius": 0.1}))
    with pytest.raises(InputError, match="model.helmet.mass"):
        scenario_from_dict(_scenario({"mass": -1.0}))
    assert math.isfinite(sc.run().channels["helmet.acc.x"][-1])
