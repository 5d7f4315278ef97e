"""Seed section 11.1.2: helmets of 1.004 kg and 2.150 kg under Figure 11.1.7's pulse.

The seed models a helmet by adjusting the head's mass and inertia; so does this script
(:func:`pinneck.occupant.helmet.adjust_head`, thin spherical shell of 0.125 m around the head's mass
centre). The pulse is an approximation of Figure 11.1.7 (half-sine, 100 m/s², 120 ms;
``pinneck/data/pulses/README.md``), applied as a deceleration (torso acceleration along -X).
Outputs (``--out``, default ``out/studies/helmet_11_1``): ``peaks.csv`` and the figures
``study_helmet_11_1_*.png`` (pulse, Figures 11.1.8 and 11.1.9). Usage::

    python examples/study_helmet_11_1.py [--out DIR] [--docs docs/figures]
"""

from __future__ import annotations

import sys

import numpy as np

from pinneck.apps import studies
from pinneck.apps.viz.charts import plot_lines, plot_pulse

NAME = "helmet_11_1"
MASSES = [0.0, 1.004, 2.150]  # kg, seed 11.1.2
LABELS = {0.0: "without helmet", 1.004: "1.004 kg helmet", 2.150: "2.150 kg helmet"}


def main(argv: list[str] | None = None) -> int:
    """Run the study; return 0."""
    args = studies.study_arguments(NAME, __doc__.splitlines()[0], argv)
    rows, results = studies.run_helmet_study(MASSES, "fig_11_1_7", t_end=0.2, rtol=args.rtol)
    out = args.out
    t, decel = studies.pulse_table("fig_11_1_7")
    figs = [
        plot_pulse(out / f"study_{NAME}_pulse.png", t, decel, figure="11.1.7"),
        plot_lines(out / f"study_{NAME}_fig_11_1_8.png",
                   studies.series(results, LABELS, lambda r: r["head.angacc.y"]),
                   title="Figure 11.1.8: head angular acceleration",
                   ylabel="Head angular acceleration [rad/s²]"),
        plot_lines(out / f"study_{NAME}_fig_11_1_9.png",
                   studies.series(results, LABELS, lambda r: np.degrees(r["head.rot.y"])),
                   title="Figure 11.1.9: head angular rotation (flexion)",
                   ylabel="Head rotation [deg]"),
    ]
    written = [studies.write_rows(rows, out / "peaks.csv"), *studies.publish(figs, args.docs)]
    print(f"{'helmet [kg]':>12} {'peak |angacc| [rad/s²]':>23} {'peak rotation [deg]':>20}")
    for r in rows:
        print(f"{r['helmet_kg']:12.3f} {r['head_angacc_peak_rad_s2']:23.0f} "
              f"{r['head_rot_peak_deg']:20.1f}")
    print("seed: helmet mass slightly decreases peak head angular acceleration and markedly "
          "increases peak head rotation")
    return studies.print_written(written)


if __name__ == "__main__":
    sys.exit(main())
