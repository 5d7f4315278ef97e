"""Whiplash study: head restraint backset and height in a 16 km/h rear impact; jaw; airbag.

The seed's future work (section 11.1.4): "headrest, seatback angle, and airbags". Base case:
``examples/rear_16kmh_head_restraint.toml`` (the 16 km/h consumer-test pulse approximated as a
10 g triangle, a foam head restraint fixed to the seat). Varied: the backset (0 to 100 mm, at
height 0), the height of the restraint's top relative to the top of the head (-120 to +20 mm,
at 40 mm backset), no restraint, and a yielding seatback (the restraint rotating with it).
Measures (:mod:`pinneck.physics.contact.whiplash`): NIC, Nkm, head-T1 extension, retraction, contact
time and force. Also: the seed's 11.2 jaw cases (4.2, 6.4, 9.6 m/s) with and without the head
restraint, and the frontal airbag example (``examples/nbdl_15g_frontal_airbag.toml``) against
the run without it. Outputs (``--out``, default ``out/studies/whiplash``): ``backset.csv``,
``height.csv``, ``seat.csv``, ``jaw.csv``, ``airbag.csv`` and the figures
``study_whiplash_*.png``. Usage::

    python examples/study_whiplash.py [--out DIR] [--docs docs/figures]
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np

from pinneck.apps.studies import publish, study_arguments, write_rows
from pinneck.apps.viz.charts import plot_bars, plot_lines, plot_panels
from pinneck.io.tomlfile import read_toml
from pinneck.occupant.seed_tables import STANDARD_GRAVITY
from pinneck.physics.contact.whiplash import case, measures, run_case
from pinneck.physics.progress import ProgressBar

NAME = "whiplash"
HERE = Path(__file__).resolve().parent
BASE = HERE / "rear_16kmh_head_restraint.toml"
AIRBAG = HERE / "nbdl_15g_frontal_airbag.toml"
BACKSETS_MM = [0, 10, 20, 40, 60, 80, 100]
HEIGHTS_MM = [-120, -90, -60, -30, 0, 20]
JAW_DELTA_V = [4.2, 6.4, 9.6]  # m/s, seed 11.2.2
#: A yielding seatback (illustrative, not a product's): recliner pivot 0.5 m below T1 and
#: 0.1 m behind it, elastic to 1.5 kN·m at 8 kN·m/rad (0.19 rad), soft beyond.
SEAT = {"pivot": [-0.10, 0.0, -0.30], "stiffness": 8000.0, "yield_moment": 1500.0,
        "hardening": 500.0, "damping": 50.0, "inertia": 2.0}


def main(argv: list[str] | None = None) -> int:
    """Run the study; return 0."""
    args = study_arguments(NAME, __doc__.splitlines()[0], argv)
    out = args.out
    base = read_toml(BASE, source="scenario", key="file")
    base["integration"] = {**base["integration"], "rtol": args.rtol, "atol": args.rtol * 1e-2}
    src = str(BASE)
    jobs = (1 + len(BACKSETS_MM) + len(HEIGHTS_MM) + 1 + 2 * len(JAW_DELTA_V) + 2)
    bar = ProgressBar(jobs, enabled=True, desc="whiplash study")
    done = 0

    def run(data: dict, source: str = src, folder: Path = HERE):  # noqa: ANN202
        nonlocal done
        res = run_case(data, source=source, base=folder)
        done += 1
        bar.update(done)
        return res

    ref_res = run(case(base, restraint=False))
    reference = measures(ref_res)
    backset_rows, backset_res = [], {}
    for b in BACKSETS_MM:
        res = run(case(base, backset=b * 1e-3, height=0.0))
        backset_res[b] = res
        backset_rows.append({"backset_mm": b, "height_mm": 0, **measures(res)})
    height_rows = []
    for h in HEIGHTS_MM:
        res = run(case(base, backset=0.04, height=h * 1e-3))
        height_rows.append({"backset_mm": 40, "height_mm": h, **measures(res)})
    seat_res = run(case(base, backset=0.04, height=0.0, seat=SEAT))
    seat_rows = [{"seat": "rigid (sled)", **backset_rows[BACKSETS_MM.index(40)]},
                 {"seat": "yielding", "seat_rotation_peak_deg": -math.degrees(float(
                     seat_res["seat.rotation.y"].min())), **measures(seat_res)}]
    jaw_rows = []
    for dv in JAW_DELTA_V:
        over = {"model": {"urdf": "head_neck_jaw", "lock": "plane"},
                "excitation": {"x": {"kind": "delta_v", "delta_v": dv, "duration": 0.1}},
                "integration": {**base["integration"], "t_end": 0.19}}
        for with_hr in (False, True):
            res = run(case(base, backset=0.04, height=0.0, restraint=with_hr, overrides=over))
            jaw_rows.append({
                "delta_v_m_s": dv, "head_restraint": "40 mm backset" if with_hr else "none",
                "jaw_angacc_peak_rad_s2": float(np.abs(res["jaw.angacc.y"]).max()),
                "jaw_acc_peak_g": float(np.linalg.norm(res.vector("jaw", "acc"),
                                                       axis=1).max()) / STANDARD_GRAVITY,
                "tmj_force_joint_peak_n": float(np.linalg.norm(res.vector("head_jaw", "force"),
                                                               axis=1).max()),
                "jaw_opening_max_deg": math.degrees(float(res["head_jaw.q.ry"].max())),
                **measures(res)})
    airbag = read_toml(AIRBAG, source="scenario", key="file")
    airbag_res = {}
    for label, with_bag in (("no airbag", False), ("airbag", True)):
        data = dict(airbag) if with_bag else {k: v for k, v in airbag.items()
                                               if k != "contacts"}
        airbag_res[label] = run(data, str(AIRBAG), HERE)
    bar.close()
    airbag_rows = [{"case": k, "head_rot_peak_deg": math.degrees(float(r["head.rot.y"].max())),
                    "head_acc_peak_g": float(np.linalg.norm(r.vector("head", "acc"),
                                                            axis=1).max()) / STANDARD_GRAVITY,
                    "airbag_force_peak_n": float(r["airbag.contact_force.n"].max())
                    if "airbag.contact_force.n" in r.channels else 0.0}
                   for k, r in airbag_res.items()]

    x_b = [float(b) for b in BACKSETS_MM]
    x_h = [float(h) for h in HEIGHTS_MM]
    panels = [("Head-T1 extension [deg]", "extension_deg"), ("NIC [m²/s²]", "nic_m2_s2"),
              ("Nkm [-]", "nkm"), ("Retraction [mm]", "retraction_mm")]
    figs = [
        plot_panels(out / f"study_{NAME}_backset.png", x_b,
                     [(lab, [r[k] for r in backset_rows], k) for lab, k in panels],
                     title="16 km/h rear impact: head restraint backset (top level with head)",
                     xlabel="Backset [mm]", reference=reference),
        plot_panels(out / f"study_{NAME}_height.png", x_h,
                     [(lab, [r[k] for r in height_rows], k) for lab, k in panels],
                     title="16 km/h rear impact: head restraint height (40 mm backset)",
                     xlabel="Restraint top above top of head [mm]", reference=reference),
        plot_lines(out / f"study_{NAME}_extension.png",
                   [("no head restraint", ref_res.time_s * 1e3,
                     -np.degrees(ref_res["head_rel_torso.rot.y"]))]
                   + [(f"backset {b} mm", r.time_s * 1e3, -np.degrees(r["head_rel_torso.rot.y"]))
                      for b, r in backset_res.items()],
                   title="Head-T1 extension, 16 km/h", ylabel="Extension [deg]"),
        plot_lines(out / f"study_{NAME}_contact_force.png",
                   [(f"backset {b} mm", r.time_s * 1e3, r["head_restraint.contact_force.n"])
                    for b, r in backset_res.items()]
                   + [("40 mm, yielding seat", seat_res.time_s * 1e3,
                       seat_res["head_restraint.contact_force.n"])],
                   title="Head restraint normal force, 16 km/h", ylabel="Force [N]"),
        plot_bars(out / f"study_{NAME}_jaw.png", [f"{dv} m/s" for dv in JAW_DELTA_V],
                  {hr: [r["jaw_angacc_peak_rad_s2"] for r in jaw_rows
                        if r["head_restraint"] == hr] for hr in ("none", "40 mm backset")},
                  title="Seed 11.2 jaw cases: peak jaw angular acceleration",
                  ylabel="Angular acceleration [rad/s²]"),
        plot_lines(out / f"study_{NAME}_airbag.png",
                   [(k, r.time_s * 1e3, np.degrees(r["head.rot.y"]))
                    for k, r in airbag_res.items()],
                   title="NBDL 15 g frontal: head rotation with and without an airbag",
                   ylabel="Head flexion [deg]"),
    ]
    written = [write_rows([{"backset_mm": "none", "height_mm": "", **reference}, *backset_rows],
                          out / "backset.csv"),
               write_rows(height_rows, out / "height.csv"),
               write_rows([{k: r.get(k, "") for k in seat_rows[1]} for r in seat_rows],
                          out / "seat.csv"),
               write_rows(jaw_rows, out / "jaw.csv"), write_rows(airbag_rows, out / "airbag.csv"),
               *publish(figs, args.docs)]
    print(f"{'backset [mm]':>12} {'ext [deg]':>9} {'NIC':>6} {'Nkm':>5} {'retr [mm]':>9} "
          f"{'contact [ms]':>12} {'F [N]':>6}")
    for r in [{"backset_mm": "none", **reference}, *backset_rows]:
        print(f"{r['backset_mm']!s:>12} {r['extension_deg']:9.1f} {r['nic_m2_s2']:6.2f} "
              f"{r['nkm']:5.2f} {r['retraction_mm']:9.1f} {r['contact_time_ms']:12.0f} "
              f"{r['contact_force_peak_n']:6.0f}")
    for path in written:
        print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
