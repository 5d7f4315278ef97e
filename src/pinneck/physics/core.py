"""The compiled core (``method = "CORE"``): the whole integration in C++ on Pinocchio's C++ API.

The extension module ``pinneck._core`` (``src/core/``, built by the package's own build with
scikit-build-core and nanobind against the ``pin`` wheel's Pinocchio) holds the compiled twin
of :class:`pinneck.physics.simulate.NeckSystem` (torso motion, stop law, muscles, ABA with the
prescribed torso, the Jacobian from Pinocchio's RNEA derivatives) and the integration loop:
the variable-order BDF of SUNDIALS CVODE in fixed-leading-coefficient Nordsieck form
(``src/core/cvbdf.hpp``: CVODE's step, order, Jacobian and factorization reuse heuristics),
with dense output and event location, its Newton systems solved in the second-order form
M - c Dv - c² Dq (size n, not 2n). The GIL is released while it runs, so that threads run
runs in parallel. ``loop="scipy"`` runs the port of scipy's BDF kept as the baseline
(``src/core/bdf.hpp``; benchmarks/bench_core.py, tests/test_core.py).

The Python implementation stays the slow, obviously-correct twin; ``tests/test_core.py``
holds the two together. When the extension is missing (no compiler at install time, a
Pinocchio of another version) or the system uses a feature the core does not implement
(:func:`unsupported`), ``method = "CORE"`` runs scipy's BDF on the Python right-hand side,
with a one-line notice on stderr, so that no run gets physics the core does not have.
"""

from __future__ import annotations

import importlib
import math
import sys
import weakref
from collections.abc import Callable
from typing import TYPE_CHECKING, Any

import numpy as np

from pinneck.physics.cvode import CvodeSolution

if TYPE_CHECKING:  # pragma: no cover
    from pinneck.physics.simulate import IntegrationOptions, NeckSystem

#: The method name in :class:`pinneck.physics.simulate.IntegrationOptions`.
NAME = "CORE"
#: The Python method a CORE run falls back to (a BDF, on the Python twin).
FALLBACK = "BDF"
#: The compiled integration loops: CVODE's algorithm (the default) and scipy's BDF.
LOOPS = ("cvode", "scipy")

_JOINT_TYPES = {"JointModelFreeFlyer": 0, "JointModelRX": 1, "JointModelRY": 2,
                "JointModelRZ": 3, "JointModelPX": 4, "JointModelPY": 5, "JointModelPZ": 6}
_COMPONENTS = {"rx": 1, "ry": 2, "rz": 3, "x": 4, "y": 5, "z": 6}
_UNLOADING = {"zero": 0, "smooth_zero": 1, "elastic": 2}
#: Attributes of a NeckSystem the core knows (a new feature adds one: then it falls back).
KNOWN_ATTRIBUTES = frozenset({
    "neck", "tissue", "motion", "dynamics", "params", "unloading", "n", "preload", "muscles",
    "nfev", "_limits", "_names", "_torso_values", "_t_torso", "_motion_of_cache", "_stop",
    "_stop_key", "_limit_cache", "_torso_qv", "_tau", "q0", "_shift", "activation", "_visco"})
#: Attributes of a NeckSystem that switch a feature the core does not have on when not None.
OFF_WHEN_NONE = {"contacts": "head contacts (pinneck.physics.contact) are not compiled"}
#: Most steps of one call into the compiled loop when a budget or a progress bar watches
#: the run (:func:`solve`): a run that creeps with ever smaller steps returns to Python, which
#: then stops it at its max_steps or time_budget_s (under 0.1 s of stepping a call).
STEP_CHUNK = 1000
#: Fields of IntegrationOptions the core knows.
KNOWN_OPTIONS = frozenset({"t_end", "rtol", "atol", "method", "dt_out", "max_step",
                           "translation_limit", "rotation_limit", "max_t_end", "max_samples",
                           "max_steps", "time_budget_s", "dt_high_rate"})

_MODULE: list[Any] = []  # [module or None, reason]
#: The compiled twin :func:`solve` built for a system and the end time it covers, by system
#: (weakly): the run's channels (:func:`pinneck.physics.core_channels.channel_rows`) reuse it.
BUILT: weakref.WeakKeyDictionary[Any, Any] = weakref.WeakKeyDictionary()
_NOTICED: set[str] = set()


_ATTRIBUTES: dict[str, Any] = {}  # name -> the extension's attribute, or None


def extension_attribute(name: str) -> Any:
    """``pinneck._core.<name>``, looked up once.

    None when the extension is not built or is a build from before that attribute (callers
    then run their Python twin).
    """
    if name not in _ATTRIBUTES:
        try:
            module = importlib.import_module("pinneck._core")
        except ImportError:
            module = None
        _ATTRIBUTES[name] = getattr(module, name, None)
    return _ATTRIBUTES[name]


def _load() -> tuple[Any, str]:
    if not _MODULE:
        try:
            import pinocchio as pin

            module = importlib.import_module("pinneck._core")
        except ImportError as exc:
            _MODULE.extend([None, f"the extension pinneck._core is not installed ({exc})"])
        else:
            if module.PINOCCHIO_VERSION != pin.__version__:
                _MODULE.extend([None, f"pinneck._core was built for Pinocchio "
                                f"{module.PINOCCHIO_VERSION}, this is {pin.__version__}"])
            else:
                _MODULE.extend([module, ""])
    return _MODULE[0], _MODULE[1]


def available() -> bool:
    """Whether the compiled core is installed and matches this Pinocchio."""
    return _load()[0] is not None


def why_unavailable() -> str:
    """Why the compiled core cannot be used here ("" if it can)."""
    return _load()[1]


def notice(reason: str) -> None:
    """Print the one-line fallback notice on stderr (once per reason and process)."""
    if reason not in _NOTICED:
        _NOTICED.add(reason)
        print(f"pinneck: method {NAME} runs on the Python implementation ({FALLBACK}, slower): "
              f"{reason}", file=sys.stderr)


def unsupported(system: NeckSystem, options: IntegrationOptions | None = None) -> str:
    """Why the core cannot run this system ("" if it can).

    It checks every feature the system uses against those the core implements: the system's
    and its dynamics' types, their attributes, the joint types, the unloading branch, the
    torso motion's profile types and the integration options.
    """
    from pinneck.occupant.posture import OffsetAngle
    from pinneck.physics.activation import Activation
    from pinneck.physics.dynamics import HybridDynamics
    from pinneck.physics.excitation import AngleProfile, HalfSine, TorsoMotion, ZeroProfile
    from pinneck.physics.excitation.profiles import SplineProfile
    from pinneck.physics.simulate import NeckSystem

    if type(system) is not NeckSystem or type(system.dynamics) is not HybridDynamics:
        return f"a right-hand side of type {type(system).__name__} is not compiled"
    for name, why in OFF_WHEN_NONE.items():
        if getattr(system, name, None) is not None:
            return why
    extra = set(vars(system)) - KNOWN_ATTRIBUTES - set(OFF_WHEN_NONE)
    if extra:
        return "the system uses features the core does not have: " + ", ".join(sorted(extra))
    if options is not None:
        extra = {f for f in vars(options)} - KNOWN_OPTIONS
        if extra:
            return "integration options the core does not have: " + ", ".join(sorted(extra))
    model = system.dynamics.model
    comps = {c.joint_id: c.components for c in system.neck.connections}
    for j in range(1, model.njoints):
        name = model.joints[j].shortname()
        if name == "JointModelComposite":
            if j not in comps or not set(comps[j]) <= set(_COMPONENTS):
                return f"composite joint {model.names[j]} is not compiled"
        elif name not in _JOINT_TYPES or (j == 1) != (name == "JointModelFreeFlyer"):
            return f"joint type {name} ({model.names[j]}) is not compiled"
    if system.dynamics.chain_model.nv != model.nv:
        return "the chain equivalent has another velocity layout"
    if system.activation is not None and type(system.activation) is not Activation:
        return f"an activation of type {type(system.activation).__name__} is not compiled"
    if system.unloading.value not in _UNLOADING:
        return f"unloading {system.unloading.value!r} is not compiled"
    if system.unloading.value == "smooth_zero" and system.params.band is None:
        return "smooth_zero unloading without a rate band"
    motion = system.motion
    rotation = motion.rotation
    if type(rotation) is OffsetAngle:  # a start posture's torso pitch
        rotation = rotation._base
    if type(motion) is not TorsoMotion or type(rotation) is not AngleProfile:
        return f"torso motion of type {type(motion).__name__} is not compiled"
    for p in motion.translation:
        if type(p) not in (ZeroProfile, HalfSine, SplineProfile):
            return f"acceleration profile {type(p).__name__} is not compiled"
    return ""


def _poly(fp: Any) -> tuple[np.ndarray, np.ndarray]:
    """Breakpoints and coefficients (pieces, degree + 1) of a FastPoly."""
    return np.asarray(fp._x, dtype=float), np.asarray(fp._c, dtype=float)


def _profile(module: Any, p: Any) -> Any:
    from pinneck.physics.excitation import HalfSine, ZeroProfile

    if isinstance(p, ZeroProfile):
        return module.Profile.zero()
    if isinstance(p, HalfSine):
        return module.Profile.half_sine(p.peak, p.duration, p.start)
    x, ca = _poly(p._a)
    return module.Profile.spline(x, ca, _poly(p._v)[1], _poly(p._x)[1], p._t0, p._t1, p._v1,
                                 p._x1)


def _motion(module: Any, motion: Any) -> Any:
    from pinneck.occupant.posture import OffsetAngle

    rot: Any = motion.rotation
    offset = 0.0
    if isinstance(rot, OffsetAngle):
        rot, offset = rot._base, rot.offset_rad
    if rot._spline is None:
        angle = module.Angle.none()
    else:
        x, c0 = _poly(rot._spline)
        angle = module.Angle.spline(x, c0, _poly(rot._d1)[1], _poly(rot._d2)[1],
                                    rot._range[0], rot._range[1])
    angle.offset = offset
    tx, ty, tz = (_profile(module, p) for p in motion.translation)
    return module.Motion(tx, ty, tz, angle, np.asarray(motion.axis, dtype=float),
                         np.asarray(motion.driven_point, dtype=float))


def _tree(module: Any, model: Any, components: dict[int, tuple[str, ...]]) -> Any:
    """A Pinocchio model as ``pinneck._core.Tree`` (composite joints by their components)."""
    counts, types = [], []
    for j in range(1, model.njoints):
        name = model.joints[j].shortname()
        if name == "JointModelComposite":
            comps = [_COMPONENTS[c] for c in components[j]]
        else:
            comps = [_JOINT_TYPES[name]]
        counts.append(len(comps))
        types += comps
    joints = range(1, model.njoints)
    return module.Tree(
        np.array(counts, dtype=np.int32), np.array(types, dtype=np.int32),
        np.array([model.parents[j] for j in joints], dtype=np.int32),
        np.vstack([model.jointPlacements[j].homogeneous for j in joints]),
        np.array([[model.inertias[j].mass, *model.inertias[j].lever,
                   *np.asarray(model.inertias[j].inertia).ravel()] for j in joints]))


def _activation_table(system: NeckSystem, t_end: float) -> tuple[np.ndarray, np.ndarray, float]:
    """The muscles' activation a(t) as the core takes it: times [s], values [-], tone [-].

    The twin's own table, extended to cover ``t_end``
    (:class:`pinneck.physics.activation.Activation` solves its ODE on a grid and interpolates it
    with np.interp; the core interpolates the same table the same way), and the tone (a(t)
    for t <= 0). Empty arrays when the system has no activation (a = 1).
    """
    from pinneck.physics.activation import GRID_STEP_S

    act = system.activation
    if act is None:
        return np.zeros(0), np.zeros(0), 1.0
    act(max(float(t_end), GRID_STEP_S))  # extends the twin's table past t_end
    return (np.array(act._t, dtype=float), np.array(act._a, dtype=float),
            float(act.params.tone))


def build(system: NeckSystem, *, translation_limit: float = 0.05,
          rotation_limit: float = 1.4, t_end: float = 0.5) -> Any:
    """The compiled twin of a NeckSystem (``pinneck._core.Core``).

    Args:
        system: A system :func:`unsupported` accepts.
        translation_limit: Divergence limit of the translations [m].
        rotation_limit: Divergence limit of the angles [rad].
        t_end: Time up to which the compiled muscle activation equals the twin's [s]: its
            table (:func:`_activation_table`) covers it (and 50 ms more at least); past the
            table's end the core holds the last value (np.interp's), where the twin would
            extend its table. :func:`solve` passes the run's end, :func:`channels` the last
            output time. No effect without an activation.

    Raises:
        RuntimeError: The core is not available (see :func:`available`).
    """
    from pinneck.physics.tissue.law import StopLawEvaluator

    module, reason = _load()
    if module is None:
        raise RuntimeError(reason)
    chain = system.dynamics.chain_model
    comps = {c.joint_id: c.components for c in system.neck.connections}
    tree = _tree(module, system.dynamics.model, comps)
    chain_tree = _tree(module, chain, {})
    n = system.n
    table = StopLawEvaluator(system.params, system.unloading, system.preload)._table
    band = (np.zeros(n) if system.params.band is None
            else np.asarray(system.params.band, dtype=float).reshape(n))
    mus = system.muscles
    if mus is not None:
        head_joint = int(mus._joint)
        args = (True, mus.params.kp, mus.params.kd, mus.params.max_moment,
                np.asarray(mus._axes, dtype=np.int32), np.asarray(mus._r0_t), head_joint,
                np.asarray(mus._off, dtype=np.int32))
    else:
        args = (False, 0.0, 0.0, 1.0, np.zeros(0, dtype=np.int32), np.eye(3), 0,
                np.zeros(0, dtype=np.int32))
    limits = np.where(system._limits > 0.5, translation_limit, rotation_limit).astype(float)
    q0 = np.zeros(n) if system.q0 is None else np.asarray(system.q0, dtype=float)
    va = system.visco  # the stops' viscoelastic arms (pinneck.physics.tissue.visco)
    visco = ((np.zeros(0, dtype=np.int32), np.zeros(0), np.zeros(0)) if va is None else
             (va.index.astype(np.int32), np.asarray(va.g1, dtype=float),
              np.asarray(va.tau1, dtype=float)))
    return module.Core(tree, chain_tree, np.asarray(chain.gravity.linear, dtype=float), table, band,
                       _UNLOADING[system.unloading.value], *args, limits, q0,
                       *_activation_table(system, t_end), *visco,
                       _motion(module, system.motion))


def solve(system: NeckSystem, options: IntegrationOptions, t_eval: np.ndarray,
          y0: np.ndarray, *, progress: Callable[[float], None] | None = None,
          budget: Any = None, loop: str = "cvode") -> CvodeSolution:
    """Integrate a system with the compiled core, output at ``t_eval``.

    Args:
        system: A system :func:`unsupported` accepts (its ``nfev`` is not counted).
        options: Integration options (rtol, atol, max_step, t_end, divergence limits).
        t_eval: Output times [s], increasing, from 0.
        y0: Initial state, shape (2n + m,) (m: the viscoelastic arms' states).
        progress: Called with the time reached [s], about 50 times in a run (then the loop
            returns to Python between chunks); None: one call into C++ for the whole run.
        budget: A :class:`pinneck.checks.run.RunBudget`, told of every step (between
            chunks of t_end / 50 or :data:`STEP_CHUNK` steps, whichever ends first: it raises
            BudgetError past max_steps or time_budget_s).
        loop: ``"cvode"`` (CVODE's BDF, the default) or ``"scipy"`` (scipy's BDF, step for
            step: the baseline of the benchmarks).

    Returns:
        The fields of solve_ivp's result that :func:`pinneck.physics.simulate.simulate` reads
        (status 1: the divergence event stopped it at ``t_events[0][0]``).
    """
    if loop not in LOOPS:
        raise ValueError(f"loop must be one of {', '.join(LOOPS)}, got {loop!r}")
    module, _ = _load()
    core = build(system, translation_limit=options.translation_limit,
                 rotation_limit=options.rotation_limit, t_end=float(options.t_end))
    BUILT[system] = (float(options.t_end), core)  # its channels reuse it
    max_step = options.max_step if math.isfinite(options.max_step) else math.inf
    y0 = np.asarray(y0, dtype=float)
    args = (0.0, y0, float(options.t_end), float(options.rtol))
    rest = (max_step, np.asarray(t_eval, dtype=float))
    if loop == "scipy":
        it = module.ScipyBdf(core, *args, float(options.atol), *rest)
    else:
        it = module.Integrator(core, *args, np.full(y0.size, float(options.atol)), *rest)
    if progress is None and budget is None:
        it.advance(math.inf)
    else:
        chunk, seen = options.t_end / 50, 0
        # at most STEP_CHUNK steps a call, so that the budget sees a run whose steps shrink
        # without end (a build from before the bound: time chunks only)
        bound = (STEP_CHUNK,) if extension_attribute("ADVANCE_MAX_STEPS") else ()
        while it.status == 0:
            it.advance(it.t + chunk, *bound)
            if budget is not None:
                for _ in range(it.steps - seen):
                    budget.tick(it.t)
                seen = it.steps
            if progress is not None:
                progress(it.t)
    t, y = it.solution()
    status = {1: 0, 2: 1}.get(it.status, -1)
    message = {0: "The solver successfully reached the end of the integration interval.",
               1: "A termination event occurred."}.get(status, it.message)
    t_events, y_events = [], []
    if status == 1:
        t_events = [np.array([it.t_event])]
        y_events = [np.asarray(it.y_event, dtype=float).reshape(1, -1)]
    return CvodeSolution(np.asarray(t, dtype=float), np.asarray(y, dtype=float), status,
                         message, int(it.nfev), int(it.njev), int(it.nlu),
                         t_events=t_events, y_events=y_events)


def channels(system: NeckSystem, t: np.ndarray, y: np.ndarray) -> dict[str, np.ndarray]:
    """Every channel at the output times, computed by the core.

    See :func:`pinneck.physics.core_channels.channels`.
    """
    from pinneck.physics.core_channels import channels as compiled_channels

    return compiled_channels(system, t, y)
