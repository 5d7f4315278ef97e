"""Are the NBDL head displacement channels consistent with the head accelerations?

Run: ``python examples/nbdl_data_consistency.py``. For each bundled subject, the head's
displacement relative to the sled is rebuilt from the accelerations alone,

    x_head/sled = ∬ head_ax - (∬ t1_ax - t1_x_mm)        (the sled = T1 minus its excursion)

and likewise for Z, with both double integrals started at rest at t = 0, and compared with
the file's ``head_x_mm``, ``head_z_mm``. The same lab-frame reading of the accelerations is
the one ``pinneck nbdl`` drives the model with. Prints the two at a few times and the largest
difference before 150 ms; docs/validation.md quotes the output.
"""

from __future__ import annotations

import numpy as np
from scipy.integrate import cumulative_trapezoid

from pinneck.analysis.validation import bundled_nbdl_subjects, load_nbdl
from pinneck.occupant.seed_tables import STANDARD_GRAVITY

TIMES_MS = (80.0, 100.0, 120.0, 140.0)


def rebuilt(test, axis: str) -> tuple[np.ndarray, np.ndarray]:
    """Head displacement relative to the sled from accelerations [mm], and the file's [mm]."""
    cols = test.file_columns()
    t = np.asarray(cols["time_ms"]) * 1e-3

    def twice(acc_g: np.ndarray) -> np.ndarray:
        vel = cumulative_trapezoid(np.asarray(acc_g) * STANDARD_GRAVITY, t, initial=0.0)
        return cumulative_trapezoid(vel, t, initial=0.0) * 1e3

    sled = twice(cols[f"t1_a{axis}_g"]) - np.asarray(cols[f"t1_{axis}_mm"])
    return twice(cols[f"head_a{axis}_g"]) - sled, np.asarray(cols[f"head_{axis}_mm"])


def main() -> None:
    """Print the table."""
    head = " ".join(f"{t:>13.0f}" for t in TIMES_MS)
    print(f"{'subject':8s} {'axis':4s} {head}   max |diff| < 150 ms [mm]")
    print(f"{'':13s} " + " ".join(f"{'acc / file':>13s}" for _ in TIMES_MS))
    for subject in bundled_nbdl_subjects():
        test = load_nbdl(subject)
        t_ms = np.asarray(test.file_columns()["time_ms"])
        for axis in ("x", "z"):
            acc, file = rebuilt(test, axis)
            cells = " ".join(f"{np.interp(t, t_ms, acc):6.0f}/{np.interp(t, t_ms, file):<6.0f}"
                             for t in TIMES_MS)
            worst = np.abs(acc - file)[t_ms < 150.0].max()
            print(f"{subject:8s} {axis:4s} {cells}   {worst:6.0f}")


if __name__ == "__main__":
    main()
