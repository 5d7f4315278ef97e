"""A run's channels by criterion group, on their finest time base, filtered on request.

Groups and classes (SAE J211/1, FMVSS 208 practice): head linear acceleration CFC 1000, joint
forces and moments CFC 600, head angular velocity and the NIC kinematics CFC 60. The channels
come from the result's high-rate series when it holds them (``pinneck run`` samples head
acceleration and joint loads at 10 kHz), else from its main one. A class is skipped, with a
:class:`~pinneck.analysis.signals.SignalWarning`, when the sample rate is below 10 x CFC.
"""

from __future__ import annotations

import warnings
from collections.abc import Sequence

import numpy as np
from numpy.typing import NDArray

from pinneck.analysis.signals import SignalWarning, cfc_filter, cfc_min_sample_rate
from pinneck.io.results import Result, Series

#: Filter class of each channel group [Hz].
CFC = {"head_acceleration": 1000, "neck_load": 600, "angular_velocity": 60, "nic": 60}
_GROUPS = {"head_acceleration": "head acceleration", "neck_load": "joint forces and moments",
           "angular_velocity": "head angular velocity", "nic": "T1 and head X kinematics (NIC)"}


class Channels:
    """The channels of one run, filtered on request.

    Args:
        result: The run.
        apply_filter: Filter at the group's class in :meth:`get`.
    """

    def __init__(self, result: Result, apply_filter: bool) -> None:
        self.result, self.apply_filter = result, apply_filter
        self.time = result.time_s
        self.rate = Series(result.time_s).rate_hz
        self.notes: list[str] = []

    def missing(self, names: Sequence[str]) -> list[str]:
        """Return the names that are not channels of the run."""
        return [n for n in names if n not in self.result.channels]

    def get(self, names: Sequence[str], group: str
            ) -> tuple[NDArray[np.float64], NDArray[np.float64], str, float]:
        """The channels as columns on their finest common time base, filtered.

        Returns:
            Time [s], the columns filtered at the group's class, the filter used, the sample
            rate [Hz].
        """
        series = self.result.finest(names)
        time, rate = series.time_s, series.rate_hz
        data = np.column_stack([series.channels[n] for n in names])
        cfc = CFC[group]
        if not self.apply_filter:
            return time, data, "none (filtering disabled)", rate
        if rate < cfc_min_sample_rate(cfc) * (1.0 - 1e-9):
            text = (f"sample rate {rate:g} Hz is below 10 x CFC {cfc} = "
                    f"{cfc_min_sample_rate(cfc):g} Hz (SAE J211/1): {_GROUPS[group]} not "
                    "filtered")
            if text not in self.notes:
                self.notes.append(text)
                warnings.warn(text, SignalWarning, stacklevel=3)
            return time, data, f"none (sample rate {rate:g} Hz < 10 x CFC {cfc})", rate
        return time, cfc_filter(time, data, cfc), f"CFC {cfc} (SAE J211/1)", rate
