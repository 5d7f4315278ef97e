"""The tensed muscles' damping of the joints' translations (``[muscles] shear_damping``,
``axial_damping``; pinneck.physics.muscle_damping.with_joint_damping).

It adds to the stop law's c0 of every joint's x and z coordinate while the muscles act, and
nothing in the passive mode (PMHS: ``muscles = false``). Checked: the added c0 of each
coordinate, the generalized force it makes (-c x' exactly, at a state inside the range), the
compiled core's right-hand side against the twin's with it (1e-12), the TOML round trip and
the input errors.
"""

from __future__ import annotations

import os
import tomllib
from dataclasses import replace

import numpy as np
import pytest

import pinneck
from pinneck.exceptions import InputError
from pinneck.occupant.seed_tables import STANDARD_GRAVITY
from pinneck.physics import core
from pinneck.physics.excitation import HalfSine, TorsoMotion, ZeroProfile
from pinneck.physics.muscles import muscles_from_dict
from pinneck.physics.simulate import NeckSystem
from pinneck.physics.tissue import tissue_from_dict

REQUIRED = os.environ.get("PINNECK_REQUIRE_CORE") == "1"
SLED = TorsoMotion(translation=(HalfSine(-120.0, 0.06), ZeroProfile(), ZeroProfile()))


def _damped(shear: float, axial: float) -> pinneck.TissueSet:
    tissue = pinneck.load_tissue("nbdl_calibrated")
    assert tissue.muscles is not None
    return replace(tissue, muscles=replace(tissue.muscles, shear_damping=shear,
                                           axial_damping=axial))


def test_damping_adds_to_x_and_z_c0_only_while_the_muscles_act() -> None:
    neck = pinneck.load_model("head_neck")
    plain = NeckSystem(neck, _damped(0.0, 0.0), SLED)
    damped = NeckSystem(neck, _damped(1800.0, 4500.0), SLED)
    passive = NeckSystem(neck, _damped(1800.0, 4500.0), SLED, muscles=False)
    comps = [k for c in neck.connections for k in c.components]
    added = damped.params.c0 - plain.params.c0
    for comp, dc in zip(comps, added, strict=True):
        assert dc == {"x": 1800.0, "z": 4500.0}.get(comp, 0.0)
    # passive: the tissue's own c0 (no muscle damping of any kind)
    np.testing.assert_array_equal(passive.params.c0, _damped(1800.0, 4500.0).arrays_for(neck).c0)
    # inside the range, at rest in position, the tissue force is the preload - c0 x'
    n = damped.n
    vn = np.zeros(n)
    i = comps.index("x")
    vn[i] = 0.01
    force = damped.tissue_forces(np.zeros(n), vn) - damped.tissue_forces(np.zeros(n),
                                                                          np.zeros(n))
    assert force[i] == pytest.approx(-(plain.params.c0[i] + 1800.0) * 0.01, rel=1e-12)


@pytest.mark.skipif(not core.available() and not REQUIRED, reason="compiled core not built")
def test_core_takes_the_damped_law(rng: np.random.Generator) -> None:
    system = NeckSystem(pinneck.load_model("head_neck", lock="plane"), _damped(900.0, 3000.0),
                        SLED)
    compiled = core.build(system, t_end=0.1)
    n = system.n
    for t in (0.0, 0.03):
        y = np.concatenate([rng.uniform(system.params.xmin, system.params.xmax) * 1.3,
                            rng.normal(0.0, 1.0, n)])
        f_py, f_c = system(t, y), compiled.rhs(t, y)
        assert np.max(np.abs(f_c - f_py)) <= 1e-12 * (np.max(np.abs(f_py)) + STANDARD_GRAVITY)


def test_damping_round_trips_and_is_checked() -> None:
    tissue = _damped(1800.0, 4500.0)
    back = tissue_from_dict(tomllib.loads(tissue.to_toml()))
    assert back.muscles is not None
    assert (back.muscles.shear_damping, back.muscles.axial_damping) == (1800.0, 4500.0)
    base = {"kp": 100.0, "kd": 10.0, "max_moment": 20.0}
    assert muscles_from_dict(base, "m.toml").shear_damping == 0.0  # optional, default none
    for bad in (-1.0, "stiff", 1e9):  # below 0, not a number, beyond the bound
        with pytest.raises(InputError) as err:
            muscles_from_dict({**base, "axial_damping": bad}, "m.toml")
        msg = str(err.value)  # the bound's message (pinneck.checks.values.number)
        assert err.value.key == "muscles.axial_damping" and "[0, 100000]" in msg
        assert "N·s/m" in msg and "m.toml" in msg
