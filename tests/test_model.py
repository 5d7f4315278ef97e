"""The loader: composite joints vs Pinocchio's own URDF parser, locking, and bad models."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

import pinneck
from conftest import scaled_error
from pinneck.exceptions import ImpossibleInertiaError, ModelError, NotFoundError
from pinneck.occupant import seed_tables
from pinneck.occupant.model import chain_equivalent


def _sym(m: np.ndarray) -> np.ndarray:
    return np.triu(m) + np.triu(m, 1).T


@pytest.mark.parametrize("name", ["head_neck", "head_neck_jaw"])
def test_sizes(name: str) -> None:
    neck = pinneck.load_model(name)
    # 9 bodies: free flyer (7 q / 6 v) + 8 six-DOF connections; the jaw adds its hinge.
    extra = 1 if name.endswith("jaw") else 0
    assert neck.model.nv == 54 + extra
    assert neck.model.nq == 55 + extra
    assert neck.nv_neck == 48 + extra
    assert [c.name for c in neck.connections][:2] == ["torso_c7", "c7_c6"]


@pytest.mark.parametrize("name", ["head_neck", "head_neck_jaw"])
def test_composite_model_equals_pinocchio_urdf_parser(name: str, rng: np.random.Generator
                                                      ) -> None:
    """Two formulations of one model: our composites vs pin.buildModelFromUrdf's 1-DOF chains."""
    neck = pinneck.load_model(name)
    ref = pin.buildModelFromUrdf(str(neck.urdf_path), pin.JointModelFreeFlyer())
    assert ref.nq == neck.model.nq and ref.nv == neck.model.nv
    ours, theirs = neck.model.createData(), ref.createData()
    for _ in range(5):
        q = pin.neutral(neck.model)
        q[:3] = rng.normal(size=3)
        q[3:7] = pin.Quaternion(pin.exp3(rng.normal(size=3))).coeffs()
        q[7:] = rng.uniform(-0.4, 0.4, size=neck.nv_neck)  # same coordinate order in both
        v = rng.normal(size=neck.model.nv)
        tau = rng.normal(size=neck.model.nv)
        m_ours = _sym(pin.crba(neck.model, ours, q))
        m_ref = _sym(pin.crba(ref, theirs, q))
        assert scaled_error(m_ours, m_ref, atol=1e-12, rtol=1e-10) <= 1.0
        a_ours = pin.aba(neck.model, ours, q, v, tau)
        a_ref = pin.aba(ref, theirs, q, v, tau)
        # 1e-10 relative to the largest acceleration: the masses span 0.25 to 49 kg, so
        # round-off in small entries scales with the largest ones (~1e4 here).
        assert np.max(np.abs(a_ours - a_ref)) <= 1e-10 * np.max(np.abs(a_ref))


def test_chain_twin_has_the_same_dynamics(head_neck_jaw: pinneck.NeckModel,
                                          rng: np.random.Generator) -> None:
    chain = chain_equivalent(head_neck_jaw)
    m = head_neck_jaw.model
    q = pin.neutral(m)
    q[7:] = rng.uniform(-0.3, 0.3, size=head_neck_jaw.nv_neck)
    v, tau = rng.normal(size=m.nv), rng.normal(size=m.nv)
    a1 = pin.aba(m, m.createData(), q, v, tau)
    a2 = pin.aba(chain, chain.createData(), q, v, tau)
    assert np.max(np.abs(a2 - a1)) <= 1e-10 * np.max(np.abs(a1))


@pytest.mark.parametrize("lock, per_joint", [("plane", 3), ("translations", 3),
                                             ("plane+translations", 1), (["z"], 5)])
def test_locking_reduces_coordinates(lock: object, per_joint: int) -> None:
    neck = pinneck.load_model("head_neck", lock=lock)
    assert neck.nv_neck == 8 * per_joint
    assert all(len(c.components) == per_joint for c in neck.connections)


def test_plane_lock_equals_full_model_restricted_to_the_plane(rng: np.random.Generator) -> None:
    # With y, rx, rz held at zero the ZYX chain reduces to RY: the plane model's mass matrix is
    # the full one's sub-block on x, z, ry.
    full = pinneck.load_model("head_neck")
    plane = pinneck.load_model("head_neck", lock="plane")
    keep = [6 + i for i, name in enumerate(full.coordinate_names())
            if name.split(".")[1] in ("x", "z", "ry")]
    qf = pin.neutral(full.model)
    qp = pin.neutral(plane.model)
    qp[7:] = rng.uniform(-0.3, 0.3, size=plane.nv_neck)
    qf[[k + 1 for k in keep]] = qp[7:]
    mf = _sym(pin.crba(full.model, full.model.createData(), qf))
    mp = _sym(pin.crba(plane.model, plane.model.createData(), qp))
    idx = list(range(6)) + keep
    assert scaled_error(mp, mf[np.ix_(idx, idx)], atol=1e-12, rtol=1e-10) <= 1.0


def test_unknown_lock_lists_presets() -> None:
    with pytest.raises(pinneck.exceptions.InputError, match="plane") as info:
        pinneck.load_model("head_neck", lock="sagittal")
    assert info.value.key == "lock"


def test_unknown_bundled_model_lists_the_bundled_ones() -> None:
    with pytest.raises(NotFoundError) as info:
        pinneck.load_model("head_nek")
    assert "head_neck" in info.value.available
    assert "head_neck_jaw" in str(info.value)


def _write(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "model.urdf"
    path.write_text(text)
    return path


@pytest.mark.parametrize("joint, axis, bad_axis, link, words", [
    # c1_head's first angle (about Z) turned into one about X: the chain reads x y z rx ry rx
    ("c1_head_rz", "0 0 1", "1 0 0", "c1_head_x", "not in the order"),
    ("c2_c1_ry", "0 1 0", "0 0.6 0.8", "c2_c1_ry", "unit X, Y or Z"),
])
def test_bad_chain_axes_are_refused(tmp_path: Path, joint: str, axis: str, bad_axis: str,
                                    link: str, words: str) -> None:
    text = seed_tables.urdf_text(with_jaw=False)
    i = text.index(f'name="{joint}"')
    j = text.index(f'<axis xyz="{axis}"/>', i)
    bad = text[:j] + f'<axis xyz="{bad_axis}"/>' + text[j + len(f'<axis xyz="{axis}"/>'):]
    with pytest.raises(ModelError) as info:
        pinneck.load_model(_write(tmp_path, bad))
    assert info.value.link == link
    assert words in str(info.value)


@pytest.mark.parametrize("mass, inertia, words", [
    ("-1.0", 'ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"', "mass must be positive"),
    ("4.38", 'ixx="0.01" ixy="0" ixz="0" iyy="-0.01" iyz="0" izz="0.01"', "positive definite"),
    ("4.38", 'ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.03"', "triangle"),
])
def test_impossible_head_inertia_names_the_link(tmp_path: Path, mass: str, inertia: str,
                                                words: str) -> None:
    text = seed_tables.urdf_text(with_jaw=False)
    head = text[text.index('<link name="head">'):]
    new_head = head.replace('<mass value="4.38"/>', f'<mass value="{mass}"/>', 1)
    old_inertia = new_head[new_head.index("<inertia "):new_head.index("/>",
                                                                      new_head.index("<inertia "))]
    new_head = new_head.replace(old_inertia, f"<inertia {inertia}", 1)
    with pytest.raises(ImpossibleInertiaError) as info:
        pinneck.load_model(_write(tmp_path, text.replace(head, new_head)))
    assert info.value.link == "head"
    assert words in str(info.value)


def test_unreadable_urdf_names_the_file(tmp_path: Path) -> None:
    path = _write(tmp_path, "<robot name='x'><link name='a'>")
    with pytest.raises(ModelError) as info:
        pinneck.load_model(path)
    assert str(path) in str(info.value)


def test_fixed_link_is_merged_into_its_parent(tmp_path: Path) -> None:
    # A 1 kg point-like helmet 0.1 m above the head's reference point, fixed to the head.
    text = seed_tables.urdf_text(with_jaw=False).replace("</robot>", """
  <joint name="head_helmet" type="fixed"><parent link="head"/><child link="helmet"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/></joint>
  <link name="helmet"><inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="1.0"/>
    <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/></inertial></link>
</robot>""")
    neck = pinneck.load_model(_write(tmp_path, text))
    assert neck.nv_neck == 48  # no new coordinates
    head_joint = neck.connection("c1_head").joint_id
    inertia = neck.model.inertias[head_joint]
    assert inertia.mass == pytest.approx(5.38)
    # Combined mass centre: (4.38 * (0.012, 0, 0.07) + 1.0 * (0, 0, 0.1)) / 5.38.
    np.testing.assert_allclose(inertia.lever, [4.38 * 0.012 / 5.38, 0.0,
                                               (4.38 * 0.07 + 0.1) / 5.38], atol=1e-12)
    assert "helmet" in [b.name for b in neck.bodies]


def test_missing_joint_lists_the_joints(head_neck: pinneck.NeckModel) -> None:
    with pytest.raises(NotFoundError) as info:
        head_neck.connection("c0_c1")
    assert "c1_head" in info.value.available
