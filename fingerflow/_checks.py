"""Input checks shared by the public API: every error names the argument and its value."""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from fingerflow._yaml import check_number

FloatArray = NDArray[np.float64]


def _describe(value: Any) -> str:
    text = repr(value)
    return text if len(text) <= 80 else text[:77] + "..."


def as_array(name: str, value: Any, shape: tuple[int | None, ...]) -> FloatArray:
    """Return ``value`` as a finite real float array of ``shape`` (``None`` matches any size).

    Raises:
        ValueError: naming ``name`` when the value is not real numbers (text, booleans,
            complex numbers, mappings, ragged lists, integers beyond the float range), has
            another shape, or holds NaN or infinity (the message gives the first such element).
    """
    if isinstance(value, np.ndarray) and value.dtype == np.float64:
        array = value
    else:
        try:
            raw = np.asarray(value)
            if raw.dtype.kind == "O":  # Python objects: only real numbers convert
                if not all(
                    isinstance(v, (int, float, np.integer, np.floating)) and not isinstance(v, bool) for v in raw.flat
                ):
                    raise TypeError("not real numbers")
            elif raw.dtype.kind not in "iuf":
                raise TypeError(f"{raw.dtype.name} values")
            array = raw.astype(np.float64)
        except (TypeError, ValueError, OverflowError) as error:
            raise ValueError(f"{name} must be real numbers, got {_describe(value)} ({error})") from error
    if array.shape == shape and np.isfinite(array).all():  # the common case, fast
        return array
    if array.ndim != len(shape) or any(
        want is not None and got != want for got, want in zip(array.shape, shape, strict=True)
    ):
        expected = "(" + ", ".join("N" if s is None else str(s) for s in shape) + ("," if len(shape) == 1 else "") + ")"
        raise ValueError(f"{name} must have shape {expected}, got shape {array.shape}")
    finite = np.isfinite(array)
    if finite.all():
        return array
    first = tuple(int(i) for i in np.argwhere(~finite)[0])
    raise ValueError(f"{name} must be finite, got {float(array[first])!r} at index {list(first)}")


def positive(name: str, value: Any) -> float:
    """Return ``value`` as a float if it is a finite number > 0, else raise ``ValueError``
    (a :class:`~fingerflow.ConfigError`) naming ``name``: the parameter files' check."""
    return check_number(name, value, minimum=0.0, exclusive=True)


_F64 = np.dtype(np.float64)


def ready(value: object, shape: tuple[int, ...]) -> bool:
    """Whether ``value`` is already what a compiled kernel takes: a C-ordered float array of
    ``shape`` (its values are the kernel's to check)."""
    return type(value) is np.ndarray and value.dtype == _F64 and value.shape == shape and value.flags.c_contiguous
