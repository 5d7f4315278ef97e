"""Validation against reference data: ISO/TS 18571 ratings and the bundled test data.

- :func:`rate` rates a simulated curve against a measured one (ISO/TS 18571).
- :func:`load_nbdl`, :func:`bundled_nbdl_subjects`, :func:`nbdl_corridor`: NBDL 15 g
  frontal volunteer sled tests, in SI units.
- :func:`load_panjabi`: Panjabi (2001) moment-rotation curves of each cervical level.
"""

from pinneck.analysis.validation.iso18571 import Rating, rate
from pinneck.analysis.validation.nbdl_corridor import NbdlCorridor, nbdl_corridor
from pinneck.analysis.validation.nbdl_data import (
    NBDL_CHANNELS,
    NBDL_COLUMNS,
    NBDL_TIME_COLUMN,
    NbdlChannel,
    NbdlTest,
    bundled_nbdl_subjects,
    load_nbdl,
)
from pinneck.analysis.validation.panjabi_data import (
    NEUTRAL_ZONE_MOMENT,
    PANJABI_LEVEL_JOINTS,
    PANJABI_LEVELS,
    PANJABI_PLANE_COMPONENTS,
    PANJABI_PLANES,
    PanjabiLevel,
    PanjabiPlane,
    load_panjabi,
)

__all__ = [
    "NBDL_CHANNELS",
    "NBDL_COLUMNS",
    "NBDL_TIME_COLUMN",
    "NEUTRAL_ZONE_MOMENT",
    "PANJABI_LEVELS",
    "PANJABI_LEVEL_JOINTS",
    "PANJABI_PLANES",
    "PANJABI_PLANE_COMPONENTS",
    "NbdlChannel",
    "NbdlCorridor",
    "NbdlTest",
    "PanjabiLevel",
    "PanjabiPlane",
    "Rating",
    "bundled_nbdl_subjects",
    "load_nbdl",
    "load_panjabi",
    "nbdl_corridor",
    "rate",
]
