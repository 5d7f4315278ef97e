"""pinneck: human head-neck(-jaw) dynamics in crashes and high-acceleration environments.

The main entry points::

    import pinneck
    model = pinneck.load_model("head_neck")            # URDF -> Pinocchio, composite joints
    tissue = pinneck.load_tissue()                     # stop-law parameters
    motion = pinneck.TorsoMotion(translation=(pinneck.HalfSine(-150.0, 0.1),
                                              pinneck.ZeroProfile(), pinneck.ZeroProfile()))
    result = pinneck.simulate(model, tissue, motion)
    result["head.rot.y"]                               # head flexion [rad]
    result.save("out/")

The package by concept (docs/architecture.md): ``pinneck.occupant`` (the URDF chain, helmets,
scaling), ``pinneck.physics`` (tissue, muscles, excitation, contacts, dynamics, integrators,
scenarios), ``pinneck.io`` (the results folder and its records), ``pinneck.analysis``
(filters, injury criteria, validation) and ``pinneck.apps`` (command line, studies, sweeps,
calibration, pictures).
"""

from pinneck._version import __version__

#: Public names and the modules that define them, imported on first use (PEP 562) so that
#: ``import pinneck`` and ``pinneck --help`` stay fast (scipy, Pinocchio and yourdfpy load
#: only when a name that needs them is touched).
_LAZY: dict[str, str] = {name: module for module, names in {
    "pinneck.occupant.model": ("NeckModel", "bundled_models", "load_model"),
    "pinneck.physics.excitation": ("AngleProfile", "HalfSine", "TorsoMotion", "ZeroProfile",
                                   "acceleration_table", "delta_v_pulse", "trapezoid"),
    "pinneck.physics.scenario": ("Scenario", "load_scenario"),
    "pinneck.physics.simulate": ("IntegrationOptions", "simulate"),
    "pinneck.physics.tissue": ("TissueSet", "Unloading", "bundled_tissues", "load_tissue"),
    "pinneck.io.results": ("Result",),
}.items() for name in names}


def __getattr__(name: str) -> object:
    """Import a public name's module on first use (see ``_LAZY``)."""
    module = _LAZY.get(name)
    if module is None:
        raise AttributeError(f"module 'pinneck' has no attribute {name!r}")
    import importlib

    value = getattr(importlib.import_module(module), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    """Public names, the lazy ones included."""
    return sorted(set(globals()) | set(_LAZY))


__all__ = [
    "AngleProfile", "HalfSine", "IntegrationOptions", "NeckModel", "Result", "Scenario",
    "TissueSet", "TorsoMotion", "Unloading", "ZeroProfile", "__version__",
    "acceleration_table", "bundled_models", "bundled_tissues", "delta_v_pulse",
    "load_model", "load_scenario", "load_tissue", "simulate", "trapezoid",
]
