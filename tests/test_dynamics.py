"""Hybrid dynamics (prescribed torso) checked against independent computations."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

import pinneck
from pinneck.physics.dynamics import HybridDynamics, prescribed_base_aba
from pinneck.physics.excitation import AngleProfile, HalfSine, TorsoMotion, TorsoState, ZeroProfile
from pinneck.physics.simulate import NeckSystem


def _erd_urdf(relative: str) -> Path | None:
    """A URDF shipped by example-robot-data (installed under the cmeel prefix)."""
    import sysconfig

    root = Path(sysconfig.get_paths()["purelib"]) / "cmeel.prefix" / "share" / \
        "example-robot-data" / "robots"
    path = root / relative
    return path if path.is_file() else None


@pytest.mark.parametrize("robot", ["solo_description/robots/solo12.urdf",
                                   "anymal_b_simple_description/robots/anymal.urdf",
                                   "talos_data/robots/talos_reduced.urdf"])
def test_prescribed_base_path_reproduces_plain_aba(robot: str,
                                                   rng: np.random.Generator) -> None:
    """On independent free-flyer robots: prescribing the base acceleration that plain ABA
    produces must give back ABA's joint accelerations and the base wrench applied."""
    path = _erd_urdf(robot)
    if path is None:
        pytest.fail(f"example-robot-data is a dev dependency but {robot} is missing")
    model = pin.buildModelFromUrdf(str(path), pin.JointModelFreeFlyer())
    data = model.createData()
    for _ in range(3):
        q = pin.randomConfiguration(model, -np.ones(model.nq), np.ones(model.nq))
        v = rng.normal(size=model.nv)
        tau = rng.normal(size=model.nv)
        expected = pin.aba(model, data, q, v, tau).copy()
        tau2 = tau.copy()
        got = prescribed_base_aba(model, data, q, v, tau2, expected[:6]).copy()
        scale = np.max(np.abs(expected))
        assert np.max(np.abs(got - expected)) <= 1e-9 * scale
        np.testing.assert_allclose(tau2[:6], tau[:6], rtol=1e-8, atol=1e-8 * np.abs(tau).max())


def _rotating_motion() -> TorsoMotion:
    tt = np.linspace(0.0, 0.3, 31)
    return TorsoMotion(translation=(HalfSine(-150.0, 0.1), ZeroProfile(), HalfSine(30.0, 0.05)),
                       rotation=AngleProfile(tt, 0.6 * np.sin(10.0 * tt)),
                       axis=(0.3, 1.0, 0.2), driven_point=(0.0, 0.0, 0.2))


@pytest.mark.parametrize("name", ["head_neck", "head_neck_jaw"])
def test_rotating_torso_matches_mass_matrix_partition(name: str,
                                                      rng: np.random.Generator) -> None:
    """Two ABA passes vs CRBA + RNEA: M_nn a_n = tau_n - b_n, with the torso rotating fast."""
    neck = pinneck.load_model(name)
    dyn = HybridDynamics(neck)
    motion = _rotating_motion()
    for t in (0.01, 0.05, 0.12):
        st = motion.state(t)
        assert np.linalg.norm(st.v[3:]) > 1.0  # the torso really rotates here
        qn = rng.uniform(-0.2, 0.2, neck.nv_neck)
        vn = rng.normal(size=neck.nv_neck)
        tau = rng.normal(size=neck.nv_neck) * 10
        fast = dyn.accelerations(st, qn, vn, tau)
        slow = dyn.reference_accelerations(st, qn, vn, tau)
        assert np.max(np.abs(fast - slow)) <= 1e-9 * np.max(np.abs(slow))
        np.testing.assert_allclose(dyn.data.ddq[:6], st.a, atol=1e-9)


def test_translating_torso_equals_the_gravity_trick(head_neck: pinneck.NeckModel,
                                                    rng: np.random.Generator) -> None:
    """A torso with constant acceleration A and no gravity responds like a torso at rest
    under a gravity field -A (Einstein's equivalence; valid for translation only). The
    resting case is computed here with plain Pinocchio, independently of HybridDynamics."""
    accel = np.array([-120.0, 0.0, 35.0])
    moving = HybridDynamics(head_neck, gravity=False)
    q0 = np.array([0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0])
    st_moving = TorsoState(q0, np.array([3.0, 0.0, -1.0, 0.0, 0.0, 0.0]),
                           np.concatenate([accel, np.zeros(3)]))
    qn = rng.uniform(-0.2, 0.2, head_neck.nv_neck)
    vn = rng.normal(size=head_neck.nv_neck)
    tau = rng.normal(size=head_neck.nv_neck)
    a_moving = moving.accelerations(st_moving, qn, vn, tau)
    resting = pin.Model(head_neck.model)
    resting.gravity = pin.Motion(np.concatenate([-accel, np.zeros(3)]))
    data = resting.createData()
    q = np.concatenate([q0, qn])
    v = np.concatenate([np.zeros(6), vn])
    bias = pin.rnea(resting, data, q, v, np.zeros(resting.nv))[6:]
    mass = pin.crba(resting, data, q)
    mass = np.triu(mass) + np.triu(mass, 1).T
    a_resting = np.linalg.solve(mass[6:, 6:], tau - bias)
    assert np.max(np.abs(a_moving - a_resting)) <= 1e-9 * np.max(np.abs(a_resting))


@pytest.mark.parametrize("name, lock", [("head_neck", None), ("head_neck_jaw", None),
                                        ("head_neck", "plane")])
def test_upright_start_is_in_static_equilibrium(name: str, lock: str | None,
                                                tissue: pinneck.TissueSet) -> None:
    neck = pinneck.load_model(name, lock=lock)
    system = NeckSystem(neck, tissue, TorsoMotion())
    y0 = np.zeros(2 * system.n)
    residual = system(0.0, y0)[system.n:]
    assert np.max(np.abs(residual)) < 1e-6  # issue 2: residual accelerations below 1e-6
    # The preload is the weight carried: the axial force at C1-head holds the head (and jaw).
    i = neck.coordinate_names().index("c1_head.z")
    carried = sum(b.mass for b in neck.bodies if b.name in ("head", "jaw"))
    assert system.preload[i] == pytest.approx(carried * 9.80665, rel=1e-9)


def test_jacobian_matches_finite_differences(head_neck_jaw: pinneck.NeckModel,
                                             tissue: pinneck.TissueSet,
                                             rng: np.random.Generator) -> None:
    system = NeckSystem(head_neck_jaw, tissue, _rotating_motion())
    n = system.n
    y = np.concatenate([rng.uniform(-0.05, 0.05, n), rng.normal(size=n)])
    jac = system.jacobian(0.05, y)
    h = 1e-6
    fd = np.empty_like(jac)
    for k in range(2 * n):
        e = np.zeros(2 * n)
        e[k] = h
        fd[:, k] = (system(0.05, y + e) - system(0.05, y - e)) / (2 * h)
    assert np.max(np.abs(jac - fd)) <= 1e-6 * np.max(np.abs(fd))


def test_joint_loads_balance_the_tissue_forces(head_neck: pinneck.NeckModel,
                                               tissue: pinneck.TissueSet,
                                               rng: np.random.Generator) -> None:
    """With six free components, the joint wrench projected on the joint's motion subspace is
    the generalized tissue force (S^T f = tau)."""
    system = NeckSystem(head_neck, tissue, _rotating_motion())
    n = system.n
    qn = rng.uniform(-0.1, 0.1, n)
    vn = rng.normal(size=n)
    st = system.motion.state(0.05)
    an = system.accelerations(0.05, qn, vn)
    dyn = system.dynamics
    loads = dyn.joint_loads(st, qn, vn, an)
    tau = system.tissue_forces(qn, vn)
    for c, load in zip(head_neck.connections, loads, strict=True):
        jdata = dyn.data.joints[c.joint_id]
        placement_rot = dyn.model.jointPlacements[c.joint_id].rotation
        rot = placement_rot.T @ dyn.data.liMi[c.joint_id].rotation  # child -> joint frame
        f_child = np.concatenate([rot.T @ load[:3], rot.T @ load[3:]])
        generalized = jdata.S.T @ f_child
        np.testing.assert_allclose(generalized, tau[c.v_slice], rtol=1e-8,
                                   atol=1e-8 * np.abs(tau).max())


def _quiet_tissue(damped: bool) -> pinneck.TissueSet:
    # Softer than the bundled set so that a tight-tolerance run of 0.25 s stays cheap; the
    # stops are still crossed (k1 > 0) to exercise the nonlinear branch.
    c = 1.0 if damped else 0.0
    comp_t = dict(k0=2.0e3, k1=2.0e6, c0=5.0 * c, c1=0.0, xmin=-0.001, xmax=0.001)
    comp_r = dict(k0=20.0, k1=500.0, c0=0.05 * c, c1=0.0, xmin=-0.05, xmax=0.05)
    return pinneck.physics.tissue.tissue_from_dict({
        "tissue": {"name": "energy", "unloading": "elastic"},
        "defaults": {**{k: comp_t for k in ("x", "y", "z")},
                     **{k: comp_r for k in ("rx", "ry", "rz")}},
        "joints": {"head_jaw": {"ry": {**comp_r, "xmin": -0.3, "xmax": 0.3}}},
    })


def _potential(x: np.ndarray, p: pinneck.physics.tissue.StopLawArrays) -> np.ndarray:
    """Closed-form potential of the elastic stop law (xmin <= 0 <= xmax): V' = -F, so
    V = k0 x²/2 ± k1 [(x³ - xs³)/3 - xs (x² - xs²)/2] beyond a stop xs (+ for xmax, - for
    xmin, where the excess is xs - x)."""
    v = 0.5 * p.k0 * x**2
    for xs, beyond, sign in ((p.xmax, x > p.xmax, 1.0), (p.xmin, x < p.xmin, -1.0)):
        extra = sign * p.k1 * ((x**3 - xs**3) / 3.0 - xs * (x**2 - xs**2) / 2.0)
        v = v + np.where(beyond, extra, 0.0)
    return v


@pytest.mark.parametrize("name", ["head_neck", "head_neck_jaw"])
def test_energy_is_conserved_without_damping(name: str, rng: np.random.Generator) -> None:
    """Damping off, gravity off, torso at rest, an initial velocity: kinetic + tissue
    potential energy stays constant (relative drift < 1e-6 over 0.25 s, issue 2)."""
    neck = pinneck.load_model(name)
    tissue = _quiet_tissue(damped=False)
    v0 = rng.normal(size=neck.nv_neck) * 0.5
    opts = pinneck.IntegrationOptions(t_end=0.25, rtol=1e-11, atol=1e-13, method="DOP853",
                                      dt_out=0.01)
    res = pinneck.simulate(neck, tissue, TorsoMotion(), options=opts, gravity=False,
                           initial_velocity=v0)
    params = tissue.arrays_for(neck)
    energy = _energy_history(neck, tissue, res)
    q_hist = np.array([res[f"{j}.q.{c}"] for j, c in (nm.split(".")
                                                      for nm in neck.coordinate_names())])
    assert np.abs(q_hist).max() > 0  # it moved
    assert (np.abs(q_hist) > np.abs(params.xmax)[:, None]).any()  # the stops were reached
    drift = np.max(np.abs(energy - energy[0])) / energy[0]
    assert drift < 1e-6, drift


def _energy_history(neck: pinneck.NeckModel, tissue: pinneck.TissueSet,
                    res: pinneck.Result) -> np.ndarray:
    params = tissue.arrays_for(neck)
    data = neck.model.createData()
    names = [nm.split(".") for nm in neck.coordinate_names()]
    energy = []
    for i in range(res.time_s.size):
        qn = np.array([res[f"{j}.q.{c}"][i] for j, c in names])
        vn = np.array([res[f"{j}.qd.{c}"][i] for j, c in names])
        q = np.concatenate([[0, 0, 0, 0, 0, 0, 1.0], qn])
        v = np.concatenate([np.zeros(6), vn])
        energy.append(pin.computeKineticEnergy(neck.model, data, q, v)
                      + _potential(qn, params).sum())
    return np.array(energy)


def _free_energy_run(neck: pinneck.NeckModel, tissue: pinneck.TissueSet,
                     rng: np.random.Generator, *, method: str, rtol: float) -> np.ndarray:
    """Gravity off, torso at rest, a random initial velocity, 0.1 s: the total energy
    (kinetic + elastic-branch potential) at every 5 ms output [J]."""
    v0 = rng.normal(size=neck.nv_neck) * 0.5
    opts = pinneck.IntegrationOptions(t_end=0.1, rtol=rtol, atol=rtol * 1e-2, method=method,
                                      dt_out=0.005)
    res = pinneck.simulate(neck, tissue, TorsoMotion(), options=opts, gravity=False,
                           initial_velocity=v0)
    return _energy_history(neck, tissue, res)


def test_damping_dissipates(head_neck: pinneck.NeckModel, rng: np.random.Generator) -> None:
    """With dampers on, the total energy never increases (passivity) and does decrease."""
    energy = _free_energy_run(head_neck, _quiet_tissue(damped=True), rng, method="BDF",
                              rtol=1e-9)
    assert np.all(np.diff(energy) <= 1e-7 * energy[0])
    assert energy[-1] < 0.9 * energy[0]


def test_smooth_zero_unloading_dissipates(rng: np.random.Generator,
                                          monkeypatch: pytest.MonkeyPatch) -> None:
    """SMOOTH_ZERO with the dampers off: kinetic + elastic-branch potential energy never
    increases (dE/dt = x' F_elastic (w - 1) <= 0 beyond a stop moving back, 0 elsewhere) and
    does decrease once the stops are crossed. True for any band; a wide one (5 rad/s,
    0.1 m/s) keeps this explicit tight-tolerance run short."""
    from dataclasses import replace

    from pinneck.physics.tissue import Unloading
    from pinneck.physics.tissue.law import SMOOTH_ZERO_BAND

    monkeypatch.setitem(SMOOTH_ZERO_BAND, "rotation", 5.0)
    monkeypatch.setitem(SMOOTH_ZERO_BAND, "translation", 0.1)

    tissue = replace(_quiet_tissue(damped=False), unloading=Unloading.SMOOTH_ZERO)
    energy = _free_energy_run(pinneck.load_model("head_neck", lock="plane"), tissue, rng,
                              method="DOP853", rtol=1e-10)
    assert np.all(np.diff(energy) <= 1e-8 * energy[0])
    assert energy[-1] < (1 - 1e-3) * energy[0]
