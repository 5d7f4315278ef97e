"""The lumped postural muscles (pinneck.physics.muscles): forces, derivatives, energy, errors."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pinocchio as pin
import pytest

import pinneck
from pinneck.physics.excitation import HalfSine, TorsoMotion, ZeroProfile
from pinneck.physics.muscles import MuscleForces, MuscleParams, muscles_from_dict
from pinneck.physics.simulate import NeckSystem
from references import assert_error_names
from test_dynamics import _energy_history, _quiet_tissue, _rotating_motion

LWA = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
MUSCLES = MuscleParams(kp=400.0, kd=15.0, max_moment=30.0, axes=("x", "y", "z"))


def _random_state(neck: pinneck.NeckModel, rng: np.random.Generator, *, spread: float = 0.2,
                  rate: float = 1.0) -> tuple[np.ndarray, np.ndarray]:
    """A seeded state: torso anywhere (unit quaternion), neck coordinates uniform in
    ±spread [m, rad], every rate normal with sd ``rate`` [m/s, rad/s]."""
    q = pin.neutral(neck.model)
    q[:3] = rng.uniform(-0.2, 0.2, 3)
    quat = rng.normal(size=4)
    q[3:7] = quat / np.linalg.norm(quat)
    q[7:] = rng.uniform(-spread, spread, neck.model.nq - 7)
    return q, rng.normal(size=neck.model.nv) * rate


@pytest.mark.parametrize("name", ["head_neck", "head_neck_jaw"])
def test_generalized_forces_equal_an_external_couple_in_aba(name: str, rng: np.random.Generator,
                                                            request: pytest.FixtureRequest
                                                            ) -> None:
    """J_w^T M on the neck coordinates is the muscles' couple: Pinocchio's ABA with the couple
    as external forces (+M on the head's joint, -M on the torso's, each in its joint's LOCAL
    frame) gives the same accelerations, all 6 + n of them, to 1e-9 relative. The jaw's
    coordinate, which does not support the head, gets no force from it."""
    head_neck = request.getfixturevalue(name)
    model, data = head_neck.model, head_neck.model.createData()
    head = head_neck.body("head").frame_id
    muscles = MuscleForces(model, head, pin.neutral(model)[:7], MUSCLES)
    for _ in range(3):
        q, v = _random_state(head_neck, rng)
        m_world = muscles.moment(q[:7], v[:6], q[7:], v[6:])
        assert np.abs(m_world).max() > 1.0  # a real load, not a zero
        tau_neck = muscles.forces(q[:7], v[:6], q[7:], v[6:])
        tau = np.concatenate([np.zeros(6), tau_neck])
        pin.framesForwardKinematics(model, data, q)
        # The couple's share on the torso's 6 coordinates: J_head^T M - J_torso^T M there.
        jh = pin.getFrameJacobian(model, data, head, LWA)[3:]
        jt = pin.getJointJacobian(model, data, 1, LWA)[3:]
        tau[:6] = (jh.T @ m_world - jt.T @ m_world)[:6]
        a_tau = pin.aba(model, data, q, v, tau).copy()
        fext = [pin.Force.Zero() for _ in range(model.njoints)]
        hj = model.frames[head].parentJoint
        pin.forwardKinematics(model, data, q)
        fext[hj] = pin.Force(np.zeros(3), data.oMi[hj].rotation.T @ m_world)
        fext[1] = pin.Force(np.zeros(3), -(data.oMi[1].rotation.T @ m_world))
        a_ext = pin.aba(model, data, q, v, np.zeros(model.nv), fext).copy()
        np.testing.assert_allclose(a_tau, a_ext, rtol=0, atol=1e-9 * np.abs(a_ext).max())


def test_derivatives_match_finite_differences(head_neck: pinneck.NeckModel,
                                              rng: np.random.Generator) -> None:
    """d/dv is exact anywhere; d/dq is exact at the upright reference at rest. Central
    differences, step 1e-6: truncation error ~1e-12 relative, rounding ~1e-16 x |F| / h
    (|F| <= 30 N·m: ~3e-9 absolute, hence the 1e-8 floor). The state is drawn near upright
    with moderate rates so that the tanh is not saturated (its slope is what is tested)."""
    model = head_neck.model
    muscles = MuscleForces(model, head_neck.body("head").frame_id, pin.neutral(model)[:7],
                           MUSCLES)
    tq, tv = pin.neutral(model)[:7], np.zeros(6)
    n = head_neck.nv_neck
    q, v = _random_state(head_neck, rng, spread=0.02, rate=0.2)
    states = [(q[7:], v[6:], "dv"), (np.zeros(n), np.zeros(n), "both")]
    h = 1e-6
    for qn, vn, which in states:
        _, dq, dv = muscles.derivatives(tq, tv, qn, vn)
        fd_v = np.column_stack([(muscles.forces(tq, tv, qn, vn + h * e)
                                 - muscles.forces(tq, tv, qn, vn - h * e)) / (2 * h)
                                for e in np.eye(n)])
        assert np.abs(fd_v).max() > 1.0  # not saturated: a real slope [N·m·s/rad]
        np.testing.assert_allclose(dv, fd_v, rtol=0, atol=1e-6 * np.abs(fd_v).max() + 1e-8)
        if which == "both":
            fd_q = np.column_stack([(muscles.forces(tq, tv, qn + h * e, vn)
                                     - muscles.forces(tq, tv, qn - h * e, vn)) / (2 * h)
                                    for e in np.eye(n)])
            np.testing.assert_allclose(dq, fd_q, rtol=0,
                                       atol=1e-6 * np.abs(fd_q).max() + 1e-8)


def test_zero_gains_give_the_passive_run(tissue: pinneck.TissueSet) -> None:
    """kp = kd = 0: the muscles exert nothing, and the run equals the passive one."""
    neck = pinneck.load_model("head_neck", lock="plane")
    motion = TorsoMotion(translation=(HalfSine(-100.0, 0.1), ZeroProfile(), ZeroProfile()))
    opts = pinneck.IntegrationOptions(t_end=0.15, rtol=1e-6, atol=1e-8)
    passive = pinneck.simulate(neck, tissue, motion, options=opts)
    idle = pinneck.simulate(neck, replace(tissue, muscles=MuscleParams(0.0, 0.0, 10.0)),
                            motion, options=opts)
    assert np.abs(idle["muscles.moment.y"]).max() == 0.0
    np.testing.assert_allclose(idle["head.rot.y"], passive["head.rot.y"], rtol=1e-12,
                               atol=1e-15)


def test_muscles_hold_the_head_back_and_saturate(tissue: pinneck.TissueSet) -> None:
    """A frontal pulse: the muscles' moment is extension (negative about Y) while the head
    flexes, it never exceeds the strength, it reaches it under a hard pulse, and the head
    flexes less than without muscles."""
    neck = pinneck.load_model("head_neck", lock="plane")
    motion = TorsoMotion(translation=(HalfSine(-150.0, 0.1), ZeroProfile(), ZeroProfile()))
    opts = pinneck.IntegrationOptions(t_end=0.15, rtol=1e-6, atol=1e-8)
    strong = replace(tissue, muscles=MuscleParams(kp=500.0, kd=10.0, max_moment=8.0))
    res = pinneck.simulate(neck, strong, motion, options=opts)
    passive = pinneck.simulate(neck, tissue, motion, options=opts)
    moment = res["muscles.moment.y"]
    assert np.abs(moment).max() <= 8.0 * (1 + 1e-12)
    assert moment.min() < -0.99 * 8.0
    assert res["head.rot.y"].max() < passive["head.rot.y"].max()


def _muscle_energy_run(kd: float, rng: np.random.Generator, *, t_end: float, rtol: float,
                       dt_out: float) -> tuple[np.ndarray, np.ndarray, MuscleParams]:
    """Undamped tissue, gravity off, torso at rest, sagittal plane, a random initial velocity:
    the head pitch θ [rad] and the total energy [J], kinetic + tissue + the muscles' kp
    potential (M_max²/kp) ln cosh(kp θ / M_max)."""
    neck = pinneck.load_model("head_neck", lock="plane")
    muscles = MuscleParams(kp=60.0, kd=kd, max_moment=2.0)
    tissue = replace(_quiet_tissue(damped=False), muscles=muscles)
    v0 = rng.normal(size=neck.nv_neck) * 0.5
    opts = pinneck.IntegrationOptions(t_end=t_end, rtol=rtol, atol=rtol * 1e-2,
                                      method="DOP853", dt_out=dt_out)
    res = pinneck.simulate(neck, tissue, TorsoMotion(), options=opts, gravity=False,
                           initial_velocity=v0)
    theta = res["head.rot.y"]
    m = muscles.max_moment
    energy = (_energy_history(neck, tissue, res)
              + m * m / muscles.kp * np.log(np.cosh(muscles.kp * theta / m)))
    return theta, energy, muscles


def test_energy_is_conserved_with_the_muscle_spring(rng: np.random.Generator) -> None:
    """kd = 0 and no tissue damping: the kp term is conservative in the sagittal plane, and
    the total energy stays constant (relative drift < 1e-6 over 0.25 s, DOP853 rtol 1e-11)."""
    theta, energy, muscles = _muscle_energy_run(0.0, rng, t_end=0.25, rtol=1e-11, dt_out=0.01)
    assert np.abs(theta).max() * muscles.kp > muscles.max_moment  # into the saturation
    drift = np.max(np.abs(energy - energy[0])) / energy[0]
    assert drift < 1e-6, drift


def test_muscle_damping_dissipates(rng: np.random.Generator) -> None:
    """kd > 0 (tissue undamped): total energy never increases, and it decreases by far more
    (> 1e-3 relative) than the conservative run's drift (< 1e-6)."""
    _, energy, _ = _muscle_energy_run(5.0, rng, t_end=0.1, rtol=1e-10, dt_out=0.005)
    assert np.all(np.diff(energy) <= 1e-8 * energy[0])
    assert energy[-1] < (1 - 1e-3) * energy[0]


def test_the_rhs_hot_path_includes_the_muscles(rng: np.random.Generator) -> None:
    """NeckSystem.__call__ (buffered hot path) equals accelerations() (tissue + muscles via
    the plain two-pass ABA) with a rotating torso."""
    neck = pinneck.load_model("head_neck")
    tissue = replace(pinneck.load_tissue("placeholder"), muscles=MUSCLES)
    motion = _rotating_motion()
    system = NeckSystem(neck, tissue, motion)
    n = system.n
    y = np.concatenate([rng.normal(size=n) * 0.02, rng.normal(size=n)])
    t = 0.04
    ref = system.accelerations(t, y[:n], y[n:])
    assert np.abs(system.muscle_forces(t, y[:n], y[n:])).max() > 1.0
    np.testing.assert_allclose(system(t, y)[n:], ref, rtol=0, atol=1e-10 * np.abs(ref).max())


@pytest.mark.parametrize(("table", "key", "allowed"), [
    ({"kd": 1.0, "max_moment": 5.0}, "muscles.kp", "a number in N·m/rad (missing)"),
    ({"kp": -1.0, "kd": 1.0, "max_moment": 5.0}, "muscles.kp", "a non-negative number"),
    ({"kp": 1.0, "kd": 1.0, "max_moment": 0.0}, "muscles.max_moment", "a positive number"),
    ({"kp": 1.0, "kd": "x", "max_moment": 5.0}, "muscles.kd", "a finite number in N·m·s/rad"),
    ({"kp": 1.0, "kd": 1.0, "max_moment": 5.0, "axes": ["q"]}, "muscles.axes",
     "distinct axes among x, y, z"),
    ({"kp": 1.0, "kd": 1.0, "max_moment": 5.0, "gain": 2.0}, "muscles.gain",
     "keys kp, kd, max_moment, axes, source"),
])
def test_bad_muscle_tables_name_the_key(table: dict, key: str, allowed: str) -> None:
    assert_error_names(lambda: muscles_from_dict(table, "my_tissue.toml"), key=key, allowed=allowed,
                       file="my_tissue.toml")


def test_tissue_file_round_trip_keeps_the_muscles(tmp_path) -> None:
    tissue = replace(pinneck.load_tissue("placeholder"),
                     muscles=MuscleParams(1.5, 2.5, 3.5, ("y", "x"), 'a "quoted" source'))
    path = tmp_path / "t.toml"
    path.write_text(tissue.to_toml())
    assert pinneck.load_tissue(path).muscles == tissue.muscles
