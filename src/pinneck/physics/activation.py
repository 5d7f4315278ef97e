"""Muscle activation that follows the pulse: a reflex delay and a first-order rise.

A muscle of fixed strength acts in every NBDL run as a constant brake (its moment is above
0.9 of its strength from 5 deg of head flexion to the peak, ``docs/validation.md``): it takes
the same moment from a 15 g load as from an 8 g one, while the volunteers' peak head rotations
ask for about 1.5 times more muscle moment at 15 g. Volunteers' neck muscles are not at a
fixed level in a sled test: their EMG rises after a latency of about 60-80 ms from the onset
of the sled's acceleration, and its amplitude grows with the severity of the pulse (e.g.
Siegmund et al. 2003, Spine 28(7):671-679; Brault et al. 2000, J Biomech 33:1471-1478). This
module gives the muscles that activation:

    u(t) = tone + (1 - tone) tanh(|a_T1(t)| / a_ref)          excitation, 0 < u <= 1 [-]
    tau da/dt = u(t - delay) - a(t),   a(0) = tone              activation [-]

with |a_T1| the magnitude of the driven point's prescribed acceleration [m/s²] (the pulse the
subject feels, before gravity; u = tone before the pulse, and before t = delay), ``tone`` the
pre-impact activation, ``a_ref`` the acceleration that excites the reflex to tanh(1) = 0.76 of
its range, ``delay`` the reflex latency and ``tau`` the excitation-activation time constant
(10-40 ms for activation and deactivation, Zajac 1989, Crit Rev Biomed Eng 17:359-411). The
muscles' moment (:mod:`pinneck.physics.muscles`) is multiplied by a(t): a muscle's force and its
short-range stiffness and damping scale with its activation.

The torso's motion is prescribed, so a(t) does not depend on the neck's state: it is a
function of time, computed once per run (the linear ODE solved exactly on a grid for an input
linear between grid points) and interpolated. It adds no state to the integration; it is a
feed-forward of the pulse (the stretch of the neck's muscles, which the reflex senses, follows
the pulse here because the head lags the torso), not a feedback of the head's motion.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from pinneck.checks import values as values_check
from pinneck.exceptions import InputError

#: Keys of a ``[muscles.activation]`` table, with their units and allowed ranges.
KEYS: dict[str, tuple[str, float, float]] = {
    "tone": ("-", 0.0, 1.0),
    "reference_acceleration": ("m/s²", 1e-3, 1e4),
    "delay": ("s", 0.0, 0.5),
    "time_constant": ("s", 1e-4, 1.0),
}
#: Grid step of the activation's exact solution [s] (its interpolation error is below 1e-4
#: of the activation's range for a time constant of 20 ms).
GRID_STEP_S = 2.5e-4


@dataclass(frozen=True)
class ActivationParams:
    """Reflex activation of the postural muscles (see the module docstring).

    Attributes:
        tone: Activation before the reflex, in (0, 1] [-].
        reference_acceleration: Pulse acceleration that excites the reflex to tanh(1) of
            its range [m/s²].
        delay: Reflex latency [s].
        time_constant: Excitation-activation time constant [s].
        source: Where the numbers come from.
    """

    tone: float
    reference_acceleration: float
    delay: float = 0.07
    time_constant: float = 0.02
    source: str = ""

    def to_toml(self) -> list[str]:
        """Lines of the ``[muscles.activation]`` table."""
        src = self.source.replace("\\", "\\\\").replace('"', '\\"')
        return ["[muscles.activation]", f"tone = {self.tone!r}  # -",
                f"reference_acceleration = {self.reference_acceleration!r}  # m/s²",
                f"delay = {self.delay!r}  # s", f"time_constant = {self.time_constant!r}  # s",
                f'source = "{src}"', ""]


def activation_from_dict(table: Any, source: str) -> ActivationParams:
    """Validate a ``[muscles.activation]`` table (keys :data:`KEYS` and ``source``).

    Raises:
        InputError: A missing, unknown or bad key; the message names file, key and value.
    """
    table = values_check.table(source, "muscles.activation", table, [*KEYS, "source"])
    values: dict[str, float] = {}
    for key, (unit, lo, hi) in KEYS.items():
        if key not in table:
            if key in ("delay", "time_constant"):
                continue
            raise InputError(source, f"muscles.activation.{key}", None,
                             f"a number in {unit} (missing)")
        v = table[key]
        ok = (not isinstance(v, bool) and isinstance(v, int | float) and math.isfinite(v)
              and lo <= v <= hi and not (key == "tone" and v == 0))
        if not ok:
            what = "in (0, 1]" if key == "tone" else f"in [{lo:g}, {hi:g}] {unit}"
            raise InputError(source, f"muscles.activation.{key}", v, f"a finite number {what}")
        values[key] = float(v)
    src = values_check.optional_text(source, "muscles.activation", table, "source")
    return ActivationParams(**values, source=src)


class Activation:
    """The activation a(t) of one run: a function of time from the prescribed pulse.

    Args:
        motion: The run's torso motion (:class:`pinneck.physics.excitation.TorsoMotion`): its
            translation profiles give the driven point's acceleration.
        params: The activation parameters.
    """

    def __init__(self, motion: Any, params: ActivationParams) -> None:
        self.motion = motion
        self.params = params
        self._t = np.zeros(1)
        self._a = np.array([params.tone])
        self._u_prev = params.tone

    def excitation(self, t: float) -> float:
        """Excitation u(t) of the reflex (no delay), in (0, 1] [-]."""
        p = self.params
        if t < 0.0:
            return p.tone
        acc = [prof.avp(t)[0] for prof in self.motion.translation]
        mag = math.sqrt(acc[0] ** 2 + acc[1] ** 2 + acc[2] ** 2)
        return p.tone + (1.0 - p.tone) * math.tanh(mag / p.reference_acceleration)

    def _extend(self, t_end: float) -> None:
        """Solve the activation ODE exactly on the grid up to at least ``t_end``."""
        p = self.params
        h = GRID_STEP_S
        n_new = int(math.ceil((t_end - self._t[-1]) / h)) + 1
        n_new = max(n_new, int(0.05 / h))  # in chunks of at least 50 ms
        decay = math.exp(-h / p.time_constant)
        ramp = p.time_constant / h * (1.0 - decay)
        t0 = float(self._t[-1])
        ts = t0 + h * np.arange(1, n_new + 1)
        out = np.empty(n_new)
        a, u0 = float(self._a[-1]), self._u_prev
        for i, t in enumerate(ts):
            u1 = self.excitation(float(t) - p.delay)
            # exact for u linear on the step: a' = (u - a)/tau
            a = u1 + (a - u0) * decay - (u1 - u0) * ramp
            out[i] = a
            u0 = u1
        self._u_prev = u0
        self._t = np.concatenate([self._t, ts])
        self._a = np.concatenate([self._a, out])

    def __call__(self, t: float) -> float:
        """Activation a(t) [-] (the tone for t <= 0)."""
        if t <= 0.0:
            return self.params.tone
        if t > self._t[-1]:
            self._extend(t)
        return float(np.interp(t, self._t, self._a))
