"""Seed section 11.2: the head-neck-jaw model in rear impacts of delta-V 4.2, 6.4, 9.6 m/s.

Sagittal plane (``lock="plane"``), 0 to 0.19 s. Rear impact: the torso is accelerated forward
(+X). The seed gives no pulse shape; we assume a half-sine of 100 ms
(:data:`pinneck.apps.studies.JAW_PULSE_DURATION`; peaks 6.7, 10.3, 15.4 g). Outputs (``--out``,
default ``out/studies/jaw_11_2``): ``peaks.csv`` and the figures ``study_jaw_11_2_*.png``
(Figures 11.2.3 to 11.2.6). Jaw opening is ``head_jaw.q.ry``, + = open (the seed plots opening
as negative angles). Usage::

    python examples/study_jaw_11_2.py [--out DIR] [--docs docs/figures]
"""

from __future__ import annotations

import sys

import numpy as np

from pinneck.apps import studies
from pinneck.apps.viz.charts import plot_lines
from pinneck.occupant.seed_tables import STANDARD_GRAVITY

NAME = "jaw_11_2"
DELTA_V = [4.2, 6.4, 9.6]  # m/s, seed 11.2.2
#: The seed's reported peaks (section 11.2.3); the TMJ force only for 9.6 m/s.
SEED = {4.2: {"jaw_angacc_peak_rad_s2": 90.0, "jaw_acc_peak_g": 5.8},
        6.4: {"jaw_angacc_peak_rad_s2": 258.0, "jaw_acc_peak_g": 11.3},
        9.6: {"jaw_angacc_peak_rad_s2": 495.0, "jaw_acc_peak_g": 14.7,
              "tmj_force_ma_seed_n": 42.1}}


def main(argv: list[str] | None = None) -> int:
    """Run the study; return 0."""
    args = studies.study_arguments(NAME, __doc__.splitlines()[0], argv)
    rows, results = studies.run_jaw_study(DELTA_V, rtol=args.rtol)
    out = args.out
    lab = {dv: f"{dv:.1f} m/s" for dv in DELTA_V}

    def series(fn):  # noqa: ANN001, ANN202 - local helper
        return studies.series(results, lab, fn)

    figs = [
        plot_lines(out / f"study_{NAME}_fig_11_2_3.png",
                   series(lambda r: np.degrees(r["head_jaw.q.ry"])),
                   title="Figure 11.2.3: jaw opening relative to the head (+ = open)",
                   ylabel="Opening [deg]"),
        plot_lines(out / f"study_{NAME}_fig_11_2_4.png", series(lambda r: r["jaw.angacc.y"]),
                   title="Figure 11.2.4: jaw angular acceleration",
                   ylabel="Angular acceleration [rad/s²]"),
        plot_lines(out / f"study_{NAME}_fig_11_2_5.png",
                   series(lambda r: r["head_jaw.moment.y"]),
                   title="Figure 11.2.5: TMJ torque (head on jaw)", ylabel="Torque [N·m]"),
        plot_lines(out / f"study_{NAME}_fig_11_2_6.png",
                   series(lambda r: np.linalg.norm(r.vector("jaw", "acc"), axis=1)
                          / STANDARD_GRAVITY),
                   title="Figure 11.2.6: jaw mass-centre acceleration", ylabel="|a| [g]"),
    ]
    for r in rows:
        for key, value in SEED[r["delta_v_m_s"]].items():
            r[f"seed_{key}"] = value
    keys = sorted({k for r in rows for k in r})
    rows = [{k: r.get(k, "") for k in ["delta_v_m_s", *[k for k in keys if k != "delta_v_m_s"]]}
            for r in rows]
    written = [studies.write_rows(rows, out / "peaks.csv"), *studies.publish(figs, args.docs)]
    print(f"{'dV [m/s]':>8} {'opening [deg]':>14} {'angacc seed/ours':>20} "
          f"{'acc [g] seed/ours':>18} {'torque [N m]':>13}")
    for r in rows:
        dv = r["delta_v_m_s"]
        print(f"{dv:8.1f} {r['jaw_opening_min_deg']:6.1f}..{r['jaw_opening_max_deg']:<6.1f} "
              f"{SEED[dv]['jaw_angacc_peak_rad_s2']:9.0f} / {r['jaw_angacc_peak_rad_s2']:<8.0f} "
              f"{SEED[dv]['jaw_acc_peak_g']:7.1f} / {r['jaw_acc_peak_g']:<8.1f} "
              f"{r['tmj_torque_peak_n_m']:13.1f}")
    last = rows[-1]
    print(f"TMJ force at 9.6 m/s: seed 42.1 N (= {studies.JAW_MASS_FORCE} kg x 14.7 g); ours: "
          "joint load "
          f"{last['tmj_force_joint_peak_n']:.1f} N, m·a {last['tmj_force_ma_stated_n']:.1f} N "
          f"({studies.JAW_MASS_STATED:.3f} kg) and {last['tmj_force_ma_seed_n']:.1f} N "
          f"({studies.JAW_MASS_FORCE} kg)")
    return studies.print_written(written)


if __name__ == "__main__":
    sys.exit(main())
