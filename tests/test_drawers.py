"""pinneck run's drawing processes (pinneck.apps.drawers): the same files, errors come back."""

from __future__ import annotations

import filecmp
import os
import shutil
from pathlib import Path

import pytest

from pinneck.apps.drawers import COST, Drawers, can_fork, shares
from pinneck.apps.postprocess import write_outputs
from pinneck.io.results import load_result

pytestmark = pytest.mark.skipif(not can_fork(), reason="needs fork and two cores")


def test_shares_hold_every_output_once_and_balance() -> None:
    from pinneck.apps.viz.plots import FIGURES

    first, second = shares(list(FIGURES), True)
    assert first[0] == "replay"  # the process that imported meshcat
    assert sorted(first + second) == sorted([*FIGURES, "replay"])
    loads = [sum(COST[s] for s in part) for part in (first, second)]
    assert abs(loads[0] - loads[1]) <= max(COST.values())


def test_drawers_write_the_files_of_one_process(main_job, tmp_path: Path) -> None:
    """Figures, time axes and the replay as write_outputs draws them in one process."""
    folders = {}
    for mode in ("drawers", "one process"):
        folder = tmp_path / mode / "out"  # the folder's name is in the figures' titles
        shutil.copytree(main_job.folder, folder,
                        ignore=shutil.ignore_patterns("plots", "replay.html"))
        result = load_result(folder)
        drawers = Drawers(plots=True, replay=True) if mode == "drawers" else None
        written = write_outputs(result, parallel=False, drawers=drawers)
        folders[mode] = (folder, [p.relative_to(folder).as_posix() for p in written])
    (one, names), (two, names_two) = folders["drawers"], folders["one process"]
    assert names == names_two and names[0] == "plots/pose_sequence.png"
    assert names[-1] == "replay.html"
    _, mismatch, errors = filecmp.cmpfiles(one, two, [n for n in names if n.endswith(".png")]
                                           + ["plots/time_axes.json"], shallow=False)
    assert not mismatch and not errors


def test_an_error_in_a_drawing_process_is_raised_here(main_job, tmp_path: Path) -> None:
    folder = tmp_path / "out"
    shutil.copytree(main_job.folder, folder, ignore=shutil.ignore_patterns("plots"))
    result = load_result(folder)
    (folder / "model.urdf").write_text("<robot name='broken'>")  # the figures read it
    with pytest.raises(Exception, match="model.urdf"):
        write_outputs(result, replay=False, drawers=Drawers(plots=True, replay=False))


def test_closing_unused_drawers_ends_them() -> None:
    """A failed run closes the processes: they exit at once (no zombie is left)."""
    drawers = Drawers(plots=False, replay=False)
    pid = drawers._pid
    drawers.close()
    with pytest.raises(ChildProcessError):
        os.waitpid(pid, os.WNOHANG)
