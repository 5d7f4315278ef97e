"""Physics checks of the head contacts (pinneck.physics.contact), each against an independent truth.

The rig: a torso and a head (the seed's 4.38 kg, its contact sphere of 0.085 m at the mass
centre, as in the bundled URDF) joined by one 6-DOF connection of which only the vertical
translation is free, with no tissue stiffness: the head is a free mass on a vertical slide,
so the contact's force is the only force but gravity on it, and the expected numbers follow
from the characteristic alone.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from scipy.optimize import brentq

import pinneck
from pinneck.io.tomlfile import read_toml
from pinneck.occupant.seed_tables import HEAD_RADIUS, SEGMENTS, STANDARD_GRAVITY
from pinneck.physics.contact import Characteristic, ContactSetup, Surface
from pinneck.physics.excitation import TorsoMotion
from pinneck.physics.simulate import IntegrationOptions, simulate

HEAD = SEGMENTS[-1]
EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
#: Head mass centre in the rig's head frame [m].
COM_Z = 0.1

_RIG = """<?xml version="1.0"?>
<robot name="rig">
  <link name="torso"><inertial><origin xyz="0 0 0"/><mass value="10"/>
    <inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>
{chain}
  <link name="head"><inertial><origin xyz="0 0 {com}"/><mass value="{mass}"/>
    <inertia ixx="{ixx}" ixy="0" ixz="0" iyy="{iyy}" iyz="0" izz="{izz}"/></inertial>
    <collision><origin xyz="0 0 {com}"/><geometry><sphere radius="{r}"/></geometry></collision>
  </link>
</robot>
"""


def _chain() -> str:
    parts, parent = [], "torso"
    axes = {"x": "1 0 0", "y": "0 1 0", "z": "0 0 1", "rx": "1 0 0", "ry": "0 1 0",
            "rz": "0 0 1"}
    for i, comp in enumerate(("x", "y", "z", "rz", "ry", "rx")):
        child = "head" if comp == "rx" else f"torso_head__{comp}"
        kind = "prismatic" if comp in "xyz" else "revolute"
        if child != "head":
            parts.append(f'  <link name="{child}"/>')
        parts.append(f'  <joint name="torso_head_{comp}" type="{kind}"><parent link="{parent}"/>'
                     f'<child link="{child}"/><origin xyz="0 0 {0.3 if i == 0 else 0}"/>'
                     f'<axis xyz="{axes[comp]}"/><limit lower="-1" upper="1" effort="1e6" '
                     'velocity="1e3"/></joint>')
        parent = child
    return "\n".join(parts)


@pytest.fixture(scope="module")
def rig(tmp_path_factory: pytest.TempPathFactory) -> tuple[pinneck.NeckModel, pinneck.TissueSet]:
    folder = tmp_path_factory.mktemp("rig")
    urdf = folder / "rig.urdf"
    ixx, iyy, izz = HEAD.inertia
    urdf.write_text(_RIG.format(chain=_chain(), com=COM_Z, mass=HEAD.mass, ixx=ixx, iyy=iyy,
                                izz=izz, r=HEAD_RADIUS))
    tissue = folder / "free.toml"
    tissue.write_text('[tissue]\nname = "free"\nstatus = "placeholder"\nunloading = "elastic"\n'
                      '[defaults.z]\nk0 = 0.0\nk1 = 0.0\nc0 = 0.0\nc1 = 0.0\nxmin = -1.0\n'
                      'xmax = 1.0\nsource = "test rig: a free vertical slide"\n')
    model = pinneck.load_model(urdf, lock={"x", "y", "rx", "ry", "rz"})
    return model, pinneck.load_tissue(tissue)


@pytest.fixture(scope="module")
def sliding_rig(tmp_path_factory: pytest.TempPathFactory, rig: tuple
                ) -> tuple[pinneck.NeckModel, pinneck.TissueSet]:
    """The rig with the fore-aft translation free too (no tissue on it either)."""
    model, _ = rig
    folder = tmp_path_factory.mktemp("sliding")
    tissue = folder / "free.toml"
    free = 'k0 = 0.0\nk1 = 0.0\nc0 = 0.0\nc1 = 0.0\nxmin = -1.0\nxmax = 1.0\nsource = "rig"\n'
    tissue.write_text('[tissue]\nname = "free"\nstatus = "placeholder"\nunloading = "elastic"\n'
                      f"[defaults.x]\n{free}[defaults.z]\n{free}")
    return (pinneck.load_model(model.urdf_path, lock={"y", "rx", "ry", "rz"}),
            pinneck.load_tissue(tissue))


def _floor(ch: Characteristic, gap: float = 0.0, width: float = 0.4) -> ContactSetup:
    """A thick plate under the head, ``gap`` [m] below the head sphere at t = 0."""
    top = 0.3 + COM_Z - HEAD_RADIUS - gap
    return ContactSetup((Surface("floor", (width, width, 0.1), 0.01, ch,
                                 centre=(0.0, 0.0, top - 0.05)),))


def _run(rig: tuple, ch: Characteristic, *, t_end: float, gravity: bool, v0: float = 0.0,
         gap: float = 0.0, rtol: float = 1e-8, dt_out: float = 1e-3) -> pinneck.Result:
    model, tissue = rig
    opts = IntegrationOptions(t_end=t_end, rtol=rtol, atol=rtol * 1e-2, dt_out=dt_out,
                              translation_limit=0.5)
    return simulate(model, tissue, TorsoMotion(), options=opts, gravity=gravity, preload=False,
                    initial_velocity=np.array([v0]), contacts=_floor(ch, gap))


@pytest.mark.parametrize("hysteresis", [False, True])
def test_a_head_resting_on_a_restraint_reaches_the_predicted_penetration(
        rig: tuple, hysteresis: bool) -> None:
    # Elastic power law k δ² (h = 0, m = n): rest where k δ² = m g, δ = sqrt(m g / k).
    # With hysteresis (h = 0.4): the head overshoots to δ_max, then rests on the unloading
    # curve through it, where F_L(δ_max) ((δ - h δ_max)/((1 - h) δ_max))² = m g.
    k = 1.72e6  # N/m²: δ = 5 mm for the 4.38 kg head
    ch = Characteristic(stiffness=k, exponent=2.0, damping=300.0,
                        permanent_set=0.4 if hysteresis else 0.0)
    res = _run(rig, ch, t_end=0.6, gravity=True, dt_out=0.01)
    weight = HEAD.mass * STANDARD_GRAVITY
    if hysteresis:
        dmax = float(res["floor.penetration.max"][-1])
        dp = 0.4 * dmax
        expected = dp + (dmax - dp) * math.sqrt(weight / (k * dmax**2))
        assert dmax > expected * 1.02  # it did overshoot and unload
    else:
        expected = math.sqrt(weight / k)
    assert res["floor.penetration.n"][-1] == pytest.approx(expected, rel=1e-4)
    assert res["floor.contact_force.z"][-1] == pytest.approx(weight, rel=1e-4)
    assert res["head.vel.z"][-1] == pytest.approx(0.0, abs=1e-5)


@pytest.mark.parametrize("kind", ["power", "table"])
def test_energy_lost_per_contact_cycle_is_the_loop_area(rig: tuple, kind: str) -> None:
    # Gravity off, no damping, no friction, no tissue: the head hits the floor at 1 m/s and
    # rebounds; the kinetic energy it loses is the area of the loop it ran through.
    if kind == "power":
        ch = Characteristic(stiffness=2.0e6, exponent=1.5, permanent_set=0.35)
    else:
        ch = Characteristic(table_penetration=(0.0, 0.005, 0.01, 0.02),
                            table_force=(0.0, 300.0, 800.0, 2500.0), permanent_set=0.5)
    v0 = -1.0
    res = _run(rig, ch, t_end=0.1, gravity=False, v0=v0, gap=0.001)
    assert res["floor.contact_force.n"][-1] == 0.0  # apart again at the end
    v1 = float(res["head.vel.z"][-1])
    assert v1 > 0.0
    lost = 0.5 * HEAD.mass * (v0**2 - v1**2)
    dmax = float(res["floor.penetration.max"][-1])
    assert lost == pytest.approx(ch.loop_area(dmax), rel=1e-4)
    if kind == "power":  # m = n: the loop's area is h times the work of loading, in closed
        # form; and the memory follows the penetration to its peak, where W_L = 1/2 m v0²
        # (to 0.05 %: it follows with a lag, pinneck.physics.contact.system.TRACK_TIME)
        assert lost == pytest.approx(0.35 * ch.loading_work(dmax), rel=1e-4)
        peak = (0.5 * HEAD.mass * v0**2 * 2.5 / 2.0e6) ** (1 / 2.5)
        assert dmax == pytest.approx(peak, rel=5e-4)


def test_no_contact_force_while_apart(rig: tuple) -> None:
    ch = Characteristic(stiffness=2.0e6, exponent=1.5, damping=500.0, friction=0.5)
    for d, rate in ((-1e-9, -3.0), (0.0, -10.0), (-0.1, 5.0)):
        assert ch.normal(d, rate, 0.01) == (0.0, 0.0, 0.0, 0.0)
    # the head moving away from a floor 1 mm below never touches it
    res = _run(rig, ch, t_end=0.05, gravity=False, v0=0.5, gap=0.001)
    assert np.all(res["floor.contact_force.magnitude"] == 0.0)
    assert res["head.vel.z"][-1] == pytest.approx(0.5, rel=1e-9)


def test_stable_at_the_stiffest_point_of_the_characteristic(rig: tuple) -> None:
    # The example head restraint's table, elastic (h = 0, m = 1: the chord lies above this
    # stiffening curve, so unloading follows the loading curve). A 10 m/s impact carries
    # 219 J, more than the 152 J the table's last point holds: the head goes on into the
    # extrapolated 70 kN/m, the stiffest segment. Elastic: it must come back at 10 m/s.
    table = read_toml(EXAMPLES / "rear_16kmh_head_restraint.toml", source="t", key="file")
    load = table["contacts"]["surface"][0]["characteristic"]["loading"]
    ch = Characteristic(table_penetration=tuple(load["penetration"]),
                        table_force=tuple(load["force"]), unloading_exponent=1.0)
    v0 = -10.0
    energy = 0.5 * HEAD.mass * v0**2
    dmax_expected = brentq(lambda d: ch.loading_work(d) - energy, 0.0, 0.2)
    assert dmax_expected > load["penetration"][-1]
    for rtol in (1e-6, 1e-9):
        res = _run(rig, ch, t_end=0.03, gravity=False, v0=v0, gap=0.001, rtol=rtol,
                   dt_out=1e-4)
        assert res["head.vel.z"][-1] == pytest.approx(-v0, rel=2e-3)
        assert res["floor.penetration.n"].max() == pytest.approx(dmax_expected, rel=2e-3)
        assert res["floor.contact_force.n"].max() == pytest.approx(ch.loading(dmax_expected)[0],
                                                          rel=5e-3)


def test_the_example_restraint_passes_the_fmvss_202a_energy_test_just() -> None:
    # The example's comment: the loading work reaches 1/2 x 6.8 kg x (24.1 km/h)² at 80 mm,
    # where the force is under 80 g on the 6.8 kg headform (FMVSS 202a energy absorption).
    table = read_toml(EXAMPLES / "rear_16kmh_head_restraint.toml", source="t", key="file")
    load = table["contacts"]["surface"][0]["characteristic"]["loading"]
    ch = Characteristic(table_penetration=tuple(load["penetration"]),
                        table_force=tuple(load["force"]))
    energy = 0.5 * 6.8 * (24.1 / 3.6) ** 2
    assert ch.loading_work(0.08) == pytest.approx(energy, rel=0.01)
    assert ch.loading(0.08)[0] / (6.8 * STANDARD_GRAVITY) < 80.0


def test_friction_decelerates_a_sliding_head_at_mu_g(sliding_rig: tuple) -> None:
    # The head lands on the floor sliding forward at 2 m/s; the contact's damping is about
    # critical (c = 2 m ω = 550 N s/m with ω = sqrt(2 k δ / m) = 63 rad/s at δ = 5 mm), so the
    # bounce has died out by 0.15 s, the head rests with F_n = m g and Coulomb friction
    # decelerates it at μ g (regularised: by v/sqrt(v² + v_ε²), above 1 - 5e-5 at the 1.1 m/s
    # it still has at 0.3 s, v_ε = 0.01 m/s).
    model, tissue = sliding_rig
    mu = 0.3
    ch = Characteristic(stiffness=1.72e6, exponent=2.0, damping=550.0, friction=mu)
    opts = IntegrationOptions(t_end=0.3, rtol=1e-8, atol=1e-10, dt_out=0.01,
                              translation_limit=1.0)
    res = simulate(model, tissue, TorsoMotion(), options=opts, preload=False,
                   initial_velocity=np.array([2.0, 0.0]), contacts=_floor(ch, width=2.0))
    t, vx = res.time_s, res["head.vel.x"]
    late = t >= 0.15
    slope = np.polyfit(t[late], vx[late], 1)[0]
    assert slope == pytest.approx(-mu * STANDARD_GRAVITY, rel=1e-3)
    assert res["floor.contact_force.x"][-1] == pytest.approx(
        -mu * HEAD.mass * STANDARD_GRAVITY, rel=1e-3)
