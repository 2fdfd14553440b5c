from __future__ import annotations

import numpy as np
import pytest

from fingerflow import FingerFlow, HandHull


def test_contains_matches_gamma_and_is_vectorised(ff: FingerFlow, rng: np.random.Generator) -> None:
    hull = ff.hull(ff.params.hand_cage)
    pts = rng.uniform(-0.2, 0.2, (5000, 3))
    g = hull.gamma(pts)
    inside = hull.contains(pts)
    assert inside.shape == (5000,)
    assert np.array_equal(inside, g < 1.0)
    assert 0 < inside.sum() < 5000
    one = np.array([hull.gamma(p[None])[0] for p in pts[:50]])
    assert np.array_equal(one, g[:50])
    # the palm's centre line is inside, a point far above is outside
    assert hull.contains(np.array([[0.0, 0.0, ff.params.hull.palm_height]]))[0]
    assert not hull.contains(np.array([[0.0, 0.0, 0.4]]))[0]


def test_revolution_symmetry_of_the_palm(ff: FingerFlow) -> None:
    hull = ff.hull(ff.params.hand_cage)
    angles = np.linspace(0, 2 * np.pi, 37)
    pts = np.stack([0.02 * np.cos(angles), 0.02 * np.sin(angles), np.full(37, -0.03)], axis=1)
    assert np.allclose(hull.gamma(pts), hull.gamma(pts[:1]))


def test_inflation_rules(ff: FingerFlow) -> None:
    params = ff.params.hull
    q = ff.params.hand_cage
    assert np.isclose(HandHull(params, q, 0.0).half_width, 0.5 * params.thickness)
    assert np.isclose(HandHull(params, q, 0.025).half_width, 0.5 * (params.thickness + 0.025))  # Eq. (A.13)
    mink = HandHull(params.with_changes(inflation=1.0), q, 0.025)
    assert np.isclose(mink.half_width, 0.5 * params.thickness + 0.025)


def test_mesh_is_a_closed_surface_on_the_boundary(ff: FingerFlow) -> None:
    hull = ff.hull(ff.params.hand_cage)
    vertices, triangles = hull.mesh(n_alpha=36, samples=8)
    assert vertices.shape[1] == 3 and triangles.shape[1] == 3
    assert triangles.min() == 0 and triangles.max() == len(vertices) - 1
    g = hull.gamma(vertices)
    assert np.median(np.abs(g - 1.0)) < 1e-9
    # every edge is shared by two triangles, except along the axis seams of the outline
    edges = np.sort(np.concatenate([triangles[:, [0, 1]], triangles[:, [1, 2]], triangles[:, [2, 0]]]), axis=1)
    _, counts = np.unique(edges, axis=0, return_counts=True)
    assert np.mean(counts == 2) > 0.95


def test_bad_hull_input(ff: FingerFlow) -> None:
    with pytest.raises(ValueError, match="q_fingers must have shape"):
        ff.hull(np.zeros(19))
    with pytest.raises(ValueError, match="q_fingers must be finite"):
        ff.hull(np.full(20, np.nan))
    hull = ff.hull(ff.params.hand_cage)
    with pytest.raises(ValueError, match="points must have shape"):
        hull.gamma(np.zeros((4, 2)))
