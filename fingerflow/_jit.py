"""The one compiler of the method: numba's ``njit``, its machine code cached on disk.

numba keeps a compiled function next to its source (``__pycache__``) or, where that folder is
read-only, in the user's cache (``NUMBA_CACHE_DIR``, else ``~/.cache``). Where neither can be
written the functions are compiled at first use in every process instead of loaded, and the
method runs all the same. ``NUMBA_DISABLE_JIT=1`` runs the same functions as plain Python
(slow; for a debugger).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any, TypeVar, cast

import numba

F = TypeVar("F", bound=Callable[..., Any])

prange = numba.prange


def jit(function: F) -> F:
    """``numba.njit`` with the on-disk cache where one can be written."""
    try:
        compiled = numba.njit(cache=True, nogil=True)(function)
    except RuntimeError:  # no cache locator: a read-only tree and no writable user cache
        compiled = numba.njit(cache=False, nogil=True)(function)
    return cast(F, compiled)


def parallel_jit(function: F) -> F:
    """:func:`jit` for a loop over points (``prange``) run on every core."""
    try:
        compiled = numba.njit(cache=True, nogil=True, parallel=True)(function)
    except RuntimeError:
        compiled = numba.njit(cache=False, nogil=True, parallel=True)(function)
    return cast(F, compiled)
