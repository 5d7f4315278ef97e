"""Corridors of the NBDL tests: mean, standard deviation and envelope of a channel.

The statistics of one channel across subjects, on one time base (:func:`nbdl_corridor`);
the tests themselves are read by :mod:`pinneck.analysis.validation.nbdl_data`.
"""

from __future__ import annotations

import math
import os
from collections.abc import Iterable
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from pinneck.analysis.validation._common import _frozen
from pinneck.analysis.validation.nbdl_data import NbdlTest, _nbdl_channel, load_nbdl
from pinneck.exceptions import InputError


@dataclass(frozen=True, eq=False)
class NbdlCorridor:
    """Statistics of one NBDL channel across subjects, on a common time base.

    Arrays are read-only, one value per time.

    Attributes:
        channel: Our channel name (``"head_rot_y"``).
        si_unit: Unit of the values.
        subjects: Subject ids, in the order given.
        time_s: Common time base [s].
        mean: Mean across subjects [si_unit].
        sd: Sample standard deviation across subjects (n - 1 in the denominator) [si_unit].
        minimum: Smallest value across subjects [si_unit].
        maximum: Largest value across subjects [si_unit].
    """

    channel: str
    si_unit: str
    subjects: tuple[str, ...]
    time_s: NDArray[np.float64] = field(repr=False)
    mean: NDArray[np.float64] = field(repr=False)
    sd: NDArray[np.float64] = field(repr=False)
    minimum: NDArray[np.float64] = field(repr=False)
    maximum: NDArray[np.float64] = field(repr=False)


def nbdl_corridor(
    subjects: Iterable[str | int | os.PathLike[str] | NbdlTest], channel: str
) -> NbdlCorridor:
    """Mean, standard deviation and envelope of one channel across NBDL subjects.

    Tests on one same time base are used as they are. Otherwise the common base runs over
    the overlap of their time ranges with the finest of their steps, and every test is
    interpolated linearly onto it. No test is shifted in time: time 0 is not sled onset.

    Args:
        subjects: Tests, bundled subject ids or CSV paths (as for :func:`load_nbdl`),
            at least two, each subject once; all bundled ones: :func:`bundled_nbdl_subjects`.
        channel: Our channel name (``"head_rot_y"``, see :data:`NBDL_CHANNELS`).

    Returns:
        The statistics, in SI units.

    Raises:
        NotFoundError: ``channel`` or a subject id does not exist.
        InputError: Fewer than two tests, a subject twice, no common time range, or a file
            that :func:`load_nbdl` refuses.
    """
    info = _nbdl_channel(channel)
    tests = [s if isinstance(s, NbdlTest) else load_nbdl(s) for s in subjects]
    if len(tests) < 2:
        raise InputError("subjects", None, len(tests), "at least two tests")
    ids = tuple(test.subject for test in tests)
    for subject in ids:
        if ids.count(subject) > 1:
            raise InputError("subjects", None, subject, "each subject once")
    first = tests[0].time_s
    if all(t.time_s.shape == first.shape and np.allclose(t.time_s, first) for t in tests):
        time_s = first.copy()
        stack = np.stack([t.channel(channel) for t in tests])
    else:
        start = max(float(t.time_s[0]) for t in tests)
        end = min(float(t.time_s[-1]) for t in tests)
        step = min(t.dt_s for t in tests)
        if end - start < step:
            raise InputError(
                "subjects",
                None,
                ", ".join(ids),
                f"tests whose time ranges overlap by at least one step (overlap {start!r} "
                f"to {end!r} s)",
            )
        count = int(math.floor((end - start) / step + 1e-9)) + 1
        time_s = start + step * np.arange(count, dtype=np.float64)
        stack = np.stack([np.interp(time_s, t.time_s, t.channel(channel)) for t in tests])
    return NbdlCorridor(
        channel=info.name,
        si_unit=info.si_unit,
        subjects=ids,
        time_s=_frozen(time_s),
        mean=_frozen(stack.mean(axis=0)),
        sd=_frozen(stack.std(axis=0, ddof=1)),
        minimum=_frozen(stack.min(axis=0)),
        maximum=_frozen(stack.max(axis=0)),
    )
