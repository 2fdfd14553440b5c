"""Where a run's trials execute: this process, a local process pool, or a Dask cluster.

Every engine runs the same task, :func:`trial_task`: one trial from the scenario and its
number, returning the results row and the trajectory file's bytes. The caller (on this
machine) writes both, so a cluster needs no shared file system and a row is the same
whichever engine, worker and order produced it (trial ``k`` draws everything from the seed
``[seed, k]``).

* ``LocalPool`` (the default): ``workers`` spawned processes on this machine.
* ``DaskCluster``: an existing Dask ``distributed`` scheduler at ``address`` (for example
  ``tcp://10.0.0.5:8786``; start one with ``dask scheduler`` and ``dask worker ADDRESS
  --nthreads 1`` on each machine, with this package installed). Dask over Ray: it is pure
  Python from PyPI (no daemons of its own to install), its ``LocalCluster`` runs on loopback
  inside a test, and its futures (``submit``/``as_completed``) are exactly this module's
  shape: independent tasks whose results arrive as they finish.
"""

from __future__ import annotations

import multiprocessing
from collections.abc import Callable, Iterable, Iterator
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from typing import Any, Protocol

from fingerflow.scenarios.spec import Scenario
from fingerflow.scenarios.trial import simulate, trajectory_bytes

TrialResult = tuple[dict[str, Any], bytes]  # the row and the trajectory (.npz) bytes


def trial_task(scenario: Scenario, trial: int, observer: Callable[[dict[str, Any]], None] | None = None) -> TrialResult:
    """Run one trial; return its row and its trajectory file's content (made in memory)."""
    row, arrays = simulate(scenario, trial, observer)
    return row.as_dict(), trajectory_bytes(arrays)


def trajectory_name(trial: int) -> str:
    return f"trial_{trial:05d}.npz"


class Engine(Protocol):
    """Runs trials of a scenario and yields their results as they finish."""

    def run(self, scenario: Scenario, trials: Iterable[int]) -> Iterator[TrialResult]: ...


_SCENARIO: Scenario | None = None  # a pool worker's copy


def _init(scenario: Scenario) -> None:
    global _SCENARIO
    _SCENARIO = scenario


def _pool_task(trial: int) -> TrialResult:
    assert _SCENARIO is not None
    return trial_task(_SCENARIO, trial)


class LocalPool:
    """``workers`` processes on this machine (``spawn``: no fork of MuJoCo or Pinocchio state);
    one worker runs the trials in this process.

    A worker that dies (killed, out of memory, a crash in native code) breaks the pool: the
    trials not yet finished then go to a fresh pool, up to ``retries`` times, so a run
    neither hangs nor loses a trial (``multiprocessing.Pool`` waits forever for the result
    of a dead worker); past that it raises, naming them."""

    def __init__(self, workers: int = 1, retries: int = 2) -> None:
        if workers < 1:
            raise ValueError(f"workers must be >= 1, got {workers}")
        self.workers = workers
        self.retries = retries

    def run(self, scenario: Scenario, trials: Iterable[int]) -> Iterator[TrialResult]:
        queue = iter(trials)
        if self.workers == 1:
            for k in queue:
                yield trial_task(scenario, k)
            return
        retry: list[int] = []  # trials of a broken pool, run first by the next one
        breaks = 0
        context = multiprocessing.get_context("spawn")
        window = 2 * self.workers  # trials in flight: memory does not grow with the count
        while True:
            pool = ProcessPoolExecutor(self.workers, mp_context=context, initializer=_init, initargs=(scenario,))
            futures: dict[Future[TrialResult], int] = {}
            broken = False
            try:
                while True:
                    while not broken and len(futures) < window:
                        drawn = retry.pop(0) if retry else next(queue, None)
                        if drawn is None:
                            break
                        futures[pool.submit(_pool_task, drawn)] = drawn
                    if not futures:
                        break
                    finished, _ = wait(futures, return_when=FIRST_COMPLETED)
                    for future in finished:
                        k = futures.pop(future)
                        try:
                            result = future.result()
                        except BrokenProcessPool:
                            retry.append(k)
                            broken = True
                            continue
                        yield result
            finally:
                pool.shutdown(wait=False, cancel_futures=True)
                _stop(pool)
            if not broken:
                return
            breaks += 1
            if breaks > self.retries:
                raise RuntimeError(
                    f"{scenario.name!r}: worker processes died {breaks} times; trials {sorted(retry)} and any after "
                    "them not run (the finished ones are saved; rerun to resume)"
                )


def _stop(pool: ProcessPoolExecutor) -> None:
    """Terminate the pool's processes (a generator closed early must not leave them running)."""
    processes = getattr(pool, "_processes", None) or {}
    for process in list(processes.values()):
        if process.is_alive():
            process.terminate()


class DaskCluster:
    """The trials as tasks on a running Dask ``distributed`` scheduler at ``address``."""

    def __init__(self, address: str) -> None:
        if not address:
            raise ValueError("cluster: needs a scheduler address such as tcp://127.0.0.1:8786, got ''")
        self.address = address

    def run(self, scenario: Scenario, trials: Iterable[int]) -> Iterator[TrialResult]:
        trials = list(trials)  # a cluster takes them all at once (the count is bounded by the scenario)
        try:
            from distributed import Client, as_completed
        except ImportError as error:  # pragma: no cover - the extra is part of the dev install
            raise RuntimeError("--cluster needs Dask: pip install 'fingerflow[cluster]'") from error
        try:
            client = Client(self.address, timeout=10)
        except OSError as error:
            raise ValueError(f"cluster: no Dask scheduler answers at {self.address!r} ({error})") from error
        try:
            shared = client.scatter(scenario, broadcast=True, hash=False)
            futures = [
                client.submit(trial_task, shared, k, key=f"{scenario.name}-{scenario.output}-{k}", pure=False)
                for k in trials
            ]
            try:
                for future in as_completed(futures):
                    yield future.result()
            finally:
                client.cancel(futures)
        finally:
            client.close()


def engine_for(workers: int = 1, cluster: str | None = None) -> Engine:
    """A Dask cluster if an address is given, else the local pool."""
    return DaskCluster(cluster) if cluster is not None else LocalPool(workers)
