"""Issue 14's pipeline work keeps every output: the faster paths against the plain ones.

The speed itself is measured by ``benchmarks/bench_pipeline.py``, never here. Each test holds
a faster path to the straightforward one it replaces: the same bytes, the same numbers, the
same order.
"""

from __future__ import annotations

import filecmp
import os
import shutil
from pathlib import Path

import numpy as np
import pytest

from pinneck.analysis.validation.dtw import banded_dtw_path
from pinneck.apps.sweep import Sweep, grid, run_sweep
from pinneck.io import csvformat
from pinneck.io.results import Result, Series, _csv_bytes, load_result
from pinneck.physics import core
from references import dtw_path_cell_by_cell, tiny_scenario

ROOT = Path(__file__).resolve().parents[1]
REQUIRED = os.environ.get("PINNECK_REQUIRE_CORE") == "1"
needs_core = pytest.mark.skipif(not core.available(), reason="compiled core not built")

#: A cheap scenario with the high-rate output (40 ms).
TINY = tiny_scenario("CORE", 0.04, dt_high_rate=0.0005)


# ---------------------------------------------------------------------------------------
# channels and files


def _reference_csv(series: Series) -> str:
    """The CSV as it was written before: one f-string per value."""
    header = ",".join(["time_s", *series.channels])
    body = np.column_stack([series.time_s, *series.channels.values()])
    return "\n".join([header] + [",".join(f"{x:.10g}" for x in row) for row in body]) + "\n"


#: Values where %g's spelling changes: exponent thresholds, rounding up to a new digit,
#: zeros, subnormals, the extremes, nan and inf.
SPECIAL = [np.nan, -np.nan, np.inf, -np.inf, 0.0, -0.0, 5e-324, 2.2250738585072014e-308,
           1.7976931348623157e308, -1.7976931348623157e308, 1e-4, 1e-5, 9.99999999995e-5,
           0.000099999999995, 1e10, 1e9, 9999999999.5, 9999999999.4, 99999.999995,
           123456789012.0, 1.00000000005, 0.5, 1.5, 2.5, 1e16, 1e300, -1e-300]


def test_csv_rows_are_the_same_bytes_as_one_format_per_value(rng) -> None:
    values = {f"c{k}": rng.normal(size=40) * 10.0 ** rng.integers(-9, 6) for k in range(7)}
    values["special"] = np.array(SPECIAL + [1.0] * (40 - len(SPECIAL)))
    series = Series(np.arange(40) * 1e-4, values)
    assert _csv_bytes(series) == _reference_csv(series).encode()
    empty = Series(np.zeros(0), {"a": np.zeros(0)})
    assert _csv_bytes(empty) == _reference_csv(empty).encode()


@pytest.mark.skipif(csvformat.compiled_formatter() is None and not REQUIRED,
                    reason="compiled core not built")
def test_compiled_csv_rows_are_the_python_twins_bytes(rng) -> None:
    """std::to_chars in the core against Python's %.10g, value for value."""
    fmt = csvformat.compiled_formatter()
    wide = rng.normal(size=(400, 25)) * 10.0 ** rng.integers(-320, 300, size=(400, 25))
    with np.errstate(over="ignore"):  # past the largest double: inf, also a case
        near = np.concatenate([np.nextafter(np.array(SPECIAL[4:]), np.inf),
                               np.nextafter(np.array(SPECIAL[4:]), -np.inf)])
    grid = np.arange(3000) * 1e-4  # the sample times
    rounded = np.round(rng.normal(size=3000), 3)  # short decimals
    for body in (wide, np.array([SPECIAL]), near.reshape(1, -1), grid.reshape(-1, 3),
                 rounded.reshape(-1, 6), wide[:, :1], np.zeros((3, 0))):
        assert bytes(fmt(np.ascontiguousarray(body), csvformat.PRECISION)) == \
            csvformat.format_rows_python(body)
    strided = wide[::2, ::3]  # not contiguous: csv_bytes makes it so
    assert csvformat.format_rows(strided) == csvformat.format_rows_python(strided)


@needs_core
def test_core_high_rate_channels_are_criteria_channels_of_the_same_states() -> None:
    """A CORE run's high-rate series: criteria_channels' names in its order, and at the
    times both grids share the same values as the main channels (one core call for both)."""
    from pinneck.physics.channels import criteria_channels
    from pinneck.physics.scenario import scenario_from_dict
    from pinneck.physics.simulate import NeckSystem

    sc = scenario_from_dict(TINY, base=ROOT)
    result = sc.run()
    assert result.meta is not None and result.meta.integration["engine"] == "compiled"
    fine = result.high_rate
    assert fine is not None
    system = NeckSystem(sc.model, sc.tissue, sc.motion, gravity=sc.gravity)
    y0 = np.zeros((2 * system.n, 1))
    assert list(fine.channels) == list(criteria_channels(system, np.zeros(1), y0))
    shared, i_main, i_fine = np.intersect1d(result.time_s, fine.time_s, return_indices=True)
    assert shared.size == result.time_s.size  # the main grid is on the fine one here
    for name, values in fine.channels.items():
        np.testing.assert_array_equal(values[i_fine], result.channels[name][i_main])


# ---------------------------------------------------------------------------------------
# loaded-model cache


def test_models_and_tissues_load_once_per_unchanged_file(tmp_path) -> None:
    from pinneck.io.loadcache import cached_model, cached_tissue, clear
    from pinneck.occupant.model import resolve_urdf

    clear()
    assert cached_model("head_neck", lock="plane") is cached_model("head_neck", lock="plane")
    assert cached_model("head_neck", lock="plane") is not cached_model("head_neck")
    assert cached_tissue("nbdl_calibrated") is cached_tissue("nbdl_calibrated")
    copy = tmp_path / "m.urdf"
    shutil.copy(resolve_urdf("head_neck"), copy)
    shutil.copytree(resolve_urdf("head_neck").parent / "meshes", tmp_path / "meshes")
    first = cached_model(copy)
    copy.write_text(copy.read_text().replace("<robot name=\"", "<robot name=\"edited_"))
    second = cached_model(copy)
    assert second is not first and second.name.startswith("edited_")


def test_a_bad_model_name_still_gets_the_loaders_message() -> None:
    from pinneck.exceptions import NotFoundError
    from pinneck.io.loadcache import cached_model

    with pytest.raises(NotFoundError, match="no_such_model"):
        cached_model("no_such_model")


# ---------------------------------------------------------------------------------------
# ISO/TS 18571's dynamic time warping


@pytest.mark.parametrize("kind", ["random", "ties", "equal", "zeros"])
def test_banded_dtw_path_is_the_cell_by_cell_one(kind, rng) -> None:
    for n in (1, 2, 3, 7, 20, 41):
        x, y = rng.normal(size=n), rng.normal(size=n)
        if kind == "ties":
            x, y = np.round(x), np.round(y)
        elif kind == "equal":
            y = x.copy()
        elif kind == "zeros":
            x, y = np.zeros(n), np.zeros(n)
        for r in sorted({1, max(1, n // 10), max(1, n // 3), n}):
            got = banded_dtw_path(x, y, r)
            want = dtw_path_cell_by_cell(x, y, r)
            assert got[0].tolist() == want[0] and got[1].tolist() == want[1], (n, r)


# ---------------------------------------------------------------------------------------
# calibration in worker processes


@needs_core
def test_calibration_pool_gives_the_in_process_residuals() -> None:
    from pinneck.analysis.validation import load_nbdl
    from pinneck.apps.calibration.parameters import start_point
    from pinneck.apps.calibration.pool import SubjectPool
    from pinneck.apps.calibration.search import evaluate
    from pinneck.occupant.model import load_model

    model = load_model("head_neck", lock="plane")
    tests = [load_nbdl(s) for s in ("1636", "1637")]
    channels = ("head_roty_deg", "head_ax_g")
    points = [dict(start_point()), {k: v * (1.05 if k != "unloading_damping" else 0.95)
                                    for k, v in start_point().items()}]  # a fraction <= 1
    here = [evaluate(x, tests, channels, model, panjabi=False, method="CORE")
            for x in points]
    with SubjectPool(tests, workers=2) as pool:
        there = [evaluate(x, tests, channels, model, panjabi=False, method="CORE", pool=pool)
                 for x in points]
    for (res_a, ev_a), (res_b, ev_b) in zip(here, there, strict=True):
        assert res_a == res_b  # the same floats, not merely close
        assert ev_a.ratings == ev_b.ratings and ev_a.peaks_deg == ev_b.peaks_deg


# ---------------------------------------------------------------------------------------
# pinneck run's figures on two cores


def test_figures_drawn_on_two_cores_are_the_same_files(main_job, tmp_path) -> None:
    from pinneck.apps.postprocess import write_outputs

    folders = {}
    for parallel in (True, False):
        folder = tmp_path / f"parallel_{parallel}" / "out"  # the name is in the titles
        shutil.copytree(main_job.folder, folder, ignore=shutil.ignore_patterns("plots"))
        result = load_result(folder)
        written = write_outputs(result, replay=False, parallel=parallel)
        assert [p.parent.name for p in written] == ["plots"] * len(written)
        folders[parallel] = (folder / "plots", [p.name for p in written])
    (one, names_one), (two, names_two) = folders[True], folders[False]
    assert names_one == names_two and names_one[0] == "pose_sequence.png"
    match, mismatch, errors = filecmp.cmpfiles(one, two, [*names_one, "time_axes.json"],
                                               shallow=False)
    assert not mismatch and not errors
    assert sorted(p.name for p in one.iterdir()) == sorted(p.name for p in two.iterdir())


def test_run_writes_plots_and_replay_of_the_main_job(main_job) -> None:
    plots = main_job.folder / "plots"
    assert (main_job.folder / "replay.html").stat().st_size > 100_000
    from pinneck.apps.viz.plots import FIGURES

    assert {f"{s}.png" for s in FIGURES} <= {p.name for p in plots.iterdir()}


# ---------------------------------------------------------------------------------------
# sweeps


@needs_core
def test_parallel_sweep_equals_sequential_and_single_runs(tmp_path, capsys) -> None:
    from pinneck.apps.sweep.spec import apply_parameters
    from pinneck.physics.scenario import scenario_from_dict

    runs = grid({"excitation.x.peak_g": [-6.0, -12.0, -18.0]})
    sweep = Sweep("tiny", TINY, ROOT, tuple(runs), injury=True)
    seq = run_sweep(sweep, tmp_path / "seq", workers=1, progress=True)
    assert "sweep tiny" in capsys.readouterr().err  # the progress bar is still shown
    par = run_sweep(sweep, tmp_path / "par", workers=2, progress=False)
    assert seq.ran == par.ran == 3 and not seq.failed and not par.failed
    summary = [(tmp_path / d / "summary.csv").read_text().splitlines() for d in ("seq", "par")]
    drop = {"integration_wall_s", "wall_s"}  # timings differ, every value else is equal
    header = summary[0][0].split(",")
    keep = [k for k, name in enumerate(header) if name not in drop]
    for row_a, row_b in zip(summary[0], summary[1], strict=True):
        assert [row_a.split(",")[k] for k in keep] == [row_b.split(",")[k] for k in keep]
    for k, params in enumerate(runs):  # each run's folder is what a single run writes
        rid = sweep.run_ids()[k]
        for name in ("channels.csv", "channels_high_rate.csv"):
            assert filecmp.cmp(tmp_path / "seq" / "runs" / rid / name,
                               tmp_path / "par" / "runs" / rid / name, shallow=False)
        data, _ = apply_parameters(TINY, params)
        alone: Result = scenario_from_dict(data, base=ROOT).run()
        alone.save(tmp_path / "alone" / rid)
        assert filecmp.cmp(tmp_path / "alone" / rid / "channels.csv",
                           tmp_path / "par" / "runs" / rid / "channels.csv", shallow=False)
