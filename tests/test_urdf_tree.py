"""The URDF tree read without yourdfpy: the same records and the same bits as yourdfpy's."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from pinneck.checks.urdf import read_urdf_file, read_urdf_tree
from pinneck.exceptions import ModelError

URDFS = sorted((Path(__file__).parents[1] / "src" / "pinneck" / "data" / "urdf").glob("*.urdf"))


def _same(a: object, b: object) -> bool:
    """Equal arrays, to the bit (the signs of zeros too), or both None."""
    if a is None or b is None:
        return a is None and b is None
    x, y = np.asarray(a), np.asarray(b)
    return (x.shape == y.shape and np.array_equal(x, y)
            and np.array_equal(np.signbit(x), np.signbit(y)))


@pytest.mark.parametrize("path", URDFS, ids=lambda p: p.name)
def test_same_records_as_yourdfpy(path: Path) -> None:
    """Every link, inertial, visual, collision, joint and material as yourdfpy reads it."""
    theirs, ours = read_urdf_file(path, scene_graph=True), read_urdf_tree(path)
    assert (ours.robot.name, ours.base_link) == (theirs.robot.name, theirs.base_link)
    for lt, lo in zip(theirs.robot.links, ours.robot.links, strict=True):
        assert lo.name == lt.name
        assert (lo.inertial is None) == (lt.inertial is None)
        if lt.inertial is not None:
            assert _same(lo.inertial.origin, lt.inertial.origin)
            assert _same(lo.inertial.inertia, lt.inertial.inertia)
            assert lo.inertial.mass == lt.inertial.mass
        for vt, vo in zip(lt.visuals + lt.collisions, lo.visuals + lo.collisions, strict=True):
            assert _same(vo.origin, vt.origin)
            gt, go = vt.geometry, vo.geometry
            for kind in ("mesh", "box", "sphere", "cylinder"):
                assert (getattr(go, kind) is None) == (getattr(gt, kind) is None)
            if gt.mesh is not None:
                assert go.mesh.filename == gt.mesh.filename
                assert _same(go.mesh.scale, gt.mesh.scale)
            if gt.sphere is not None:
                assert go.sphere.radius == gt.sphere.radius
            material = getattr(vt, "material", None)
            if material is not None:
                assert vo.material.name == material.name
                assert _same(vo.material.color.rgba, material.color.rgba)
        np.testing.assert_allclose(ours.get_transform(lo.name, ours.base_link),
                                   theirs.get_transform(lt.name, theirs.base_link), atol=1e-15)
    for jt, jo in zip(theirs.robot.joints, ours.robot.joints, strict=True):
        assert (jo.name, jo.type, jo.parent, jo.child) == (jt.name, jt.type, jt.parent, jt.child)
        assert _same(jo.origin, jt.origin)
        assert _same(jo.axis, jt.axis)
    assert [(m.name, m.color.rgba.tolist()) for m in ours.robot.materials] == [
        (m.name, m.color.rgba.tolist()) for m in theirs.robot.materials]


def test_unknown_geometry_names_the_link(tmp_path: Path) -> None:
    path = tmp_path / "m.urdf"
    path.write_text("<robot name='r'><link name='a'><visual><geometry><cone radius='1'/>"
                    "</geometry></visual></link></robot>")
    with pytest.raises(ModelError) as info:
        read_urdf_tree(path)
    assert str(info.value) == f"{path}: line 1: link 'a': cannot be read as URDF: Unknown tag: cone"


def test_loading_a_model_imports_no_yourdfpy() -> None:
    """load_model reads the URDF without yourdfpy and trimesh (0.6-0.9 s to import)."""
    code = ("import sys, pinneck\npinneck.load_model('head_neck')\n"
            "print(sorted({'yourdfpy', 'trimesh'} & set(sys.modules)))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True)
    assert out.stdout.strip() == "[]"
