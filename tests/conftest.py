"""Shared fixtures: the default controller, and the seeds of the tests that draw random inputs.

Those tests take the ``rng`` fixture. By default it has one fixed seed, so two runs of the suite
on one commit give the same pass/fail set. ``pytest --fuzz-seeds N`` runs each of them on N
fresh seeds instead (printed in the header and in each test's id); ``FINGERFLOW_SEED=S`` replays
one seed. Under pytest-xdist (``dev.py test`` runs the suite on every core) the workers take the
controller's seeds, so every worker collects the same tests.
"""

from __future__ import annotations

import os

import numpy as np
import pytest

from fingerflow import FingerFlow

FIXED_SEED = 0


def pytest_addoption(parser: pytest.Parser) -> None:
    parser.addoption(
        "--fuzz-seeds",
        type=int,
        default=0,
        metavar="N",
        help="run every test that draws random inputs on N fresh seeds (printed) instead of the fixed one",
    )


def _seeds(config: pytest.Config) -> list[int]:
    cached = getattr(config, "_fingerflow_seeds", None)
    if cached is None:
        count = int(config.getoption("--fuzz-seeds"))
        drawn = getattr(config, "workerinput", {}).get("fingerflow_seeds")  # an xdist worker's
        if drawn is not None:
            cached = [int(s) for s in drawn]
        elif "FINGERFLOW_SEED" in os.environ:
            cached = [int(os.environ["FINGERFLOW_SEED"])]
        elif count > 0:
            cached = [int(s) for s in np.random.SeedSequence().generate_state(count)]
        else:
            cached = [FIXED_SEED]
        config._fingerflow_seeds = cached  # type: ignore[attr-defined]
    return list(cached)


@pytest.hookimpl(optionalhook=True)
def pytest_configure_node(node: object) -> None:
    """pytest-xdist: each worker runs the seeds the controller drew (fresh ones differ per process)."""
    node.workerinput["fingerflow_seeds"] = _seeds(node.config)  # type: ignore[attr-defined]


def pytest_report_header(config: pytest.Config) -> str:
    return f"fingerflow seeds of the rng fixture: {_seeds(config)}"


def pytest_generate_tests(metafunc: pytest.Metafunc) -> None:
    if "rng" in metafunc.fixturenames:
        seeds = _seeds(metafunc.config)
        metafunc.parametrize("rng_seed", seeds, ids=[f"seed{s}" for s in seeds])


@pytest.fixture(scope="session")
def ff() -> FingerFlow:
    return FingerFlow.default()


@pytest.fixture
def rng(rng_seed: int) -> np.random.Generator:
    """A generator on this run's seed (see the module docstring)."""
    return np.random.default_rng(rng_seed)
