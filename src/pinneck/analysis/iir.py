"""The recursive filter the SAE J211/1 CFC filter runs, without importing ``scipy.signal``.

``import scipy.signal`` costs 0.4-0.7 s (it loads ``scipy.stats`` and parses hundreds of
docstrings), a fifth of ``pinneck run`` of the main job, for one function: the direct-form II
transposed recursion of :func:`scipy.signal.lfilter`. :func:`lfilter` calls that same compiled
routine (``scipy.signal._sigtools._linear_filter``), loaded alone from its extension file, and
:func:`lfilter_zi` solves the same linear system as :func:`scipy.signal.lfilter_zi`, so the
results are the same bits (``tests/test_iir.py`` holds them together). Where the extension
cannot be loaded alone (another SciPy layout), both fall back to ``scipy.signal`` itself.
"""

from __future__ import annotations

import importlib.machinery
import importlib.util
import sys
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

_NAME = "scipy.signal._sigtools"
_LINEAR_FILTER: list[Callable[..., Any]] = []


def _linear_filter() -> Callable[..., Any]:
    """SciPy's compiled ``_linear_filter`` (loaded once), else ``scipy.signal.lfilter``."""
    if _LINEAR_FILTER:
        return _LINEAR_FILTER[0]
    module = sys.modules.get(_NAME)
    if module is None:
        module = _load_alone()
    func = getattr(module, "_linear_filter", None) if module is not None else None
    if func is None:  # pragma: no cover - another SciPy layout
        from scipy import signal

        def func(b: Any, a: Any, x: Any, axis: int, zi: Any) -> Any:
            return signal.lfilter(b, a, x, axis=axis, zi=zi)

    _LINEAR_FILTER.append(func)
    return func


def _load_alone() -> Any:
    """The ``_sigtools`` extension module, without running ``scipy/signal/__init__.py``."""
    spec = importlib.util.find_spec("scipy")
    if spec is None or spec.origin is None:  # pragma: no cover - SciPy is a dependency
        return None
    folder = Path(spec.origin).parent / "signal"
    for suffix in importlib.machinery.EXTENSION_SUFFIXES:
        path = folder / f"_sigtools{suffix}"
        if path.is_file():
            try:
                loader = importlib.machinery.ExtensionFileLoader(_NAME, str(path))
                found = importlib.util.spec_from_file_location(_NAME, path, loader=loader)
                if found is None:  # pragma: no cover
                    return None
                module = importlib.util.module_from_spec(found)
                loader.exec_module(module)
            except ImportError:  # pragma: no cover - e.g. an ABI mismatch
                return None
            return module
    return None  # pragma: no cover


def lfilter(b: NDArray[np.float64], a: NDArray[np.float64], x: NDArray[np.float64],
            zi: NDArray[np.float64]) -> NDArray[np.float64]:
    """Filter ``x`` (1-D) with the rational filter b/a from the state ``zi``; return y.

    The same result, bit for bit, as ``scipy.signal.lfilter(b, a, x, zi=zi)[0]`` for float64
    arrays (``a[0] != 0``; the coefficients are normalised by it, as SciPy does).

    Args:
        b: Numerator coefficients, shape (n,).
        a: Denominator coefficients, shape (n,), ``a[0] != 0``.
        x: Samples, shape (N,).
        zi: Initial state of the delays, shape (n - 1,).
    """
    b = np.array(b, dtype=np.float64)
    a = np.array(a, dtype=np.float64)
    x = np.asarray(x, dtype=np.float64)
    zi = np.asarray(zi, dtype=np.float64)
    y, _ = _linear_filter()(b, a, x, -1, zi)
    return np.asarray(y)


def lfilter_zi(b: NDArray[np.float64], a: NDArray[np.float64]) -> NDArray[np.float64]:
    """The steady-state delays of :func:`lfilter` for a unit step input.

    The linear system of :func:`scipy.signal.lfilter_zi`, solved the same way (the same bits)
    for coefficient arrays of equal length with ``a[0] != 0``.
    """
    b = np.asarray(b, dtype=np.float64)
    a = np.asarray(a, dtype=np.float64)
    if a[0] != 1.0:
        b = b / a[0]
        a = a / a[0]
    n = a.shape[0]
    companion = np.zeros((n - 1, n - 1), dtype=a.dtype)  # scipy.linalg.companion(a)
    companion[0] = -a[1:] / a[0]
    companion[list(range(1, n - 1)), list(range(0, n - 2))] = 1
    i_minus_a = np.eye(n - 1) - companion.T
    rhs = b[1:] - a[1:] * b[0]
    return np.asarray(np.linalg.solve(i_minus_a, rhs))
