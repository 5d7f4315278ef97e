"""The stops' unloading damping: how much of the growth damping c1 acts while a stop recoils.

On the seed law's ELASTIC branch a stop beyond its limit unloads along its loading curve and
keeps its damping c = c0 + c1 e (e the excess beyond the stop) in both directions. With the
NBDL fit's c1 (1161 N·m·s/rad² in run 21's set) that damping holds a post-mortem specimen's
flexed neck where the specimens recoil: in the Kang 2018 frontal case, at 125 ms, C6-C7 is
6.8 deg flexed (3.6 deg beyond its stop) and moving back at 0.22 rad/s; its elastic moment
(k0 + k1 e) x = 19.5 N·m is cancelled by (c0 + c1 e) x' = -16.2 N·m (c/k about 0.44 s), so
the base moment falls to 4 N·m while the specimens' peaks at 98 N·m (105 ms) and their head
rebounds from -62 to -35 deg by 196 ms (the model's to -50).

The growth damping c1 e models the resistance of the fibres a stop recruits as it is
stretched (their number grows with e; :mod:`pinneck.physics.tissue.law`). A recruited fibre
that is being released shortens with its own elastic recoil, so a tissue set's
``[tissue] unloading_damping`` = beta [-] (0 to 1) keeps only that fraction of c1 while a
coordinate moves back toward its range beyond a stop:

    loading   (x' away from the range or 0):  c = c0 + c1 e
    unloading (x' toward the range):          c = c0 + beta c1 e

beta = 1 is the seed's ELASTIC law (the default; absent, every run is today's bit for bit);
beta = 0 is an elastic recoil with only c0 while unloading. The force stays continuous at the
switch (the damping force c x' vanishes at x' = 0), so the integrators see a kink, not a jump.
The c1 the muscles add while they act (``[muscles] joint_damping_growth``,
:mod:`pinneck.physics.muscle_damping`) is viscous muscle damping and acts both ways.
The other unloading branches (ZERO, SMOOTH_ZERO) already drop the damping while unloading;
beta applies to ELASTIC only.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import replace
from typing import Any

import numpy as np

from pinneck.exceptions import InputError
from pinneck.physics.tissue.law import StopLawArrays

#: The ``[tissue]`` key of the fraction.
KEY = "unloading_damping"


def unloading_damping_from(head: Mapping[str, Any], source: str) -> float:
    """The ``[tissue] unloading_damping`` fraction beta of a tissue file (1.0 when absent).

    Raises:
        InputError: Not a finite number in [0, 1]; the message names file and key.
    """
    value = head.get(KEY, 1.0)
    if (isinstance(value, bool) or not isinstance(value, int | float)
            or not math.isfinite(value) or not 0.0 <= value <= 1.0):
        raise InputError(source, f"tissue.{KEY}", value,
                         "a number from 0 to 1: the fraction of every stop's growth damping "
                         "c1 kept while it unloads (1: the seed's elastic law)")
    return float(value)


def with_unloading_damping(arrays: StopLawArrays, fraction: float) -> StopLawArrays:
    """The arrays with ``c1_back = fraction * c1`` (``arrays`` itself when fraction is 1).

    Args:
        arrays: The tissue's stop-law arrays.
        fraction: beta [-], in [0, 1].
    """
    if fraction == 1.0:
        return arrays
    return replace(arrays, c1_back=fraction * np.asarray(arrays.c1, dtype=float))
