"""The fuzz harness (fingerflow/fuzz.py): a fixed-seed run keeps the contract, and the
harness does catch a controller that breaks it."""

from __future__ import annotations

from typing import Any

import numpy as np

from fingerflow import FingerFlow
from fingerflow.fuzz import bad_inputs, fuzz_step, magnitude_vector


def test_step_keeps_its_contract_on_inputs_of_every_magnitude_and_kind(ff: FingerFlow) -> None:
    capsule = FingerFlow(ff.params.with_changes(object_extent="capsule", object_half_length=0.07))
    for controller in (ff, capsule):
        report = fuzz_step(controller, 2000, 200, np.random.default_rng(0)).as_dict()
        assert report["calls"] == 2000 and report["bad_calls"] == 200
        assert report["raised"] == report["nan"] == report["unbounded"] == report["bad_not_refused"] == 0, report


class _Broken(FingerFlow):
    """A controller that returns NaN far away and takes a complex position."""

    def step(self, object_position: Any, *args: Any, **kwargs: Any) -> Any:
        position = np.asarray(object_position)
        if np.iscomplexobj(position):
            position = position.real
        out = super().step(np.clip(position.astype(float), -1.0, 1.0), *args, **kwargs)
        if np.abs(position).max() > 1e100:
            out.hand_twist.flags.writeable = True
            out.hand_twist[0] = np.nan
        return out


def test_the_fuzz_catches_nan_and_accepted_bad_input(ff: FingerFlow) -> None:
    report = fuzz_step(_Broken(ff.params), 400, 80, np.random.default_rng(1)).as_dict()
    assert report["nan"] > 0 and report["bad_not_refused"] > 0 and report["examples"]


def test_the_draws_reach_every_magnitude() -> None:
    rng = np.random.default_rng(2)
    norms = np.array([np.abs(magnitude_vector(rng, 3)).max() for _ in range(2000)])
    assert (norms == 0).any() and (norms[norms > 0] < 1e-250).any() and (norms > 1e250).any()
    assert np.isfinite(norms).all()
    kinds = {type(v).__name__ for v in bad_inputs((3,))}
    assert {"NoneType", "str", "bytes", "dict", "list", "ndarray"} <= kinds
