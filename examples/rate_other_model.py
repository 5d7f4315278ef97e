"""Rate another model's curves against a validation case, as pinneck's own are rated.

Run: ``python examples/rate_other_model.py [CASE.toml CURVES.csv] [--docs DIR]``. The curves
file is ``;``- or ``,``-separated with a header row: a time column in ms (``time_ms``) and one
column a rated channel, named by the channel's label (``ax``, ``Fx``...) or by any name given
with ``--column LABEL=NAME``, in the case's frame, sign and unit (the reference's). Each channel
gets the ISO/TS 18571 rating and, for corridors, the time inside, from the same code
``pinneck validate`` uses (:func:`pinneck.analysis.validation.run_case.rate_signal`).

Without arguments it rates SAFER HBM v11's frontal run (bundled, see
``src/pinneck/data/kang2018/README.md``) against ``kang2018_front`` next to pinneck's own run
of the case, and writes ``docs/figures/other_model_kang2018_front.md``, which
docs/validation.md quotes.
"""

from __future__ import annotations

import argparse
import csv
from importlib.resources import files
from pathlib import Path

import numpy as np

from pinneck.analysis.validation.case import load_case
from pinneck.analysis.validation.run_case import rate_case, rate_signal
from pinneck.io.fileio import atomic_write_text

DATA = files("pinneck") / "data"
DEFAULT_CASE = DATA / "cases" / "kang2018_front.toml"
DEFAULT_CURVES = DATA / "kang2018" / "safer_hbm11_front.csv"
SAFER_COLUMNS = {"ax": "ax_g", "az": "az_g", "roty": "roty_deg", "My": "My_Nm", "Fx": "Fx_N",
                 "Fz": "Fz_N"}


def read_curves(path: Path) -> dict[str, np.ndarray]:
    """Every column of a curves file, as floats."""
    text = Path(str(path)).read_text(encoding="utf-8-sig")
    delimiter = ";" if ";" in text.splitlines()[0] else ","
    rows = list(csv.reader(text.splitlines(), delimiter=delimiter))
    head, body = rows[0], [r for r in rows[1:] if r]
    try:
        return {h.strip(): np.array([float(r[i]) for r in body]) for i, h in enumerate(head)}
    except (ValueError, IndexError) as exc:
        raise SystemExit(f"{path}: every row needs a number in each of {head} ({exc})") from exc


def rate_curves(case_path: Path, curves_path: Path, columns: dict[str, str]
                ) -> dict[str, dict]:
    """Rating rows of the curves file's channels (label -> row)."""
    case = load_case(case_path)
    cols = read_curves(curves_path)
    if "time_ms" not in cols:
        raise SystemExit(f"{curves_path}: no time_ms column; found {sorted(cols)}")
    t = cols["time_ms"] * 1e-3
    rows = {}
    for ch in case.channels:
        name = columns.get(ch.label, ch.label)
        if name not in cols:
            raise SystemExit(f"{curves_path}: no column {name!r} for channel {ch.label}; "
                             f"found {sorted(cols)} (name it with --column {ch.label}=NAME)")
        rows[ch.label] = rate_signal(case, ch, t, cols[name], key=f"{curves_path}: time_ms")[0]
    return rows


def table(other: dict[str, dict], own: dict[str, dict], name: str) -> str:
    """Markdown: each channel's rating and time inside, the other model's and pinneck's."""
    lines = [f"| channel | {name}: ISO 18571 | {name}: inside | pinneck: ISO 18571 | "
             "pinneck: inside |", "|---|---|---|---|---|"]

    def cell(row: dict, key: str) -> str:
        return f"{row[key]:.3f}" if key in row else "-"

    for label, row in other.items():
        mine = own.get(label, {})
        lines.append(f"| {label} | {cell(row, 'overall')} | {cell(row, 'inside_band')} | "
                     f"{cell(mine, 'overall')} | {cell(mine, 'inside_band')} |")
    return "\n".join(lines) + "\n"


def main(argv: list[str] | None = None) -> None:
    """Rate the curves; print the table (and write it for the bundled comparison)."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("case", nargs="?", type=Path, help="case file")
    parser.add_argument("curves", nargs="?", type=Path, help="the other model's curves")
    parser.add_argument("--column", action="append", default=[], metavar="LABEL=NAME",
                        help="the curves file's column of a channel")
    parser.add_argument("--name", default=None, help="the other model's name in the table")
    parser.add_argument("--docs", type=Path, default=Path("docs/figures"))
    args = parser.parse_args(argv)
    bundled = args.case is None and args.curves is None
    if not bundled and (args.case is None or args.curves is None):
        raise SystemExit("give both CASE.toml and CURVES.csv, or neither")
    case_path = Path(str(DEFAULT_CASE)) if bundled else args.case
    curves = Path(str(DEFAULT_CURVES)) if bundled else args.curves
    columns = dict(SAFER_COLUMNS) if bundled else {}
    for item in args.column:
        label, sep, name = item.partition("=")
        if not sep:
            raise SystemExit(f"--column {item!r}: write LABEL=NAME (e.g. Fx=force_x)")
        columns[label] = name
    name = args.name or ("SAFER HBM v11" if bundled else curves.stem)
    text = table(rate_curves(case_path, curves, columns), rate_case(load_case(case_path)), name)
    print(text)
    if bundled:
        out = args.docs / "other_model_kang2018_front.md"
        atomic_write_text(out, "<!-- written by python examples/rate_other_model.py -->\n"
                          + text, parents=True)
        print(f"wrote {out}")


if __name__ == "__main__":
    main()
