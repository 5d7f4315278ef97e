"""Seed section 11.3: helmets of 0.8, 1.2 and 1.6 kg under Figure 11.3.3's pulse.

Helmets as in the seed: the head's mass and inertia adjusted
(:func:`pinneck.occupant.helmet.adjust_head`, thin spherical shell of 0.125 m around the head's mass
centre). The pulse is an approximation of Figure 11.3.3 (half-sine, 65 m/s², 150 ms;
``pinneck/data/pulses/README.md``), applied as a deceleration (torso acceleration along -X). Outputs
(``--out``, default ``out/studies/helmet_11_3``): ``peaks.csv``, ``percentages.csv`` (ours beside
the seed's) and the figures ``study_helmet_11_3_*.png`` (pulse, Figures 11.3.4 to 11.3.8). Usage::

    python examples/study_helmet_11_3.py [--out DIR] [--docs docs/figures]
"""

from __future__ import annotations

import sys

import numpy as np

from pinneck.apps import studies
from pinneck.apps.viz.charts import plot_bars, plot_lines, plot_pulse
from pinneck.occupant.seed_tables import STANDARD_GRAVITY

NAME = "helmet_11_3"
MASSES = [0.8, 1.2, 1.6]  # kg, seed 11.3.2
#: The seed's percentages (section 11.3.3): 1.6 kg over 1.2 kg and over 0.8 kg.
SEED_PERCENT = {"head_acc_peak_g": (36.8, 104.0), "c4_acc_peak_g": (60.0, 125.0),
                "head_rel_chest_peak_deg": (19.9, 62.4)}


def main(argv: list[str] | None = None) -> int:
    """Run the study; return 0."""
    args = studies.study_arguments(NAME, __doc__.splitlines()[0], argv)
    rows, results = studies.run_helmet_study(MASSES, "fig_11_3_3", t_end=0.25, rtol=args.rtol)
    out = args.out
    t, decel = studies.pulse_table("fig_11_3_3")
    lab = {m: f"{m:.1f} kg" for m in MASSES}

    def norm_g(res, body):  # noqa: ANN001, ANN202 - local helper
        return np.linalg.norm(res.vector(body, "acc"), axis=1) / STANDARD_GRAVITY

    figs = [
        plot_pulse(out / f"study_{NAME}_pulse.png", t, decel, figure="11.3.3"),
        plot_lines(out / f"study_{NAME}_fig_11_3_4.png",
                   studies.series(results, lab, lambda r: norm_g(r, "head")),
                   title="Figure 11.3.4: head mass-centre acceleration", ylabel="|a| [g]"),
        plot_lines(out / f"study_{NAME}_fig_11_3_5.png",
                   studies.series(results, lab, lambda r: norm_g(r, "c4")),
                   title="Figure 11.3.5: neck (C4) mass-centre acceleration", ylabel="|a| [g]"),
        plot_bars(out / f"study_{NAME}_fig_11_3_6.png", ["Head", "Neck (C4)"],
                  {lab[r["helmet_kg"]]: [r["head_acc_peak_g"], r["c4_acc_peak_g"]]
                   for r in rows}, title="Figure 11.3.6: peak accelerations",
                  ylabel="Peak |a| [g]"),
        plot_lines(out / f"study_{NAME}_fig_11_3_7.png",
                   studies.series(results, lab,
                                  lambda r: np.degrees(r["head_rel_torso.rot.y"])),
                   title="Figure 11.3.7: head rotation relative to the chest",
                   ylabel="Rotation [deg]"),
        plot_bars(out / f"study_{NAME}_fig_11_3_8.png", ["Head"],
                  {lab[r["helmet_kg"]]: [r["head_rel_chest_peak_deg"]] for r in rows},
                  title="Figure 11.3.8: peak head rotation", ylabel="Peak rotation [deg]"),
    ]
    pct = []
    for key, (seed_12, seed_08) in SEED_PERCENT.items():
        ours = {m: studies.percent_over(rows, key, "helmet_kg", 1.6, m) for m in (1.2, 0.8)}
        pct.append({"quantity": key, "seed_1.6_over_1.2_pct": seed_12,
                    "ours_1.6_over_1.2_pct": ours[1.2], "seed_1.6_over_0.8_pct": seed_08,
                    "ours_1.6_over_0.8_pct": ours[0.8]})
    written = [studies.write_rows(rows, out / "peaks.csv"),
               studies.write_rows(pct, out / "percentages.csv"), *studies.publish(figs, args.docs)]
    print(f"{'helmet [kg]':>12} {'head [g]':>9} {'C4 [g]':>8} {'rotation [deg]':>15}")
    for r in rows:
        print(f"{r['helmet_kg']:12.1f} {r['head_acc_peak_g']:9.2f} {r['c4_acc_peak_g']:8.2f} "
              f"{r['head_rel_chest_peak_deg']:15.1f}")
    print(f"{'1.6 kg over':<28} {'1.2 kg: seed / ours':>22} {'0.8 kg: seed / ours':>22}")
    for p in pct:
        print(f"{p['quantity']:<28} {p['seed_1.6_over_1.2_pct']:10.1f} % / "
              f"{p['ours_1.6_over_1.2_pct']:6.1f} % {p['seed_1.6_over_0.8_pct']:10.1f} % / "
              f"{p['ours_1.6_over_0.8_pct']:6.1f} %")
    return studies.print_written(written)


if __name__ == "__main__":
    sys.exit(main())
