"""Whole runs: invariants over models, convergence, divergence, results on disk."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

import pinneck
from pinneck.exceptions import InputError, IntegrationError, NotFoundError
from pinneck.physics import cvode
from pinneck.physics.excitation import HalfSine, TorsoMotion, ZeroProfile

SLED = TorsoMotion(translation=(HalfSine(-100.0, 0.06), ZeroProfile(), ZeroProfile()))
QUICK = pinneck.IntegrationOptions(t_end=0.08, rtol=1e-5, atol=1e-7, method="BDF",
                                   dt_out=0.002)


@pytest.fixture(scope="module")
def plane_run(tissue: pinneck.TissueSet) -> pinneck.Result:
    return pinneck.simulate(pinneck.load_model("head_neck", lock="plane"), tissue, SLED,
                            options=QUICK)


@pytest.mark.parametrize("name, lock", [("head_neck", None), ("head_neck_jaw", None),
                                        ("head_neck", "plane"), ("head_neck_jaw", "plane"),
                                        ("head_neck", "translations")])
def test_every_model_gives_finite_deterministic_output(name: str, lock: str | None,
                                                       tissue: pinneck.TissueSet) -> None:
    neck = pinneck.load_model(name, lock=lock)
    r1 = pinneck.simulate(neck, tissue, SLED, options=QUICK)
    r2 = pinneck.simulate(neck, tissue, SLED, options=QUICK)
    assert r1.time_s.shape == (41,)
    for key, values in r1.channels.items():
        assert np.all(np.isfinite(values)), key
        np.testing.assert_array_equal(values, r2[key], err_msg=key)  # deterministic
    # No shared buffers between channels (Pinocchio reuses its data between steps).
    arrays = list(r1.channels.values())
    assert not any(np.shares_memory(arrays[0], a) for a in arrays[1:])
    # The head flexes forward under a frontal deceleration.
    assert r1["head.rot.y"].max() > 0.05
    if lock == "plane":
        assert np.all(r1["head.rot.x"] == 0.0) and np.all(r1["c1_head.q.y"] == 0.0)


def test_plane_lock_matches_the_symmetric_3d_response(tissue: pinneck.TissueSet,
                                                      plane_run: pinneck.Result) -> None:
    """A sagittal pulse on the symmetric 3-D model keeps it in the plane, so the plane model
    must give the same response (up to integration tolerance)."""
    full = pinneck.simulate(pinneck.load_model("head_neck"), tissue, SLED, options=QUICK)
    np.testing.assert_allclose(full["head.rot.y"], plane_run["head.rot.y"], atol=1e-4)
    assert np.max(np.abs(full["head.rot.x"])) < 1e-8


def test_head_rotation_converges_as_rtol_tightens(tissue: pinneck.TissueSet) -> None:
    neck = pinneck.load_model("head_neck", lock="plane")

    def peak(rtol: float) -> np.ndarray:
        opts = pinneck.IntegrationOptions(t_end=0.08, rtol=rtol, atol=rtol * 1e-2,
                                          method="BDF", dt_out=0.002)
        return pinneck.simulate(neck, tissue, SLED, options=opts)["head.rot.y"]

    ref = peak(1e-10)
    errors = [np.max(np.abs(peak(r) - ref)) for r in (1e-3, 1e-5, 1e-7)]
    assert errors[0] > errors[1] > errors[2]
    assert errors[2] < 1e-6 * np.max(np.abs(ref)) + 1e-9


def test_method_choice_does_not_change_the_answer(tissue: pinneck.TissueSet,
                                                  plane_run: pinneck.Result) -> None:
    neck = pinneck.load_model("head_neck", lock="plane")
    opts = pinneck.IntegrationOptions(t_end=0.08, rtol=1e-5, atol=1e-7, method="Radau",
                                      dt_out=0.002)
    other = pinneck.simulate(neck, tissue, SLED, options=opts)
    np.testing.assert_allclose(other["head.rot.y"], plane_run["head.rot.y"], atol=2e-4)


def test_kinematic_channels_are_consistent(plane_run: pinneck.Result) -> None:
    """vel is d(pos)/dt and acc is d(vel)/dt (central differences of the sampled output)."""
    t = plane_run.time_s
    for q_from, q_to in (("pos", "vel"), ("vel", "acc"), ("rot", "angvel"),
                         ("angvel", "angacc")):
        axis = "y" if q_from in ("rot", "angvel") else "x"
        x = plane_run[f"head.{q_from}.{axis}"]
        dx = np.gradient(x, t)
        ref = plane_run[f"head.{q_to}.{axis}"]
        assert np.max(np.abs(dx[2:-2] - ref[2:-2])) < 0.05 * np.max(np.abs(ref)) + 1e-9


@pytest.mark.parametrize("method", [
    "RK45", "CORE", pytest.param("CVODE", marks=pytest.mark.skipif(
        not cvode.available(), reason="scikit-sundae not installed"))])
def test_divergence_stops_with_time_and_joint(method: str) -> None:
    """A neck with no tissue at all under gravity and no preload collapses: the run must stop
    with a message naming the time and the joint, not return NaNs (solve_ivp's event, and
    CVODE's root finding, :mod:`pinneck.physics.cvode`, and the compiled core's,
    :mod:`pinneck.physics.core`)."""
    limp = pinneck.physics.tissue.tissue_from_dict({"defaults": {
        c: dict(k0=0.0, k1=0.0, c0=0.0, c1=0.0, xmin=-1.0, xmax=1.0)
        for c in ("x", "y", "z", "rx", "ry", "rz")}}, source="limp.toml")
    neck = pinneck.load_model("head_neck", lock="plane")
    with pytest.raises(IntegrationError) as info:
        pinneck.simulate(neck, limp, TorsoMotion(), options=pinneck.IntegrationOptions(
            t_end=1.0, method=method), preload=False)
    err = info.value
    assert 0.0 < err.time < 1.0
    assert err.joint in [c.name for c in neck.connections]
    assert "t = " in str(err) and err.joint in str(err)


@pytest.mark.parametrize("kwargs, key", [
    (dict(t_end=-1.0), "t_end"), (dict(rtol=0.0), "rtol"), (dict(method="Euler"), "method"),
    (dict(dt_out=1.0, t_end=0.1), "dt_out"), (dict(atol=float("nan")), "atol"),
])
def test_bad_integration_options(kwargs: dict, key: str) -> None:
    with pytest.raises(InputError) as info:
        pinneck.IntegrationOptions(**kwargs)
    assert info.value.key == key


def test_bad_initial_velocity_shape(tissue: pinneck.TissueSet) -> None:
    neck = pinneck.load_model("head_neck", lock="plane")
    with pytest.raises(InputError, match=r"shape \(24,\)"):
        pinneck.simulate(neck, tissue, SLED, options=QUICK, initial_velocity=np.zeros(3))


def test_save_and_load_round_trip(plane_run: pinneck.Result, tmp_path: Path) -> None:
    out = plane_run.save(tmp_path / "run")
    assert sorted(p.name for p in out.iterdir()) == ["channels.csv", "channels_high_rate.csv",
                                                    "meshes", "meta.json", "model.urdf"]
    header = (out / "channels.csv").read_text().splitlines()[0].split(",")
    assert header[0] == "time_s"
    for name in ("head.acc.x", "head.angacc.y", "head.rot.y", "c1_head.q.ry",
                 "c1_head.force.z", "t1.acc.x", "oc.pos.z", "head_rel_torso.rot.y"):
        assert name in header
    meta = json.loads((out / "meta.json").read_text())
    assert meta["pinneck_version"] == pinneck.__version__
    assert meta["model"]["nv_neck"] == 24
    assert meta["integration"]["method"] == "BDF"
    again = pinneck.Result.load(out)
    np.testing.assert_allclose(again["head.rot.y"], plane_run["head.rot.y"], rtol=1e-9,
                               atol=1e-12)
    assert not list(out.glob(".*.tmp"))  # atomic writes leave no temp files
    df = plane_run.to_dataframe()
    assert list(df.columns[:2]) == ["time_s", plane_run.names[0]]


def test_unknown_channel_lists_similar_ones(plane_run: pinneck.Result) -> None:
    with pytest.raises(NotFoundError) as info:
        plane_run["head.rotation.y"]
    assert "head.rot.y" in info.value.available


def test_loading_a_folder_without_results(tmp_path: Path) -> None:
    with pytest.raises(NotFoundError, match="channels.csv"):
        pinneck.Result.load(tmp_path)
