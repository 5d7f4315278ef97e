"""Checks of a run before it starts, and its budget while it runs.

Before: the integration options (tolerances in range, ``t_end`` and the output size within
their limits, a step count the run can afford) and the types of :func:`pinneck.simulate`'s
arguments. While it runs: :class:`RunBudget` counts the integrator's steps and the wall-clock
time and stops the run with a :class:`~pinneck.exceptions.BudgetError` that names the limit
and how to raise it.
"""

from __future__ import annotations

import math
import time
from typing import Any

import numpy as np

from pinneck.checks import limits
from pinneck.checks.values import number
from pinneck.exceptions import BudgetError, InputError

_RAISE = ("raise it with [integration] {key} = ... in the scenario, or "
          "IntegrationOptions({key}=...)")


def how_to_raise(key: str) -> str:
    """The sentence telling how to raise the budget ``key``."""
    return _RAISE.format(key=key)


def check_options(opts: Any, source: str = "integration") -> None:
    """Check :class:`~pinneck.physics.simulate.IntegrationOptions` beyond positivity.

    Raises:
        InputError: A tolerance out of range, ``t_end`` beyond ``max_t_end``, more output
            samples than ``max_samples`` or a ``max_step`` that needs more than ``max_steps``
            steps (each message names the limit and how to raise it).
    """
    for key in ("max_samples", "max_steps"):
        value = getattr(opts, key)
        if isinstance(value, bool) or not isinstance(value, int | np.integer) or value < 1:
            raise InputError(source, key, value, "a whole number >= 1")
    number(source, "time_budget_s", opts.time_budget_s, lo=0.0, lo_open=True, unit="s")
    number(source, "max_t_end", opts.max_t_end, lo=0.0, lo_open=True, unit="s")
    number(source, "rtol", opts.rtol, lo=1e-13, hi=limits.MAX_RTOL,
           why="beyond 10 % per step the error control controls nothing; docs/inputs.md")
    number(source, "atol", opts.atol, lo=0.0, hi=limits.MAX_ATOL, lo_open=True,
           unit="[m, rad, m/s, rad/s]",
           why="1 mm / 1 mrad, the width of the translational stops; docs/inputs.md")
    if opts.t_end > opts.max_t_end:
        raise InputError(source, "t_end", opts.t_end,
                         f"at most max_t_end = {opts.max_t_end:g} s (a crash's head-neck "
                         f"response is over within 0.5 s); {how_to_raise('max_t_end')}")
    samples = math.floor(opts.t_end / opts.dt_out + 1e-9) + 1
    if samples > opts.max_samples:
        raise InputError(source, "dt_out", opts.dt_out,
                         f"an output step giving at most max_samples = {opts.max_samples} "
                         f"samples (t_end / dt_out + 1 = {samples:.3g}); "
                         f"{how_to_raise('max_samples')}")
    if math.isfinite(opts.max_step) and opts.t_end / opts.max_step > opts.max_steps:
        raise InputError(source, "max_step", opts.max_step,
                         f"a step limit needing at most max_steps = {opts.max_steps} steps "
                         f"(t_end / max_step = {opts.t_end / opts.max_step:.3g}); "
                         f"{how_to_raise('max_steps')}")
    for key in ("translation_limit", "rotation_limit"):
        number(source, key, getattr(opts, key), lo=0.0, lo_open=True)


def check_simulate_args(neck: Any, tissue: Any, motion: Any, options: Any) -> None:
    """Check the types of :func:`pinneck.simulate`'s arguments (not their values).

    Raises:
        InputError: An argument of the wrong type, naming it and the type expected.
    """
    from pinneck.occupant.model import NeckModel
    from pinneck.physics.excitation import TorsoMotion
    from pinneck.physics.simulate import IntegrationOptions
    from pinneck.physics.tissue import TissueSet

    for key, value, kind, allowed in (
            ("neck", neck, NeckModel, "a NeckModel (pinneck.load_model)"),
            ("tissue", tissue, TissueSet, "a TissueSet (pinneck.load_tissue)"),
            ("motion", motion, TorsoMotion, "a TorsoMotion (pinneck.physics.excitation)"),
            ("options", options, (IntegrationOptions, type(None)),
             "an IntegrationOptions or None")):
        if not isinstance(value, kind):
            text = repr(value)
            raise InputError("simulate", key, f"{type(value).__name__} {text[:60]}", allowed)


class RunBudget:
    """Step and wall-clock budget of one integration.

    Args:
        max_steps: Most integrator steps (calls of the step event) allowed.
        time_budget_s: Most wall-clock time allowed [s].
    """

    def __init__(self, max_steps: int, time_budget_s: float) -> None:
        self.max_steps = int(max_steps)
        self.time_budget_s = float(time_budget_s)
        self.steps = 0
        self._start = time.perf_counter()
        self._next_clock = 64

    def tick(self, t: float) -> None:
        """Count one step at simulated time ``t`` [s]; raise BudgetError past a limit."""
        self.steps += 1
        if self.steps > self.max_steps:
            raise BudgetError(
                f"integration stopped at t = {t:.6g} s after {self.max_steps} steps "
                f"(max_steps = {self.max_steps}): the run is far stiffer or longer than a "
                f"crash run; {how_to_raise('max_steps')}", t, "max_steps", self.max_steps)
        if self.steps >= self._next_clock:  # the clock is read every 64 steps
            self._next_clock += 64
            wall = time.perf_counter() - self._start
            if wall > self.time_budget_s:
                raise BudgetError(
                    f"integration stopped at t = {t:.6g} s after {wall:.0f} s of wall-clock "
                    f"time (time_budget_s = {self.time_budget_s:g}); "
                    f"{how_to_raise('time_budget_s')}", t, "time_budget_s",
                    self.time_budget_s)
