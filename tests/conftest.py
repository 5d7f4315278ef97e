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
