"""Segment cases (``kind = "segments"``): quasi-static moment-rotation of cervical segments.

A virtual Nightingale et al. (2007) test: a pure flexion or extension moment on the top of a
segment, its base held, applied slowly. Each joint of the segment carries the whole moment,
so the segment's rotation is the sum of its joints' quasi-static rotations
(:func:`pinneck.analysis.panjabi.quasi_static_rotation`; OC-C2 = C0-C1 + C1-C2). The reference
gives, per segment and direction, the average (``<seg>A``) and the bounds (``<seg>U``, ``<seg>L``)
of the rotation at moments 0 to 3.5 N·m. A channel is inside when the model's rotation lies
between the bounds at every moment (the zero-moment row is skipped: the digitised bounds
meet there); its score is the fraction of moments inside, and its error the largest
rotation difference from the average [deg].

Channel table: ``column`` (the segment, ``OC2``), ``joints`` (the model joints summed),
optional ``direction`` via ``label``; the case's ``header_rows`` (3) and the tissue of the
case's ``[tissue]`` table.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from pinneck.analysis.validation.case import ValidationCase
from pinneck.analysis.validation.rating import CaseRating
from pinneck.analysis.validation.reference import read_multiheader

#: Directions of the Nightingale file, their header name and the sign of the moment.
DIRECTIONS: dict[str, float] = {"FLEX": 1.0, "EXT": -1.0}


def _tissue(case: ValidationCase) -> Any:
    from pinneck.physics.scenario import load_scenario

    return load_scenario(case.path).tissue


def segment_rows(case: ValidationCase, *, tissue: Any = None, axes: Any = None
                 ) -> dict[str, dict[str, Any]]:
    """Every segment channel's row in both directions (drawn into ``axes`` if given)."""
    from pinneck.analysis.panjabi import quasi_static_rotation

    tissue = tissue or _tissue(case)
    rows: dict[str, dict[str, Any]] = {}
    for k, ch in enumerate(case.channels):
        ax = None if axes is None else axes[k]
        joints = [str(j) for j in ch.spec["joints"]]  # type: ignore[union-attr]
        for direction, sign in DIRECTIONS.items():
            curves = {}
            for tag in ("A", "U", "L"):
                c = _read(case, direction, f"{ch.column}{tag}")
                curves[tag] = c
            moments = np.abs(curves["A"][0])
            model = np.array([sum(quasi_static_rotation(tissue.params(j, "ry"), sign * m)
                                  for j in joints) for m in moments])
            model_deg = np.degrees(model)
            lo = np.fmin(curves["U"][1], curves["L"][1])
            hi = np.fmax(curves["U"][1], curves["L"][1])
            loaded = moments > 0.1
            inside = (model_deg >= lo - 1e-9) & (model_deg <= hi + 1e-9)
            label = f"{ch.label} {direction.lower()}"
            rows[label] = {
                "group": ch.group, "reference_kind": "corridor", "unit": "deg",
                "moments_nm": [float(sign * m) for m in moments[loaded]],
                "model_deg": [float(v) for v in model_deg[loaded]],
                "average_deg": [float(v) for v in curves["A"][1][loaded]],
                "lower_deg": [float(v) for v in lo[loaded]],
                "upper_deg": [float(v) for v in hi[loaded]],
                "inside_band": float(np.mean(inside[loaded])),
                "inside_every_moment": bool(np.all(inside[loaded])),
                "max_error_deg": float(np.max(np.abs(model_deg - curves["A"][1])[loaded])),
                "rms_outside_deg": float(np.sqrt(np.mean(np.square(np.maximum.reduce([
                    lo - model_deg, model_deg - hi, np.zeros_like(lo)])[loaded])))),
                "overall": float(np.mean(inside[loaded])),
            }
            if ax is not None:
                ax.fill_betweenx(sign * moments, lo, hi, color="0.85")
                ax.plot(curves["A"][1], sign * moments, "k-", lw=1.2)
                ax.plot(model_deg, sign * moments, "C3-o", ms=3, lw=1.2)
        if ax is not None:
            ax.set(title=f"{ch.label} ({' + '.join(joints)})", xlabel="rotation [deg]",
                   ylabel="moment [N·m]")
            ax.grid(alpha=0.3)
    return rows


def run_segments(case: ValidationCase, folder: Path) -> CaseRating:
    """Rate every segment channel in both directions; write the figure; return the report."""
    from pinneck.apps.viz.charts import figure_grid, save_png

    tissue = _tissue(case)
    fig, axes = figure_grid(1, len(case.channels), (4.3 * len(case.channels), 3.4))
    rows = segment_rows(case, tissue=tissue, axes=axes[0])
    fig.suptitle(f"{case.name}: model (red) vs Nightingale 2007 mean and bounds", fontsize=9)
    png = save_png(fig, folder / f"{case.name}.png", dpi=90)
    every = all(r["inside_every_moment"] for r in rows.values())
    groups = {"segments": {"mean_overall": float(np.mean([r["overall"] for r in rows.values()])),
                           "threshold": 1.0, "met": every}}
    return CaseRating(
        case=case.name, file=str(case.path), kind=case.kind, reference=str(case.reference),
        reference_kind="corridor", description=str(case.table.get("description", "")),
        tissue=tissue.name, muscles=False, channels=rows, groups=groups, figure=png.name,
        score="fraction of loaded moments with the rotation inside the bounds")


def _read(case: ValidationCase, direction: str, curve: str) -> tuple[np.ndarray, np.ndarray]:
    """(moment [N·m], rotation [deg]) of one Nightingale curve."""
    m = read_multiheader(case.reference, direction, curve, rows=3, specimen_row=1, x_tag="M")
    return m.time_ms, m.values  # the pair's abscissa is the moment, its ordinate the rotation
