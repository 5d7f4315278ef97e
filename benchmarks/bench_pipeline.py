"""Issue 14's pipeline figures, this tree side by side with an earlier revision (fresh processes).

Run: ``python benchmarks/bench_pipeline.py [--before REV] [--repeat N] [--runs N]
[--calibrate] [--parts run,sweep]``. The earlier revision (default: main before the pipeline
work; its ``pinneck.physics.core`` must fit the installed compiled core) is extracted with
``git archive`` into a temporary folder and run from there (``PYTHONPATH``; the compiled
core is the installed one for both), interleaved with this tree, best of ``--repeat``:

1. ``pinneck run`` of the main job with ``method = "CORE"`` (wall and CPU time of the fresh
   process and its children), with and without plots and replay;
2. sweep throughput, ``benchmarks/sweep_200.toml``'s scenario with ``method = "CORE"``
   (``--runs`` runs, 1 and 2 worker processes, start-up included), parallel efficiency;
3. with ``--calibrate``: ``pinneck calibrate --method CORE --budget 12`` of both trees, and the
   default ``pinneck calibrate`` (100 evaluations) of this tree.

The machine is shared: the load average is printed with every figure; compare the ratios.
"""

from __future__ import annotations

import argparse
import importlib.util
import json
import os
import resource
import subprocess
import sys
import tempfile
import time
import tomllib
from pathlib import Path

from _common import NBDL, ROOT, table

#: main before issue 14's pipeline work, with the compiled core's CVODE loop (the installed
#: core must fit both trees: the table of docs/benchmarks.md was measured against 51f242d,
#: main before that loop, with the core of its day).
BEFORE = "4967e5d"
SWEEP = """
import json, sys, tempfile, time
from pathlib import Path
from pinneck.apps.sweep import grid, load_sweep, run_sweep
if __name__ == "__main__":
    base = load_sweep(Path(sys.argv[1]))
    runs, workers = int(sys.argv[2]), int(sys.argv[3])
    b = dict(base.base)
    b["integration"] = dict(b["integration"], method="CORE")
    peaks = [-8.0 - 12.0 * i / max(runs - 1, 1) for i in range(runs)]
    sweep = type(base)(base.name, b, base.base_dir,
                       tuple(grid({"excitation.x.peak_g": peaks})), injury=True)
    with tempfile.TemporaryDirectory() as tmp:
        rep = run_sweep(sweep, tmp, workers=workers, progress=False)
    print(json.dumps({"ran": rep.ran, "failed": len(rep.failed), "wall": rep.wall_s}))
"""


def _env(src: Path) -> dict[str, str]:
    """Environment running the package from ``src`` (ahead of an editable install).

    When the installed package is ``src`` itself (an editable install of this tree, whose
    compiled core lives in the install, not in ``src``), the environment is left as it is, so
    that the run finds that core.
    """
    spec = importlib.util.find_spec("pinneck")
    if spec is not None and spec.origin and (
            Path(spec.origin).resolve().parent == (src / "pinneck").resolve()):
        return dict(os.environ)
    env = dict(os.environ, PYTHONPATH=str(src))
    skip = [getattr(f, "path", "") for f in sys.meta_path
            if type(f).__name__ == "ScikitBuildRedirectingFinder"]
    if skip and skip[0]:
        env["SKBUILD_EDITABLE_SKIP"] = str(skip[0])
    return env


def _extract(rev: str, into: Path) -> Path:
    archive = subprocess.run(["git", "archive", rev, "src"], cwd=ROOT, check=True,
                             capture_output=True).stdout
    subprocess.run(["tar", "-x", "-C", str(into)], input=archive, check=True)
    spec = importlib.util.find_spec("pinneck._core")
    if spec is not None and spec.origin:
        (into / "src" / "pinneck" / Path(spec.origin).name).symlink_to(spec.origin)
    return into / "src"


def _timed(cmd: list[str], env: dict[str, str]) -> tuple[float, float, str]:
    r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    done = subprocess.run(cmd, check=True, capture_output=True, text=True, env=env, cwd=ROOT)
    wall = time.perf_counter() - t0
    r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = r1.ru_utime - r0.ru_utime + r1.ru_stime - r0.ru_stime
    return wall, cpu, done.stdout


def _load() -> str:
    return f"{os.getloadavg()[0]:.1f}"


def interleaved_row(label: str, cli: list[str], extra: list[str],
                    trees: dict[str, dict[str, str]], repeat: int, tmp: Path) -> tuple:
    """A table row: best wall and CPU of ``cli + extra`` in the trees "before" and "after",
    fresh processes, the trees interleaved ``repeat`` times, with the load seen."""
    best = {name: (float("inf"), float("inf")) for name in trees}
    loads = []
    for _ in range(repeat):
        for name, env in trees.items():
            wall, cpu, _ = _timed(cli + ["--out", str(tmp / f"o_{name}")] + extra, env)
            best[name] = (min(best[name][0], wall), min(best[name][1], cpu))
            loads.append(_load())
    b, a = best["before"], best["after"]
    return (label, f"{b[0]:.2f} / {b[1]:.2f}", f"{a[0]:.2f} / {a[1]:.2f}",
            f"{b[0] / a[0]:.2f}x / {b[1] / a[1]:.2f}x", f"{min(loads)}-{max(loads)}")


def runs(trees: dict[str, dict[str, str]], repeat: int, tmp: Path) -> list[tuple]:
    scenario = tmp / "nbdl_core.toml"
    scenario.write_text(NBDL.read_text().replace('method = "BDF"', 'method = "CORE"'))
    cli = [sys.executable, "-m", "pinneck.apps.cli", "run", str(scenario), "-q"]
    rows = []
    for label, extra in (("plots and replay", []), ("--no-plots --no-replay",
                                                    ["--no-plots", "--no-replay"])):
        rows.append(interleaved_row(label, cli, extra, trees, repeat, tmp))
    print("1. pinneck run of the main job, method CORE (fresh process; best of "
          f"{repeat}); target <= 2.5 s wall")
    print(table(rows, ("outputs", "before wall / CPU [s]", "after wall / CPU [s]",
                       "ratio wall / CPU", "load")))
    return rows


def sweeps(trees: dict[str, dict[str, str]], count: int, repeat: int, tmp: Path
           ) -> list[tuple]:
    driver = tmp / "sweep_driver.py"
    driver.write_text(SWEEP)
    spec = ROOT / "benchmarks" / "sweep_200.toml"
    rate: dict[tuple[str, int], float] = {}
    loads: dict[tuple[str, int], list[str]] = {}
    for _ in range(repeat):
        for workers in (1, 2):
            for name, env in trees.items():
                _, _, out = _timed([sys.executable, str(driver), str(spec), str(count),
                                    str(workers)], env)
                info = json.loads(out.strip().splitlines()[-1])
                r = info["ran"] / info["wall"] * 60.0
                rate[name, workers] = max(rate.get((name, workers), 0.0), r)
                loads.setdefault((name, workers), []).append(_load())
    rows = []
    for name in trees:
        eff = rate[name, 2] / rate[name, 1] / 2.0
        rows.append((name, f"{rate[name, 1]:.0f}", f"{rate[name, 2]:.0f}", f"{eff * 100:.0f} %",
                     ", ".join(loads[name, 1] + loads[name, 2])))
    rows.append(("after / before", f"{rate['after', 1] / rate['before', 1]:.2f}x",
                 f"{rate['after', 2] / rate['before', 2]:.2f}x", "", ""))
    print(f"\n2. Sweep, {count} CORE runs of sweep_200.toml's scenario (injury criteria "
          f"included, start-up included; best of {repeat}); target >= 1500 runs/min on 2 "
          "cores, >= 85 %")
    print(table(rows, ("tree", "1 worker [runs/min]", "2 workers [runs/min]", "efficiency",
                       "load")))
    return rows


def calibration(trees: dict[str, dict[str, str]], tmp: Path) -> None:
    cal = [sys.executable, "-m", "pinneck.apps.cli", "calibrate", "--method", "CORE", "-q"]
    rows = []
    for name, env in trees.items():
        wall, cpu, _ = _timed(cal + ["--budget", "12", "--out", str(tmp / f"{name}.toml")], env)
        rows.append((f"{name}: --budget 12", f"{wall:.1f}", f"{cpu:.1f}", _load()))
    fits = [tomllib.loads((tmp / f"{name}.toml").read_text())["provenance"] for name in trees]
    same = all(fits[0][k] == fits[1][k] for k in ("parameters", "final_cost", "final_ratings"))
    wall, cpu, _ = _timed([sys.executable, "-m", "pinneck.apps.cli", "calibrate", "-q", "--out",
                           str(tmp / "default.toml")], trees["after"])
    rows.append(("after: default (100 evaluations)", f"{wall:.1f}", f"{cpu:.1f}", _load()))
    print("\n3. pinneck calibrate (the four NBDL subjects); target: default <= 90 s")
    print(table(rows, ("run", "wall [s]", "CPU [s] (this process)", "load")))
    print(f"   --budget 12 fits of the two trees: the same parameters, cost and ratings: "
          f"{'yes' if same else 'NO'} (cost {fits[0]['final_cost']!r} / "
          f"{fits[1]['final_cost']!r})")


def main(before: str, repeat: int, count: int, calibrate: bool,
         parts: tuple[str, ...] = ("run", "sweep")) -> None:
    print(f"load: {_load()} (2 cores; other jobs share the machine); before = {before}\n")
    with tempfile.TemporaryDirectory() as tmp_name:
        tmp = Path(tmp_name)
        (tmp / "old").mkdir()
        trees = {"before": _env(_extract(before, tmp / "old")), "after": _env(ROOT / "src")}
        if "run" in parts:
            runs(trees, repeat, tmp)
        if "sweep" in parts:
            sweeps(trees, count, max(1, repeat // 2), tmp)
        if calibrate:
            calibration(trees, tmp)


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--before", default=BEFORE, help=f"baseline revision (default {BEFORE})")
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--runs", type=int, default=60, help="runs of each sweep (default 60)")
    ap.add_argument("--calibrate", action="store_true", help="also time the calibration")
    ap.add_argument("--parts", default="run,sweep",
                    help="comma-separated parts among run, sweep (default both)")
    a = ap.parse_args()
    main(a.before, a.repeat, a.runs, a.calibrate, tuple(a.parts.split(",")))
