"""Shared fixtures: the default controller and seeds the tests draw themselves."""

from __future__ import annotations

import os

import numpy as np
import pytest

from fingerflow import FingerFlow


@pytest.fixture(scope="session")
def ff() -> FingerFlow:
    return FingerFlow.default()


@pytest.fixture
def rng(request: pytest.FixtureRequest) -> np.random.Generator:
    """A fresh seed per test run (printed on failure), or FINGERFLOW_SEED to replay one."""
    fresh = int(np.random.SeedSequence().generate_state(1)[0])
    seed = int(os.environ.get("FINGERFLOW_SEED", fresh))
    request.node.user_properties.append(("seed", seed))
    print(f"seed={seed}")
    return np.random.default_rng(seed)
