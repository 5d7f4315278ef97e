"""Editing a tissue set by factors: the one way pinneck changes a set's constants.

A scaled occupant (:func:`pinneck.occupant.scaling.occupant_tissue`) and a sweep's
``tissue_scale.*`` parameters (:func:`pinneck.apps.sweep.spec.sweep_tissue`) both go through
:func:`scale_tissue`; the result is round-tripped through the file format, so it is validated like a
file.
"""

from __future__ import annotations

import tomllib
from collections.abc import Callable, Iterable, Mapping
from dataclasses import replace
from typing import Any

from pinneck.physics.tissue.params import PARAMETERS, ComponentParams, TissueSet, tissue_from_dict

#: factor(joint, component, parameter): the joint is ``None`` for the set's ``[defaults]``.
Factor = Callable[[str | None, str, str], float]


def scale_tissue(tissue: TissueSet, factor: Factor, *, explicit: Iterable[tuple[str, str]] = (),
                 muscles: Mapping[str, float] | None = None,
                 activation: Mapping[str, float] | None = None, name: str | None = None,
                 provenance: Mapping[str, Any] | None = None) -> TissueSet:
    """A copy of a tissue set with its stop-law constants (and muscles) multiplied by factors.

    Args:
        tissue: The set.
        factor: Factor of each constant, ``factor(joint, component, parameter)``, applied to
            every ``[defaults]`` entry (joint ``None``) and every ``[joints]`` entry.
        explicit: (joint, component) pairs to write into ``[joints]`` even where the set
            falls back to its defaults (their scaled values then stand in the file).
        muscles: Factor of each muscle parameter (``kp``, ``kd``, ``max_moment``).
        activation: Factor of each parameter of the muscles' activation (``delay``,
            ``time_constant``, ``reference_acceleration``; :mod:`pinneck.physics.activation`).
        name: Name of the new set (default ``<name>_scaled``).
        provenance: Entries added to the set's provenance.

    Returns:
        The new set, validated (round trip through the TOML format).
    """

    def scaled(joint: str | None, comp: str, p: ComponentParams) -> ComponentParams:
        return replace(p, **{n: getattr(p, n) * factor(joint, comp, n) for n in PARAMETERS})

    defaults = {c: scaled(None, c, p) for c, p in tissue.defaults.items()}
    joints = {j: {c: scaled(j, c, p) for c, p in comps.items()}
              for j, comps in tissue.joints.items()}
    for joint, comp in explicit:
        if comp not in joints.get(joint, {}):
            joints.setdefault(joint, {})[comp] = scaled(joint, comp, tissue.params(joint, comp))
    new_muscles = tissue.muscles
    if muscles and new_muscles is not None:
        new_muscles = replace(new_muscles, **{k: getattr(new_muscles, k) * f
                                              for k, f in muscles.items()})
    act = None if new_muscles is None else new_muscles.activation
    if activation and new_muscles is not None and act is not None:
        new_muscles = replace(new_muscles, activation=replace(
            act, **{k: getattr(act, k) * f for k, f in activation.items()}))
    out = replace(tissue, name=name or f"{tissue.name}_scaled", defaults=defaults,
                  joints=joints, muscles=new_muscles,
                  provenance={**tissue.provenance, **(provenance or {})})
    return tissue_from_dict(tomllib.loads(out.to_toml()), source=str(tissue.source))
