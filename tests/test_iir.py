"""The CFC filter's recursion without scipy.signal: the same bits as scipy.signal's."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest
from scipy import signal

from pinneck.analysis.iir import lfilter, lfilter_zi
from pinneck.analysis.signals import cfc_coefficients


@pytest.mark.parametrize(("cfc", "dt"), [(10.0, 5e-4), (60.0, 1e-4), (1000.0, 1e-5),
                                         (180.0, 1e-4)])
def test_same_bits_as_scipy(cfc: float, dt: float) -> None:
    """lfilter_zi and lfilter (forward and on a reversed view) equal scipy.signal's exactly."""
    b, a = cfc_coefficients(cfc, dt).ba()
    zi = lfilter_zi(b, a)
    assert np.array_equal(zi, signal.lfilter_zi(b, a))
    x = np.random.default_rng(int(cfc)).normal(size=2001).cumsum()
    y = lfilter(b, a, x, zi * x[0])
    assert np.array_equal(y, signal.lfilter(b, a, x, zi=zi * x[0])[0])
    back = lfilter(b, a, y[::-1], zi * y[-1])
    assert np.array_equal(back, signal.lfilter(b, a, y[::-1], zi=zi * y[-1])[0])


def test_unnormalised_denominator() -> None:
    """With a[0] != 1 the coefficients are normalised as scipy.signal does."""
    b, a = np.array([0.2, 0.4, 0.2]), np.array([2.0, -0.6, 0.3])
    x = np.linspace(0.0, 1.0, 50) ** 2
    zi = lfilter_zi(b, a)
    assert np.array_equal(zi, signal.lfilter_zi(b, a))
    assert np.array_equal(lfilter(b, a, x, zi), signal.lfilter(b, a, x, zi=zi)[0])


def test_cfc_filter_does_not_import_scipy_signal() -> None:
    """Filtering a record loads no scipy.signal package (its import costs 0.4-0.7 s)."""
    code = ("import sys, numpy as np\n"
            "from pinneck.analysis.signals import cfc_filter\n"
            "t = np.arange(400) * 1e-4\n"
            "cfc_filter(t, np.sin(40 * t), 60)\n"
            "print('scipy.signal' in sys.modules)\n")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True)
    assert out.stdout.strip() == "False"


def test_cumulative_trapezoid_same_bits_as_scipy() -> None:
    """The injury criteria's running integral equals scipy.integrate's (initial 0) exactly."""
    from scipy.integrate import cumulative_trapezoid as theirs

    from pinneck.analysis.signals import cumulative_trapezoid

    rng = np.random.default_rng(5)
    t = np.cumsum(rng.uniform(1e-5, 2e-4, 3001))
    a = rng.normal(size=t.size).cumsum()
    assert np.array_equal(cumulative_trapezoid(a, t), theirs(a, t, initial=0.0))
