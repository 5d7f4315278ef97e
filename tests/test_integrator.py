"""The compiled core's integration loop (CVODE's BDF, ``src/core/cvbdf.hpp``) on closed-form
problems.

It runs here on ``pinneck._core.LinearOde`` (dy/dt = A y, the Newton systems solved with a
dense LU of I - gamma A), so that its answers can be compared with the exact solution
expm(A t) y0 (scipy.linalg.expm), independent of the neck model: a linear oscillator, a
stiff linear system with eigenvalues over six decades, the convergence as the tolerance
tightens, the location of the divergence event, and the reuse of Jacobians and
factorizations that makes it cheaper than scipy's BDF. Where the extension is not built
these tests are skipped, unless PINNECK_REQUIRE_CORE=1 (as in .ci/run).
"""

from __future__ import annotations

import os

import numpy as np
import pytest
from scipy.linalg import expm

from pinneck.physics import core

REQUIRED = os.environ.get("PINNECK_REQUIRE_CORE") == "1"
pytestmark = pytest.mark.skipif(not core.available() and not REQUIRED,
                                reason=f"compiled core not built: {core.why_unavailable()}")


def _run(a: np.ndarray, y0: np.ndarray, t_end: float, rtol: float, atol: float,
         t_eval: np.ndarray, *, limit: float = np.inf, max_step: float = np.inf):
    module = core._load()[0]
    system = module.LinearOde(np.asarray(a, dtype=float), limit)
    it = module.LinearIntegrator(system, 0.0, np.asarray(y0, dtype=float), t_end, rtol,
                                 np.array([atol]), max_step, t_eval)
    it.advance(np.inf)
    return it


def _exact(a: np.ndarray, y0: np.ndarray, t: np.ndarray) -> np.ndarray:
    return np.stack([expm(a * tk) @ y0 for tk in t], axis=1)


def _oscillator(omega: float, zeta: float) -> np.ndarray:
    """x'' + 2 zeta omega x' + omega^2 x = 0 as a first-order system [x, x']."""
    return np.array([[0.0, 1.0], [-omega**2, -2.0 * zeta * omega]])


def _scaled_error(y: np.ndarray, ref: np.ndarray, rtol: float, atol: float) -> float:
    """max |y - y_exact| / (atol + rtol |y_exact|): the error in units of the tolerance."""
    return float(np.max(np.abs(y - ref) / (atol + rtol * np.abs(ref))))


def test_damped_oscillator_matches_the_closed_form() -> None:
    """A 5 Hz oscillator at 10 % damping (a neck mode: 3-10 Hz, damped) over 5 periods: the
    global error stays within 20 tolerance units (atol + rtol max|x|); measured 2.8, 6.2
    and 10 units at rtol 1e-4, 1e-6, 1e-8 (scipy's BDF: 2.5, 6.0, 16)."""
    a = _oscillator(2 * np.pi * 5.0, 0.1)
    y0 = np.array([1.0, 0.0])
    t = np.linspace(0.0, 1.0, 201)
    for rtol in (1e-4, 1e-6, 1e-8):
        atol = rtol * 1e-2
        it = _run(a, y0, 1.0, rtol, atol, t)
        assert it.status == 1, it.message
        tt, y = it.solution()
        np.testing.assert_array_equal(tt, t)
        scale = atol + rtol * np.max(np.abs(y0))  # a global scale: x crosses zero
        assert np.max(np.abs(y[0] - _exact(a, y0, t)[0])) < 20 * scale, rtol


def test_undamped_oscillator_as_accurate_as_scipys_bdf() -> None:
    """Undamped, the phase error of any BDF grows period by period (6-130 tolerance units
    after 5 periods here): the error stays within twice that of scipy's BDF (an independent
    implementation of the same family) at the same tolerance, for fewer RHS. Measured: 0.5,
    1.3 and 0.8 times scipy's error, with 48, 46 and 53 % of its RHS."""
    from scipy.integrate import solve_ivp

    a = _oscillator(2 * np.pi * 5.0, 0.0)
    y0 = np.array([1.0, 0.0])
    t = np.linspace(0.0, 1.0, 201)
    exact = _exact(a, y0, t)[0]
    for rtol in (1e-4, 1e-6, 1e-8):
        it = _run(a, y0, 1.0, rtol, rtol * 1e-2, t)
        ref = solve_ivp(lambda _, y: a @ y, (0.0, 1.0), y0, method="BDF", t_eval=t,
                        rtol=rtol, atol=rtol * 1e-2, jac=a)
        mine = np.max(np.abs(it.solution()[1][0] - exact))
        theirs = np.max(np.abs(ref.y[0] - exact))
        assert mine < 2 * theirs, (rtol, mine, theirs)
        assert it.nfev < ref.nfev, (rtol, it.nfev, ref.nfev)


def test_stiff_linear_system_matches_the_closed_form() -> None:
    """Eigenvalues -1, -1e2, -1e4 and -1e6 s^-1, coupled by a rotation: an explicit method
    would need some 10^6 steps for stability over 10 s (step < 2.8e-6 s for RK45); BDF
    needs a few hundred RHS (measured 456). The error at every output stays within 50
    tolerance units (atol + rtol |y_i|) of the exact solution: measured 43 at the first
    output (t = 1e-6 s, inside the fast transient), under 8 at the others (scipy's BDF:
    13)."""
    rng = np.random.default_rng(3)
    q, _ = np.linalg.qr(rng.normal(size=(4, 4)))
    a = q @ np.diag([-1.0, -1e2, -1e4, -1e6]) @ q.T
    y0 = np.array([1.0, -0.5, 0.25, 2.0])
    t = np.concatenate([[0.0], np.geomspace(1e-6, 10.0, 40)])
    rtol, atol = 1e-6, 1e-9
    it = _run(a, y0, 10.0, rtol, atol, t)
    assert it.status == 1, it.message
    _, y = it.solution()
    ref = _exact(a, y0, t)
    assert _scaled_error(y[:, 1:], ref[:, 1:], rtol, atol) < 50.0
    assert it.nfev < 1500, it.nfev  # explicit: > 10^6 (stability bound above)


def test_error_converges_as_rtol_tightens() -> None:
    """The damped oscillator's error falls with the tolerance: each 100-fold tighter rtol
    cuts it at least 10-fold (a BDF of order 1-5 gives 40-100x here)."""
    a = _oscillator(2 * np.pi * 3.0, 0.2)
    y0 = np.array([0.0, 1.0])
    t = np.linspace(0.0, 1.0, 101)
    ref = _exact(a, y0, t)
    errors = []
    for rtol in (1e-3, 1e-5, 1e-7, 1e-9):
        _, y = _run(a, y0, 1.0, rtol, rtol * 1e-2, t).solution()
        errors.append(float(np.max(np.abs(y - ref))))
    for coarse, fine in zip(errors, errors[1:], strict=False):
        assert fine < coarse / 10.0, errors


def test_event_is_located_at_the_closed_form_time() -> None:
    """dy/dt = y from y(0) = 1 crosses the limit e at t = 1: the divergence event
    (1 - max|y| / limit) stops the run there, within the solution's accuracy: a relative
    error e in y moves the crossing by e (measured -1.3e-7 at rtol 1e-8)."""
    it = _run(np.array([[1.0]]), np.array([1.0]), 5.0, 1e-8, 1e-10,
              np.linspace(0.0, 5.0, 51), limit=np.e)
    assert it.status == 2
    assert abs(it.t_event - 1.0) < 1e-6
    t, _ = it.solution()
    assert t[-1] <= it.t_event  # no output past the event


def test_reuses_jacobians_and_factorizations() -> None:
    """CVODE's reuse: on the oscillator at rtol 1e-6 there are fewer than a third as many
    Jacobians and factorizations as steps (measured 7 and 34 for 365 steps), and the last
    step ends exactly on t_bound."""
    a = _oscillator(2 * np.pi * 5.0, 0.05)
    it = _run(a, np.array([1.0, 0.0]), 1.0, 1e-6, 1e-8, np.array([0.0, 1.0]))
    assert it.status == 1 and it.t == 1.0
    assert it.njev < it.steps / 3 and it.nlu < it.steps / 3, (it.njev, it.nlu, it.steps)
    assert it.nfev < 2 * it.steps  # 1-2 Newton iterations per step


def test_max_step_is_respected() -> None:
    """With max_step, no step is longer: a decaying exponential at a loose tolerance, whose
    steps otherwise grow to seconds (15 steps over 10 s), takes at least t_end / max_step."""
    it = _run(np.array([[-1.0]]), np.array([1.0]), 10.0, 1e-2, 1e-2, np.array([0.0, 10.0]),
              max_step=0.5)
    assert it.status == 1 and it.steps >= 20
    free = _run(np.array([[-1.0]]), np.array([1.0]), 10.0, 1e-2, 1e-2, np.array([0.0, 10.0]))
    assert free.steps < 20


def test_a_blow_up_fails_with_a_message_naming_the_time() -> None:
    """A system whose solution leaves the floating-point range (dy/dt = 1e3 y, no event)
    stops with status -1 and a message that names the time, instead of returning inf."""
    it = _run(np.array([[1e3]]), np.array([1.0]), 10.0, 1e-6, 1e-9, np.array([0.0, 10.0]))
    assert it.status == -1
    assert "at t = " in it.message
    assert 0.0 < it.t < 10.0
