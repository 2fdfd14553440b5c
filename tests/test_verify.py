from __future__ import annotations

import numpy as np

from fingerflow import FingerFlow
from fingerflow.verify import integrate, sample_configurations, sample_starts, sweep


def test_theorems_1_and_2_on_a_reduced_sweep(ff: FingerFlow, rng: np.random.Generator) -> None:
    """O1 and O2: 200 starts × 5 configurations (the cage and 4 random ones), 10 s of RK4."""
    report = sweep(ff, configurations=5, starts=200, seed=int(rng.integers(2**32)))
    print({k: v for k, v in report.as_dict().items() if k != "failures"})
    assert report.trajectories == 1000
    assert report.dorsal_starts > 100 and report.axis_starts >= 100
    assert report.converged == report.trajectories, report.failures[:5]
    assert report.penetrated == 0, report.failures[:5]
    assert report.max_final_distance_m < 1e-3
    assert report.min_gamma >= 1.0 - 1e-3


def test_halving_the_step_changes_no_outcome(ff: FingerFlow, rng: np.random.Generator) -> None:
    q = sample_configurations(ff, 2, 0.5, rng)[1]
    hull = ff.hull(q)
    x0 = sample_starts(hull, ff.attractor, 60, 0.5, rng)
    coarse = integrate(ff, q, x0, dt=2e-3)
    fine = integrate(ff, q, x0, dt=1e-3)
    ok_coarse = coarse.distance(ff.attractor) <= 1e-3
    ok_fine = fine.distance(ff.attractor) <= 1e-3
    assert np.array_equal(ok_coarse, ok_fine)
    assert np.array_equal(coarse.min_gamma >= 1 - 1e-3, fine.min_gamma >= 1 - 1e-3)
    assert np.array_equal(coarse.entered, fine.entered)


def test_starts_are_outside_the_hull_and_inside_omega(ff: FingerFlow, rng: np.random.Generator) -> None:
    hull = ff.hull(ff.params.hand_cage)
    x0 = sample_starts(hull, ff.attractor, 500, 0.5, rng)
    assert len(x0) == 500
    assert np.all(hull.gamma(x0) > 1.0)
    assert np.all(np.linalg.norm(x0 - ff.attractor, axis=1) <= 0.5)
    assert np.sum(x0[:, 2] < 0) > 150 and np.sum(x0[:, 2] >= 0) > 150
