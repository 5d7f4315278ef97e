"""The bundled URDFs are the seed's tables (Tables 11.1.1-11.1.4, section 11.2.2)."""

from __future__ import annotations

from importlib.resources import files
from pathlib import Path

import numpy as np
import pytest

import pinneck
from pinneck.exceptions import ImpossibleInertiaError
from pinneck.occupant import seed_tables

URDF_DIR = Path(str(files("pinneck") / "data" / "urdf"))


@pytest.mark.parametrize("with_jaw, name", [(False, "head_neck"), (True, "head_neck_jaw")])
def test_shipped_urdf_matches_the_tables(with_jaw: bool, name: str) -> None:
    # The shipped file must be exactly what `python -m pinneck.occupant.seed_tables` writes.
    assert (URDF_DIR / f"{name}.urdf").read_text() == seed_tables.urdf_text(with_jaw=with_jaw)


def test_shipped_meshes_match_the_generator() -> None:
    for mesh, text in seed_tables.mesh_objs().items():
        assert (URDF_DIR / "meshes" / f"{mesh}.obj").read_text() == text


def test_masses_and_total_mass(head_neck: pinneck.NeckModel) -> None:
    # Table 11.1.1: 49.14 + 7 x 0.25 + 4.38 = 55.27 kg.
    masses = {b.name: b.mass for b in head_neck.bodies}
    assert masses["torso"] == pytest.approx(49.14)
    assert masses["head"] == pytest.approx(4.38)
    assert sum(masses.values()) == pytest.approx(55.27)


def test_head_reference_point_height(head_neck: pinneck.NeckModel) -> None:
    # Table 11.1.3: the head's reference point (the occipital condyle) is
    # 0.20 + 0.015 + 0.013 + 0.013 + 0.014 + 0.014 + 0.017 + 0.018 = 0.304 m above the torso's.
    import pinocchio as pin

    data = head_neck.model.createData()
    pin.framesForwardKinematics(head_neck.model, data, pin.neutral(head_neck.model))
    oc = data.oMf[head_neck.points["oc"]].translation
    np.testing.assert_allclose(oc, [0.0, 0.0, 0.304], atol=1e-12)


def test_jaw_is_a_twentieth_of_the_head(head_neck_jaw: pinneck.NeckModel) -> None:
    jaw = head_neck_jaw.body("jaw")
    assert jaw.mass == pytest.approx(4.38 / 20)  # seed 11.2.2: 1/20 of the head
    assert jaw.com_local == pytest.approx((0.076, 0.0, -0.076))  # seed Figure 11.2.2
    assert seed_tables.JAW_MASS_SEED_FORCE == pytest.approx(42.1 / (14.7 * 9.80665), rel=2e-3)


def test_c5_correction_is_the_minimal_physical_one() -> None:
    c5 = next(s for s in seed_tables.SEGMENTS if s.name == "c5")
    ixx, iyy, izz = c5.inertia
    assert izz == pytest.approx(ixx + iyy)  # triangle inequality holds with equality
    assert seed_tables.C5_IZZ_SEED > ixx + iyy  # the seed's value violates it


def test_the_seeds_c5_inertia_is_refused(tmp_path: Path) -> None:
    text = seed_tables.urdf_text(with_jaw=False)
    bad = text.replace('izz="0.0004"', 'izz="0.00041"', 1)
    assert bad != text
    path = tmp_path / "seed_c5.urdf"
    path.write_text(bad)
    with pytest.raises(ImpossibleInertiaError) as info:
        pinneck.load_model(path)
    assert info.value.link == "c5"
    assert "triangle inequality" in str(info.value)
    assert str(path) in str(info.value)
