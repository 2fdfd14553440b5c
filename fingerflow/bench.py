"""Timing of the controller's hot path (``fingerflow bench step``)."""

from __future__ import annotations

import time

import numba
import numpy as np

from fingerflow.controller import FingerFlow


def _times(call, repeats: int) -> np.ndarray:  # type: ignore[no-untyped-def]
    out = np.empty(repeats)
    for i in range(repeats):
        start = time.perf_counter_ns()
        call(i)
        out[i] = (time.perf_counter_ns() - start) * 1e-3
    return out


def bench_step(ff: FingerFlow, repeats: int = 5000, batch: int = 200_000, seed: int = 0) -> dict[str, float]:
    """Median and p99 [µs] of ``ff.step`` and ``ff.object_flow`` at random object states,
    and the throughput [points/s] of ``ff.object_flow_batch`` on ``batch`` points (every core:
    ``batch_threads``)."""
    rng = np.random.default_rng(seed)
    q = ff.params.hand_cage
    points = ff.attractor + rng.uniform(-0.4, 0.4, size=(repeats, 3))
    rotation = np.eye(3)
    for i in range(min(200, repeats)):  # warm up
        ff.step(points[i], rotation, q)
    step = _times(lambda i: ff.step(points[i], rotation, q), repeats)
    flow = _times(lambda i: ff.object_flow(points[i], q), repeats)
    many = ff.attractor + rng.uniform(-0.4, 0.4, size=(batch, 3))
    runs = []
    for _ in range(5):
        start = time.perf_counter()
        ff.object_flow_batch(many, q)
        runs.append(time.perf_counter() - start)
    return {
        "step_median_us": float(np.median(step)),
        "step_p99_us": float(np.percentile(step, 99)),
        "flow_median_us": float(np.median(flow)),
        "flow_p99_us": float(np.percentile(flow, 99)),
        "batch_points_per_s": float(batch / np.median(runs)),
        "repeats": float(repeats),
        "batch_points": float(batch),
        "batch_threads": float(numba.get_num_threads()),
    }
