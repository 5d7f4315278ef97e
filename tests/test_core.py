"""The compiled core (``method = "CORE"``, :mod:`pinneck.physics.core`) against its Python twin.

Independent checks: the C++ right-hand side and Jacobian must equal the Python ones
(:class:`pinneck.physics.simulate.NeckSystem`, a different code: composite-joint ABA in Python, the
two-pass prescribed-torso ABA and the stop law written again in C++) to 1e-12; the Newton
solve in its second-order form must equal a dense solve of (I - cJ) x = b; the C++ port of
scipy's BDF (the baseline loop) must take scipy's steps given the same right-hand side, and
the core's loop (CVODE's algorithm) SUNDIALS CVODE's; a whole run must agree with scipy's
BDF on the Python twin within the tolerances, and the default scenario stay within issue
14's budget (RHS count, head rotation error). The loop on closed-form problems:
tests/test_integrator.py. The dispatch must fall back to Python, with a notice, for a
feature the core does not have; the muscles' reflex activation (pinneck.physics.activation, on in
the default set) is compiled. Where the extension is not built these tests are skipped,
unless PINNECK_REQUIRE_CORE=1 (as in .ci/run).
"""

from __future__ import annotations

import threading
from dataclasses import replace

import numpy as np
import pytest
from scipy.integrate import solve_ivp

import pinneck
from pinneck.occupant.posture import head_level_posture
from pinneck.occupant.seed_tables import STANDARD_GRAVITY
from pinneck.physics import core
from pinneck.physics.excitation import AngleProfile, HalfSine, TorsoMotion, ZeroProfile
from pinneck.physics.scenario import load_scenario
from pinneck.physics.simulate import IntegrationOptions, NeckSystem
from pinneck.physics.tissue import Unloading
from references import REQUIRED, needs_core

SLED = TorsoMotion(translation=(HalfSine(-100.0, 0.06), ZeroProfile(), ZeroProfile()))
T = np.array([0.0, 0.004, 0.0101, 0.05, 0.12])
TURN = TorsoMotion(translation=(HalfSine(-80.0, 0.05), ZeroProfile(), HalfSine(20.0, 0.03)),
                   rotation=AngleProfile(T, np.array([0.0, 0.01, 0.05, 0.2, 0.25])),
                   axis=(0.2, 1.0, 0.1), driven_point=(0.02, 0.0, 0.15))


def test_core_is_built_where_required() -> None:
    if REQUIRED:
        assert core.available(), core.why_unavailable()


def _without_activation(tissue: pinneck.TissueSet) -> pinneck.TissueSet:
    """The set without the muscles' reflex activation (pinneck.physics.activation): a(t) = 1."""
    if tissue.muscles is None:
        return tissue
    return replace(tissue, muscles=replace(tissue.muscles, activation=None))


def _systems() -> list[tuple[str, NeckSystem]]:
    # the default set: muscles with their reflex activation (pinneck.physics.activation), a
    # table-driven torso; and the same muscles always fully active (a = 1)
    nbdl = load_scenario("examples/nbdl_15g_frontal.toml")
    assert nbdl.tissue.muscles is not None and nbdl.tissue.muscles.activation is not None
    placeholder = pinneck.load_tissue("placeholder")
    out = [("nbdl", NeckSystem(nbdl.model, nbdl.tissue, nbdl.motion, gravity=True)),
           ("nbdl-no-activation", NeckSystem(nbdl.model, _without_activation(nbdl.tissue),
                                             nbdl.motion, gravity=True)),
           ("jaw-sled", NeckSystem(pinneck.load_model("head_neck_jaw"), placeholder, SLED)),
           ("plane-turn", NeckSystem(pinneck.load_model("head_neck", lock="plane"),
                                     nbdl.tissue, TURN, gravity=False))]
    for mode in (Unloading.ZERO, Unloading.SMOOTH_ZERO):
        out.append((mode.value, NeckSystem(nbdl.model, replace(nbdl.tissue, unloading=mode),
                                           TURN)))
    # a start posture (pinneck.occupant.posture): the stop law about q0, the torso pitched by 25 deg
    # (OffsetAngle), the muscles' reference the posture's head; with and without a rotation
    neck = pinneck.load_model("head_neck", lock="plane")
    posture = head_level_posture(neck, nbdl.tissue, np.radians(25.0))
    for label, motion in (("posture-turn", PITCH), ("posture-sled", SLED)):
        out.append((label, NeckSystem(neck, nbdl.tissue, posture.torso_motion(motion),
                                      gravity=True, posture=posture)))
    return out


PITCH = TorsoMotion(translation=(HalfSine(80.0, 0.05), ZeroProfile(), ZeroProfile()),
                    rotation=AngleProfile(T, np.array([0.0, -0.01, -0.05, -0.2, -0.25])))
SYSTEMS = _systems()


def _states(system: NeckSystem, rng: np.random.Generator) -> list[np.ndarray]:
    """Rest, small and large states: the large ones beyond the stops, moving in and out."""
    n = system.n
    p = system.params
    out = [np.zeros(2 * n)]
    for scale in (0.3, 1.5):
        q = rng.uniform(p.xmin, p.xmax) * scale
        out.append(np.concatenate([q, rng.normal(0.0, scale, n)]))
    return out


def _cond_mass(system: NeckSystem, t: float, y: np.ndarray) -> float:
    import pinocchio as pin

    dyn = system.dynamics
    q = np.concatenate([system.motion.state(t).q, y[: system.n]])
    mass = pin.crba(dyn.model, dyn.model.createData(), q)[6:, 6:]
    return float(np.linalg.cond(np.triu(mass) + np.triu(mass, 1).T))


@needs_core
@pytest.mark.parametrize("name, system", SYSTEMS, ids=[s[0] for s in SYSTEMS])
def test_rhs_and_jacobian_equal_the_python_twin(name: str, system: NeckSystem,
                                                rng: np.random.Generator) -> None:
    compiled = core.build(system, t_end=0.3)
    for t in (0.0, 0.011, 0.0437, 0.1, 0.2):
        for y in _states(system, rng):
            f_py, f_c = system(t, y), compiled.rhs(t, y)
            # 1e-12 (issue 14) of the largest entry, or of g = 9.81 m/s² at rest, where the
            # right-hand side is a rounding residual of the preload (7e-13 here)
            scale = np.max(np.abs(f_py)) + STANDARD_GRAVITY
            assert np.max(np.abs(f_c - f_py)) <= 1e-12 * scale, (name, t)
            j_py, j_c = system.jacobian(t, y), compiled.jacobian(t, y)
            err = np.max(np.abs(j_c - j_py)) / np.max(np.abs(j_py))
            # 1e-12, or the rounding bound of the solve with the mass matrix that both make
            # (numpy's LAPACK and Eigen differ by up to cond(M) eps; cond(M) ~ 1e4-1e5 here)
            assert err <= max(1e-12, 4 * np.finfo(float).eps * _cond_mass(system, t, y)), (
                name, t, err)


@needs_core
def test_torso_motion_equals_python(rng: np.random.Generator) -> None:
    for _, system in SYSTEMS:
        compiled = core.build(system)
        for t in np.concatenate([rng.uniform(-0.01, 0.4, 50), T]):
            st = system.motion.state(float(t))
            np.testing.assert_allclose(compiled.torso(float(t)), np.concatenate(
                [st.q, st.v, st.a]), rtol=1e-13, atol=1e-13)


@needs_core
def test_newton_solve_equals_a_dense_solve(rng: np.random.Generator) -> None:
    """(I - cJ) x = b solved in the second-order form M - c Dv - c² Dq (size n)."""
    for _, system in SYSTEMS[:4]:
        compiled = core.build(system)
        y = _states(system, rng)[1]
        jac = system.jacobian(0.03, y)
        for c in (1e-6, 1e-4, 3e-3):
            b = rng.normal(size=2 * system.n)
            x = compiled.newton_solve(0.03, y, c, b)
            ref = np.linalg.solve(np.eye(2 * system.n) - c * jac, b)
            assert np.max(np.abs(x - ref)) <= 1e-9 * np.max(np.abs(ref)), c


def _sled_system() -> NeckSystem:
    return NeckSystem(pinneck.load_model("head_neck", lock="plane"),
                      pinneck.load_tissue("placeholder"), SLED)


@needs_core
@pytest.mark.parametrize("rtol", [1e-4, 1e-6, 1e-8])
def test_bdf_loop_takes_scipys_steps(rtol: float) -> None:
    """The C++ loop is scipy's BDF: on the same (compiled) right-hand side and Jacobian it
    takes the same steps, up to the Newton decisions that rounding flips (the two solve the
    Newton systems differently): the same counts within 3 % (measured: 0.2-2 %), and the
    same solution within the tolerance (measured: 0.3-1.2 rtol of the peak)."""
    system = _sled_system()
    compiled = core.build(system)
    n = system.n
    t_eval = np.linspace(0.0, 0.08, 41)
    ref = solve_ivp(compiled.rhs, (0.0, 0.08), np.zeros(2 * n), method="BDF", t_eval=t_eval,
                    rtol=rtol, atol=rtol * 1e-2, jac=compiled.jacobian)
    it = core._load()[0].ScipyBdf(compiled, 0.0, np.zeros(2 * n), 0.08, rtol, rtol * 1e-2,
                                    np.inf, t_eval)
    assert it.advance(np.inf) == 1
    t, y = it.solution()
    np.testing.assert_array_equal(t, ref.t)
    for mine, theirs in ((it.nfev, ref.nfev), (it.njev, ref.njev), (it.nlu, ref.nlu)):
        assert abs(mine - theirs) <= 0.03 * theirs + 5, (mine, theirs)
    assert np.max(np.abs(y - ref.y)) <= 2 * rtol * np.max(np.abs(ref.y))


@needs_core
@pytest.mark.parametrize("model, lock", [("head_neck", "plane"), ("head_neck_jaw", "none")])
def test_core_run_agrees_with_python_bdf(model: str, lock: str) -> None:
    """Whole runs (channels included): CORE against scipy's BDF on the Python twin, both at
    rtol 1e-6, agree within the tolerance (3e-5 of each channel's peak, as CVODE and BDF in
    tests/test_cvode.py). The default set, its muscles' reflex activation included (it
    rises from 70 ms on: the last 30 ms of the run)."""
    neck = pinneck.load_model(model, lock=lock)
    tissue = pinneck.load_tissue("nbdl_calibrated")
    assert tissue.muscles is not None and tissue.muscles.activation is not None
    runs = {m: pinneck.simulate(neck, tissue, SLED, options=IntegrationOptions(
        t_end=0.1, rtol=1e-6, atol=1e-8, method=m, dt_out=0.002)) for m in ("CORE", "BDF")}
    a, b = runs["CORE"], runs["BDF"]
    assert a.meta["integration"]["engine"] == "compiled"
    assert b.meta["integration"]["engine"] == "python"
    np.testing.assert_array_equal(a.time_s, b.time_s)
    for key in ("head.rot.y", "head.acc.x", "head.angacc.y", "c1_head.force.z",
                "c1_head.moment.y"):
        scale = np.max(np.abs(b[key]))
        np.testing.assert_allclose(a[key], b[key], rtol=0, atol=3e-5 * scale, err_msg=key)


@needs_core
def test_core_converges_to_a_tight_reference() -> None:
    """As the tolerance tightens, CORE converges to a DOP853 reference at rtol 1e-10."""
    neck = pinneck.load_model("head_neck", lock="plane")
    tissue = pinneck.load_tissue("placeholder")

    def run(method: str, rtol: float) -> np.ndarray:
        return pinneck.simulate(neck, tissue, SLED, options=IntegrationOptions(
            t_end=0.08, rtol=rtol, atol=rtol * 1e-2, method=method, dt_out=0.002))["head.rot.y"]

    ref = run("DOP853", 1e-10)
    errors = [np.max(np.abs(run("CORE", r) - ref)) for r in (1e-3, 1e-5, 1e-7)]
    assert errors[0] > errors[1] > errors[2]
    # atol + rtol|y| of the tightest run (peak 0.45 rad; scipy's BDF: 2.4e-9 rad)
    assert errors[2] < 1e-9 + 1e-7 * np.max(np.abs(ref))


@needs_core
def test_threads_run_runs_in_parallel_with_the_same_results() -> None:
    """The loop releases the GIL: runs in two threads give what they give one after the
    other (each thread its own core object)."""
    neck = pinneck.load_model("head_neck", lock="plane")
    tissue = pinneck.load_tissue("placeholder")
    pulses = [HalfSine(-100.0, 0.06), HalfSine(-60.0, 0.08)]

    def run(p: HalfSine) -> np.ndarray:
        motion = TorsoMotion(translation=(p, ZeroProfile(), ZeroProfile()))
        return pinneck.simulate(neck, tissue, motion, options=IntegrationOptions(
            t_end=0.06, rtol=1e-5, method="CORE", dt_out=0.002))["head.rot.y"]

    alone = [run(p) for p in pulses]
    together: dict[int, np.ndarray] = {}
    threads = [threading.Thread(target=lambda i=i: together.__setitem__(i, run(pulses[i])))
               for i in range(2)]
    for th in threads:
        th.start()
    for th in threads:
        th.join()
    for i in range(2):
        np.testing.assert_array_equal(together[i], alone[i])


def test_unknown_feature_falls_back_with_a_notice(monkeypatch: pytest.MonkeyPatch,
                                                  capsys: pytest.CaptureFixture[str]) -> None:
    """A system attribute the core does not know (as a new feature adds one) sends the run to
    the Python twin, with a one-line notice naming it, and the same answer as BDF."""
    system = _sled_system()
    system.head_contact = object()  # type: ignore[attr-defined]
    assert "head_contact" in core.unsupported(system)
    monkeypatch.setattr(core, "KNOWN_ATTRIBUTES", core.KNOWN_ATTRIBUTES - {"muscles"})
    monkeypatch.setattr(core, "_NOTICED", set())
    opts = IntegrationOptions(t_end=0.02, rtol=1e-5, method="CORE", dt_out=0.002)
    neck = pinneck.load_model("head_neck", lock="plane")
    tissue = pinneck.load_tissue("placeholder")
    res = pinneck.simulate(neck, tissue, SLED, options=opts)
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "method CORE runs on the Python implementation" in err
    assert "muscles" in err
    assert res.meta["integration"]["engine"] == "python"
    assert res.meta["integration"]["method"] == "CORE"
    ref = pinneck.simulate(neck, tissue, SLED, options=replace(opts, method="BDF"))
    np.testing.assert_array_equal(res["head.rot.y"], ref["head.rot.y"])


def test_missing_extension_falls_back_with_a_notice(monkeypatch: pytest.MonkeyPatch,
                                                    capsys: pytest.CaptureFixture[str]) -> None:
    monkeypatch.setattr(core, "_MODULE", [None, "the extension pinneck._core is not installed"])
    monkeypatch.setattr(core, "_NOTICED", set())
    assert not core.available()
    res = pinneck.simulate(pinneck.load_model("head_neck", lock="plane"),
                           pinneck.load_tissue("placeholder"), SLED,
                           options=IntegrationOptions(t_end=0.01, method="CORE", dt_out=0.002))
    assert "pinneck._core is not installed" in capsys.readouterr().err
    assert res.meta["integration"]["engine"] == "python"


def test_contacts_fall_back_to_python(capsys: pytest.CaptureFixture[str],
                                      monkeypatch: pytest.MonkeyPatch) -> None:
    """A run with head contacts (pinneck.physics.contact, not in the core) runs on the Python twin,
    with the notice naming them."""
    monkeypatch.setattr(core, "_NOTICED", set())
    sc = load_scenario("examples/rear_16kmh_head_restraint.toml")
    res = replace(sc, options=replace(sc.options, method="CORE", t_end=0.01)).run()
    assert res.meta["integration"]["engine"] == "python"
    err = capsys.readouterr().err
    assert "head contacts" in err or "not installed" in err


def test_start_posture_is_compiled() -> None:
    """A start posture (pinneck.occupant.posture: the stop law about q0, the torso's start
    pitch) runs in the core (its RHS, Jacobian, torso and channels are among SYSTEMS above)."""
    for name, system in SYSTEMS:
        if name.startswith("posture"):
            assert system.q0 is not None and core.unsupported(system) == "", name


def test_activation_is_compiled() -> None:
    """The default set's reflex activation (pinneck.physics.activation) runs in the core."""
    nbdl = load_scenario("examples/nbdl_15g_frontal.toml")
    system = NeckSystem(nbdl.model, nbdl.tissue, nbdl.motion)
    assert system.activation is not None
    assert core.unsupported(system) == ""


@needs_core
def test_activation_equals_the_python_twin(rng: np.random.Generator) -> None:
    """The core's a(t) is the twin's (the same table, interpolated as np.interp): equal to
    1e-15 from before the start to the table's end, held past it; it leaves the tone (the
    test can fail); and the muscles' generalized forces are a(t) times the fully active
    ones, as NeckSystem.muscle_forces, to 1e-12."""
    nbdl = load_scenario("examples/nbdl_15g_frontal.toml")
    system = NeckSystem(nbdl.model, nbdl.tissue, nbdl.motion, gravity=True)
    full = NeckSystem(nbdl.model, _without_activation(nbdl.tissue), nbdl.motion, gravity=True)
    act = system.activation
    assert act is not None
    compiled, compiled_full = core.build(system, t_end=0.3), core.build(full)
    end = float(act._t[-1])
    assert end >= 0.3
    ts = np.concatenate([[-0.01, 0.0, 0.07, 0.3, end], rng.uniform(0.0, end, 400),
                         act._t[::37]])
    got = np.array([compiled.activation(float(t)) for t in ts])
    ref = np.array([act(float(t)) for t in ts])
    np.testing.assert_allclose(got, ref, rtol=0, atol=1e-15)
    assert ref.max() > act.params.tone + 0.2
    assert compiled.activation(end + 1.0) == act._a[-1]
    assert compiled_full.activation(0.2) == 1.0
    fresh = NeckSystem(nbdl.model, nbdl.tissue, nbdl.motion, gravity=True)
    assert core.build(fresh, t_end=0.0).activation(0.01) == act.params.tone  # a 50 ms table
    n = system.n
    for t in (0.05, 0.15, 0.2):
        y = np.concatenate([rng.normal(0, 0.02, n), rng.normal(0, 0.5, n)])
        ref_f = system.muscle_forces(t, y[:n], y[n:])
        got_f = compiled.muscle_forces(t, y)
        scale = np.max(np.abs(ref_f))
        assert np.max(np.abs(got_f - ref_f)) <= 1e-12 * scale, t
        np.testing.assert_allclose(got_f, act(t) * compiled_full.muscle_forces(t, y),
                                   rtol=0, atol=1e-12 * scale)


@pytest.mark.parametrize("change, needle", [
    (lambda s: setattr(s, "motion", replace(s.motion, translation=(
        _Ramp(), ZeroProfile(), ZeroProfile()))), "_Ramp"),
    (lambda s: setattr(s, "unloading", _FakeUnloading()), "unloading"),
])
def test_unsupported_names_the_feature(change, needle: str) -> None:  # noqa: ANN001
    system = _sled_system()
    change(system)
    assert needle in core.unsupported(system)


class _Ramp(ZeroProfile):
    """A profile type the core does not know (a subclass counts as unknown)."""


class _FakeUnloading:
    value = "plastic"


@needs_core
@pytest.mark.parametrize("name, system", SYSTEMS[:4], ids=[s[0] for s in SYSTEMS[:4]])
def test_channels_equal_compute_channels(name: str, system: NeckSystem,
                                         rng: np.random.Generator) -> None:
    """The compiled channels are compute_channels' (same names, order and values to 1e-10 of
    each channel's peak, or 1e-14 absolute for the channels that a plane motion leaves at
    rounding level) on the same states."""
    from pinneck.physics.channels import compute_channels

    t = np.linspace(0.0, 0.12, 13)
    p = system.params
    n = system.n
    y = np.stack([np.concatenate([rng.uniform(p.xmin, p.xmax) * 0.5, rng.normal(0, 0.5, n)])
                  for _ in t], axis=1)
    ref = compute_channels(system, t, y)
    got = core.channels(system, t, y)
    assert list(got) == list(ref)
    for key, values in ref.items():
        bound = 1e-10 * np.max(np.abs(values)) + 1e-14
        assert np.max(np.abs(got[key] - values)) <= bound, (name, key)


@needs_core
@pytest.mark.parametrize("name, system", SYSTEMS[:4], ids=[s[0] for s in SYSTEMS[:4]])
def test_light_samples_are_criteria_channels(name: str, system: NeckSystem,
                                             rng: np.random.Generator) -> None:
    """The high-rate path: at a "light" sample the core computes only the joint loads (the
    same numbers as in full: the same inverse dynamics) and the head's kinematics (from the
    inverse dynamics' pass instead of the forward kinematics: equal to rounding), and those
    are criteria_channels' (names, order, values to 1e-10 of the peak); the first sample is
    always full, the other columns of a light one 0."""
    from pinneck.physics import core_channels as cc
    from pinneck.physics.channels import criteria_channels

    t = np.linspace(0.0, 0.12, 13)
    p, n = system.params, system.n
    y = np.stack([np.concatenate([rng.uniform(p.xmin, p.xmax) * 0.5, rng.normal(0, 0.5, n)])
                  for _ in t], axis=1)
    light = np.arange(t.size) % 3 != 0
    light[0] = True  # computed in full all the same
    lay, full = cc.channel_rows(system, t, y)
    _, rows = cc.channel_rows(system, t, y, light=light)
    np.testing.assert_array_equal(rows[~light], full[~light])
    np.testing.assert_array_equal(rows[0], full[0])
    got = cc.criteria_from_rows(system, lay, rows)
    assert got.keys() == cc.criteria_from_rows(system, lay, full).keys()
    for key, values in cc.criteria_from_rows(system, lay, full).items():
        if key.startswith("head."):  # the rounding of another sum: 1e-12 of the peak
            bound = 1e-12 * np.max(np.abs(values)) + 1e-12
            assert np.max(np.abs(got[key] - values)) <= bound, (name, key)
        else:
            np.testing.assert_array_equal(got[key], values)
    head = 18 * lay.frames["head:com"]
    for block in (slice(head, head + 9), slice(head + 12, head + 18)):  # all but rot
        scale = np.max(np.abs(full[:, block])) + 1.0
        assert np.max(np.abs(rows[:, block] - full[:, block])) <= 1e-12 * scale, name
    ref = criteria_channels(system, t, y)
    assert list(got) == list(ref)
    for key, values in ref.items():
        bound = 1e-10 * np.max(np.abs(values)) + 1e-14
        assert np.max(np.abs(got[key] - values)) <= bound, (name, key)
    kept = np.zeros(rows.shape[1], dtype=bool)
    kept[head:head + 9] = kept[head + 12:head + 18] = True  # the head's kinematics but rot
    kept[lay.base + 6:] = True  # the loads
    assert not np.any(rows[1:][light[1:]][:, ~kept])


@needs_core
def test_core_runs_keep_the_run_budget(head_neck: pinneck.NeckModel,
                                       tissue: pinneck.TissueSet) -> None:
    """max_steps (issue 13's run budget) stops a CORE run as it stops a Python one."""
    from pinneck.exceptions import BudgetError

    with pytest.raises(BudgetError) as info:
        pinneck.simulate(head_neck, tissue, SLED, options=IntegrationOptions(
            t_end=0.05, max_steps=10, method="CORE"))
    assert info.value.limit == "max_steps" and 0.0 < info.value.time < 0.05


@needs_core
def test_core_run_that_creeps_keeps_the_run_budget() -> None:
    """The seed's zero unloading branch chatters beyond a stop in NBDL 1635 (with the shipped
    set near 116 ms; scipy's BDF: "step size less than spacing"; docs/validation.md,
    "Unloading branches"), and the core's steps shrink without end there: max_steps stops it
    in the pulse (before the compiled loop returned every 1000 steps, the budget was checked
    between time chunks only and the run did not return)."""
    from pinneck.analysis.nbdl import options_for, run_nbdl
    from pinneck.analysis.validation import load_nbdl
    from pinneck.exceptions import BudgetError

    model = pinneck.load_model("head_neck", lock="plane")
    test = load_nbdl("1635")
    zero = replace(pinneck.load_tissue(), unloading=Unloading.ZERO)
    with pytest.raises(BudgetError) as info:
        run_nbdl(test, model, zero, options=options_for(test, dt_high_rate=0.0,
                                                        max_steps=20_000))
    assert info.value.limit == "max_steps" and 0.05 < info.value.time < 0.2


@needs_core
def test_step_bounded_advance_gives_the_same_run(head_neck: pinneck.NeckModel,
                                                 tissue: pinneck.TissueSet) -> None:
    """Returning to Python every few steps (advance's max_steps) changes no number."""
    module = pytest.importorskip("pinneck._core")
    system = NeckSystem(head_neck, _without_activation(tissue), SLED)
    y0 = np.zeros(2 * system.n)
    t_eval = np.linspace(0.0, 0.1, 101)
    runs = []
    for bound in (None, 7):
        it = module.Integrator(core.build(system, translation_limit=0.05, rotation_limit=1.4,
                                          t_end=0.1), 0.0, y0, 0.1, 1e-4,
                               np.full(y0.size, 1e-7), np.inf, t_eval)
        while it.status == 0:
            it.advance(np.inf) if bound is None else it.advance(np.inf, bound)
        runs.append((it.steps, it.nfev, *it.solution()))
    assert runs[0][:2] == runs[1][:2] and runs[0][0] > 7
    assert np.array_equal(runs[0][2], runs[1][2]) and np.array_equal(runs[0][3], runs[1][3])
