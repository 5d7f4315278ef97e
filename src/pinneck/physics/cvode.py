"""SUNDIALS CVODE as an integration method (``method = "CVODE"``), through scikit-sundae.

CVODE is the variable-order BDF integrator of SUNDIALS (Hindmarsh et al. 2005, ACM TOMS
31:363-396), the same family of methods as scipy's ``BDF``, but with its step control, Newton
iteration and linear algebra in C. With the same right-hand side, analytic Jacobian and
tolerances it takes fewer right-hand sides and about a third of the wall time of scipy's
``BDF`` on an NBDL run (``benchmarks/bench_default.py``); the two agree within the
tolerances (``tests/test_cvode.py``).

It is optional: scikit-sundae (BSD-3-Clause, https://github.com/NatLabRockies/scikit-sundae)
has wheels for x86-64 Linux, macOS and Windows, not for ARM Linux. ``pip install
"pinneck[cvode]"`` adds it; without it, ``method = "CVODE"`` is refused with an
:class:`InputError` that says so.
"""

from __future__ import annotations

import importlib.util
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from pinneck.exceptions import InputError

#: The method name in :class:`pinneck.physics.simulate.IntegrationOptions`.
NAME = "CVODE"
#: Largest number of internal steps between two output times (CVODE's default is 500).
MAX_STEPS_PER_OUTPUT = 100_000


def available() -> bool:
    """Whether scikit-sundae is installed."""
    return importlib.util.find_spec("sksundae") is not None


def require(source: str = "integration") -> None:
    """Raise a clear error when scikit-sundae is missing.

    Raises:
        InputError: scikit-sundae is not installed (names the method and how to install it).
    """
    if not available():
        raise InputError(source, "method", NAME,
                         "an installed integrator: CVODE needs scikit-sundae (pip install "
                         "'pinneck[cvode]'; wheels for x86-64 Linux, macOS and Windows), or "
                         "use method = \"BDF\"")


@dataclass
class CvodeSolution:
    """The fields of :func:`scipy.integrate.solve_ivp`'s result that pinneck reads.

    Attributes:
        t: Output times reached [s], shape (k,).
        y: States at those times, shape (n, k).
        status: 0 done, 1 a terminal event stopped it, -1 the integrator failed.
        message: CVODE's message.
        nfev: Right-hand-side evaluations.
        njev: Jacobian evaluations.
        nlu: Not reported by CVODE through scikit-sundae: -1.
        t_events: One array of event times (the first entry: the terminal event).
        y_events: One array of event states, shape (m, n).
    """

    t: np.ndarray
    y: np.ndarray
    status: int
    message: str
    nfev: int
    njev: int
    nlu: int = -1
    t_events: list[np.ndarray] = field(default_factory=list)
    y_events: list[np.ndarray] = field(default_factory=list)


def solve(fun: Callable[[float, np.ndarray], np.ndarray],
          jac: Callable[[float, np.ndarray], np.ndarray],
          t_eval: np.ndarray, y0: np.ndarray, *, rtol: float, atol: float,
          max_step: float, event: Callable[[float, np.ndarray], float] | None = None
          ) -> CvodeSolution:
    """Integrate dy/dt = fun(t, y) with CVODE's BDF and a dense analytic Jacobian.

    Args:
        fun: Right-hand side, returns shape (n,).
        jac: Jacobian d fun / d y, returns shape (n, n).
        t_eval: Output times [s], strictly increasing, t_eval[0] the start, shape (k,).
        y0: State at t_eval[0], shape (n,).
        rtol: Relative tolerance.
        atol: Absolute tolerance.
        max_step: Largest step [s] (``inf``: unbounded).
        event: Terminal event: integration stops where it crosses zero (either direction).

    Returns:
        The solution at the output times reached.
    """
    require()
    from sksundae.cvode import CVODE

    def rhs(t: float, y: np.ndarray, yp: np.ndarray) -> None:
        yp[:] = fun(t, y)

    def jacobian(t: float, y: np.ndarray, yp: np.ndarray, jj: np.ndarray) -> None:
        jj[:, :] = jac(t, y)

    opts: dict = {"method": "BDF", "rtol": rtol, "atol": atol, "jacfn": jacobian,
                  "linsolver": "dense", "max_num_steps": MAX_STEPS_PER_OUTPUT,
                  "max_step": 0.0 if not np.isfinite(max_step) else float(max_step)}
    if event is not None:
        def events(t: float, y: np.ndarray, out: np.ndarray) -> None:
            out[0] = event(t, y)

        events.terminal = [True]  # type: ignore[attr-defined]
        opts.update(eventsfn=events, num_events=1)
    res = CVODE(rhs, **opts).solve(np.asarray(t_eval, dtype=float), np.asarray(y0, dtype=float))
    t, y = np.asarray(res.t, dtype=float), np.asarray(res.y, dtype=float)
    t_events = [] if res.t_events is None else [np.asarray(res.t_events, dtype=float)]
    y_events = [] if res.y_events is None else [np.asarray(res.y_events, dtype=float)]
    hit = bool(t_events and t_events[0].size)
    if hit and t.size and t[-1] == t_events[0][0] and t[-1] not in t_eval:
        t, y = t[:-1], y[:-1]  # scikit-sundae appends the terminal event to the output
    status = 1 if hit else (0 if res.success else -1)
    return CvodeSolution(t, y.T.copy(), status, str(res.message), int(res.nfev),
                         int(res.njev), t_events=t_events, y_events=y_events)
