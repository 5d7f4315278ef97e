"""``pinneck run`` of the main job, this tree side by side with an earlier one (issue 14).

Run: ``python benchmarks/bench_run.py [--before REV] [--repeat N] [--phases]``. Issue 14's
acceptance line: ``pinneck run examples/nbdl_15g_frontal.toml --out DIR`` <= 2.5 s wall in
all, plots and replay included. The earlier revision (default: main before this work) is
extracted with ``git archive`` and run from there with the installed compiled core, each
command a fresh process, the trees interleaved, best of ``--repeat`` (wall, and the CPU of the
process and all its children):

1. the main job as this tree ships it, with ``method = "CORE"`` (the compiled core) and with
   ``method = "BDF"`` (SciPy's integrator on the Python twin), all outputs (the scenario file
   is this tree's for both trees);
2. ``method = "CORE"`` with ``--no-plots --no-replay`` (the run and its data files);
3. with ``--phases``: where this tree's CPU goes, one phase after the other in one process
   (imports, scenario, run, files, each figure, the replay), the table of docs/benchmarks.md.

The machine is shared: the load average is printed with every row; compare the CPU times and
the ratios.
"""

from __future__ import annotations

import argparse
import os
import re
import sys
import tempfile
import time
from pathlib import Path

from _common import NBDL, ROOT, table
from bench_pipeline import _env, _extract, _timed, interleaved_row

#: main before this work (issue 14's `pinneck run` line).
BEFORE = "59dbc23"

PHASES = r"""
import sys, time
t0 = time.process_time()
rows = []
def mark(what):
    global t0
    now = time.process_time(); rows.append((what, now - t0)); t0 = now
from pathlib import Path
import numpy
mark("python, numpy")
from pinneck.io.results import save_result
from pinneck.physics.scenario import load_scenario
mark("import the run's modules (Pinocchio, the core)")
scenario = load_scenario(Path(sys.argv[1]))
mark("read the scenario (model, tissue, pulse tables, CFC filter)")
result = scenario.run(progress=False)
mark("simulate (the compiled core) and the channels")
save_result(result, Path(sys.argv[2]))
mark("write channels.csv, channels_high_rate.csv, meta.json, model")
from pinneck.apps.postprocess import write_replay
from pinneck.apps.viz.plots import FIGURES, render_figures
from pinneck.apps.viz.results import load_run
from pinneck.apps.viz.subject import load_subject
mark("import the plotting stack (matplotlib, SciPy spatial)")
run = load_run(result)
subject = load_subject(run)
for stem in FIGURES:
    render_figures(run, subject, [stem], run.directory / "plots", formats=("png",))
    mark(f"figure {stem}")
import meshcat, pinneck.apps.viz.scene, pinneck.apps.viz.static, pinneck.apps.viz.tracking
mark("import the replay's stack (meshcat)")
write_replay(result)
mark("replay.html")
for what, cpu in rows:
    print(f"{cpu:.3f}\t{what}")
"""


def _load() -> str:
    return f"{os.getloadavg()[0]:.1f}"


def _variant(tmp: Path, method: str) -> Path:
    """The main job with ``method`` (next to nothing else changed)."""
    text = re.sub(r'^method = "\w+"', f'method = "{method}"', NBDL.read_text(), flags=re.M)
    path = tmp / f"nbdl_15g_frontal_{method.lower()}.toml"
    path.write_text(text)
    return path


def commands(trees: dict[str, dict[str, str]], repeat: int, tmp: Path) -> list[tuple]:
    """Best wall and CPU of each command of each tree, interleaved."""
    shipped = re.search(r'^method = "(\w+)"', NBDL.read_text(), flags=re.M)
    core, bdf = _variant(tmp, "CORE"), _variant(tmp, "BDF")
    cases = [(f"examples/nbdl_15g_frontal.toml ({shipped[1] if shipped else '?'}), all "
              "outputs", NBDL, []),
             ('the same with method = "CORE", all outputs', core, []),
             ('the same with method = "BDF" (scipy), all outputs', bdf, []),
             ('method = "CORE", --no-plots --no-replay', core, ["--no-plots", "--no-replay"])]
    if shipped and shipped[1] == "CORE":
        del cases[1]
    rows = []
    for label, scenario, extra in cases:
        cli = [sys.executable, "-m", "pinneck.apps.cli", "run", str(scenario), "-q"]
        rows.append(interleaved_row(label, cli, extra, trees, repeat, tmp))
    print(f"pinneck run (fresh processes, interleaved, best of {repeat}); target <= 2.5 s wall")
    print(table(rows, ("command", "before wall / CPU [s]", "after wall / CPU [s]",
                       "ratio wall / CPU", "load")))
    return rows


def phases(tmp: Path, repeat: int) -> None:
    """This tree's CPU per phase, one after the other in one process (best of ``repeat``)."""
    core = _variant(tmp, "CORE")
    script = tmp / "phases.py"
    script.write_text(PHASES)
    best: dict[str, float] = {}
    order: list[str] = []
    env = _env(ROOT / "src")
    for k in range(repeat):
        out = tmp / f"phases_{k}"
        _, _, text = _timed([sys.executable, str(script), str(core), str(out)], env)
        for line in text.strip().splitlines():
            cpu, what = line.split("\t")
            if what not in best:
                order.append(what)
            best[what] = min(best.get(what, float("inf")), float(cpu))
    total = sum(best.values())
    rows = [(what, f"{best[what]:.3f}", f"{best[what] / total:.0%}") for what in order]
    rows.append(("total (one process, nothing in parallel)", f"{total:.2f}", "100%"))
    print(f"\nwhere the CPU goes (this tree, method CORE, best of {repeat}, load {_load()})")
    print(table(rows, ("phase", "CPU [s]", "share")))


def main(before: str, repeat: int, with_phases: bool) -> None:
    """Print the side-by-side table (and the phases)."""
    print(f"load: {_load()} (2 cores, shared); before = {before}\n")
    with tempfile.TemporaryDirectory() as tmp_name:
        tmp = Path(tmp_name)
        (tmp / "old").mkdir()
        trees = {"before": _env(_extract(before, tmp / "old")), "after": _env(ROOT / "src")}
        t0 = time.perf_counter()
        commands(trees, repeat, tmp)
        if with_phases:
            phases(tmp, repeat)
        print(f"\n({time.perf_counter() - t0:.0f} s)")


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--before", default=BEFORE, help=f"baseline revision (default {BEFORE})")
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--phases", action="store_true", help="also the CPU per phase")
    a = ap.parse_args()
    main(a.before, a.repeat, a.phases)
