"""Run a simulation: integrate the neck under a prescribed torso motion with scipy's solve_ivp.

(Or with SUNDIALS CVODE, ``method = "CVODE"``, when scikit-sundae is installed:
:mod:`pinneck.physics.cvode`.)

The state is y = [q_n, v_n] (neck coordinates and rates; nq == nv for the neck). The torso's
six coordinates are prescribed, not integrated. The run starts at rest in the upright posture,
in static equilibrium: a constant tissue preload (the generalized forces that hold the upright
neck against gravity, :meth:`HybridDynamics.static_load`) is added to the stop law.
"""

from __future__ import annotations

import math
import time as _time
from dataclasses import asdict
from typing import TYPE_CHECKING, Any

import numpy as np

from pinneck.checks.run import RunBudget, check_simulate_args
from pinneck.checks.values import float_array
from pinneck.exceptions import BudgetError, InputError, IntegrationError
from pinneck.io.records import run_metadata
from pinneck.io.results import Result, Series
from pinneck.occupant.model import NeckModel
from pinneck.occupant.posture import Posture
from pinneck.physics import core, cvode
from pinneck.physics.activation import Activation
from pinneck.physics.channels import compute_channels, criteria_channels
from pinneck.physics.dynamics import HybridDynamics
from pinneck.physics.excitation import TorsoMotion, TorsoState
from pinneck.physics.muscle_damping import with_joint_damping
from pinneck.physics.muscles import MuscleForces
from pinneck.physics.options import IMPLICIT, METHODS, IntegrationOptions, output_times
from pinneck.physics.progress import ProgressBar
from pinneck.physics.tissue import TissueSet, stop_force, stop_force_derivatives
from pinneck.physics.tissue.arms import ArmStates
from pinneck.physics.tissue.law import StopLawEvaluator

if TYPE_CHECKING:  # pragma: no cover
    from pinneck.physics.contact import ContactModel, ContactSetup

#: IntegrationOptions, METHODS and IMPLICIT live in :mod:`pinneck.physics.options`; re-exported
#: here.
__all__ = ["IMPLICIT", "METHODS", "IntegrationOptions", "NeckSystem", "output_times", "simulate"]


class NeckSystem(ArmStates):
    """The right-hand side f(t, y) of the neck's equations of motion.

    Args:
        neck: Loaded model.
        tissue: Tissue parameters (must cover every free component of every joint).
        motion: Prescribed torso motion.
        gravity: Whether gravity acts.
        preload: Whether the upright posture is held in equilibrium by a tissue preload.
        muscles: Whether the tissue set's postural muscles (``tissue.muscles``) act.
    """

    def __init__(self, neck: NeckModel, tissue: TissueSet, motion: TorsoMotion, *,
                 gravity: bool = True, preload: bool = True, muscles: bool = True,
                 posture: Posture | None = None) -> None:
        self.neck = neck
        self.tissue = tissue
        self.motion = motion
        self.dynamics = HybridDynamics(neck, gravity=gravity)
        self.params = tissue.arrays_for(neck)
        self.unloading = tissue.unloading
        self.n = self.dynamics.n
        # Start posture (pinneck.occupant.posture): the tissue's neutral posture q0; None = upright.
        self.q0 = None if posture is None else np.asarray(posture.neck_q0, dtype=float)
        self._shift = None if self.q0 is None else np.concatenate([self.q0, np.zeros(self.n)])
        self.preload = (self.dynamics.static_load(self.q0, motion.state(0.0).q) if preload
                        else np.zeros(self.n))
        self.muscles = (MuscleForces(self.dynamics.model, neck.body("head").frame_id,
                                     motion.state(0.0).q, tissue.muscles, neck_q0=self.q0)
                        if muscles and tissue.muscles is not None else None)
        if self.muscles is not None and tissue.muscles is not None:  # the muscles damp too
            self.params = with_joint_damping(self.params, neck, tissue.muscles)
        #: Reflex activation a(t) of the muscles (pinneck.physics.activation), None: always 1.
        self.activation = (Activation(motion, tissue.muscles.activation)
                           if self.muscles is not None and tissue.muscles is not None
                           and tissue.muscles.activation is not None else None)
        self.nfev = 0
        self._limits = np.array([
            self._limit_of(k) for c in neck.connections for k in c.components])
        self._names = neck.coordinate_names()
        # Hot-path state: the torso's (q, v, a) at the last time asked for (implicit methods
        # ask for the same t several times), and a preallocated stop-law evaluator.
        self._torso_values: tuple[float, ...] = ()
        self._torso_qv: tuple[np.ndarray, np.ndarray] = (np.zeros(7), np.zeros(6))
        self._tau = np.zeros(self.n)
        self._t_torso: float | None = None
        self._motion_of_cache: TorsoMotion | None = None
        self._stop: StopLawEvaluator | None = None
        self._stop_key: tuple = ()
        self._limit_cache: tuple[tuple[float, float], np.ndarray] | None = None
        #: Head contacts (:mod:`pinneck.physics.contact`), set by ``ContactModel(system, setup)``:
        #: the state grows by their memories and every evaluation goes through them (Python only).
        self.contacts: ContactModel | None = None
        #: The stops' viscoelastic arms (ArmStates: ``visco``, ``m``): y = [q_n; v_n; w].
        self._visco = (0, None)

    def _stop_law(self) -> StopLawEvaluator:
        """The stop-law evaluator, rebuilt if params, unloading or preload were replaced."""
        key = (id(self.params), self.unloading, id(self.preload))
        if self._stop is None or key != self._stop_key:
            self._stop = StopLawEvaluator(self.params, self.unloading, self.preload)
            self._stop_key = key
        return self._stop

    @staticmethod
    def _limit_of(component: str) -> float:
        return 0.0 if component.startswith("r") else 1.0

    def tissue_forces(self, qn: np.ndarray, vn: np.ndarray,
                      w: np.ndarray | None = None) -> np.ndarray:
        """Generalized tissue forces (stop law + preload + arms), shape (n,) [N, N·m].

        ``w``: the viscoelastic arms' states, shape (m,) (None: relaxed arms, no arm force).
        """
        x = qn if self.q0 is None else qn - self.q0
        out = stop_force(x, vn, self.params, self.unloading) + self.preload
        arm = self._arm(qn, w)
        if arm is not None:
            out[arm[0].index] += arm[3]
        return out

    def torso_state(self, t: float, y: np.ndarray) -> TorsoState:
        """The torso's state at time t for the state y (a seat may carry it: contacts)."""
        if self.contacts is not None:
            return self.contacts.torso_state(t, y)
        return self.motion.state(t)

    def muscle_forces(self, t: float, qn: np.ndarray, vn: np.ndarray) -> np.ndarray:
        """Generalized forces of the postural muscles at time t, shape (n,) (zero if none)."""
        if self.muscles is None:
            return np.zeros(self.n)
        torso = self.motion.state(t)
        out = self.muscles.forces(torso.q, torso.v, qn, vn)
        return out if self.activation is None else self.activation(t) * out

    def muscle_moment(self, t: float, qn: np.ndarray, vn: np.ndarray) -> np.ndarray:
        """Muscle moment on the head, world frame, shape (3,) [N·m] (zero if none)."""
        if self.muscles is None:
            return np.zeros(3)
        torso = self.motion.state(t)
        out = self.muscles.moment(torso.q, torso.v, qn, vn)
        return out if self.activation is None else self.activation(t) * out

    def accelerations(self, t: float, qn: np.ndarray, vn: np.ndarray,
                      extra: np.ndarray | None = None) -> np.ndarray:
        """Neck accelerations at time t, shape (n,) (``extra``: the contacts' states)."""
        if self.contacts is not None:
            return self.contacts.accelerations(t, qn, vn, np.zeros(self.contacts.m)
                                               if extra is None else extra)
        return self.dynamics.accelerations(
            self.motion.state(t), qn, vn,
            self.tissue_forces(qn, vn, extra) + self.muscle_forces(t, qn, vn))

    def __call__(self, t: float, y: np.ndarray) -> np.ndarray:
        """solve_ivp right-hand side: dy/dt = [v_n, a_n].

        The hot path: the same values as :meth:`accelerations` (its slow, obviously-correct
        twin is :meth:`HybridDynamics.reference_accelerations` with :meth:`tissue_forces`),
        with preallocated buffers, a buffered stop law (StopLawEvaluator) and the torso state
        cached per time.
        """
        self.nfev += 1
        if self.contacts is not None:
            return self.contacts.rates(t, y)
        n = self.n
        if t != self._t_torso or self.motion is not self._motion_of_cache:
            self._t_torso = None  # not valid while being refilled
            values = self._torso_values = self.motion.state_values(t)
            if self.muscles is not None:  # the muscles take the torso's q and v as arrays
                self._torso_qv = (np.array(values[:7]), np.array(values[7:13]))
            self._t_torso = t
            self._motion_of_cache = self.motion
        key = (id(self.params), self.unloading, id(self.preload))
        stop = self._stop
        if stop is None or key != self._stop_key:
            stop = self._stop_law()
        arm = self._arm(y[:n], y[2 * n:])
        if arm is not None:  # [q; v; w]: the stop law sees [q; v] only
            y = y[:2 * n]
        tau = stop(y if self._shift is None else y - self._shift, out=self._tau)
        if arm is not None:
            tau[arm[0].index] += arm[3]
        if self.muscles is not None:
            mus = self.muscles.forces(*self._torso_qv, y[:n], y[n:])
            tau += mus if self.activation is None else self.activation(t) * mus
        out = np.empty(2 * n + (0 if arm is None else arm[0].m))
        out[:n] = y[n:]
        out[n:2 * n] = self.dynamics.fast_accelerations(self._torso_values, y[:n], y[n:], tau)
        if arm is not None:
            out[2 * n:] = arm[1] / arm[0].tau1
        return out

    def jacobian(self, t: float, y: np.ndarray) -> np.ndarray:
        """D f / d y, shape (2n, 2n), from Pinocchio's RNEA derivatives (for implicit methods)."""
        if self.contacts is not None:
            return self.contacts.jacobian(t, y)
        n = self.n
        qn = y[:n]
        vn = y[n:2 * n]
        torso = self.motion.state(t)
        dfq, dfv = stop_force_derivatives(qn if self.q0 is None else qn - self.q0, vn,
                                          self.params, self.unloading)
        arm = self._arm(qn, y[2 * n:])
        tau = self.tissue_forces(qn, vn, None if arm is None else y[2 * n:])
        if arm is not None:  # dF_arm/dx = -g1 dP/dx
            dfq = dfq.copy()
            dfq[arm[0].index] += -arm[0].g1 * arm[2]
        if self.muscles is not None:
            tm, dmq, dmv = self.muscles.derivatives(torso.q, torso.v, qn, vn)
            if self.activation is not None:
                act = self.activation(t)
                tm, dmq, dmv = act * tm, act * dmq, act * dmv
            tau = tau + tm
            dfq, dfv = np.diag(dfq) + dmq, np.diag(dfv) + dmv
        an = self.dynamics.accelerations(torso, qn, vn, tau)
        if arm is None:
            return self._assemble(*self.dynamics.acceleration_jacobians(torso, qn, vn, an,
                                                                        dfq, dfv))
        dtau_dw = np.zeros((n, arm[0].m))  # dF_arm/dw = +g1
        dtau_dw[arm[0].index, np.arange(arm[0].m)] = arm[0].g1
        daq, dav, daw = self.dynamics.acceleration_jacobians(torso, qn, vn, an, dfq, dfv,
                                                             extra=dtau_dw)
        return self._assemble(daq, dav, daw, arm[2])

    def worst_joint(self, y: np.ndarray, opts: IntegrationOptions) -> tuple[str, float]:
        """Coordinate furthest beyond its divergence limit, and that ratio."""
        lkey = (opts.translation_limit, opts.rotation_limit)
        if self._limit_cache is None or self._limit_cache[0] != lkey:
            self._limit_cache = (lkey, np.where(self._limits > 0.5, opts.translation_limit,
                                                opts.rotation_limit))
        ratio = np.abs(y[: self.n]) / self._limit_cache[1]
        i = int(np.argmax(ratio))
        if math.isfinite(ratio[i]) and np.isfinite(y[self.n:]).all():  # the common case
            return self._names[i], float(ratio[i])
        ratio = np.where(np.isfinite(ratio), ratio, np.inf)
        rate = np.abs(y[self.n:])
        ratio = np.where(np.isfinite(rate), ratio, np.inf)
        i = int(np.argmax(ratio))
        return self._names[i], float(ratio[i])


def simulate(
    neck: NeckModel,
    tissue: TissueSet,
    motion: TorsoMotion,
    *,
    options: IntegrationOptions | None = None,
    gravity: bool = True,
    preload: bool = True,
    muscles: bool = True,
    initial_velocity: np.ndarray | None = None,
    posture: Posture | None = None,
    progress: bool = False,
    meta: dict | None = None,
    contacts: ContactSetup | None = None,
) -> Result:
    """Simulate the head-neck response to a prescribed torso motion.

    Args:
        neck: Loaded model (:func:`pinneck.load_model`).
        tissue: Tissue parameters (:func:`pinneck.load_tissue`).
        motion: Prescribed torso motion (:mod:`pinneck.physics.excitation`).
        options: Integration parameters (defaults: 0.3 s, rtol 1e-6, atol 1e-8, BDF, 1 ms out).
        gravity: Whether gravity acts (-Z, 9.80665 m/s²).
        preload: Hold the upright posture in equilibrium at t = 0 by a tissue preload.
        muscles: Let the tissue set's postural muscles act (:mod:`pinneck.physics.muscles`); no
            effect for a set without ``[muscles]``.
        initial_velocity: Neck rates at t = 0, shape (nv_neck,) [m/s, rad/s]; default zero.
        posture: Start posture (:mod:`pinneck.occupant.posture`): the neck starts at its
            ``neck_q0``, the tissue's neutral posture; the torso's pitch is in ``motion``
            (:meth:`~pinneck.occupant.posture.Posture.torso_motion`). Default: upright.
        progress: Show a progress bar on stderr.
        meta: Extra metadata stored in the result (e.g. the scenario).
        contacts: Head restraint, seat and airbag surfaces (:mod:`pinneck.physics.contact`).

    Returns:
        The time histories of every body, point and joint.

    Raises:
        IntegrationError: The integration failed or diverged; the message names the time and
            the worst joint coordinate.
    """
    check_simulate_args(neck, tissue, motion, options)
    opts = options or IntegrationOptions()
    budget = RunBudget(opts.max_steps, opts.time_budget_s)
    system = NeckSystem(neck, tissue, motion, gravity=gravity, preload=preload,
                        muscles=muscles, posture=posture)
    n = system.n
    y0 = np.zeros(2 * n) if system._shift is None else system._shift.copy()
    if initial_velocity is not None:
        v0 = float_array("simulate", "initial_velocity", initial_velocity)
        if v0.shape != (n,) or not np.all(np.isfinite(v0)):
            raise InputError("simulate", "initial_velocity", f"shape {v0.shape}",
                             f"a finite array of shape ({n},)")
        y0[n:] = v0
    if system.m:  # the stops' viscoelastic arms, relaxed at the start: w = P(x0)
        if contacts is not None:
            raise InputError("simulate", "contacts", contacts.describe(), "no head contacts "
                             "with stops with viscoelastic arms (g1 > 0): not implemented")
        y0 = np.concatenate([y0, system.arm_start(y0[:n])])
    if contacts is not None:
        from pinneck.physics.contact import ContactModel

        y0 = np.concatenate([y0, ContactModel(system, contacts).initial_state()])
    t_out = output_times(opts.t_end, opts.dt_out)
    t_fine = (output_times(opts.t_end, opts.dt_high_rate)
              if 0 < opts.dt_high_rate < opts.dt_out else np.zeros(0))
    t_eval = np.union1d(t_out, t_fine)
    bar = ProgressBar(opts.t_end, enabled=progress, desc=f"simulate {neck.name}")

    def event_diverged(t: float, y: np.ndarray) -> float:
        budget.tick(t)
        bar.update(t)
        return 1.0 - system.worst_joint(y, opts)[1]

    event_diverged.terminal = True  # type: ignore[attr-defined]
    method, engine = opts.method, "python"
    if method == core.NAME:
        reason = core.unsupported(system, opts) or core.why_unavailable()
        if reason:
            core.notice(reason)
            method = core.FALLBACK
        else:
            engine = "compiled"
    start = _time.perf_counter()
    with np.errstate(over="raise", invalid="raise", divide="raise"):
        try:
            sol: Any
            if engine == "compiled":
                sol = core.solve(system, opts, t_eval, y0,
                                 progress=bar.update if progress else None, budget=budget)
            elif method == cvode.NAME:
                sol = cvode.solve(system, system.jacobian, t_eval, y0, rtol=opts.rtol,
                                  atol=opts.atol, max_step=opts.max_step, event=event_diverged)
            else:
                from scipy.integrate import solve_ivp  # not needed by the compiled path

                implicit = {"jac": system.jacobian} if method in IMPLICIT else {}
                sol = solve_ivp(system, (0.0, opts.t_end), y0, method=method,
                                t_eval=t_eval, rtol=opts.rtol, atol=opts.atol,
                                max_step=opts.max_step, events=event_diverged, **implicit)
        except BudgetError:
            bar.close()
            raise
        except FloatingPointError as exc:
            bar.close()
            raise IntegrationError(f"integration produced a non-finite value ({exc}); "
                                   "the model diverged", time=float("nan")) from None
    wall = _time.perf_counter() - start
    bar.close()
    if sol.status == 1 or sol.status == -1:
        t_fail = float(sol.t_events[0][0]) if sol.status == 1 else float(sol.t[-1]) if len(
            sol.t) else 0.0
        y_fail = sol.y_events[0][0] if sol.status == 1 else (sol.y[:, -1] if sol.y.size else y0)
        name, ratio = system.worst_joint(y_fail, opts)
        why = "diverged" if sol.status == 1 else f"failed ({sol.message})"
        raise IntegrationError(
            f"integration {why} at t = {t_fail:.6g} s; worst joint coordinate {name} "
            f"at {ratio:.3g} x its limit (translation_limit {opts.translation_limit} m, "
            f"rotation_limit {opts.rotation_limit} rad)", time=t_fail,
            joint=name.split(".")[0])
    integration = {**asdict(opts), "nfev": int(sol.nfev), "njev": int(sol.njev),
                   "nlu": int(sol.nlu), "wall_time_s": wall, "engine": engine}
    extra = dict(meta or {})
    if posture is not None:
        extra["posture"] = posture.describe()
    if contacts is not None:
        extra["contacts"] = contacts.describe()
    run_meta = run_metadata(neck, tissue, motion, integration=integration, gravity=gravity,
                            preload=preload, muscles=system.muscles is not None, **extra)
    main = np.isin(sol.t, t_out)
    hit = np.isin(sol.t, t_fine) if t_fine.size else None
    fine = None
    if engine == "compiled":  # one call of the core on the union of both grids
        from pinneck.physics import core_channels as cc

        # the high-rate samples off the main grid need only criteria_channels' channels
        lay, rows = cc.channel_rows(system, sol.t, sol.y, light=~main)
        channels = cc.channels_from_rows(system, lay, rows[main], sol.y[:, main])
        if hit is not None:  # criteria_channels' names and order, the same values
            fine = Series(sol.t[hit], cc.criteria_from_rows(system, lay, rows[hit]))
    else:
        channels = compute_channels(system, sol.t[main], sol.y[:, main])
        if hit is not None:
            fine = Series(sol.t[hit], criteria_channels(system, sol.t[hit], sol.y[:, hit]))
    return Result(sol.t[main], channels, run_meta, neck.urdf_path, high_rate=fine)
