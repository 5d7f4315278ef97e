"""Shared fixtures: models are loaded once per session (loading parses the URDF)."""

from __future__ import annotations

import numpy as np
import pytest

import pinneck


@pytest.fixture(scope="session")
def head_neck() -> pinneck.NeckModel:
    return pinneck.load_model("head_neck")


@pytest.fixture(scope="session")
def head_neck_jaw() -> pinneck.NeckModel:
    return pinneck.load_model("head_neck_jaw")


@pytest.fixture(scope="session")
def tissue() -> pinneck.TissueSet:
    return pinneck.load_tissue("placeholder")


@pytest.fixture()
def rng() -> np.random.Generator:
    return np.random.default_rng(20261214)


@pytest.fixture(autouse=True)
def _seed_pinocchio() -> None:
    """pin.randomConfiguration draws from Pinocchio's own generator: seed it per test, so a
    test sees the same configurations whatever ran before it."""
    import pinocchio as pin

    pin.seed(20261214)


def scaled_error(actual: np.ndarray, expected: np.ndarray, *, atol: float, rtol: float) -> float:
    """max |actual - expected| / (atol + rtol |expected|): <= 1 means within tolerance."""
    actual = np.asarray(actual, dtype=float)
    expected = np.asarray(expected, dtype=float)
    return float(np.max(np.abs(actual - expected) / (atol + rtol * np.abs(expected))))


class MainJob:
    """The README's main job, run once by the real commands: ``pinneck run`` then
    ``pinneck injury`` on examples/nbdl_15g_frontal.toml, in a temporary folder."""

    def __init__(self, folder, run_output: str, injury_output: str, injury_errors: str) -> None:
        self.folder = folder
        self.run_output = run_output
        self.injury_output = injury_output
        self.injury_errors = injury_errors


@pytest.fixture(scope="session")
def main_job(tmp_path_factory) -> MainJob:
    """The main job's results folder (treat as read-only: copy it before changing it)."""
    import contextlib
    import io
    from pathlib import Path

    from pinneck.apps.cli import main

    folder = tmp_path_factory.mktemp("main_job") / "out"
    scenario = Path(__file__).resolve().parents[1] / "examples" / "nbdl_15g_frontal.toml"
    run_out, inj_out, inj_err = io.StringIO(), io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(run_out), contextlib.redirect_stderr(io.StringIO()):
        assert main(["run", str(scenario), "--out", str(folder), "--quiet"]) == 0
    with contextlib.redirect_stdout(inj_out), contextlib.redirect_stderr(inj_err):
        assert main(["injury", str(folder)]) == 0
    return MainJob(folder, run_out.getvalue(), inj_out.getvalue(), inj_err.getvalue())
