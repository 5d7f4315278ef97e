"""The head contacts in the full model: forces, placement, carriers, the seat, the scenario."""

from __future__ import annotations

import copy
import math
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

import pinneck
from pinneck.exceptions import InputError
from pinneck.io.tomlfile import read_toml
from pinneck.occupant.scaling import ScaleFactors, scale_urdf
from pinneck.occupant.seed_tables import HEAD_RADIUS
from pinneck.physics.contact import ContactModel
from pinneck.physics.contact.geometry import head_spheres
from pinneck.physics.contact.whiplash import case
from pinneck.physics.scenario import load_scenario, scenario_from_dict
from pinneck.physics.simulate import NeckSystem

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
REAR = EXAMPLES / "rear_16kmh_head_restraint.toml"
SEAT = {"pivot": [-0.10, 0.0, -0.30], "stiffness": 8000.0, "yield_moment": 1500.0,
        "hardening": 500.0, "damping": 50.0, "inertia": 2.0}


@pytest.fixture(scope="module")
def rear() -> dict:
    return read_toml(REAR, source="scenario", key="file")


def _scenario(data: dict) -> pinneck.Scenario:
    return scenario_from_dict(data, source=str(REAR), base=EXAMPLES)


def _short(data: dict, t_end: float = 0.12) -> dict:
    data = copy.deepcopy(data)
    data["integration"] = {**data["integration"], "t_end": t_end}
    return data


def _system(sc: pinneck.Scenario) -> tuple[NeckSystem, ContactModel]:
    system = NeckSystem(sc.model, sc.tissue, sc.motion, gravity=sc.gravity)
    assert sc.contacts is not None
    return system, ContactModel(system, sc.contacts)


@pytest.mark.parametrize("seated", [False, True])
def test_contact_forces_in_the_equations_agree_with_rnea_and_fext(rear: dict, seated: bool,
                                                                  rng: np.random.Generator
                                                                  ) -> None:
    # Two formulations: pinneck adds J_p^T F to the neck's generalized forces (and solves the
    # seat through the articulated-body inertia); Pinocchio's RNEA takes F as an external
    # force on the head. For the accelerations found, RNEA with fext must return the tissue
    # forces on the neck and, with a seat, a torso wrench that balances the seat's equation
    # I_s θ'' + S^T f = Q.
    data = case(rear, backset=-0.01, height=0.0, seat=SEAT if seated else None)
    system, contacts = _system(_scenario(data))
    n = system.n
    y = np.concatenate([rng.normal(0, 0.02, n), rng.normal(0, 0.2, n), np.zeros(contacts.m)])
    y[2 * n] = 0.002
    if seated:
        y[2 * n + 1:2 * n + 3] = (0.05, 0.5)
    t = 0.03
    rates = contacts.rates(t, y)
    an = rates[n:2 * n]
    torso = contacts.torso_state(t, y)
    tau_c, states = contacts.evaluate(t, torso, y[:n], y[n:2 * n], y[2 * n:])
    assert states[0].fn > 100.0  # in contact
    tau = system.tissue_forces(y[:n], y[n:2 * n])
    if system.muscles is not None:  # times the reflex activation a(t) (pinneck.physics.activation)
        act = 1.0 if system.activation is None else system.activation(t)
        tau = tau + act * system.muscles.forces(torso.q, torso.v, y[:n], y[n:2 * n])
    model = system.dynamics.model
    d = model.createData()
    q = np.concatenate([torso.q, y[:n]])
    v = np.concatenate([torso.v, y[n:2 * n]])
    full = pin.rnea(model, d, q, v, np.concatenate([torso.a, an]), contacts.fext(states))
    np.testing.assert_allclose(full[6:], tau, rtol=1e-8, atol=1e-8 * np.abs(tau).max())
    if seated:
        seat = contacts.seat
        assert seat is not None
        _, s_vec = contacts.torso(t, y[2 * n:])
        theta_dd = rates[2 * n + 2]
        pivot = np.asarray(seat.pivot) + contacts._sled(t)[0]
        q_moment = (-seat.moment(0.05, 0.0)[0] - seat.damping * 0.5 + contacts._seat_preload
                    + float(np.cross(states[0].point - pivot, states[0].force)[1]))
        assert seat.inertia * theta_dd + s_vec @ full[:6] == pytest.approx(q_moment, rel=1e-8)
    assert np.abs(tau_c).max() > 1.0


@pytest.mark.parametrize("backset,height", [(0.04, 0.0), (0.0, -0.05), (0.1, 0.02)])
def test_the_head_restraint_is_placed_by_backset_and_height(rear: dict, backset: float,
                                                            height: float) -> None:
    sc = _scenario(case(rear, backset=backset, height=height))
    system, contacts = _system(sc)
    surface = sc.contacts.surfaces[0]  # type: ignore[union-attr]
    centre = contacts.centre0[surface.name]
    # the head's contact sphere at t = 0: the mass centre of the upright head, radius 0.085
    head = pinneck.load_model("head_neck").body("head")
    data = system.dynamics.model.createData()
    pin.framesForwardKinematics(system.dynamics.model, data,
                                pin.neutral(system.dynamics.model))
    com = data.oMf[head.com_frame_id].translation
    assert centre[0] + surface.size[0] / 2 == pytest.approx(com[0] - HEAD_RADIUS - backset)
    assert centre[2] + surface.size[2] / 2 == pytest.approx(com[2] + HEAD_RADIUS + height)


def test_the_head_restraint_moves_with_the_sled_not_with_t1() -> None:
    # The default NBDL run: the torso is driven at T1, which also rotates; a restraint on the
    # sled translates with the driven point and does not rotate.
    data = read_toml(EXAMPLES / "nbdl_15g_frontal.toml", source="scenario", key="file")
    rear = read_toml(REAR, source="scenario", key="file")
    data["contacts"] = copy.deepcopy(rear["contacts"])
    data["contacts"]["surface"][0]["backset"] = 0.3  # far: no contact
    data["integration"] = {**data["integration"], "t_end": 0.15}
    res = scenario_from_dict(data, source=str(EXAMPLES / "x.toml"), base=EXAMPLES).run()
    x = res["head_restraint.surface_pos.x"]
    np.testing.assert_allclose(x - x[0], res["t1.pos.x"] - res["t1.pos.x"][0], atol=1e-9)
    assert np.all(res["head_restraint.surface_rot.y"] == 0.0)
    assert abs(res["torso.rot.y"]).max() > math.radians(5)


def test_no_contact_force_when_apart_and_the_run_is_the_run_without(rear: dict) -> None:
    far = _scenario(_short(case(rear, backset=0.3, height=0.0))).run()
    none = _scenario(_short(case(rear, restraint=False))).run()
    assert np.all(far["head_restraint.contact_force.magnitude"] == 0.0)
    assert far["head_restraint.penetration.n"].max() < -0.1
    # the same equations: the runs differ only by the integrator's steps (rtol 1e-4; the
    # contact memories are extra, constant states in its error norm)
    np.testing.assert_allclose(far["head.rot.y"], none["head.rot.y"], atol=2e-4)


def test_a_yielding_seat_carries_torso_and_restraint(rear: dict) -> None:
    res = _scenario(_short(case(rear, backset=0.04, height=0.0, seat=SEAT), 0.15)).run()
    seat = res["seat.rotation.y"]
    assert seat.min() < -math.radians(10)  # rearward (about -Y), beyond the elastic 0.19 rad
    np.testing.assert_allclose(res["torso.rot.y"], seat, atol=1e-9)
    np.testing.assert_allclose(res["head_restraint.surface_rot.y"], seat, atol=1e-9)
    # torso and restraint move as one rigid seat: their distance does not change
    r0 = np.hypot(res["head_restraint.surface_pos.x"][0] - res["torso.pos.x"][0],
                  res["head_restraint.surface_pos.z"][0] - res["torso.pos.z"][0])
    r = np.hypot(res["head_restraint.surface_pos.x"] - res["torso.pos.x"],
                 res["head_restraint.surface_pos.z"] - res["torso.pos.z"])
    np.testing.assert_allclose(r, r0, rtol=1e-9)


def test_the_contact_shape_scales_with_the_model(tmp_path: Path) -> None:
    out = scale_urdf("head_neck", tmp_path / "scaled.urdf", ScaleFactors(1.1, 1.2))
    (sphere,) = head_spheres(out)
    assert sphere.radius == pytest.approx(1.1 * HEAD_RADIUS)
    assert sphere.centre[2] == pytest.approx(1.1 * 0.07)


@pytest.mark.parametrize("edit,key,allowed", [
    (lambda c: c["surface"][0].update(colour="red"), "contacts.surface[0].colour", "keys"),
    (lambda c: c["surface"][0]["characteristic"]["loading"].update(kind="spline"),
     "contacts.surface[0].characteristic.loading.kind", "power or table"),
    (lambda c: c["surface"][0].pop("backset"), "contacts.surface[0].backset", "centre"),
    (lambda c: c["surface"][0]["characteristic"]["loading"].update(force=[0.0, 1.0]),
     "contacts.surface[0].characteristic.loading.force", "as many forces"),
    (lambda c: c["surface"][0]["characteristic"].update(permanent_set=1.0),
     "contacts.surface[0].characteristic.permanent_set", "0 <= h < 1"),
    (lambda c: c["surface"][0].update(attached="roof"), "contacts.surface[0].attached", "sled"),
    (lambda c: c.update(seat={"pivot": [0, 0, 0]}), "contacts.seat.stiffness", "missing"),
    (lambda c: c["surface"][0].update(rounding=0.06), "contacts.surface[0].rounding",
     "half the smallest size (0.05 m)"),
    (lambda c: c.update(seat={**SEAT, "inertia": 0.0}), "contacts.seat.inertia", "positive"),
])
def test_bad_contact_keys_name_file_key_and_allowed(rear: dict, edit, key: str,  # noqa: ANN001
                                                    allowed: str) -> None:
    data = copy.deepcopy(rear)
    edit(data["contacts"])
    with pytest.raises(InputError) as err:
        _scenario(data)
    assert err.value.key == key
    assert "rear_16kmh_head_restraint.toml" in str(err.value)
    assert allowed in str(err.value)


def test_the_example_scenarios_run_with_their_contacts(tmp_path: Path) -> None:
    res = load_scenario(EXAMPLES / "nbdl_15g_frontal_airbag.toml").run()
    assert res["airbag.contact_force.n"].max() > 100.0  # the face reaches the bag
    assert res.meta["contacts"]["surfaces"][0]["name"] == "airbag"
    folder = res.save(tmp_path / "run")
    assert pinneck.Result.load(folder)["airbag.contact_force.n"].max() == pytest.approx(
        res["airbag.contact_force.n"].max(), rel=1e-9)


@pytest.mark.parametrize("seated,tol", [(False, 1e-4), (True, 2e-3)])
def test_the_jacobian_matches_finite_differences_in_contact(rear: dict, seated: bool,
                                                            tol: float) -> None:
    # tol: about 5x what the terms the Jacobian drops give (pinneck.physics.contact.system's
    # docstring: 2e-5, the muscles' first-order d/dq; with a seat 6e-4, θ'''s dependence on
    # the neck state)
    data = case(rear, backset=-0.01, height=0.0, seat=SEAT if seated else None)
    system, contacts = _system(_scenario(data))
    n = system.n
    rng = np.random.default_rng(3)
    y = np.concatenate([rng.normal(0, 1e-3, n), rng.normal(0, 0.1, n), np.zeros(contacts.m)])
    if seated:
        y[2 * n + 1:2 * n + 3] = (0.05, 0.5)
    t = 0.03
    jac = contacts.jacobian(t, y)
    f0 = contacts.rates(t, y)
    fd = np.zeros_like(jac)
    for k in range(y.size):
        step = 1e-7 * max(1.0, abs(y[k]))
        yk = y.copy()
        yk[k] += step
        fd[:, k] = (contacts.rates(t, yk) - f0) / step
    block = (slice(n, 2 * n), slice(0, 2 * n))
    assert contacts.evaluate(t, contacts.torso_state(t, y), y[:n], y[n:2 * n],
                             y[2 * n:])[1][0].fn > 100.0
    err = np.linalg.norm(jac[block] - fd[block]) / np.linalg.norm(fd[block])
    assert err < tol


def test_a_sweep_key_indexes_the_array_of_surfaces(rear: dict) -> None:
    from pinneck.apps.sweep.spec import apply_parameters

    data, _ = apply_parameters(rear, {"contacts.surface.0.backset": 0.07,
                                      "contacts.surface.0.size.2": 0.25})
    surface = _scenario(data).contacts.surfaces[0]  # type: ignore[union-attr]
    assert (surface.backset, surface.size[2]) == (0.07, 0.25)
    assert rear["contacts"]["surface"][0]["backset"] == 0.04  # the base is not modified
    with pytest.raises(InputError) as err:
        apply_parameters(rear, {"contacts.surface.1.backset": 0.07})
    assert "an index 0 to 0 into contacts.surface" in str(err.value)


def test_the_seated_occupant_starts_at_rest(rear: dict) -> None:
    # The seat's preload holds the occupant still at t = 0 (pinneck.physics.contact.system), as the
    # tissue preload holds the neck (residual accelerations below 1e-6, docs/model.md).
    data = case(rear, backset=0.04, height=0.0, seat=SEAT)
    system, contacts = _system(_scenario(data))
    rates = contacts.rates(0.0, np.zeros(2 * system.n + contacts.m))
    assert np.abs(rates).max() < 1e-6
    assert contacts._seat_preload != 0.0  # the occupant's weight is ahead of the pivot
