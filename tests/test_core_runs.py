"""Whole runs of the compiled core (``method = "CORE"``) against independent truths.

The default scenario within issue 14's budget (RHS count against SUNDIALS CVODE's, head
rotation within 1e-4 rad of a tight reference), the core's loop taking SUNDIALS CVODE's steps,
the divergence message as on the Python path, and a start posture (the Stemper case) run
compiled as scipy's BDF runs it on the Python twin. The twins' RHS, Jacobian and channels:
tests/test_core.py; the loop on closed-form problems: tests/test_integrator.py. Where the
extension is not built these tests are skipped, unless PINNECK_REQUIRE_CORE=1 (.ci/run).
"""

from __future__ import annotations

from dataclasses import replace
from importlib.resources import files
from pathlib import Path

import numpy as np
import pytest

import pinneck
from pinneck.physics import core, cvode
from pinneck.physics.excitation import HalfSine, TorsoMotion, ZeroProfile
from pinneck.physics.scenario import load_scenario
from pinneck.physics.simulate import IntegrationOptions, NeckSystem
from references import needs_core


@needs_core
def test_stemper_case_runs_compiled_as_python_bdf() -> None:
    """The validation catalogue's Stemper 2004 case (a 25 deg start posture, rear pulse) runs
    compiled, and agrees with scipy's BDF on the Python twin within the tolerance (both at
    rtol 1e-8: 3e-5 of each channel's peak, as in test_core_run_agrees_with_python_bdf).
    With the passive joints' own damping (the muscles' share off) C2-C3 reaches its extension
    stop at about 91 ms, and there the two loops' C0-C1 moments differ by 5e-5 of its peak at
    rtol 1e-6, 1.3e-5 at 1e-7 and 9e-8 at 1e-8 (convergent): hence 1e-8."""
    sc = load_scenario(Path(str(files("pinneck") / "data" / "cases"
                                / "stemper2004_rear_1.8mps.toml")))
    assert sc.posture is not None
    runs = {m: replace(sc, options=replace(sc.options, method=m, rtol=1e-8, atol=1e-10)).run()
            for m in ("CORE", "BDF")}
    a, b = runs["CORE"], runs["BDF"]
    assert a.meta["integration"]["engine"] == "compiled"
    for key in ("head.rot.y", "c3_c2.q.ry", "head.acc.x", "c1_head.moment.y"):
        scale = np.max(np.abs(b[key]))
        np.testing.assert_allclose(a[key], b[key], rtol=0, atol=3e-5 * scale, err_msg=key)


@needs_core
def test_default_scenario_within_issue_14s_budget() -> None:
    """Issue 14's acceptance on the default scenario (examples/nbdl_15g_frontal.toml, rtol
    1e-4 and its atol, 1e-7; the default set, its muscles' reflex activation included), counted
    rather than timed: CORE (CVODE's algorithm in C++) needs no more than 10 % more
    right-hand sides than SUNDIALS CVODE itself on the Python twin (run here when
    scikit-sundae is installed; else its count measured on this scenario, 3 687), fewer than
    scipy's BDF loop (the core's loop before), and its head rotation is within 1e-4 rad of a
    tight reference (CORE at rtol 1e-10: within 2.9e-9 rad of scipy's BDF at rtol 1e-9 on
    the Python twin, benchmarks/bench_core.py)."""
    sc = load_scenario("examples/nbdl_15g_frontal.toml")
    assert sc.tissue.muscles is not None and sc.tissue.muscles.activation is not None

    def run(method: str, rtol: float, atol: float) -> pinneck.Result:
        opts = replace(sc.options, method=method, rtol=rtol, atol=atol)
        return pinneck.simulate(sc.model, sc.tissue, sc.motion, options=opts,
                                gravity=sc.gravity)

    res = run("CORE", sc.options.rtol, sc.options.atol)
    info = res.meta["integration"]
    assert info["engine"] == "compiled"
    cvode_nfev = (run("CVODE", sc.options.rtol, sc.options.atol).meta["integration"]["nfev"]
                  if cvode.available() else 3687)
    assert info["nfev"] <= 1.1 * cvode_nfev, (info["nfev"], cvode_nfev)
    system = NeckSystem(sc.model, sc.tissue, sc.motion, gravity=sc.gravity)
    opts = sc.options
    t_eval = np.arange(0.0, opts.t_end, opts.dt_out)
    y0 = np.zeros(2 * system.n)
    scipy_loop = core.solve(system, opts, t_eval, y0, loop="scipy")
    assert info["nfev"] < scipy_loop.nfev and info["njev"] < scipy_loop.njev
    ref = run("CORE", 1e-10, 1e-12)
    assert np.max(np.abs(res["head.rot.y"] - ref["head.rot.y"])) <= 1e-4


@needs_core
def test_divergence_matches_the_python_path() -> None:
    """A limp neck (no tissue, no preload) collapses under gravity: CORE stops with the
    message, time and joint that scipy's BDF on the Python twin gives (time within 1e-4 s:
    both locate the limit crossing on their interpolants at rtol 1e-6)."""
    from pinneck.exceptions import IntegrationError

    limp = pinneck.physics.tissue.tissue_from_dict({"defaults": {
        c: dict(k0=0.0, k1=0.0, c0=0.0, c1=0.0, xmin=-1.0, xmax=1.0)
        for c in ("x", "y", "z", "rx", "ry", "rz")}}, source="limp.toml")
    neck = pinneck.load_model("head_neck", lock="plane")
    errors = {}
    for method in ("CORE", "BDF"):
        with pytest.raises(IntegrationError) as info:
            pinneck.simulate(neck, limp, TorsoMotion(), options=IntegrationOptions(
                t_end=1.0, method=method), preload=False)
        errors[method] = info.value
    mine, theirs = errors["CORE"], errors["BDF"]
    assert mine.joint == theirs.joint and mine.joint in str(mine)
    assert "diverged at t = " in str(mine) and "diverged at t = " in str(theirs)
    assert abs(mine.time - theirs.time) < 1e-4, (mine.time, theirs.time)


@needs_core
@pytest.mark.skipif(not cvode.available(),
                    reason="scikit-sundae not installed")
def test_core_loop_takes_sundials_cvodes_steps() -> None:
    """The core's loop is CVODE's algorithm: on the head-neck chain with linear springs (the
    MuJoCo benchmark's problem, benchmarks/bench_mujoco.py; 54 DOF, a 15 g half-sine sled
    pulse) SUNDIALS CVODE itself (scikit-sundae, on the Python twin) and CORE take the same
    steps: the same Jacobian counts, RHS counts within 1 % (measured: equal at rtol 3e-5,
    1e-5 and 1e-6, 381 against 383 at 1e-4), head rotations within 1e-7 rad of each other
    (measured 6e-12 to 7e-9 rad, peak 3.1 rad): what is left is rounding, the two right-hand
    sides being equal to 1e-12 only."""
    import tomllib

    data = tomllib.loads(Path(pinneck.load_tissue("placeholder").source).read_text())
    for table in [*data.get("defaults", {}).values(),
                  *(c for j in data.get("joints", {}).values() for c in j.values())]:
        table.update(k1=0.0, c1=0.0, xmin=-1e3, xmax=1e3)
    tissue = pinneck.physics.tissue.tissue_from_dict(data, source="placeholder, linearised")
    neck = pinneck.load_model("head_neck")
    motion = TorsoMotion((HalfSine(-150.0, 0.12), ZeroProfile(), ZeroProfile()))
    for rtol in (1e-4, 1e-5):
        runs = {m: pinneck.simulate(neck, tissue, motion, options=IntegrationOptions(
            t_end=0.3, rtol=rtol, atol=rtol * 1e-2, method=m, dt_out=1e-3, dt_high_rate=0.0))
            for m in ("CVODE", "CORE")}
        a, b = (runs[m].meta["integration"] for m in ("CORE", "CVODE"))
        assert a["engine"] == "compiled" and a["njev"] == b["njev"], (a["njev"], b["njev"])
        assert abs(a["nfev"] - b["nfev"]) <= 0.01 * b["nfev"], (a["nfev"], b["nfev"])
        diff = np.max(np.abs(runs["CORE"]["head.rot.y"] - runs["CVODE"]["head.rot.y"]))
        assert diff < 1e-7, (rtol, diff)
