"""The seed's parametric studies (helmets, 11.1.2 and 11.3; jaw, 11.2), shared by the examples.

``examples/study_helmet_11_1.py``, ``study_helmet_11_3.py`` and ``study_jaw_11_2.py`` are thin
command-line wrappers around :func:`run_helmet_study` and :func:`run_jaw_study`;
``tests/test_studies.py`` runs the same functions with short, loose settings.

Conventions (see ``docs/studies.md``): X forward, Z up, flexion +ry. A frontal deceleration
(helmet studies) is a torso acceleration along -X, the inertial frame moving with the sled's
initial speed; a rear impact (jaw study) accelerates the torso along +X. The seed's sled pulses
exist only as plots: the bundled tables (``pinneck/data/pulses``) are stated approximations.
"""

from __future__ import annotations

import csv
import math
import tempfile
from collections.abc import Callable, Mapping
from importlib.resources import files
from pathlib import Path
from typing import Any

import numpy as np

from pinneck.io.results import Result
from pinneck.occupant.helmet import adjust_head
from pinneck.occupant.model import load_model
from pinneck.occupant.seed_tables import (
    JAW_FRACTION_OF_HEAD,
    JAW_MASS_SEED_FORCE,
    SEGMENTS,
    STANDARD_GRAVITY,
)
from pinneck.physics.excitation import TorsoMotion, ZeroProfile, acceleration_table, delta_v_pulse
from pinneck.physics.simulate import IntegrationOptions, simulate
from pinneck.physics.tissue import TissueSet, load_tissue

#: Bundled pulse tables (approximate digitisations; see ``data/pulses/README.md``).
PULSES: dict[str, str] = {"fig_11_1_7": "fig_11_1_7.csv", "fig_11_3_3": "fig_11_3_3.csv"}
#: Rear-impact pulse duration [s] assumed for the jaw study (the seed gives none): a half-sine
#: of 100 ms, the order of a vehicle crash pulse, ending well inside the seed's 0.19 s window.
JAW_PULSE_DURATION = 0.1
#: Jaw mass [kg] as the seed states it (1/20 of the 4.38 kg head) and as its force uses.
JAW_MASS_STATED = SEGMENTS[-1].mass * JAW_FRACTION_OF_HEAD
JAW_MASS_FORCE = JAW_MASS_SEED_FORCE


def pulse_table(name: str) -> tuple[np.ndarray, np.ndarray]:
    """Return (time [s], deceleration [m/s², positive = slowing down]) of a bundled pulse."""
    from pinneck.exceptions import NotFoundError

    if name not in PULSES:
        raise NotFoundError("pulse", name, list(PULSES))
    path = Path(str(files("pinneck") / "data" / "pulses" / PULSES[name]))
    data = np.loadtxt(path, delimiter=",", skiprows=1, comments="#")
    return data[:, 0] * 1e-3, data[:, 1]


def frontal_motion(name: str) -> TorsoMotion:
    """Torso motion of a frontal deceleration pulse: acceleration -decel(t) along X."""
    t, decel = pulse_table(name)
    return TorsoMotion(translation=(acceleration_table(t, -decel, source=name),
                                    ZeroProfile(), ZeroProfile()))


def rear_motion(delta_v: float, duration: float = JAW_PULSE_DURATION) -> TorsoMotion:
    """Torso motion of a rear impact: a half-sine of ``delta_v`` [m/s] along +X."""
    return TorsoMotion(translation=(delta_v_pulse(delta_v, duration=duration), ZeroProfile(),
                                    ZeroProfile()))


def _options(t_end: float, rtol: float) -> IntegrationOptions:
    return IntegrationOptions(t_end=t_end, rtol=rtol, atol=rtol * 1e-2, method="BDF",
                              dt_high_rate=0.0)  # peaks only: no high-rate channels


def helmet_model_path(mass: float, folder: Path) -> str:
    """The seed's helmet model: the head's mass and inertia adjusted (thin shell, defaults)."""
    if mass == 0:
        return "head_neck"
    return str(adjust_head("head_neck", folder / f"head_neck_helmet_{mass:g}kg.urdf",
                           added_mass=mass))


def _norm_peak(res: Result, body: str) -> float:
    return float(np.linalg.norm(res.vector(body, "acc"), axis=1).max())


def run_helmet_study(masses: list[float], pulse: str, *, t_end: float = 0.2,
                     rtol: float = 1e-4, tissue: TissueSet | None = None
                     ) -> tuple[list[dict[str, Any]], dict[float, Result]]:
    """Simulate the head-neck model with helmets of the given masses under a bundled pulse.

    Args:
        masses: Helmet masses [kg]; 0 means no helmet.
        pulse: Bundled pulse name (``PULSES``).
        t_end: End time [s].
        rtol: Relative tolerance (absolute: rtol/100).
        tissue: Tissue set; default :func:`pinneck.load_tissue`'s default set.

    Returns:
        One row of peaks per case, and the results keyed by helmet mass.
    """
    tissue = tissue or load_tissue()
    motion = frontal_motion(pulse)
    rows, results = [], {}
    with tempfile.TemporaryDirectory(prefix="pinneck-helmet-study-") as tmp:
        for mass in masses:
            model = load_model(helmet_model_path(mass, Path(tmp)), lock="plane")
            res = simulate(model, tissue, motion, options=_options(t_end, rtol))
            results[mass] = res
            angacc = res["head.angacc.y"]
            rows.append({
                "helmet_kg": mass,
                "head_angacc_peak_rad_s2": float(np.abs(angacc).max()),
                "head_angacc_max_rad_s2": float(angacc.max()),
                "head_angacc_min_rad_s2": float(angacc.min()),
                "head_rot_peak_deg": math.degrees(float(res["head.rot.y"].max())),
                "head_rel_chest_peak_deg": math.degrees(float(
                    res["head_rel_torso.rot.y"].max())),
                "head_acc_peak_g": _norm_peak(res, "head") / STANDARD_GRAVITY,
                "c4_acc_peak_g": _norm_peak(res, "c4") / STANDARD_GRAVITY,
            })
    return rows, results


def run_jaw_study(delta_vs: list[float], *, duration: float = JAW_PULSE_DURATION,
                  t_end: float = 0.19, rtol: float = 1e-4, tissue: TissueSet | None = None
                  ) -> tuple[list[dict[str, Any]], dict[float, Result]]:
    """Simulate the head-neck-jaw model (sagittal plane) in rear impacts of given delta-V.

    Args:
        delta_vs: Velocity changes [m/s].
        duration: Half-sine pulse duration [s].
        t_end: End time [s] (the seed: 0.19 s).
        rtol: Relative tolerance (absolute: rtol/100).
        tissue: Tissue set; default :func:`pinneck.load_tissue`'s default set.

    Returns:
        One row of peaks per case, and the results keyed by delta-V.
    """
    tissue = tissue or load_tissue()
    model = load_model("head_neck_jaw", lock="plane")
    rows, results = [], {}
    for dv in delta_vs:
        res = simulate(model, tissue, rear_motion(dv, duration), options=_options(t_end, rtol))
        results[dv] = res
        opening = np.degrees(res["head_jaw.q.ry"])
        acc = _norm_peak(res, "jaw")
        rows.append({
            "delta_v_m_s": dv,
            "jaw_opening_max_deg": float(opening.max()),
            "jaw_opening_min_deg": float(opening.min()),
            "jaw_angacc_peak_rad_s2": float(np.abs(res["jaw.angacc.y"]).max()),
            "tmj_torque_peak_n_m": float(np.abs(res["head_jaw.moment.y"]).max()),
            "jaw_acc_peak_g": acc / STANDARD_GRAVITY,
            "tmj_force_joint_peak_n": float(np.linalg.norm(res.vector("head_jaw", "force"),
                                                           axis=1).max()),
            "tmj_force_ma_stated_n": JAW_MASS_STATED * acc,
            "tmj_force_ma_seed_n": JAW_MASS_FORCE * acc,
            "head_rot_min_deg": math.degrees(float(res["head.rot.y"].min())),
        })
    return rows, results


def write_rows(rows: list[dict[str, Any]], path: Path) -> Path:
    """Write rows of peaks as a CSV (header from the first row's keys)."""
    path.parent.mkdir(parents=True, exist_ok=True)
    with path.open("w", newline="") as fh:
        writer = csv.DictWriter(fh, fieldnames=list(rows[0]))
        writer.writeheader()
        for row in rows:
            writer.writerow({k: f"{v:.6g}" if isinstance(v, float) else v
                             for k, v in row.items()})
    return path


def percent_over(rows: list[dict[str, Any]], key: str, ref: str, value: float,
                 other: float) -> float:
    """Percentage by which ``rows[ref == value][key]`` exceeds ``rows[ref == other][key]``."""
    by = {r[ref]: r[key] for r in rows}
    return 100.0 * (by[value] / by[other] - 1.0)


def study_arguments(name: str, description: str, argv: list[str] | None = None) -> Any:
    """Parse the examples' common options: ``--out``, ``--docs``, ``--rtol``."""
    import argparse

    p = argparse.ArgumentParser(prog=f"study_{name}.py", description=description)
    p.add_argument("--out", type=Path, default=Path("out") / "studies" / name,
                   help="folder for peaks.csv and the figures (default: out/studies/%(default)s)"
                   .replace("%(default)s", name))
    p.add_argument("--docs", type=Path, default=None,
                   help="also copy the figures here (docs/figures to refresh docs/studies.md)")
    p.add_argument("--rtol", type=float, default=1e-4, help="relative tolerance (default 1e-4)")
    return p.parse_args(argv)


def publish(figures: list[Path], docs: Path | None) -> list[Path]:
    """Copy figures into ``docs`` (if given); return every path written."""
    import shutil

    out = list(figures)
    if docs is not None:
        docs.mkdir(parents=True, exist_ok=True)
        out += [Path(shutil.copyfile(f, docs / f.name)) for f in figures]
    return out


def series(results: Mapping[float, Result], labels: Mapping[float, str],
           value: Callable[[Result], np.ndarray]) -> list[tuple[str, np.ndarray, np.ndarray]]:
    """(label, time [ms], value(result)) of every run of a study, for a line chart."""
    return [(labels[k], r.time_s * 1e3, value(r)) for k, r in results.items()]


def print_written(paths: list[Path]) -> int:
    """Print ``wrote <path>`` for every file a study wrote; return the exit code 0."""
    for path in paths:
        print(f"wrote {path}")
    return 0
