"""The excitation's piecewise cubics without scipy.interpolate: SciPy's coefficients, bitwise."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from scipy.interpolate import CubicSpline, PchipInterpolator
from scipy.interpolate import PPoly as ScipyPPoly

from pinneck.physics.excitation import ppoly


def _same(a: np.ndarray, b: np.ndarray) -> bool:
    """Equal to the bit, the signs of zeros too."""
    return bool(np.array_equal(a, b) and np.array_equal(np.signbit(a), np.signbit(b)))


def _tables() -> list[tuple[np.ndarray, np.ndarray]]:
    rng = np.random.default_rng(14)
    out = []
    for trial in range(60):
        n = int(rng.integers(4, 300))
        x = (np.arange(n) * 5e-4 if trial % 2 else  # uniform (pulse files), then uneven
             np.cumsum(rng.uniform(0.05, 1.0, n)) * 1e-3)
        y = rng.normal(size=n).cumsum() * 10.0
        if trial % 3 == 0:
            y[: n // 3] = 0.0  # flat runs: PCHIP's zero slopes
        out.append((x, y))
    return out


@pytest.mark.parametrize(("x", "y"), _tables()[:30])
def test_pchip_and_its_antiderivatives(x: np.ndarray, y: np.ndarray) -> None:
    theirs, ours = PchipInterpolator(x, y), ppoly.pchip(x, y)
    assert _same(ours.x, theirs.x) and _same(ours.c, theirs.c)
    for nu in (1, 2):
        assert _same(ours.antiderivative(nu).c, theirs.antiderivative(nu).c)


@pytest.mark.parametrize(("x", "y"), _tables()[30:])
def test_natural_spline_and_its_derivatives(x: np.ndarray, y: np.ndarray) -> None:
    """Uneven steps make dgtsv interchange rows: those are the same bits too."""
    theirs, ours = CubicSpline(x, y, bc_type="natural"), ppoly.natural_spline(x, y)
    assert _same(ours.x, theirs.x) and _same(ours.c, theirs.c)
    for nu in (1, 2):
        assert _same(ours.derivative(nu).c, theirs.derivative(nu).c)


def test_trapezoid_pieces() -> None:
    """A piecewise linear PPoly (the trapezoid pulse) integrates as SciPy's."""
    knots, c = np.array([0.0, 0.01, 0.03, 0.05]), np.array([[100.0, 0.0, -100.0],
                                                            [0.0, 1.0, 1.0]])
    for nu in (1, 2):
        assert _same(ppoly.PPoly(c, knots).antiderivative(nu).c,
                     ScipyPPoly(c, knots).antiderivative(nu).c)


def test_loading_the_main_job_imports_no_scipy() -> None:
    """The main job's scenario (pulse tables, CFC filter, the model) loads no SciPy package.

    (Only the compiled filter of :mod:`pinneck.analysis.iir`, loaded alone.)
    """
    code = ("import sys\nfrom pathlib import Path\n"
            "from pinneck.physics.scenario import load_scenario\n"
            "load_scenario(Path('examples/nbdl_15g_frontal.toml'))\n"
            "names = set(sys.modules) - {'scipy.signal._sigtools'}\n"
            "print(sorted({m.split('.')[0] for m in names} & "
            "{'scipy', 'pandas', 'yourdfpy', 'trimesh', 'matplotlib'}))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True, cwd=Path(__file__).parents[1])
    assert out.stdout.strip() == "[]"
