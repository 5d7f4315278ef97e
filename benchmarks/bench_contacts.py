"""Cost of the head contacts: the 16 km/h rear run with and without its head restraint.

``python benchmarks/bench_contacts.py`` prints, side by side in one process, the integration
wall time (best of 3), right-hand-side and Jacobian evaluations of
``examples/rear_16kmh_head_restraint.toml`` without ``[contacts]``, with the restraint out of
reach (300 mm backset: the contact path, no contact) and as given (40 mm: contact from 52 ms).
The contact path is Python (``pinneck.physics.contact.system``): compare the ratios.
"""

from __future__ import annotations

import sys
from pathlib import Path

from pinneck.io.tomlfile import read_toml
from pinneck.physics.contact.whiplash import case, run_case

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
BASE = EXAMPLES / "rear_16kmh_head_restraint.toml"


def main() -> int:
    """Run the benchmark; print its table."""
    base = read_toml(BASE, source="scenario", key="file")
    cases = {"no [contacts]": case(base, restraint=False),
             "restraint at 300 mm (apart)": case(base, backset=0.3),
             "restraint at 40 mm (contact)": case(base)}
    rows = []
    for label, data in cases.items():
        best, meta = float("inf"), {}
        for _ in range(3):
            res = run_case(data, source=str(BASE), base=EXAMPLES)
            info = res.meta["integration"]
            if info["wall_time_s"] < best:
                best, meta = info["wall_time_s"], info
        rows.append((label, best, meta["nfev"], meta["njev"]))
    ref = rows[0][1]
    print(f"{'case':32} {'integration [s]':>16} {'x no contacts':>14} {'nfev':>6} {'njev':>5}")
    for label, wall, nfev, njev in rows:
        print(f"{label:32} {wall:16.3f} {wall / ref:14.1f} {nfev:6d} {njev:5d}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
