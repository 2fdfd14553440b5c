from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import pytest
from fingerflow.scenarios.spec import SHIPPED, load_scenario
from fingerflow.scenarios.trial import run_trial


@pytest.fixture(scope="session")
def trial_file(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A short saved roly-poly trial (1.5 s)."""
    out = tmp_path_factory.mktemp("trial")
    scenario = replace(load_scenario(SHIPPED["roly_poly"]), duration=1.5)
    run_trial(scenario, 0, out)
    return out / "trial_00000.npz"
