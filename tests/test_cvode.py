"""SUNDIALS CVODE (``method = "CVODE"``): the same answers as scipy's integrators.

Independent checks: CVODE and scipy's BDF integrate the same equations with different codes,
so they must agree within the tolerances they were given; CVODE must converge as its
tolerance tightens to a DOP853 reference at rtol 1e-10 (a collapsing neck must stop with the
time and the joint, as with solve_ivp: tests/test_simulate.py). Skipped where scikit-sundae
is not installed (it has no wheel for ARM Linux), except the test of the error that says it
is missing.
"""

from __future__ import annotations

import numpy as np
import pytest

import pinneck
from pinneck.exceptions import InputError
from pinneck.physics import cvode
from pinneck.physics.excitation import HalfSine, TorsoMotion, ZeroProfile

needs_cvode = pytest.mark.skipif(not cvode.available(), reason="scikit-sundae not installed")
SLED = TorsoMotion(translation=(HalfSine(-100.0, 0.06), ZeroProfile(), ZeroProfile()))


def _run(tissue: pinneck.TissueSet, method: str, rtol: float, t_end: float = 0.08
         ) -> pinneck.Result:
    opts = pinneck.IntegrationOptions(t_end=t_end, rtol=rtol, atol=rtol * 1e-2, method=method,
                                      dt_out=0.002)
    return pinneck.simulate(pinneck.load_model("head_neck", lock="plane"), tissue, SLED,
                            options=opts)


@needs_cvode
def test_cvode_agrees_with_scipy_bdf(tissue: pinneck.TissueSet) -> None:
    a, b = _run(tissue, "CVODE", 1e-6), _run(tissue, "BDF", 1e-6)
    np.testing.assert_array_equal(a.time_s, b.time_s)
    for key in ("head.rot.y", "head.acc.x", "c1_head.force.z", "c1_head.moment.y"):
        scale = np.max(np.abs(b[key]))
        # Two rtol-1e-6 solutions, each within a few 1e-6 of the truth relative to its peak
        # (measured: at most 3e-6 of the peak, in the C0-C1 axial force).
        np.testing.assert_allclose(a[key], b[key], rtol=0, atol=3e-5 * scale, err_msg=key)
    assert a.meta["integration"]["method"] == "CVODE"
    assert a.meta["integration"]["nfev"] > 0


@needs_cvode
def test_cvode_converges_to_a_tight_reference(tissue: pinneck.TissueSet) -> None:
    ref = _run(tissue, "DOP853", 1e-10)["head.rot.y"]
    errors = [np.max(np.abs(_run(tissue, "CVODE", r)["head.rot.y"] - ref))
              for r in (1e-3, 1e-5, 1e-7)]
    assert errors[0] > errors[1] > errors[2]
    # atol + rtol|y| scale of the tightest run, rtol 1e-7 (peak head rotation 0.45 rad here;
    # measured 2.8e-9 rad, as scipy's BDF at the same tolerance: 2.4e-9 rad).
    assert errors[2] < 1e-9 + 1e-7 * np.max(np.abs(ref))


def test_missing_scikit_sundae_is_a_clear_error(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(cvode, "available", lambda: False)
    with pytest.raises(InputError) as info:
        pinneck.IntegrationOptions(method="CVODE")
    assert info.value.key == "method"
    assert "scikit-sundae" in str(info.value) and "BDF" in str(info.value)
