"""Soft tissue: the seed's nonlinear stop law and the parameter files that feed it."""

from pinneck.physics.tissue.law import (
    StopLawArrays,
    Unloading,
    stop_coefficients,
    stop_force,
    stop_force_derivatives,
    stop_force_scalar,
)
from pinneck.physics.tissue.params import (
    DEFAULT_TISSUE,
    PARAMETERS,
    ComponentParams,
    TissueSet,
    bundled_tissues,
    load_tissue,
    tissue_from_dict,
    units_of,
)
from pinneck.physics.tissue.scale import scale_tissue

__all__ = [
    "DEFAULT_TISSUE", "PARAMETERS", "ComponentParams", "StopLawArrays", "TissueSet", "Unloading",
    "bundled_tissues", "load_tissue", "scale_tissue", "stop_coefficients", "stop_force",
    "stop_force_derivatives", "stop_force_scalar",
    "tissue_from_dict", "units_of",
]
