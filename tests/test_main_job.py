"""The README's main job as a user runs it (``pinneck run`` + ``pinneck injury`` on
examples/nbdl_15g_frontal.toml, the session fixture ``main_job``): its results folder, the
injury criteria, the report, the plots and the replay, and that it is the validated NBDL case."""

from __future__ import annotations

import json
import re
import shutil

import numpy as np
import pytest

import pinneck
from pinneck.analysis.validation import load_nbdl
from pinneck.exceptions import InputError
from pinneck.io.records import SCHEMA
from pinneck.io.results import HIGH_RATE_FILE, read_injury
from pinneck.occupant.seed_tables import STANDARD_GRAVITY

CRITERIA = ("HIC15", "HIC36", "Nij", "Nkm", "NIC", "BrIC")


def test_folder_holds_every_file_with_its_schema(main_job) -> None:
    names = sorted(p.name for p in main_job.folder.iterdir())
    for name in ("channels.csv", HIGH_RATE_FILE, "meta.json", "injury.json", "model.urdf",
                 "meshes", "plots", "replay.html"):
        assert name in names, name
    for name in ("meta.json", "injury.json"):
        assert json.loads((main_job.folder / name).read_text())["schema"] == SCHEMA
    result = pinneck.Result.load(main_job.folder)
    assert result.meta is not None and result.meta.subject_file.endswith("subject-1635.csv")
    # head acceleration and joint loads at 10 kHz (SAE J211/1: 10 x CFC 1000), the rest at 2 kHz
    assert result.high_rate is not None and result.high_rate.rate_hz == pytest.approx(1e4)
    assert {"head.acc.x", "c1_head.force.z", "torso_c7.moment.y"} <= set(result.high_rate.channels)
    assert np.diff(result.time_s) == pytest.approx(np.full(result.time_s.size - 1, 5e-4))


def test_injury_filters_every_channel_without_a_warning(main_job) -> None:
    assert "warning" not in main_job.injury_errors, main_job.injury_errors
    report = read_injury(main_job.folder)
    assert tuple(report.criteria) == CRITERIA and report.warnings == ()
    for name, c in report.criteria.items():
        assert c.computed and c.value is not None and c.filter.startswith("CFC "), name
    assert report.criteria["HIC15"].filter == "CFC 1000 (SAE J211/1)"
    assert report.criteria["HIC15"].sample_rate_hz == pytest.approx(1e4)
    assert report.criteria["Nij"].filter == "CFC 600 (SAE J211/1)"


def test_report_shows_one_row_a_criterion(main_job, tmp_path) -> None:
    from pinneck.apps.viz.report import write_report

    folder = tmp_path / "out"
    shutil.copytree(main_job.folder, folder)
    page = write_report(folder, replay="none").read_text()
    start = page.index("<h2>Injury criteria</h2>")
    table = page[start:page.index("<h2>", start + 1)]
    rows = re.findall(r"<tr[^>]*><td>([^<]*)</td><td class=\"num\">([^<]*)</td>", table)
    report = read_injury(folder)
    assert [r[0] for r in rows] == list(CRITERIA)
    for name, value in rows:  # the numbers of injury.json, as written
        assert value.split()[0] == f"{report.criteria[name].value:.4g}", name
    for meta_key in ("pinneck_version", "results_dir", "run_meta", "criteria", "schema"):
        assert f"<td>{meta_key}</td>" not in table


def test_plots_are_titled_by_the_scenario(main_job) -> None:
    from pinneck.apps.viz.plots import FIGURES

    pngs = sorted(p.stem for p in (main_job.folder / "plots").glob("*.png"))
    assert pngs == sorted(FIGURES)
    svg = pytest.importorskip("matplotlib")  # noqa: F841 - drawing one figure as SVG below
    from pinneck.apps.viz.plots import head_acceleration
    from pinneck.apps.viz.results import load_run
    from pinneck.apps.viz.subject import load_subject

    run = load_run(main_job.folder)
    fig = head_acceleration(run, load_subject(run))
    assert fig is not None and fig.get_suptitle() == "nbdl_15g_frontal: head linear acceleration"
    labels = [line.get_label() for line in fig.axes[0].get_lines()]
    assert "NBDL subject-1635 x" in labels  # the volunteer overlaid
    from pinneck.apps.viz.poses import pose_sequence

    poses = pose_sequence(run, load_subject(run))
    assert poses is not None and poses.get_suptitle().startswith("nbdl_15g_frontal: pose sequence")


def test_replay_is_an_offline_page(main_job) -> None:
    pytest.importorskip("meshcat")
    page = (main_job.folder / "replay.html").read_text()
    assert "MeshCat.Viewer" in page and not re.search(r"(src|href)=\"http", page)


def test_main_job_is_the_validated_nbdl_case(main_job) -> None:
    """The scenario's head channels equal pinneck nbdl's for subject 1635 (same model, tissue,
    CFC 10 filter of the T1 tables, integration), and its peak resultant head acceleration is
    within 1.5x of the volunteer's (NBDL 1635 head_ax_g, head_az_g)."""
    from pinneck.analysis.nbdl import options_for, run_nbdl
    from pinneck.physics.tissue import DEFAULT_TISSUE

    test = load_nbdl("1635")
    nbdl = run_nbdl(test, pinneck.load_model("head_neck", lock="plane"),
                    pinneck.load_tissue(DEFAULT_TISSUE), options=options_for(test))
    run = pinneck.Result.load(main_job.folder)
    np.testing.assert_allclose(run.time_s, nbdl.time_s, rtol=1e-12, atol=0)  # same samples
    heads = [n for n in nbdl.names if n.startswith("head.")]
    assert len(heads) == 18
    for name in heads:  # the CSV keeps 10 significant digits
        np.testing.assert_allclose(run[name], nbdl[name], rtol=1e-9,
                                   atol=1e-9 * np.abs(nbdl[name]).max(), err_msg=name)
    model_peak = np.linalg.norm(run.vector("head", "acc"), axis=1).max()
    volunteer = np.hypot(test.head_acc_x, test.head_acc_z).max()
    assert volunteer / 1.5 < model_peak < 1.5 * volunteer
    assert 20.0 < model_peak / STANDARD_GRAVITY < 45.0  # a 15 g sled test, not a 70 g head


def test_newer_and_older_schemas(main_job, tmp_path) -> None:
    folder = tmp_path / "out"
    shutil.copytree(main_job.folder, folder)
    meta = json.loads((folder / "meta.json").read_text())
    (folder / "meta.json").write_text(json.dumps({**meta, "schema": SCHEMA + 1}))
    with pytest.raises(InputError, match=r"meta.json: schema: found 3; allowed: a run metadata "
                       r"\(meta.json\) of schema 1 to 2: this pinneck .* reads no newer one"):
        pinneck.Result.load(folder)
    # schema 1 (before the results contract): no schema key, the subject under another name
    old = {k: v for k, v in meta.items() if k not in ("schema", "subject_file", "files")}
    (folder / "meta.json").write_text(json.dumps({**old, "excitation_subject_file": "x.csv"}))
    again = pinneck.Result.load(folder)
    assert again.meta.schema == 1 and again.meta.subject_file == "x.csv"
    injury = json.loads((folder / "injury.json").read_text())
    injury.pop("schema")
    (folder / "injury.json").write_text(json.dumps(injury))
    assert read_injury(folder).schema == 1
