"""Newton's check of the references: do their head kinematics and base forces agree?

Run: ``python examples/reference_newton_check.py [CASE.toml ...] [--docs DIR]`` (default: the
two Kang 2018 cases; about 5 s). For each case, along its sled axis, the base force the load
cell reports is set against the head's inertial force (head mass times the head's
acceleration, from its head-axes accelerations and its rotation); their difference is what
the neck's mass alone would have to take (:mod:`pinneck.analysis.validation.newton`). With
corridors, the most favourable values inside every band are taken (the least neck force).
The case is also run with the shipped set: the model's neck obeys Newton and is drawn for
comparison.

Writes ``reference_newton.png`` and ``reference_newton.md`` into ``--docs`` (default
``docs/figures``); docs/validation.md quotes them. Any case with a horizontal base force,
the head's rotation about the other horizontal axis and head-axes accelerations can be
checked: new data get the same test before their rating is read.
"""

from __future__ import annotations

import argparse
from importlib.resources import files
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from pinneck.analysis.validation.case import load_case  # noqa: E402
from pinneck.analysis.validation.newton import (  # noqa: E402
    NECK_BODIES,
    NewtonCheck,
    head_and_neck_masses,
    newton_check,
)
from pinneck.analysis.validation.run_case import case_scenario, reference_curve  # noqa: E402
from pinneck.io.fileio import atomic_write_text  # noqa: E402
from pinneck.occupant.seed_tables import STANDARD_GRAVITY  # noqa: E402

CASES = files("pinneck") / "data" / "cases"
DEFAULT = (CASES / "kang2018_front.toml", CASES / "kang2018_side.toml")


def sled_axis(case, scenario) -> str:
    """The case's excited horizontal axis (x or y)."""
    raw = scenario.raw.get("excitation", {})
    for axis in ("x", "y"):
        if raw.get(axis, {}).get("kind", "none") != "none":
            return axis
    raise SystemExit(f"{case.path}: no horizontal excitation (excitation.x or .y)")


def check_case(path: Path) -> tuple[NewtonCheck, NewtonCheck, np.ndarray, float,
                                    tuple[float, float]]:
    """The reference's check, the model run's, the model's neck [g], the rating window's end
    [s], and the model's neck and sled speed changes over the reference's worst span [m/s]."""
    case = load_case(path)
    scenario = case_scenario(case)
    axis = sled_axis(case, scenario)
    model = scenario.model
    neck = [b for b in model.bodies if b.name in NECK_BODIES]
    m_head, m_neck = head_and_neck_masses(model)
    result = scenario.run()
    ref = newton_check(case, axis=axis, head_mass_kg=m_head, neck_mass_kg=m_neck)
    own = newton_check(case, axis=axis, head_mass_kg=m_head, neck_mass_kg=m_neck,
                       result=result)
    a = sum(b.mass * np.asarray(result[f"{b.name}.acc.{axis}"]) for b in neck) / m_neck
    neck_g = np.interp(ref.time_s, result.time_s, a) / STANDARD_GRAVITY
    v = sum(b.mass * np.asarray(result[f"{b.name}.vel.{axis}"]) for b in neck) / m_neck
    t0, t1, _ = ref.worst_span()

    def change(values) -> float:  # over the reference's worst span [m/s]
        at = np.interp([t0, t1], result.time_s, values)
        return float(at[1] - at[0])

    speeds = (change(v), change(np.asarray(result[f"torso.vel.{axis}"])))
    window_end = max(float(reference_curve(case, ch).time_s[-1]) for ch in case.channels)
    return ref, own, neck_g, window_end, speeds


def figure(rows, out: Path) -> Path:
    """One column a case: forces (top), the neck's acceleration (bottom)."""
    fig, axes = plt.subplots(2, len(rows), figsize=(6.2 * len(rows), 7.2), squeeze=False,
                             sharex=True)
    for k, (ref, own, neck_g, w_end, _speeds) in enumerate(rows):
        t = ref.time_s * 1e3
        top, bottom = axes[0, k], axes[1, k]
        if ref.base_band_n is not None:
            top.fill_between(t, *ref.base_band_n, color="0.8", label="base force, band")
        top.plot(t, ref.base_force_n, "k", label="base force (reference)")
        if ref.head_band_n is not None:
            top.fill_between(t, *ref.head_band_n, color="tab:blue", alpha=0.25,
                             label="head's inertial force, band")
        top.plot(t, ref.head_force_n, color="tab:blue",
                 label="head's inertial force (reference kinematics)")
        top.plot(t, own.base_force_n, "r--", lw=1, label="base force (model)")
        t0, t1, imp = ref.worst_span()
        for ax in (top, bottom):
            ax.axvspan(t0 * 1e3, t1 * 1e3, color="tab:purple", alpha=0.12)
            ax.axvline(w_end * 1e3, color="0.4", lw=0.8, ls=":")
            ax.grid(alpha=0.3)
        top.set_title(f"{ref.case}: along {ref.axis.upper()} (pinneck frame)")
        top.set_ylabel("force on the specimen [N]")
        bottom.plot(t, ref.neck_acceleration_g, "k", label="neck, implied by the mid-lines")
        bottom.plot(t, ref.least_neck_force_n / (ref.neck_mass_kg * STANDARD_GRAVITY),
                    color="tab:purple", label="neck, least any values in the bands allow")
        bottom.plot(t, neck_g, "r", label="neck of the model (Σ m a / m, C1-C7)")
        bottom.set_ylabel(f"neck mass centre acceleration along {ref.axis.upper()} [g]")
        bottom.set_xlabel("time [ms]  (dotted: end of the rating window)")
        top.legend(fontsize=7, loc="lower right")
        bottom.legend(fontsize=7, loc="lower right")
        bottom.text(0.02, 0.95, f"shaded {t0 * 1e3:.0f}-{t1 * 1e3:.0f} ms: the neck alone "
                    f"must take ≥ {abs(imp):.1f} N·s\n(≥ {abs(imp) / ref.neck_mass_kg:.1f} m/s "
                    f"of its {ref.neck_mass_kg:.2f} kg)", transform=bottom.transAxes,
                    va="top", fontsize=8)
    fig.tight_layout()
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=110)
    plt.close(fig)
    return out


def table(rows) -> str:
    """The markdown table docs/validation.md quotes."""
    lines = ["| case | axis | head / neck mass [kg] | span where no values inside the bands "
             "balance the head [ms] | least neck impulse there [N·s] | the neck's speed "
             "change it needs [m/s] | model over the span: neck / sled speed change [m/s] | "
             "largest neck acceleration [g]: mid-lines / model | rating window ends [ms] |",
             "|---|---|---|---|---|---|---|---|---|"]
    for ref, _own, neck_g, w_end, (dv_neck, dv_sled) in rows:
        t0, t1, imp = ref.worst_span()
        lines.append(
            f"| {ref.case} | {ref.axis} | {ref.head_mass_kg:.2f} / {ref.neck_mass_kg:.2f} | "
            f"{t0 * 1e3:.0f}-{t1 * 1e3:.0f} | {imp:+.1f} | {imp / ref.neck_mass_kg:+.1f} | "
            f"{dv_neck:+.2f} / {dv_sled:+.2f} | "
            f"{np.max(np.abs(ref.neck_acceleration_g)):.1f} / {np.max(np.abs(neck_g)):.1f} | "
            f"{w_end * 1e3:.0f} |")
    return "\n".join(lines) + "\n"


def main(argv: list[str] | None = None) -> None:
    """Check the cases; print the table and write the figure."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("cases", nargs="*", type=Path, help="case files (default: Kang 2018)")
    parser.add_argument("--docs", type=Path, default=Path("docs/figures"),
                        help="folder for reference_newton.png and .md")
    args = parser.parse_args(argv)
    rows = [check_case(Path(str(p))) for p in (args.cases or DEFAULT)]
    text = table(rows)
    print(text)
    png = figure(rows, args.docs / "reference_newton.png")
    atomic_write_text(args.docs / "reference_newton.md",
                      "<!-- written by python examples/reference_newton_check.py -->\n" + text)
    print(f"wrote {png} and {args.docs / 'reference_newton.md'}")


if __name__ == "__main__":
    main()
