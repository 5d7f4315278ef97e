"""Injury criteria of head-neck responses: HIC, Nij, Nkm, NIC, BrIC and joint-load margins.

Every criterion is *computed only*: none has been validated for the pinneck model. See
``docs/injury.md`` for formulas, thresholds, channels and citations.
"""

from pinneck.analysis.injury.bric import BRIC_CRITICAL, BricCritical, BricResult, bric
from pinneck.analysis.injury.hic import HICResult, hic, hic15, hic36
from pinneck.analysis.injury.neck import (
    NIC_THRESHOLD,
    NIJ_INTERCEPTS,
    NIJ_THRESHOLD,
    NKM_INTERCEPTS,
    NKM_THRESHOLD,
    FourModeResult,
    ModePeak,
    NICResult,
    NijIntercepts,
    NkmIntercepts,
    nic,
    nij,
    nkm,
)
from pinneck.analysis.injury.report import (
    evaluate,
    evaluate_results_dir,
    write_report_json,
)
from pinneck.analysis.injury.tolerances import (
    LoadMargin,
    Tolerance,
    ToleranceTable,
    joint_load_margins,
    load_tolerances,
    parse_tolerances,
)

__all__ = [
    "BRIC_CRITICAL",
    "NIC_THRESHOLD",
    "NIJ_INTERCEPTS",
    "NIJ_THRESHOLD",
    "NKM_INTERCEPTS",
    "NKM_THRESHOLD",
    "BricCritical",
    "BricResult",
    "FourModeResult",
    "HICResult",
    "LoadMargin",
    "ModePeak",
    "NICResult",
    "NijIntercepts",
    "NkmIntercepts",
    "Tolerance",
    "ToleranceTable",
    "bric",
    "evaluate",
    "evaluate_results_dir",
    "hic",
    "hic15",
    "hic36",
    "joint_load_margins",
    "load_tolerances",
    "nic",
    "nij",
    "nkm",
    "parse_tolerances",
    "write_report_json",
]
