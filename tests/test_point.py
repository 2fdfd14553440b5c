from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from fingerflow import FingerFlow
from fingerflow.cone import cone_direction
from fingerflow.flow import semi_tangent_flow
from fingerflow.point import PointHull, point_flow
from fingerflow.verify import sample_configurations
from tests.geometry import boundary_points


@pytest.mark.parametrize(("continuity", "inside"), [("blend", "stop"), ("virtual_ellipse", "stop"), ("blend", "slide")])
def test_point_path_equals_the_vectorised_path(
    ff: FingerFlow, rng: np.random.Generator, continuity: str, inside: str
) -> None:
    """Same region everywhere; same flow to 1e-7 relative (the two paths round differently at
    1e-9 from s_1, where β divides small distances)."""
    flow = dataclasses.replace(ff.params.flow, s1_continuity=continuity, inside=inside)
    ff = FingerFlow(ff.params.with_changes(flow=flow))
    p = ff.params
    for q in sample_configurations(ff, 3, 0.6, rng):
        hull = ff.hull(q)
        fast = PointHull(p.hull, q.tolist(), p.object_radius)
        n = 3000
        pts = ff.attractor + rng.uniform(-0.5, 0.5, (n, 3))
        pts[: n // 6, :2] = 0.0  # the axis
        pts[n // 6 : n // 3, 2] = 0.0  # the dorsal plane
        pts[n // 3 : n // 2] = rng.uniform(-0.12, 0.12, (n // 6, 3))  # in and around the hull
        near = boundary_points(hull, 600, rng)
        near += 1e-9 * hull.normal(near)  # Γ ≈ 1 + 1e-7: clear of rounding at Γ = 1
        alpha = rng.uniform(0, 2 * np.pi, 300)
        d1x, d1y = cone_direction(hull.profile(alpha), p.flow.attractor_height)
        s = rng.uniform(0, 0.4, 300)
        side = np.where(rng.random(300) < 0.5, 1e-9, -1e-9)  # just either side of s_1
        z1, z2 = s * d1x + side * d1y, 0.02 + s * d1y - side * d1x
        on_s1 = np.stack([z1 * np.cos(alpha), z1 * np.sin(alpha), z2], axis=1)
        pts = np.concatenate([pts, near, on_s1])
        field = semi_tangent_flow(hull, pts, p.flow)
        for i, x in enumerate(pts):
            v, region, gamma, eta, angle = point_flow(fast, x[0], x[1], x[2], p.flow)
            assert region == field.region[i], (i, x)
            assert np.allclose(v, field.velocity[i], rtol=1e-7, atol=1e-10), (i, x, np.subtract(v, field.velocity[i]))
            assert np.isclose(gamma, field.gamma[i], rtol=1e-12)
            assert np.isclose(eta, field.eta[i], rtol=1e-12)
            assert np.isclose(angle, field.angle[i], rtol=1e-8, atol=1e-9)  # rad; the α-slope is a difference
