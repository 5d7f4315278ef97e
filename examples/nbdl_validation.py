"""Validate the default tissue set: NBDL volunteers, virtual Panjabi test, unloading branches.

Run from the repository root (10-17 s on this 2-core machine at load 2-4; ``--workers N``:
the number of processes the 24 runs are spread over, default 2):

    python examples/nbdl_validation.py

Every run integrates with the compiled core (method ``CORE``, as ``pinneck nbdl``), except
those of the seed's zero unloading branch, which run scipy's BDF on the Python twin: they fail
near 110 ms whichever integrator runs them (docs/validation.md, "Unloading branches"), and
scipy's BDF says so within a second (see :func:`method_for`).

Writes, under docs/figures/:
- nbdl_head_kinematics.png: head angular acceleration, angular velocity and angular
  displacement vs time, model vs the four volunteers (the style of the seed's Figures
  11.1.4-11.1.6); each model curve is driven by that subject's own T1 motion;
- nbdl_ratings.csv: ISO/TS 18571 ratings (overall, corridor, phase, magnitude, slope) of every
  subject and channel, for the tissue's unloading branch and the other ones;
- nbdl_unloading.csv: mean overall rating per channel and unloading branch;
- nbdl_drive_filter.csv: the acceptance ratings and peaks with the T1 drive filtered at
  CFC 10 (the default) and CFC 60, and with the T1 accelerations read in a frame turning
  with T1 (``t1_frame="t1"``) instead of the lab frame;
- nbdl_muscles_off.csv: the same tissue with its postural muscles removed (passive only):
  ratings and peaks of the acceptance channels, next to the default's;
- nbdl_timing.csv: a diagnostic, not a model variant: the acceptance ratings of the default
  model's curves shifted later by 0, 3, 6 and 9 ms, with the time the head passes 5 deg of
  flexion (model and subject); it measures how early the model's head turns;
- panjabi_virtual_test.png and panjabi_virtual_test.csv: virtual Panjabi test at every level;
- nbdl_summary.md: the tables of those files that docs/validation.md points to, with the
  tissue set's version.
"""

from __future__ import annotations

import argparse
import csv
import multiprocessing as mp
import re
import sys
import threading
import time
from concurrent.futures import ProcessPoolExecutor, as_completed
from dataclasses import dataclass, replace
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
from tqdm import tqdm

import pinneck
from pinneck.analysis.nbdl import (
    NBDL_OPTIONS,
    RESPONSE_COLUMNS,
    T1_CFC,
    options_for,
    rate_response,
    response,
    run_nbdl,
)
from pinneck.analysis.panjabi import virtual_test
from pinneck.analysis.signals import cfc_filter
from pinneck.analysis.validation import bundled_nbdl_subjects, load_nbdl
from pinneck.analysis.validation.catalogue import tissue_version
from pinneck.apps.viz.charts import plot_virtual_test
from pinneck.exceptions import IntegrationError
from pinneck.physics.tissue import Unloading

OUT = Path(__file__).resolve().parents[1] / "docs" / "figures"
ACCEPT = {"head_roty_deg": 0.80, "head_alphay_rad_s2": 0.65, "head_ax_g": 0.65}
#: Shifts of the model's curves in the timing diagnostic [ms].
DELAYS_MS = (0.0, 3.0, 6.0, 9.0)
#: Head flexion that marks the onset of the head's turn [deg].
ONSET_DEG = 5.0
#: Processes the runs are spread over (``--workers``; this machine has 2 cores).
WORKERS = 2
#: Method of the zero-unloading runs (:func:`method_for`): scipy's BDF on the Python twin.
ZERO_METHOD = "BDF"
#: Channels of a run the kinematics figure draws.
TRACES = ("head.angacc.y", "head.angvel.y", "head.rot.y", "muscles.moment.y")


@dataclass(frozen=True)
class Variant:
    """One model variant, run on every subject: the tissue as shipped unless a field says."""

    label: str
    #: Unloading branch (None: the tissue's own).
    unloading: Unloading | None = None
    #: Whether the tissue keeps its postural muscles.
    muscles: bool = True
    #: CFC class of the T1 drive filter [Hz].
    cfc: float = T1_CFC
    #: Frame the T1 accelerations are read in (pinneck.analysis.nbdl.T1_FRAMES).
    t1_frame: str = "lab"


def method_for(unloading: Unloading) -> str:
    """Integration method of a run: the compiled core (as ``pinneck nbdl``) but for ZERO.

    The seed's zero branch chatters on its switch (see docs/validation.md, "Unloading
    branches"): scipy's BDF on the Python twin stops within a second ("step size less than
    spacing"), while the compiled core creeps on with ever smaller steps until its max_steps
    (100 000 steps, about 6 s a run, at the same time; before its loop returned every
    pinneck.physics.core.STEP_CHUNK steps it did not stop at all).
    """
    return ZERO_METHOD if unloading is Unloading.ZERO else str(NBDL_OPTIONS["method"])


#: Failed runs' messages, by (variant label, subject) (filled by :func:`run_variants`).
FAILURES: dict[tuple[str, str], str] = {}
#: Per worker process: the model, the shipped tissue and the tests by subject.
_STATE: dict = {}


def _init() -> None:
    """Load the model, the tissue and the tests once per process (a forked worker has them)."""
    if _STATE:
        return
    _STATE.update(model=pinneck.load_model("head_neck", lock="plane"),
                  tissue=pinneck.load_tissue(),
                  tests={s: load_nbdl(s) for s in bundled_nbdl_subjects()})


def _run_one(variant: Variant, subject: str) -> dict:
    """Run and rate one subject with a variant (in a worker); what the tables and figure need."""
    _init()
    tissue, test = _STATE["tissue"], _STATE["tests"][subject]
    if variant.unloading is not None:
        tissue = replace(tissue, unloading=variant.unloading)
    if not variant.muscles:
        tissue = replace(tissue, muscles=None)
    method = method_for(tissue.unloading)
    t0 = time.perf_counter()
    try:
        res = run_nbdl(test, _STATE["model"], tissue, cfc=variant.cfc,
                       t1_frame=variant.t1_frame,
                       options=options_for(test, dt_high_rate=0.0, method=method))  # rated only
    except IntegrationError as exc:  # reported as a failed run (rating 0)
        return {"error": str(exc), "method": method, "wall": time.perf_counter() - t0}
    resp = response(test, res)
    return {"response": resp, "ratings": rate_response(test, resp), "method": method,
            "traces": {"time_s": res.time_s, **{n: res[n] for n in TRACES if n in res.names}},
            "wall": time.perf_counter() - t0}


def _pool(workers: int) -> ProcessPoolExecutor:
    """``workers`` processes; forked from this one (instant) when it runs no other thread."""
    methods = mp.get_all_start_methods()
    use_fork = "fork" in methods and threading.active_count() == 1
    ctx = mp.get_context("fork" if use_fork else "spawn")
    return ProcessPoolExecutor(max_workers=workers, mp_context=ctx, initializer=_init)


def run_variants(variants: list[Variant], subjects: list[str], workers: int
                 ) -> dict[str, dict[str, dict | None]]:
    """Every variant on every subject, over ``workers`` processes, with a progress bar.

    Returns:
        label -> subject -> the run (:func:`_run_one`), None for a failed run.
    """
    jobs = [(v, s) for v in variants for s in subjects]
    jobs.sort(key=lambda j: method_for(j[0].unloading or _STATE["tissue"].unloading)
              == ZERO_METHOD, reverse=True)  # the slow Python runs first
    out: dict[str, dict[str, dict | None]] = {v.label: {} for v in variants}
    walls: dict[str, float] = {}
    with _pool(workers) as pool:
        futures = {pool.submit(_run_one, v, s): (v, s) for v, s in jobs}
        with tqdm(total=len(jobs), desc="nbdl runs", unit="run", file=sys.stderr) as bar:
            for fut in as_completed(futures):
                v, s = futures[fut]
                run = fut.result()
                walls[run["method"]] = walls.get(run["method"], 0.0) + run["wall"]
                if "error" in run:
                    FAILURES[(v.label, s)] = run["error"]
                    bar.write(f"  {s} {v.label} ({run['method']}): failed ({run['error']})")
                out[v.label][s] = None if "error" in run else run
                bar.update(1)
    print("run time by method (sum over the workers): " + ", ".join(
        f"{m} {w:.1f} s" for m, w in sorted(walls.items())))
    return out


def acceptance_rows(tests, label_key: str, variants: dict[str, dict]) -> list[dict]:
    """One row per subject and variant: the acceptance ratings and the peak head rotation."""
    rows = []
    for test in tests:
        for label, runs in variants.items():
            run = runs[test.subject]
            rows.append({"subject": test.subject, label_key: label, **{
                c: run["ratings"][c].overall if run else "failed" for c in ACCEPT},
                "model_peak_roty_deg": float(run["response"]["head_roty_deg"].max())
                if run else float("nan")})
    return rows


def delayed(resp: dict, delay_ms: float) -> dict:
    """The response with every curve shifted later by ``delay_ms``, held at its start value."""
    t = resp["time_ms"]
    return {c: v if c == "time_ms" else np.interp(t - delay_ms, t, v) for c, v in resp.items()}


def onset_ms(time_ms: np.ndarray, roty_deg: np.ndarray) -> float:
    """First time the head's flexion passes :data:`ONSET_DEG` [ms]."""
    return float(time_ms[np.argmax(roty_deg > ONSET_DEG)])


def timing_rows(tests, runs: dict) -> list[dict]:
    """The timing diagnostic (see the module docstring), one row per subject and shift."""
    rows = []
    for test in tests:
        resp = runs[test.subject]["response"]
        data_onset = onset_ms(resp["time_ms"], np.degrees(test.head_rot_y))
        for d in DELAYS_MS:
            shifted = delayed(resp, d)
            ratings = rate_response(test, shifted, tuple(ACCEPT))
            rows.append({"subject": test.subject, "delay_ms": d,
                         **{c: ratings[c].overall for c in ACCEPT},
                         "model_onset_ms": onset_ms(shifted["time_ms"],
                                                    shifted["head_roty_deg"]),
                         "subject_onset_ms": data_onset})
    return rows


def kinematics_figure(tests, runs, path: Path) -> None:
    fig, axes = plt.subplots(4, 1, figsize=(7, 12.5), sharex=True)
    for k, test in enumerate(tests):
        col = f"C{k}"
        t = test.time_s
        rot = np.asarray(test.head_rot_y)
        omega = np.gradient(cfc_filter(t, rot, 60.0), t)  # smoothed, then differentiated
        axes[0].plot(t * 1e3, test.head_alpha_y, "--", color=col, lw=1,
                     label=f"volunteer {test.subject}")
        axes[1].plot(t * 1e3, omega, "--", color=col, lw=1)
        axes[2].plot(t * 1e3, rot, "--", color=col, lw=1)
        run = runs.get(test.subject)
        if run is None:
            continue
        tr = run["traces"]
        t_ms = tr["time_s"] * 1e3
        axes[0].plot(t_ms, tr["head.angacc.y"], "-", color=col, lw=1.4,
                     label=f"model, {test.subject}'s T1 drive")
        axes[1].plot(t_ms, tr["head.angvel.y"], "-", color=col, lw=1.4)
        axes[2].plot(t_ms, tr["head.rot.y"], "-", color=col, lw=1.4)
        if "muscles.moment.y" in tr:
            axes[3].plot(t_ms, tr["muscles.moment.y"], "-", color=col, lw=1.4)
    labels = ["head angular acceleration [rad/s²]", "head angular velocity [rad/s]",
              "head angular displacement [rad]", "model muscle moment on head, Y [N·m]"]
    for ax, lab in zip(axes, labels, strict=True):
        ax.set_ylabel(lab)
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=7, ncol=2)
    axes[3].set_xlabel("time [ms]")
    axes[0].set_title("NBDL 15 g frontal: model (solid) vs volunteers (dashed)")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n", 1)[0])
    parser.add_argument("--workers", type=int, default=WORKERS,
                        help=f"processes the runs are spread over (default {WORKERS})")
    args = parser.parse_args(argv)
    wall0, cpu0 = time.perf_counter(), time.process_time()
    OUT.mkdir(parents=True, exist_ok=True)
    _init()
    tissue, tests = _STATE["tissue"], list(_STATE["tests"].values())
    peaks = [np.degrees(t.head_rot_y.max()) for t in tests]
    print(f"tissue {tissue.name} ({tissue.unloading.value}); measured peak head rotation "
          f"{min(peaks):.1f}-{max(peaks):.1f} deg")
    order = [tissue.unloading, *(u for u in Unloading if u is not tissue.unloading)]
    variants = [Variant(u.value, unloading=u) for u in order]  # every branch, same parameters
    if tissue.muscles is not None:
        variants.append(Variant("muscles off", muscles=False))
    variants += [Variant("CFC 60", cfc=60.0), Variant("T1 frame", t1_frame="t1")]
    for u in order:
        print(f"  unloading {u.value}: method {method_for(u)}")
    done = run_variants(variants, [t.subject for t in tests], max(1, args.workers))
    branches = {u: done[u.value] for u in order}
    kinematics_figure(tests, branches[tissue.unloading], OUT / "nbdl_head_kinematics.png")
    rows, means = [], []
    for unl, runs in branches.items():
        per_channel = {c: [] for c in RESPONSE_COLUMNS}
        for test in tests:
            run = runs[test.subject]
            for c in RESPONSE_COLUMNS:
                r = run["ratings"][c] if run else None
                per_channel[c].append(r.overall if r else 0.0)
                peak = float(run["response"]["head_roty_deg"].max()) if run else float("nan")
                rows.append({"unloading": unl.value, "subject": test.subject, "channel": c,
                             "overall": r.overall if r else "failed",
                             "corridor": r.corridor if r else "", "phase": r.phase if r else "",
                             "magnitude": r.magnitude if r else "",
                             "slope": r.slope if r else "", "model_peak_roty_deg": peak,
                             "subject_peak_roty_deg": np.degrees(test.head_rot_y.max()),
                             "threshold": ACCEPT.get(c, "")})
        failed = sum(runs[t.subject] is None for t in tests)
        for c, v in per_channel.items():
            means.append({"unloading": unl.value, "channel": c, "mean_overall": np.mean(v),
                          "failed_runs": failed})
        acc = np.mean([np.mean(per_channel[c]) for c in ACCEPT])
        means.append({"unloading": unl.value, "channel": "acceptance channels",
                      "mean_overall": acc, "failed_runs": failed})
        print(f"{unl.value}: mean overall of the acceptance channels {acc:.3f} (a failed run "
              f"counts as 0; {failed} of {len(tests)} failed)")
    _write_csv(OUT / "nbdl_ratings.csv", rows)
    _write_csv(OUT / "nbdl_unloading.csv", means)
    for row in rows:
        if row["unloading"] == tissue.unloading.value and row["channel"] in ACCEPT:
            ok = row["overall"] != "failed" and row["overall"] >= row["threshold"]
            print(f"  {row['subject']} {row['channel']:20s} {row['overall']:.3f} "
                  f"(>= {row['threshold']}: {'yes' if ok else 'NO'}); peak "
                  f"{row['model_peak_roty_deg']:.1f} deg")
    if tissue.muscles is not None:
        mrows = acceptance_rows(tests, "tissue", {"default": branches[tissue.unloading],
                                                  "muscles off": done["muscles off"]})
        for row in mrows:
            print(f"  {row['tissue']:11s} {row['subject']}: " + ", ".join(
                f"{c} {row[c]:.3f}" for c in ACCEPT)
                + f"; peak {row['model_peak_roty_deg']:.1f} deg")
        _write_csv(OUT / "nbdl_muscles_off.csv", mrows)
    else:
        mrows = []
    frows = acceptance_rows(tests, "t1_filter", {
        f"CFC {T1_CFC:g} (default)": branches[tissue.unloading],
        "CFC 60": done["CFC 60"], f"CFC {T1_CFC:g}, T1 frame": done["T1 frame"]})
    _write_csv(OUT / "nbdl_drive_filter.csv", frows)
    trows = timing_rows(tests, branches[tissue.unloading])
    for row in trows:
        met = sum(row[c] >= v for c, v in ACCEPT.items())
        print(f"  shifted {row['delay_ms']:3.0f} ms {row['subject']}: "
              + ", ".join(f"{c} {row[c]:.3f}" for c in ACCEPT)
              + f" ({met}/3); onset {row['model_onset_ms']:.1f} vs "
              f"{row['subject_onset_ms']:.1f} ms")
    _write_csv(OUT / "nbdl_timing.csv", trows)
    pj = virtual_test(tissue)
    plot_virtual_test(pj, OUT / "panjabi_virtual_test.png")
    prow = [{"plane": r.plane, "level": r.level, "joint": r.joint,
             "data_plus1_deg": np.degrees(r.data_rad[np.argmax(r.moment_nm)]),
             "model_plus1_deg": np.degrees(r.model_rad[np.argmax(r.moment_nm)]),
             "error_plus1": r.error_at(1.0),
             "data_minus1_deg": np.degrees(r.data_rad[np.argmin(r.moment_nm)]),
             "model_minus1_deg": np.degrees(r.model_rad[np.argmin(r.moment_nm)]),
             "error_minus1": r.error_at(-1.0)} for r in pj]
    _write_csv(OUT / "panjabi_virtual_test.csv", prow)
    worst = max(max(abs(r["error_plus1"]), abs(r["error_minus1"])) for r in prow)
    print(f"Panjabi: worst error at ±1 N·m {worst * 100:.1f} %")
    summary = summary_markdown(tissue, tests, rows, means, mrows, frows, trows, prow)
    (OUT / "nbdl_summary.md").write_text(summary, encoding="utf-8")
    print(f"wrote {OUT / 'nbdl_summary.md'}")
    print(f"done in {time.perf_counter() - wall0:.1f} s wall ({time.process_time() - cpu0:.1f} s "
          f"CPU in this process, {args.workers} worker processes)")
    return 0


def _fmt(v: object, spec: str = ".3f") -> str:
    return format(v, spec) if isinstance(v, float) else str(v)


def summary_markdown(tissue, tests, rows, means, mrows, frows, trows, prow) -> str:
    """The tables docs/validation.md points to, from the CSV files' rows (one source)."""
    subjects = [t.subject for t in tests]
    out = ["# NBDL 15 g and Panjabi: the validation figures' tables",
           "", f"Written by `python examples/nbdl_validation.py` with the tissue set "
           f"{tissue_version(tissue.name)}; every number is in the CSV files next to this one.",
           "", "## Unloading branches (`nbdl_unloading.csv`, `nbdl_ratings.csv`)", "",
           "| unloading | method | runs completed | mean overall, acceptance channels (rotation, "
           "angular acceleration, ax) | peaks [deg] |", "|---|---|---|---|---|"]
    for unl in dict.fromkeys(r["unloading"] for r in means):
        mean = {r["channel"]: r for r in means if r["unloading"] == unl}
        failed = mean["acceptance channels"]["failed_runs"]
        peaks = [r["model_peak_roty_deg"] for r in rows
                 if r["unloading"] == unl and r["channel"] == "head_roty_deg"]
        if failed == len(subjects):
            at = sorted(float(m) * 1e3 for (label, _), e in FAILURES.items() if label == unl
                        for m in re.findall(r"at t = ([0-9.]+) s", e)[:1])
            rated = ("cannot be rated: every run failed"
                     + (f" (at t = {at[0]:.1f}-{at[-1]:.1f} ms)" if at else ""))
        else:
            rated = f"{mean['acceptance channels']['mean_overall']:.3f} (" + ", ".join(
                f"{mean[c]['mean_overall']:.3f}" for c in ACCEPT) + ")"
        out.append(f"| {unl} | {method_for(Unloading(unl))} | "
                   f"{len(subjects) - failed} / {len(subjects)} | {rated} | "
                   + (", ".join(_fmt(p, ".1f") for p in peaks) if failed < len(subjects)
                      else "-") + " |")
    heads = " | ".join(ACCEPT)
    if mrows:
        out += ["", "## Postural muscles off (`nbdl_muscles_off.csv`)", "",
                "| subject | " + " | ".join(f"{c}: default / off" for c in ACCEPT)
                + " | peak rotation [deg] |",
                "|---|---|---|---|---|"]
        for s in subjects:
            on, off = (r for r in mrows if r["subject"] == s)
            out.append(f"| {s} | " + " | ".join(f"{_fmt(on[c])} / {_fmt(off[c])}"
                                                 for c in ACCEPT)
                       + f" | {on['model_peak_roty_deg']:.1f} / "
                       f"{off['model_peak_roty_deg']:.1f} |")
    out += ["", "## T1 drive filter and frame (`nbdl_drive_filter.csv`)", "",
            f"| subject | T1 drive | peak rotation [deg] | {heads} |", "|---|---|---|---|---|---|"]
    out += [f"| {r['subject']} | {r['t1_filter']} | {r['model_peak_roty_deg']:.1f} | "
            + " | ".join(_fmt(r[c]) for c in ACCEPT) + " |" for r in frows]
    out += ["", "## Timing diagnostic (`nbdl_timing.csv`)", "",
            f"| subject | shift [ms] | {heads} | onset, model [ms] | onset, subject [ms] |",
            "|---|---|---|---|---|---|---|"]
    out += [f"| {r['subject']} | {r['delay_ms']:.0f} | " + " | ".join(
        _fmt(r[c]) for c in ACCEPT) + f" | {r['model_onset_ms']:.1f} | "
        f"{r['subject_onset_ms']:.1f} |" for r in trows]
    worst = max(prow, key=lambda r: max(abs(r["error_plus1"]), abs(r["error_minus1"])))
    err = max(worst["error_plus1"], worst["error_minus1"], key=abs)
    out += ["", "## Virtual Panjabi test (`panjabi_virtual_test.csv`)", "",
            f"Worst error at ±1 N·m: {err * 100:+.1f} % ({worst['plane']}, {worst['level']}).",
            ""]
    return "\n".join(out)


def _write_csv(path: Path, rows: list[dict]) -> None:
    with path.open("w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=list(rows[0]))
        w.writeheader()
        for r in rows:
            w.writerow({k: f"{v:.4f}" if isinstance(v, float) else v for k, v in r.items()})
    print(f"wrote {path}")


if __name__ == "__main__":
    sys.exit(main())
