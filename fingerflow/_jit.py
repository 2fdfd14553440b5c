"""The one compiler of the method: numba's ``njit``, its machine code cached on disk.

numba keeps a compiled function next to its source (``__pycache__``) or, where that folder is
read-only, in the user's cache (``NUMBA_CACHE_DIR``, else ``~/.cache``). Where neither can be
written the functions are compiled at first use in every process instead of loaded, and the
method runs all the same. ``NUMBA_DISABLE_JIT=1`` runs the same functions as plain Python
(slow; for a debugger).

numba checks a cached function against its own source file only: a compiled caller carries
the machine code of the compiled functions it calls from other files (the IK's tick calls the
QP solver of ``controllers/active_set.py``), and an edit there would leave the caller's cache
running the old callee. So every function compiled here records the files of the compiled
functions it can reach (through its module's globals: a compiled function or a module of them,
transitively), and its cache entry is stamped with their contents too: an edit to any of them
compiles it anew.
"""

from __future__ import annotations

import hashlib
import inspect
import sys
from collections.abc import Callable
from pathlib import Path
from types import ModuleType
from typing import Any, TypeVar, cast

import numba

F = TypeVar("F", bound=Callable[..., Any])

prange = numba.prange

SOURCES = "_kernel_sources"  # the attribute on a compiled function and on its module: the files it reaches


def _reached(function: Callable[..., Any]) -> frozenset[str]:
    """The source files of ``function`` and of every compiled function it names (module
    globals bound now: the imports), transitively."""
    files = {inspect.getfile(function)}
    for value in function.__globals__.values():
        if isinstance(value, ModuleType) or hasattr(value, SOURCES):
            files.update(getattr(value, SOURCES, ()))
    return frozenset(files)


def _stamped(compiled: Any, function: Callable[..., Any]) -> Any:
    """``compiled`` with its reach recorded and, where it caches, its cache stamp extended by
    the contents of the other files it reaches (numba's stamp covers its own file)."""
    files = _reached(function)
    setattr(compiled, SOURCES, files)
    module = sys.modules.get(function.__module__)
    if module is not None:
        setattr(module, SOURCES, frozenset(getattr(module, SOURCES, frozenset()) | files))
    others = sorted(files - {inspect.getfile(function)})
    cache_file = getattr(getattr(compiled, "_cache", None), "_cache_file", None)  # absent: no cache (NullCache)
    if others and cache_file is not None:
        digest = hashlib.sha256()
        for name in others:
            digest.update(Path(name).read_bytes())
        cache_file._source_stamp = (cache_file._source_stamp, digest.hexdigest())
    return compiled


def _compile(function: F, **options: Any) -> F:
    try:
        compiled = numba.njit(cache=True, nogil=True, **options)(function)
    except RuntimeError:  # no cache locator: a read-only tree and no writable user cache
        compiled = numba.njit(cache=False, nogil=True, **options)(function)
    return cast(F, _stamped(compiled, function))


def jit(function: F) -> F:
    """``numba.njit`` with the on-disk cache where one can be written."""
    return _compile(function)


def parallel_jit(function: F) -> F:
    """:func:`jit` for a loop over points (``prange``) run on every core."""
    return _compile(function, parallel=True)
